"""Success checks of a station episode: when a task has ended, and whether it succeeded.

:func:`.episode.run_station_episode` ends a task by itself when the planner
reports an error, when the skill executor gives up on a leaf (the skill's
reason), or at the task's sim-time limit. Otherwise, every control period,
it asks its checks in turn for a :class:`Verdict`; the first one given ends
the task. A check keeps what it measured (the table's binned blocks) for the
configuration that made it to report.

- :class:`PlannerVerdict`: the planner's own verdict once it is done (the soak's goals).
- :class:`GoalReached`: the planner's verdict and the true poses in the goal's regions (a Cleanup goal).
- :class:`RobotInRegion`: the robot's true pose in a region once the planner is done (a corridor behaviour).
- :class:`BlocksBinned`: every block a person put down is off the table (Baxter's standing instruction).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..planning.task_spec import GoalSpec
from ..systems.station import AGENT
from ..worlds.table import ASIDE_AREA, BIN_AREA
from ..worlds.table_scene import block_pose
from .episode_state import Episode, SuccessCheck, Verdict

if TYPE_CHECKING:
    from ..planning.domains.corridor import GoalRegion
    from .perturbations import Person

SETTLE_S = 5.0
"""How long after the planner is done a still-running skill may go on before the goal is checked (s)."""


def _done_reason(episode: Episode) -> str:
    task = episode.planner.task
    return task.status.reason if task is not None else "the planner is done"


class PlannerVerdict(SuccessCheck):
    """The task ends when the planner is done; its verdict is the task's."""

    def verdict(self, episode: Episode) -> Verdict | None:
        memory = episode.planner
        return Verdict(memory.success, _done_reason(episode)) if memory.done else None


class GoalReached(SuccessCheck):
    """The planner is done and the robot's skill has stopped (or :data:`SETTLE_S` have passed); success is the
    planner's verdict and, for a goal, every entity's true pose in its goal region."""

    def begin(self, episode: Episode) -> None:
        self._done_at: float | None = None

    def verdict(self, episode: Episode) -> Verdict | None:
        memory = episode.planner
        if not memory.done:
            return None
        if episode.skill is not None and episode.now <= (self._done_at or 1e18) + SETTLE_S:
            self._done_at = episode.now if self._done_at is None else self._done_at
            return None
        truth = memory.success and all(episode.station.world.region_of(*episode.true_pose(entity)[:2]) == region
                                       for entity, region in self._goal_regions(episode))
        return Verdict(memory.success and truth, _done_reason(episode), truth)

    @staticmethod
    def _goal_regions(episode: Episode) -> list[tuple[str, str]]:
        """(entity, region) pairs of a goal spec, as bound when it was given (none for steps and formulas)."""
        spec = episode.spec
        if not isinstance(spec, GoalSpec) or spec.step is not None:
            return []
        return [tuple(p.arguments) for p in spec.propositions]


class RobotInRegion(SuccessCheck):
    """Once the planner is done, success is the robot's true pose in ``region`` (a corridor behaviour's
    ground truth, :class:`groundplan.worlds.scenario.BehaviourGoal`)."""

    def __init__(self, region: "GoalRegion"):
        self.region = region

    def verdict(self, episode: Episode) -> Verdict | None:
        if not episode.planner.done:
            return None
        inside = self.region.holds(*episode.true_pose(AGENT))
        reason = _done_reason(episode) if inside else f"the robot ended outside the region: {_done_reason(episode)}"
        return Verdict(episode.planner.success and inside, reason, inside)


class BlocksBinned(SuccessCheck):
    """Baxter's table: the task ends once ``person`` has put every block down, each is in the bin or the aside
    area and no skill is moving a block. Measures, from the blocks' true poses, each revealed block's area
    (``areas``; None: fell off the table) and how many blocks had been revealed when the first red one
    entered the bin (``first_red_binned_after``: the GLTL failure)."""

    def __init__(self, person: "Person"):
        self.person = person
        self.areas: dict[str, str | None] = {}
        self.first_red_binned_after: int | None = None

    def verdict(self, episode: Episode) -> Verdict | None:
        self.measure(episode.station, episode.context)
        if not (self.person.done and all(a in (BIN_AREA, ASIDE_AREA) for a in self.areas.values())):
            return None
        if episode.skill is not None and episode.skill.block is not None:
            return None
        return Verdict(True, "every block put down is in the bin or aside")

    def measure(self, station, root_context) -> None:
        """The revealed blocks' areas now (and the first red one binned)."""
        plant = station.plant
        plant_context = plant.GetMyContextFromRoot(root_context)
        colours = self.person.colours
        self.areas = {}
        for block in self.person.chosen[:len(self.person.revealed)]:
            p = block_pose(plant, plant_context, block).translation()
            self.areas[block.name] = None if p[2] < station.world.table.z - 0.05 else station.world.region_of(p[0], p[1])
        if self.first_red_binned_after is None and any(
                area == BIN_AREA and colours[b] == "red" for b, area in self.areas.items()):
            self.first_red_binned_after = len(self.person.revealed)
