"""The ``taxi`` scenario: Fickle Taxi wired to the methods of the ICAPS 2017 comparison.

The domain is :mod:`.taxi`, its AMDP hierarchy :mod:`.taxi_amdp`, its MAXQ
graph :mod:`.taxi_maxq` and its picture :mod:`.taxi_drawing`; this module
only puts them together into a :class:`PlanningScenario` (``--domain taxi``).
"""

from __future__ import annotations

import numpy as np

from ..amdp import OnlineAMDPSolver
from ..execution import PolicyActor
from ..maxq import MAXQQ
from ..mdp import Problem
from ..oomdp import OOState
from ..planners import BRTDP, ValueIteration
from ..scenario import PlanningScenario
from .taxi import TaxiDomain, TaxiTask, describe, random_start
from .taxi_amdp import GridDomain, taxi_hierarchy
from .taxi_drawing import draw
from .taxi_maxq import taxi_maxq_hierarchy

#: An episode completes when the passenger is delivered within this many primitive steps (ICAPS 2017).
MAX_STEPS = 100


def taxi_scenario(
    noise: float = 0.2,
    fickle: float = 0.3,
    putdown_anywhere: bool = False,
    gamma: float = 0.99,
    nav_planner: str = "brtdp",
    brtdp_epsilon: float = 0.5,
) -> PlanningScenario:
    """Fickle Taxi from Gymnasium's random starts, and the methods of the ICAPS 2017 comparison.

    Methods (each a factory ``(budget, seed) -> actor``): ``amdp``, the
    online AMDP solver of :mod:`.taxi_amdp` sharing the budget across its
    planners; ``maxq``, the MAXQ-Q learner of :mod:`.taxi_maxq`, learning
    within the budget on its own simulator and then acting greedily;
    ``brtdp`` and ``vi``, flat BRTDP and value iteration on the ground MDP.
    An episode completes when the passenger is delivered within 100 steps.
    """
    domain = TaxiDomain(noise, fickle, putdown_anywhere)
    task = TaxiTask(domain)
    grid = GridDomain(noise)
    maxq_hierarchy = taxi_maxq_hierarchy(domain)
    flat = Problem(domain, task, domain.state(0, 0, 0, 1), gamma, heuristic=task.heuristic(gamma))

    def start(rng: np.random.Generator) -> OOState:
        return random_start(domain, rng)

    def amdp(budget, seed):
        hierarchy = taxi_hierarchy(domain, nav_planner=nav_planner, gamma=gamma, brtdp_epsilon=brtdp_epsilon,
                                   seed=seed, grid=grid)
        return OnlineAMDPSolver(hierarchy, budget)

    def maxq(budget, seed):
        # the learner's generator differs from the episode's, so it does not rehearse the test start
        return MAXQQ(maxq_hierarchy, domain, task, start, budget, seed=(seed, 1))

    def brtdp(budget, seed):
        planner = BRTDP(budget, seed=seed, max_depth=MAX_STEPS, refine_trials=None)
        return PolicyActor(planner, Problem(domain, task, flat.initial_state, gamma, heuristic=flat.heuristic,
                                            _cache=flat._cache))

    def vi(budget, seed):
        return PolicyActor(ValueIteration(budget), Problem(domain, task, flat.initial_state, gamma, _cache=flat._cache))

    rules = ("noisy" if noise else "deterministic") + (", fickle" if fickle else "")
    return PlanningScenario(
        name="taxi",
        description=f"Dietterich's Taxi ({rules}; noise {noise}, fickleness {fickle}), random starts",
        domain=domain,
        goal=task,
        start=start,
        methods={"amdp": amdp, "maxq": maxq, "brtdp": brtdp, "vi": vi},
        max_steps=MAX_STEPS,
        state_count=domain.state_count,
        draw=lambda trajectory, path: draw(domain, trajectory, path),
        describe_state=lambda s: describe(domain, s),
        default_budgets=(1000, 2000, 4000, 8000, 16000, 32000, 64000),
        benchmark_methods=("amdp", "maxq"),
    )
