"""Symbol sequences in a corridor world: the spec planner that drives to each learned symbol's region in turn.

The station's planner for :class:`~groundplan.planning.task_spec.SymbolSequenceSpec`
(dissertation 7.3): the spec carries its symbol model; for the current
symbol, the target is where running that symbol's skill from the robot's
pose first enters the symbol's region on the map
(:func:`groundplan.symbols.planning.symbol_target`), and the leaf subtask is
``driveToPose(target)``, which the robot's skill table runs as an OMPL
path timed by ruckig. Once the projected pose is within ``reach`` of the
target, the next symbol is planned from there; after the last, the task
succeeds. A symbol whose skill never enters its region from here fails the
task with the reason.
"""

from __future__ import annotations

import copy
import math

from ..planning.amdp import Invocation, SolverStatus
from ..planning.domains.cleanup import X, Y
from ..planning.domains.corridor import DRIVE_TO_POSE, YAW, CorridorMap
from ..planning.motion.occupancy import Footprint
from ..planning.motion.se2 import wrap_angle
from ..planning.oomdp import OOState
from ..planning.task_spec import SymbolSequenceSpec
from .planning import NoSymbolTarget, symbol_target
from ..planning.spec_planners.base import SpecPlanner


class SymbolTask:
    """One symbol sequence being followed: the current symbol's target pose and the leaf that drives there."""

    def __init__(self, spec: SymbolSequenceSpec, corridor: CorridorMap, footprint: Footprint, agent: str,
                 reach: tuple[float, float]):
        self.spec, self.corridor, self.footprint, self.agent, self.reach = spec, corridor, footprint, agent, reach
        self.index, self.target = 0, None
        self.reached: list[tuple[float, float, float]] = []
        self.status = SolverStatus()
        self.task_stack = [f"symbols {spec}"]

    def __deepcopy__(self, memo) -> "SymbolTask":
        """A copy with its own progress; the spec, its model and the map are shared."""
        twin = copy.copy(self)
        twin.reached, twin.task_stack = list(self.reached), list(self.task_stack)
        return twin

    def _arrived(self, pose: tuple[float, float, float]) -> bool:
        tx, ty, tyaw = self.target
        return (math.hypot(pose[0] - tx, pose[1] - ty) <= self.reach[0]
                and abs(wrap_angle(pose[2] - tyaw)) <= self.reach[1])

    def act(self, state: OOState) -> Invocation | None:
        if self.status.done:
            return None
        agent = state.object(self.agent)
        pose = (float(agent[X]), float(agent[Y]), float(agent[YAW]))
        if self.target is not None and self._arrived(pose):
            self.reached.append(pose)
            self.index, self.target = self.index + 1, None
        symbols = self.spec.symbols
        if self.index == len(symbols):
            self.status = SolverStatus(True, True, f"reached {' -> '.join(symbols)}")
            self.task_stack = [f"symbols {self.spec} (reached)"]
            return None
        if self.target is None:
            try:
                self.target = symbol_target(self.spec.model, symbols[self.index], self.corridor, self.footprint, pose)
            except NoSymbolTarget as err:
                self.status = SolverStatus(True, False, str(err))
                return None
        x, y, yaw = self.target
        self.task_stack = [f"symbols {self.spec}", f"symbol {self.index + 1}/{len(symbols)} {symbols[self.index]} "
                           f"at ({x:.2f}, {y:.2f}, {math.degrees(yaw):.0f} deg)"]
        return Invocation(DRIVE_TO_POSE, ((round(x, 3), round(y, 3), round(yaw, 3)),))


class SymbolPlanner(SpecPlanner):
    """Symbol-sequence specs in the corridor world ``corridor`` for a robot of ``footprint``."""

    kind = SymbolSequenceSpec.kind

    def __init__(self, corridor: CorridorMap, footprint: Footprint, agent: str,
                 reach: tuple[float, float] = (0.08, 0.2)):
        self.corridor, self.footprint, self.agent, self.reach = corridor, footprint, agent, reach

    def start(self, spec: SymbolSequenceSpec, state: OOState) -> SymbolTask:
        if spec.model is None:
            raise ValueError(f"the symbol sequence {spec} comes with no symbol model to ground it on the map")
        if not spec.symbols:
            raise ValueError("an empty symbol sequence: the instruction named no learned symbol")
        return SymbolTask(spec, self.corridor, self.footprint, self.agent, self.reach)
