"""The skill executor on its own: a finished skill restarts for the same leaf only when it says it may."""

import numpy as np
from pydrake.systems.analysis import Simulator

from groundplan.planning.amdp import Invocation
from groundplan.robots.skills import Skill, SkillStatus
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
    log = executor.memory(context).log
    return sum(1 for _, _, status in log if status == "start")


def test_a_finished_skill_restarts_while_asked_only_when_it_repeats():
    assert _starts(repeats=True, seconds=1.0) >= 4
    assert _starts(repeats=False, seconds=1.0) == 1
