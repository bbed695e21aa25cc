import dataclasses

import numpy as np
import pytest

from groundplan.planning.amdp import OnlineAMDPSolver
from groundplan.planning.domains import scenario
from groundplan.planning.domains.cleanup import (BLOCK_IN_ROOM, AgentSpec, CleanupConfig, CleanupDomain, CleanupLayout,
                                                 ConfigurationError, DoorSpec, ObjectSpec, RoomSpec, ACTIONS)
from groundplan.planning.domains.cleanup_amdp import cleanup_hierarchy
from groundplan.planning.domains.cleanup_scenarios import TASKS
from groundplan.planning.execution import run_episode

RSS = TASKS["cleanup-rss2017"].config


def test_rss2017_layout_matches_the_dataset_readme():
    layout = CleanupLayout(RSS)
    assert layout.region_at[(6, 6)] == "room2" and layout.region_at[(3, 2)] == "room0"
    assert layout.door_at == {(6, 4): "door0", (2, 4): "door1"}
    assert layout.adjacent["door0"] == ("room0", "room2")


def test_state_counts_are_computed_not_enumerated():
    assert scenario("cleanup-3rm-1obj").state_count == 4 * 79 * 78
    assert 50e6 < scenario("cleanup-3rm").state_count < 60e6
    assert scenario("cleanup-4rm").state_count > 900e6
    assert scenario("cleanup-6rm").state_count > 1e12


@pytest.mark.parametrize("change, message", [
    (dict(rooms=RSS.rooms + (RoomSpec("room9", "red", 2, 2, 6, 6),)), "overlap"),
    (dict(doors=RSS.doors + (DoorSpec("door9", 3, 3),)), "door9.*not in a wall"),
    (dict(objects=(ObjectSpec("block0", 20, 3),)), "block0.*outside every room"),
    (dict(agent=AgentSpec(3, 2)), "both stand at"),
    (dict(rooms=(RoomSpec("room0", "mauve", 0, 0, 8, 4),) + RSS.rooms[1:]), "mauve"),
])
def test_bad_configurations_name_the_offending_element(change, message):
    with pytest.raises(ConfigurationError, match=message):
        CleanupLayout(dataclasses.replace(RSS, **change))


def test_config_from_plain_data_reports_missing_sections():
    with pytest.raises(ConfigurationError, match="agent"):
        CleanupConfig.from_dict({"rooms": []})
    with pytest.raises(ConfigurationError, match=r"rooms\[0\]"):
        CleanupConfig.from_dict({"rooms": [{"name": "r", "hue": "red"}], "agent": {"x": 1, "y": 1}})


def test_transitions_are_distributions_and_sampling_follows_them():
    layout = CleanupLayout(RSS)
    domain = CleanupDomain(layout)
    state = layout.initial_state()
    for action in ACTIONS:
        outcomes = domain.transitions(state, action)
        assert abs(sum(p for p, _ in outcomes) - 1.0) < 1e-12
    rng = np.random.default_rng(0)
    draws = [domain.sample(state, "west", rng).object("agent0")["x"] for _ in range(4000)]
    assert abs(np.mean(np.array(draws) == 5) - 0.9) < 0.02  # 0.1 slips north or south


def test_push_and_pull_move_the_object():
    layout = CleanupLayout(dataclasses.replace(RSS, move_noise=0.0))
    domain = CleanupDomain(layout)
    state = layout.initial_state().with_values("agent0", x=4, y=2, direction="west")
    pushed = domain.move(state, "west")
    assert (pushed.object("block0")["x"], pushed.object("agent0")["x"]) == (2, 3)
    pulled = domain.pull(pushed)
    assert (pulled.object("block0")["x"], pulled.object("agent0")["x"]) == (3, 4)
    against_wall = domain.move(domain.move(pushed, "west"), "west")
    assert against_wall.object("block0")["x"] == 1  # the wall at x = 0 stops it


@pytest.mark.parametrize("name", ["cleanup-rss2017", "cleanup-3rm-1obj", "cleanup-3rm"])
@pytest.mark.parametrize("method", ["amdp", "amdp-brtdp"])
def test_amdp_solves_cleanup(name, method):
    sc = scenario(name)
    successes = [sc.run(method, None, seed).success for seed in range(3)]
    assert all(successes)


def test_task_stack_descends_three_levels():
    sc = scenario("cleanup-rss2017")
    stacks = []
    result = sc.run("amdp", None, 0, prepare=lambda solver: setattr(solver, "on_push", lambda st: stacks.append([str(f) for f in st])))
    assert result.success
    assert stacks[2] == ["L2 root()", "L1 blockToRoom(block0, room2)", "L0 agentToRegion(door0)"]


def test_reactive_when_the_object_is_moved_mid_task():
    """The chair is taken from the robot and put back in the far corner of the red room (Figure 3.6)."""
    sc = scenario("cleanup-rss2017")
    layout = sc.domain.layout
    solver = sc.methods["amdp"](None, 0)
    moved = []

    def perturb(t, state):
        block = state.object("block0")
        if not moved and layout.region_at[(block["x"], block["y"])] != "room0":
            moved.append(t)
            return state.with_values("block0", x=1, y=1)
        return state

    result = run_episode(sc.domain, sc.start(None), solver, sc.goal.is_goal, np.random.default_rng(0), 300,
                         backups=lambda: solver.backups, perturb=perturb)
    assert moved, "the perturbation never fired"
    assert result.success, result.reason
    assert (1, 1) in [(s.object("block0")["x"], s.object("block0")["y"]) for s in result.trajectory]


def test_unreachable_goal_fails_explicitly_within_budget():
    locked = dataclasses.replace(RSS, doors=tuple(dataclasses.replace(d, locked=True) for d in RSS.doors))
    layout = CleanupLayout(locked)
    domain = CleanupDomain(layout)
    initial = layout.initial_state()
    solver = OnlineAMDPSolver(cleanup_hierarchy(layout, domain, (BLOCK_IN_ROOM("block0", "room2"),), initial), 10_000)
    result = run_episode(domain, initial, solver, lambda s: False, np.random.default_rng(0), 50,
                         backups=lambda: solver.backups)
    assert not result.success and result.steps == 0
    assert "unreachable" in result.reason and solver.backups <= 10_000


def test_infeasible_subtask_is_ruled_out_and_the_parent_routes_around_it():
    """Seed 45 of the six-room world: the basket ends up in a doorway the plan needs;
    the L0 subtask through it is infeasible, so L1 rules it out and takes another door."""
    sc = scenario("cleanup-6rm")
    solvers = []
    result = sc.run("amdp", None, 45, prepare=solvers.append)
    assert result.success, result.reason
    assert solvers[0]._ruled_out, "no subtask was ruled out: the regression scenario no longer exercises the path"
