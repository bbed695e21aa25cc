"""The skill executor on its own: a finished skill restarts for the same leaf only when it says it may."""

import numpy as np
from pydrake.systems.analysis import Simulator

from groundplan.planning.amdp import Invocation
from groundplan.robots.skills import Skill, SkillEventKind, SkillStatus
from groundplan.systems.skill_executor import SkillExecutor
from groundplan.systems.state_projection import ProjectedState


class Nudge(Skill):
    """Two ticks of a constant command, then done."""

    def __init__(self, repeats: bool):
        self.repeats_while_asked, self.ticks = repeats, 0

    def step(self, obs):
        self.ticks += 1
        return (1.0,), SkillStatus.DONE if self.ticks >= 2 else SkillStatus.RUNNING


def _starts(repeats: bool, seconds: float) -> int:
    executor = SkillExecutor({"nudge": lambda leaf, obs, seed: Nudge(repeats)}, "robot", 1, rate_hz=10.0,
                             region_of=lambda x, y: "room")
    simulator = Simulator(executor)
    context = simulator.get_mutable_context()
    executor.GetInputPort("leaf_subtask").FixValue(context, Invocation("nudge"))
    executor.GetInputPort("state").FixValue(context, ProjectedState({"robot": np.zeros(3)}, {}, None))
    simulator.AdvanceTo(seconds)
    return sum(1 for e in executor.memory(context).events if e.kind is SkillEventKind.STARTED)


def test_a_finished_skill_restarts_while_asked_only_when_it_repeats():
    assert _starts(repeats=True, seconds=1.0) >= 4
    assert _starts(repeats=False, seconds=1.0) == 1


class Stuck(Skill):
    """Fails on its first tick, every time."""

    name = "stuck"
    failure = "wedged"

    def step(self, obs):
        return (0.0,), SkillStatus.FAILED


def _stuck_executor(retries: int):
    executor = SkillExecutor({"nudge": lambda leaf, obs, seed: Stuck()}, "robot", 1, rate_hz=10.0,
                             region_of=lambda x, y: "room", recovery=lambda leaf, obs, seed: Nudge(True),
                             retry_delay_s=0.2, retries=retries)
    simulator = Simulator(executor)
    context = simulator.get_mutable_context()
    executor.GetInputPort("leaf_subtask").FixValue(context, Invocation("nudge"))
    executor.GetInputPort("state").FixValue(context, ProjectedState({"robot": np.zeros(3)}, {}, None))
    return executor, simulator, context


def test_a_skill_that_keeps_failing_gives_up_after_its_retries_with_a_recovery_between():
    executor, simulator, context = _stuck_executor(retries=3)
    simulator.AdvanceTo(10.0)
    memory = executor.memory(context)
    kinds = [e.kind for e in memory.events]
    assert kinds.count(SkillEventKind.FAILED) == 4 and kinds.count(SkillEventKind.RECOVERING) == 1
    assert kinds[-1] is SkillEventKind.GAVE_UP and memory.gave_up
    assert memory.events.last().reason == "wedged (failed 4 times in a row: gave up)"
    executor.start_over(context)  # a new task: the leaf is tried again
    simulator.AdvanceTo(10.15)
    assert [e.kind for e in executor.memory(context).events][-1] is SkillEventKind.FAILED


def test_a_leafs_failed_tries_are_kept_while_the_planner_sends_the_robot_elsewhere():
    """After its recovery the planner may give another leaf first (drive back into the room) and then the failing
    one again: its count goes on from where it was, so the executor still gives up."""
    executor = SkillExecutor({"stuck": lambda leaf, obs, seed: Stuck(), "nudge": lambda leaf, obs, seed: Nudge(False)},
                             "robot", 1, rate_hz=10.0, region_of=lambda x, y: "room", retry_delay_s=0.2, retries=3)
    simulator = Simulator(executor)
    context = simulator.get_mutable_context()
    executor.GetInputPort("state").FixValue(context, ProjectedState({"robot": np.zeros(3)}, {}, None))
    leaf_port = executor.GetInputPort("leaf_subtask")
    for _ in range(3):  # one failure of the stuck leaf, then the other leaf, then back
        leaf_port.FixValue(context, Invocation("stuck"))
        simulator.AdvanceTo(context.get_time() + 0.15)
        leaf_port.FixValue(context, Invocation("nudge"))
        simulator.AdvanceTo(context.get_time() + 0.5)
    leaf_port.FixValue(context, Invocation("stuck"))
    simulator.AdvanceTo(context.get_time() + 1.0)
    memory = executor.memory(context)
    failed = [e for e in memory.events if e.kind is SkillEventKind.FAILED]
    assert memory.gave_up and len(failed) == 4
    assert memory.events.last().reason == "wedged (failed 4 times in a row: gave up)"
