"""Standing instructions: a temporal task that stays in force while the world keeps changing.

"Put every block you find in the bin" is never finished: the human keeps
placing blocks. The agent follows the product policy while its task is
open and takes the scenario's idle action while it is met. Under the exact
semantics the DFA keeps reading the trace, so a new block reopens the task.
Under GLTL a specification that ended (its operators expired, accepting or
rejecting) is issued again from the formula, as a person repeating the
instruction would (dissertation 5.3.2); its product is solved once, from
every environment state, by the sparse GLTL solver (:mod:`.gltl_sparse`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..mdp import Action, Problem, State
from ..planners import PlanningFailure, ValueIteration
from .automaton import translate
from .formula import Formula
from .gltl import GLTLProduct, SpecificationMDP, SpecificationTask
from .gltl_sparse import GLTLSolution, solve_gltl
from .labelled import LabelledScenario
from .planner import EXACT, GLTL, parse_formula
from .product import AutomatonTask, ProductDomain


@dataclass
class StandingPolicy:
    """A solved product and how its task state follows the environment.

    ``planner`` is the exact semantics' value iteration (it solves states met later as they come);
    GLTL's product is solved once, in ``solved_s``."""

    scenario: LabelledScenario
    formula: Formula
    semantics: str
    problem: Problem
    policy: object
    planner: ValueIteration | None = None
    solved_s: float = 0.0

    @property
    def planning_s(self) -> float:
        """Wall time spent planning so far: the first solve and every state solved on the way."""
        return self.solved_s + (self.planner.stats.wall_s if self.planner is not None else 0.0)

    def first_task_state(self, env_state: int) -> int:
        """The task state on starting in ``env_state``."""
        return self.problem.domain.start(env_state)[1] if self.semantics == EXACT else 0

    def act(self, env_state: int, task_state: int) -> Action:
        product = (env_state, task_state)
        if self.problem.is_terminal(product):
            return self.scenario.idle_action
        try:
            return self.policy.action(product)
        except PlanningFailure:
            return self.scenario.idle_action  # the task cannot be met from here

    def advance(self, task_state: int, env_state: int, next_env_state: int, rng: np.random.Generator) -> int:
        """The task state after the environment moved from ``env_state`` to ``next_env_state``."""
        domain = self.problem.domain
        if self.semantics == EXACT:
            return domain.step(task_state, next_env_state)
        spec = domain.spec
        if task_state in (spec.accept, spec.reject):
            task_state = 0  # the instruction is issued again
        outs = spec.step[task_state][domain.letters[env_state]]
        return outs[_draw(rng, [p for p, _ in outs])][1]


def solve_standing(scenario: LabelledScenario, formula: Formula | str, semantics: str = EXACT, mu: float = 0.99,
                   gamma: float = 0.99) -> StandingPolicy:
    """Solve the product from the start with value iteration from the planning core; states met
    later (a met task reopened) are solved when first reached."""
    if isinstance(formula, str):
        formula = parse_formula(formula, scenario.propositions)
    env = scenario.compiled()
    if semantics == EXACT:
        dfa = translate(formula)
        product = ProductDomain(env, dfa)
        problem = Problem(product, AutomatonTask(dfa), product.start(0), gamma)
    elif semantics == GLTL:
        spec = SpecificationMDP(formula, mu)
        problem = Problem(GLTLProduct(env, spec), SpecificationTask(spec), (0, 0), gamma)
        t0 = time.perf_counter()
        solution = solve_gltl(env, spec, gamma, start=None)
        if not solution.accepts:
            raise PlanningFailure(f"goal unreachable: no product state reachable from the start satisfies {problem.task}")
        return StandingPolicy(scenario, formula, semantics, problem, _SolutionPolicy(solution),
                              solved_s=time.perf_counter() - t0)
    else:
        raise ValueError(f"unknown semantics {semantics!r}: choose {EXACT!r} or {GLTL!r}")
    planner = ValueIteration()
    policy = planner.plan(problem)
    return StandingPolicy(scenario, formula, semantics, problem, policy, planner)


class _SolutionPolicy:
    """A GLTL solution's greedy actions as a policy (a terminal or unreachable state has none: the standing
    task idles there)."""

    def __init__(self, solution: GLTLSolution):
        self.solution = solution

    def action(self, state: tuple[int, int]) -> Action:
        action = self.solution.action(state)
        if action is None:
            raise PlanningFailure(f"the GLTL product state {state} has no action")
        return action


def run_standing(standing: StandingPolicy, rng: np.random.Generator, max_steps: int,
                 on_step: Callable[[State, Action, State], bool] | None = None) -> int:
    """Act for up to ``max_steps`` steps; ``on_step(before, action, after)`` returning true stops early.

    Returns the number of steps taken.
    """
    env = standing.scenario.compiled()
    s = 0
    task = standing.first_task_state(s)
    for t in range(max_steps):
        action = standing.act(s, task)
        outs = env.transitions(s, action)
        nxt = outs[_draw(rng, [p for p, _ in outs])][1]
        task = standing.advance(task, s, nxt, rng)
        stop = on_step is not None and on_step(env.states[s], action, env.states[nxt])
        s = nxt
        if stop:
            return t + 1
    return max_steps


def _draw(rng: np.random.Generator, probabilities: list[float]) -> int:
    if len(probabilities) == 1:
        return 0
    return int(min(np.searchsorted(np.cumsum(probabilities), rng.random(), side="right"), len(probabilities) - 1))
