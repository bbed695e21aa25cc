"""Goals to the AMDP: the spec planner of goal propositions (dissertation 3.3.3, 4.5).

A :class:`GoalSpec` is bound to the objects of the current state by the
grounding module's binder (:func:`groundplan.planning.domains.cleanup_binding.bind_goal`:
object ids or lifted descriptions) and solved by the online AMDP over the
world's own Cleanup hierarchy (built from its layout: L2 rooms, L1 regions;
the L1 actions ``agentToRegion``/``blockToRegion`` are the leaf subtasks the
robot's skills execute). Because the hierarchy re-projects on every step
(Algorithm 1 of ICAPS 2017), a block moved under the robot changes the
abstract state and the plan at once. A level-0 step goal (``goNorth``) has
one leaf, ``gridStep(north)``, until the agent has moved one cell.
"""

from __future__ import annotations

from ..domains.cleanup_binding import bind_goal
from ..amdp import AMDPHierarchy, Invocation, OnlineAMDPSolver, SolverStatus
from ..domains.cleanup import AGENT, OFFSETS, X, Y, CleanupDomain, CleanupLayout
from ..domains.cleanup_amdp import GRID_STEP, cleanup_hierarchy
from ..oomdp import GroundedProposition, OOState
from ..task_spec import GoalSpec
from .base import SpecPlanner


class GridStepTask:
    """A level-0 step goal: the leaf ``gridStep(heading)`` until the agent stands one cell further."""

    def __init__(self, spec: GoalSpec, state: OOState):
        agent = state.objects_of_class(AGENT)[0]
        dx, dy = OFFSETS[spec.step]
        self.agent, self.target, self.heading = agent.name, (agent[X] + dx, agent[Y] + dy), spec.step
        self.status = SolverStatus()
        self.task_stack = [f"L0 {spec}"]

    def act(self, state: OOState) -> Invocation | None:
        agent = state.object(self.agent)
        if (agent[X], agent[Y]) == self.target:
            self.status = SolverStatus(done=True, success=True, reason="goal reached")
            return None
        return Invocation(GRID_STEP, (self.heading,))


def upper_hierarchy(layout: CleanupLayout, goal: tuple[GroundedProposition, ...], state: OOState) -> AMDPHierarchy:
    """The Cleanup AMDP's L2 and L1 nodes for ``goal``; the L1 actions are the leaf subtasks."""
    full = cleanup_hierarchy(layout, CleanupDomain(layout), goal, state)
    return AMDPHierarchy({name: node for name, node in full.nodes.items() if node.level >= 1}, full.root)


class AmdpGoalPlanner(SpecPlanner):
    """Goal specs in the Cleanup World ``layout``, by the online AMDP solver."""

    kind = GoalSpec.kind

    def __init__(self, layout: CleanupLayout):
        self.layout = layout

    def start(self, spec: GoalSpec, state: OOState):
        if spec.step is not None:
            return GridStepTask(spec, state)
        return OnlineAMDPSolver(upper_hierarchy(self.layout, bind_goal(spec, state), state))
