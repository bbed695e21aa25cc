"""The soak driver: goals every window, each with an outcome, memory sampled, deterministic in the seed."""

import pytest

from groundplan.robots import load_scenario
from groundplan.bench.soak import random_goal, run_soak


@pytest.mark.slow
def test_a_short_soak_gives_every_window_a_goal_and_an_outcome():
    scenario = load_scenario("cleanup-3room")
    report = run_soak(scenario, sim_s=40.0, goal_every_s=20.0, seed=1)
    assert len(report.goals) == 2 and len(report.memory) == 3
    assert report.goals[1].given_s == pytest.approx(20.0, abs=0.1)
    assert all(g.success or g.reason for g in report.goals)
    assert report.sim_s == pytest.approx(40.0, abs=0.1)


def test_random_goals_name_the_worlds_rooms_and_block():
    import numpy as np

    scenario = load_scenario("cleanup-3room")
    goals = {random_goal(scenario, np.random.default_rng(s)) for s in range(40)}
    assert goals == {f"{kind} roomIs{c}" for kind in ("blockInRoom block0", "agentInRoom agent0")
                     for c in ("Red", "Green", "Blue")}


def test_the_soak_is_a_goal_schedule_on_the_one_runner():
    scenario = load_scenario("cleanup-3room")
    told = []
    report = run_soak(scenario, sim_s=6.0, goal_every_s=3.0, seed=0, on_goal=lambda goal, mb: told.append(goal))
    assert [g.given_s for g in report.goals] == pytest.approx([0.0, 3.0], abs=0.06) and told == report.goals
    assert all(g.given_s <= g.ended_s <= g.given_s + 3.0 + 1e-6 and g.reason for g in report.goals)
    assert len(report.memory) == 3 and report.sim_s == pytest.approx(6.0, abs=0.06)
