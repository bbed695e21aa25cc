"""Fickle Taxi: the model, its rewards, the AMDP hierarchy and the scenario."""

import numpy as np
import pytest

from groundplan.planning.amdp import OnlineAMDPSolver
from groundplan.planning.domains.taxi import (EAST, IN_TAXI, LOCATION_NAMES, NORTH, PICKUP, PUTDOWN, SOUTH, WEST,
                                              PASSENGER_DELIVERED, PASSENGER_IN_TAXI, TAXI_AT, TaxiDomain, TaxiTask,
                                              random_start)
from groundplan.planning.domains.taxi_amdp import GridDomain, taxi_hierarchy
from groundplan.planning.domains.taxi_scenario import taxi_scenario
from groundplan.planning.execution import run_episode
from groundplan.planning.mdp import Problem
from groundplan.planning.planners import ValueIteration


@pytest.fixture(scope="module")
def fickle():
    return TaxiDomain()


def test_transition_probabilities_sum_to_one(fickle):
    for domain in (fickle, TaxiDomain(0.0, 0.0), TaxiDomain(0.2, 0.0, putdown_anywhere=True)):
        states = domain.all_states()
        assert len(states) == domain.state_count == len(set(states))
        for s in states:
            for a in domain.actions(s):
                outs = domain.transitions(s, a)
                assert sum(p for p, _ in outs) == pytest.approx(1.0)
                assert all(p > 0 for p, _ in outs)
                assert len({n for _, n in outs}) == len(outs)


def test_walls_and_noise(fickle):
    det = TaxiDomain(0.0, 0.0)
    step = lambda x, y, a: det.key(det.transitions(det.state(x, y, 0, 1), a)[0][1])[:2]
    assert step(1, 4, EAST) == (1, 4)      # the wall below G's row, between columns 1 and 2
    assert step(1, 2, EAST) == (2, 2)      # the middle row is open
    assert step(0, 0, EAST) == (0, 0) and step(3, 1, WEST) == (3, 1)
    assert step(0, 4, NORTH) == (0, 4) and step(2, 0, SOUTH) == (2, 0)
    outs = {fickle.key(s)[:2]: p for p, s in fickle.transitions(fickle.state(2, 2, 0, 1), NORTH)}
    assert outs == pytest.approx({(2, 3): 0.8, (1, 2): 0.1, (3, 2): 0.1})
    # blocked sideways slips leave the taxi in place
    outs = {fickle.key(s)[:2]: p for p, s in fickle.transitions(fickle.state(1, 4, 0, 1), SOUTH)}
    assert outs == pytest.approx({(1, 3): 0.8, (0, 4): 0.1, (1, 4): 0.1})


def test_fickle_destination_changes_on_the_first_move_only(fickle):
    picked = fickle.transitions(fickle.make_state((0, 4), "R", "B"), PICKUP)
    [(p, riding)] = picked
    assert fickle.key(riding) == (0, 4, 4, 3, True)
    outs = fickle.transitions(riding, EAST)  # 0.8 east and 0.1 south move; 0.1 north bumps the border
    changed = {LOCATION_NAMES[fickle.key(s)[3]]: 0.0 for _, s in outs}
    for q, s in outs:
        changed[LOCATION_NAMES[fickle.key(s)[3]]] += q
    assert changed["B"] == pytest.approx(0.1 + 0.9 * 0.7)
    for other in ("R", "G", "Y"):
        assert changed[other] == pytest.approx(0.9 * 0.3 / 3)
    bumped = [s for _, s in outs if fickle.key(s)[:2] == (0, 4)]
    assert [fickle.key(s)[4] for s in bumped] == [True]  # still to come
    moved = [s for _, s in outs if fickle.key(s)[:2] != (0, 4)]
    assert not any(fickle.key(s)[4] for s in moved)
    # after the first move the destination is fixed
    calm = fickle.state(1, 2, 4, 3)
    assert {fickle.key(s)[3] for _, s in fickle.transitions(calm, NORTH)} == {3}


def test_fickleness_frequency_by_sampling(fickle):
    rng = np.random.default_rng(0)
    riding = fickle.state(2, 2, 4, 1, True)  # not a real pickup cell, but the flag is what matters
    n = 20000
    changed = sum(fickle.key(fickle.sample(riding, NORTH, rng))[3] != 1 for _ in range(n))
    assert changed / n == pytest.approx(0.3, abs=0.015)
    assert TaxiDomain(0.2, 0.0).transitions(TaxiDomain(0.2, 0.0).make_state((0, 4), "R", "B"), PICKUP)[0][1] \
        .object("passenger")["just_picked_up"] is False


def test_rewards_follow_dietterich(fickle):
    task = TaxiTask(fickle)
    waiting = fickle.make_state((0, 4), "R", "G")
    elsewhere = fickle.make_state((1, 1), "R", "G")
    [(_, riding)] = fickle.transitions(waiting, PICKUP)
    assert task.reward(waiting, PICKUP, riding) == -1
    assert task.reward(elsewhere, PICKUP, elsewhere) == -10
    assert task.reward(riding, PICKUP, riding) == -10
    at_goal = fickle.make_state((4, 4), IN_TAXI, "G")
    [(_, delivered)] = fickle.transitions(at_goal, PUTDOWN)
    assert task.reward(at_goal, PUTDOWN, delivered) == 20 and task.is_terminal(delivered) and task.is_goal(delivered)
    wrong = fickle.make_state((0, 0), IN_TAXI, "G")
    assert fickle.transitions(wrong, PUTDOWN) == [(1.0, wrong)]  # Dietterich: only at the destination
    assert task.reward(wrong, PUTDOWN, wrong) == -10
    assert task.reward(elsewhere, NORTH, fickle.state(1, 2, 0, 1)) == -1
    lo, hi = task.value_bounds(0.99)
    assert lo == pytest.approx(-1000) and hi == 20


def test_propositions(fickle):
    s = fickle.make_state((4, 4), IN_TAXI, "G")
    assert TAXI_AT.holds(s, "taxi", "G") and not TAXI_AT.holds(s, "taxi", "R")
    assert PASSENGER_IN_TAXI.holds(s, "passenger") and not PASSENGER_DELIVERED.holds(s, "passenger")
    assert [str(g) for g in TAXI_AT.groundings(s)] == [f"taxiAt taxi {n}" for n in "BGRY"]
    rebuilt = type(s).from_dict(s.to_dict())
    assert fickle.key(rebuilt) == fickle.key(s)


def test_heuristic_is_optimistic(fickle):
    task = TaxiTask(fickle)
    h = task.heuristic(0.99)
    for p, d in ((0, 3), (2, 1)):
        start = fickle.state(2, 2, p, d)
        policy = ValueIteration().plan(Problem(fickle, task, start, 0.99))
        for s in fickle.all_states():
            if not task.is_terminal(s) and policy.value(s) != task.value_bounds(0.99)[1]:
                assert h(s) >= policy.value(s) - 1e-9


def _amdp_episode(domain, seed, budget, nav_planner="brtdp", on_step=None):
    rng = np.random.default_rng(seed)
    state = random_start(domain, rng)
    solver = OnlineAMDPSolver(taxi_hierarchy(domain, nav_planner=nav_planner, seed=seed), budget)
    result = run_episode(domain, state, solver, TaxiTask(domain).is_goal, rng, 100, backups=lambda: solver.backups,
                         on_step=on_step and (lambda t, s, a: on_step(solver, s, a)))
    return solver, result


@pytest.mark.parametrize("nav_planner,budget", [("brtdp", 8000), ("astar", 1000)])
def test_amdp_solves_fickle_taxi(fickle, nav_planner, budget):
    for seed in range(20):
        solver, result = _amdp_episode(fickle, seed, budget, nav_planner)
        assert result.success, (seed, result.reason)
        assert result.steps <= 100
        assert result.backups <= budget


def test_task_stack_mid_episode_follows_the_fickle_destination(fickle):
    seen = []

    def watch(solver, state, action):
        seen.append((fickle.key(state), list(solver.task_stack), action))

    changes = 0
    for seed in range(40):
        seen.clear()
        _, result = _amdp_episode(fickle, seed, 8000, on_step=watch)
        assert result.success
        for key, stack, action in seen:
            x, y, p, d, flag = key
            assert stack[0] == "L2 root()"
            if p == 4 and not flag and action not in (PICKUP, PUTDOWN):
                assert stack[1:] == ["L1 put()", f"L0 nav({LOCATION_NAMES[d]})"]
            elif p < 4 and action not in (PICKUP, PUTDOWN):
                assert stack[1:] == ["L1 get()", f"L0 nav({LOCATION_NAMES[p]})"]
        dests = {key[3] for key, _, _ in seen}
        changes += len(dests) > 1
    assert changes > 0  # some episodes met a passenger who changed their mind, and were still solved


def test_amdp_with_a_tiny_budget_still_acts(fickle):
    solver, result = _amdp_episode(fickle, 0, 20)
    assert result.backups <= 20
    assert result.steps > 0


def test_scenario(tmp_path):
    scenario = taxi_scenario()
    assert scenario.state_count == 600 and scenario.max_steps == 100
    assert set(scenario.methods) == {"amdp", "maxq", "brtdp", "vi"}
    assert scenario.benchmark_methods == ("amdp", "maxq")
    starts = {scenario.domain.key(scenario.start(np.random.default_rng(i))) for i in range(200)}
    assert all(k[2] != k[3] and k[2] < 4 and not k[4] for k in starts) and len(starts) > 100
    for method in ("amdp", "vi", "brtdp"):
        result = scenario.run(method, None, 3)
        assert result.success, (method, result.reason)
    result = scenario.run("amdp", 4000, 5)
    assert result.success and result.backups <= 4000
    path = tmp_path / "taxi.png"
    scenario.draw(result.trajectory, str(path))
    assert path.stat().st_size > 1000 and path.read_bytes()[:4] == b"\x89PNG"
    assert "destination" in scenario.describe_state(result.trajectory[0])
    deterministic = taxi_scenario(noise=0.0, fickle=0.0)
    assert deterministic.state_count == 500


def test_grid_domain_matches_ground_moves(fickle):
    grid = GridDomain(fickle.noise)
    for x in range(5):
        for y in range(5):
            for a in (NORTH, SOUTH, EAST, WEST):
                ground = {fickle.key(s)[:2]: p for p, s in fickle.transitions(fickle.state(x, y, 0, 1), a)}
                abstract = {grid.state.key[s]: p for p, s in grid.transitions(grid.state(x, y), a)}
                assert ground == pytest.approx(abstract)
