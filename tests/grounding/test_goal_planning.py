"""Grounded goals at each level become planners that act; the response-time benchmark on a few goals."""

from __future__ import annotations

import numpy as np
import pytest

from groundplan.grounding.dataset import corpus_layout
from groundplan.grounding.goal_planning import PLANNERS, PlanningWorld, doubled, make_actor, plan_episode
from groundplan.grounding.prediction import LiftedExample
from groundplan.grounding import response_time
from groundplan.grounding.response_time import RATIOS, Timing, plot_ratios, run_response_benchmark
from groundplan.planning.amdp import OnlineAMDPSolver
from groundplan.planning.domains.cleanup import CleanupLayout


def test_doubled_layout_keeps_rooms_doors_and_objects():
    layout = corpus_layout()
    big = CleanupLayout(doubled(layout.config))
    assert set(big.rooms) == set(layout.rooms) and set(big.door_at.values()) == set(layout.door_at.values())
    assert big.adjacent == layout.adjacent
    assert big.free_cells > 4 * layout.free_cells


@pytest.mark.parametrize("level, goal", [(2, "agentInRegion agent0 room1"), (1, "agentInRegion agent0 door1"),
                                         (1, "blockInRegion block0 door0"), (0, "goNorth")])
def test_amdp_rooted_at_the_goal_level_reaches_the_goal(level, goal):
    episode = plan_episode(level, goal)
    assert episode.success, episode.reason
    assert episode.response_s > 0.0
    if level == 0:
        assert episode.steps >= 1
    else:
        assert episode.lines[0].startswith("▸ L" + str(level))


def test_level_one_root_plans_over_regions():
    actor = make_actor(PlanningWorld(corpus_layout()), "amdp", 1, "agentInRegion agent0 door0")
    assert isinstance(actor, OnlineAMDPSolver)
    actor.act(PlanningWorld(corpus_layout()).initial)
    assert actor.task_stack[0].startswith("L1 root") and actor.task_stack[-1].startswith("L0")


def test_every_planner_answers_under_a_backup_cap():
    world = PlanningWorld(corpus_layout())
    for planner in PLANNERS:
        actor = make_actor(world, planner, 2, "agentInRegion agent0 room1 blockInRegion block0 room2", budget=50)
        assert actor.act(world.initial) in ("north", "south", "east", "west", "pull")
    with pytest.raises(ValueError, match="unknown planner"):
        make_actor(world, "magic", 2, "agentInRegion agent0 room1")


def test_response_benchmark_on_three_commands(tmp_path):
    examples = [LiftedExample("go to the green room", 2, "agentInRegion roomIsGreen"),
                LiftedExample("go into the red room", 1, "agentInRegion roomIsRed"),
                LiftedExample("one step north", 0, "goNorth")]
    small = corpus_layout()
    report = run_response_benchmark(examples, budget=3000, layouts={"corpus": small})
    layout = report.layouts[0]
    assert layout.commands == 3 and set(layout.summary) == set(PLANNERS)
    for name, _, _ in RATIOS:
        assert np.isfinite(layout.ratio_values(name)).all()
        assert 0.0 <= layout.ratios[name]["wilcoxon_p"] <= 1.0
    assert report.to_dict()["layouts"][0]["commands"] == 3
    assert plot_ratios(report, tmp_path / "ratios.png").stat().st_size > 1000


THREE = [LiftedExample("go to the green room", 2, "agentInRegion roomIsGreen"),
         LiftedExample("go into the red room", 1, "agentInRegion roomIsRed"),
         LiftedExample("go to the green room now", 2, "agentInRegion roomIsGreen")]


def test_response_timings_are_placed_by_goal_and_a_stopped_sweep_keeps_complete_commands(monkeypatch):
    """Jobs are the distinct (planner, level, goal): the third command shares the first's. A fake sweep
    finishes them backwards, each timed at its index in ms, and is stopped before NH of the second command."""
    def backwards_then_stopped(function, jobs, workers, backend, address, on_result):
        done = {}
        for index in reversed(range(len(jobs))):
            if jobs[index][1:3] == ("nh", 1):
                continue
            done[index] = Timing(index / 1e3, index / 1e3, index, False)
            on_result(index, done[index])
        return done, True

    monkeypatch.setattr(response_time, "collect_sweep", backwards_then_stopped)
    report = run_response_benchmark(THREE, budget=10, layouts={"corpus": corpus_layout()})
    (layout,) = report.layouts
    assert report.interrupted and (report.timings, report.timings_total) == (5, 6)
    assert layout.levels == [2, 2]
    first = {planner: layout.seconds[planner][0] for planner in PLANNERS}
    assert [layout.seconds[p][1] for p in PLANNERS] == [first[p] for p in PLANNERS]
    assert sorted(first.values()) == [0.0, 0.001, 0.002] and first["base"] == 0.002


def test_response_benchmark_times_the_same_goals_on_one_and_two_workers():
    reports = [run_response_benchmark(THREE, budget=3000, layouts={"corpus": corpus_layout()}, workers=workers)
               for workers in (1, 2)]
    one, two = (r.layouts[0] for r in reports)
    assert not reports[1].interrupted and reports[1].timings == reports[1].timings_total == 6
    assert one.levels == two.levels == [2, 1, 2] and one.censored == two.censored
    assert all(len(one.seconds[p]) == len(two.seconds[p]) == 3 for p in PLANNERS)
