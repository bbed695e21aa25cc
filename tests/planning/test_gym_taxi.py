"""Our Taxi against Gymnasium's Taxi-v4: the same optimal values from every start state.

With noise and fickleness off and Gymnasium's putdown rule, ValueIteration on
:class:`TaxiDomain` and on the adapted ``gymnasium.make("Taxi-v4")`` agree on
all 400 live states (states mapped one-to-one through ``encode``).
"""

import gymnasium
import pytest

from groundplan.planning.domains.gym_adapter import GymDomain, GymTask, Terminated
from groundplan.planning.domains.taxi import HEIGHT, LOCATIONS, TaxiDomain, TaxiTask
from groundplan.planning.mdp import Problem
from groundplan.planning.planners import ValueIteration

GAMMA = 0.95


def _values(domain, task, starts):
    """Optimal values of every state reached from ``starts`` (one unlimited VI per start not yet covered)."""
    values = {}
    for start in starts:
        if start in values:
            continue
        planner = ValueIteration(budget=None, epsilon=1e-11)
        policy = planner.plan(Problem(domain, task, start, GAMMA))
        assert planner.budget.limit is None
        reached, _ = planner._reachable(Problem(domain, task, start, GAMMA))
        for s in reached:
            values[s] = policy.value(s)
    return values


@pytest.fixture(scope="module")
def envs():
    env = gymnasium.make("Taxi-v4")
    yield env
    env.close()


def test_adapter_reads_the_model(envs):
    domain = GymDomain(envs)
    assert len(domain.states) == 500
    for s in domain.states:
        for a in domain.actions(s):
            assert sum(p for p, _ in domain.transitions(s, a)) == pytest.approx(1.0)
    terminal = [k for s in domain.states for a in domain.actions(s) for _, k in domain.transitions(s, a)
                if isinstance(k, Terminated)]
    assert terminal and all(domain.reward(*_find(domain, k)) == 20 for k in terminal[:5])


def _find(domain, terminal):
    for s in domain.states:
        for a in domain.actions(s):
            if any(k == terminal for _, k in domain.transitions(s, a)):
                return s, a, terminal
    raise AssertionError


def test_optimal_values_match_gymnasium(envs):
    gym_env = envs.unwrapped
    gdomain = GymDomain(envs)
    gtask = GymTask(gdomain)
    ours = TaxiDomain(noise=0.0, fickle=0.0, putdown_anywhere=True)
    task = TaxiTask(ours)

    pairs = []
    for x in range(5):
        for y in range(HEIGHT):
            for p in range(len(LOCATIONS) + 1):
                for d in range(len(LOCATIONS)):
                    if p == d:
                        continue  # delivered: terminal here, only ever entered through a terminating step there
                    pairs.append((ours.state(x, y, p, d), gym_env.encode(HEIGHT - 1 - y, x, p, d)))
    assert len(pairs) == 400

    v_ours = _values(ours, task, [s for s, _ in pairs])
    v_gym = _values(gdomain, gtask, [g for _, g in pairs])
    worst = max(abs(v_ours[s] - v_gym[g]) for s, g in pairs)
    assert worst < 1e-6
    # spot checks: the values are real (not bounds), e.g. deliveries one step away are worth +20
    s = ours.make_state((3, 0), "taxi", "B")
    assert v_ours[s] == pytest.approx(20.0)


def test_decode_agrees_with_our_coordinates(envs):
    gym_env = envs.unwrapped
    for i, (name, _, x, y) in enumerate(LOCATIONS):
        assert gym_env.locs[i] == (HEIGHT - 1 - y, x), name


def test_every_deterministic_step_matches_gymnasium(envs):
    gym_env = envs.unwrapped
    ours = TaxiDomain(noise=0.0, fickle=0.0, putdown_anywhere=True)
    task = TaxiTask(ours)
    actions = {0: "south", 1: "north", 2: "east", 3: "west", 4: "pickup", 5: "putdown"}
    for s in ours.all_states():
        x, y, p, d, _ = ours.key(s)
        if p == d:
            continue
        for a, name in actions.items():
            [(prob, nxt, r, terminated)] = gym_env.P[gym_env.encode(HEIGHT - 1 - y, x, p, d)][a]
            [(q, ours_next)] = ours.transitions(s, name)
            nx, ny, np_, nd, _ = ours.key(ours_next)
            assert gym_env.encode(HEIGHT - 1 - ny, nx, np_, nd) == nxt, (ours.key(s), name)
            assert task.reward(s, name, ours_next) == r
            assert task.is_terminal(ours_next) == terminated
