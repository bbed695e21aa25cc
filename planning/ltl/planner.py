"""Plan an LTL or GLTL formula in a labelled scenario: the one call the CLI and grounding use.

``plan_ltl(scenario, "F & B F C")`` compiles the formula (Spot DFA for the
exact LTLf semantics, a specification MDP for GLTL), plans in the product
with the environment, runs the plan or policy, and checks the trace it
produced against the formula by progression, independently of the
automaton that planned it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Collection

import numpy as np

from ..execution import PolicyActor, run_episode
from ..mdp import Problem
from ..planners import PlanningFailure, ValueIteration
from .automaton import translate
from .formula import Formula, FormulaError, atoms, parse_prefix, to_infix
from .infix import parse_infix
from .gltl import GLTLProduct, SpecificationMDP, SpecificationTask
from .gltl_sparse import SolutionActor, solve_gltl
from .labelled import LabelledScenario
from .product import AutomatonTask, ProductDomain, breadth_first_plan
from .progression import satisfies

EXACT, GLTL = "exact", "gltl"


class _Clock:
    """Wall and process CPU time since it was made (the CPU time tells planning apart from a busy machine)."""

    def __init__(self):
        self.wall, self.cpu = time.perf_counter(), time.process_time()

    def spent(self) -> dict[str, float]:
        return dict(planning_s=time.perf_counter() - self.wall, planning_cpu_s=time.process_time() - self.cpu)


def parse_formula(text: str, propositions: Collection[str] | None = None) -> Formula:
    """Read prefix (``F & B F C``) or infix (``F(B & F C)``) notation, whichever parses.

    When neither does, the error of the reading that got further is raised.
    """
    try:
        return parse_prefix(text, propositions)
    except FormulaError as prefix_error:
        try:
            return parse_infix(text, propositions)
        except FormulaError as infix_error:
            raise max((prefix_error, infix_error), key=lambda e: e.position) from None


@dataclass
class LTLPlanResult:
    """What planning a temporal formula produced.

    ``satisfiable`` is false when no trace at all meets the formula (exact
    semantics) or acceptance is unreachable (GLTL); ``found`` whether a
    plan or policy for it exists in this environment; ``satisfied`` whether
    the executed ``trace`` satisfies the formula on finite traces.
    ``planning_s`` is wall time, ``planning_cpu_s`` the process's CPU time
    over the same span (on a busy machine the two part).
    """

    formula: Formula
    semantics: str
    satisfiable: bool
    found: bool
    satisfied: bool
    message: str
    actions: list = field(default_factory=list)
    trace: list = field(default_factory=list)
    letters: list = field(default_factory=list)
    planning_s: float = 0.0
    planning_cpu_s: float = 0.0
    compile_s: float = 0.0
    specification_states: int = 0
    product_states: int = 0


def plan_ltl(scenario: LabelledScenario, formula: Formula | str, semantics: str = EXACT, mu: float = 0.99,
             gamma: float = 0.99, seed: int = 0, planner: str = "auto", max_steps: int | None = None) -> LTLPlanResult:
    """Plan ``formula`` in ``scenario`` (a :class:`LabelledScenario` or its name) and run it once.

    ``semantics`` is ``"exact"`` (LTLf, via Spot's DFA) or ``"gltl"``
    (geometric operators with parameter ``mu``). For the exact semantics,
    ``planner="auto"`` searches the determinised product breadth-first when
    the environment is deterministic and runs value iteration on the
    product otherwise; ``"vi"`` forces value iteration. For GLTL, ``"auto"``
    is the sparse solver of :mod:`.gltl_sparse` and ``"vi"`` the planning
    core's value iteration on the product (the slower reference). ``seed``
    draws the stochastic outcomes of the run.
    """
    if isinstance(scenario, str):
        from ..domains.labelled_scenarios import labelled_scenario

        scenario = labelled_scenario(scenario)
    if isinstance(formula, str):
        formula = parse_formula(formula, scenario.propositions)
    else:
        unknown = sorted(atoms(formula) - set(scenario.propositions))
        if unknown:
            raise FormulaError(f"unknown proposition {unknown[0]!r}; known propositions: "
                               f"{', '.join(sorted(scenario.propositions))}", 0, unknown[0])
    if semantics not in (EXACT, GLTL):
        raise ValueError(f"unknown semantics {semantics!r}: choose {EXACT!r} or {GLTL!r}")
    if planner not in ("auto", "vi"):
        raise ValueError(f"unknown planner {planner!r}: choose 'auto' or 'vi'")
    t0 = time.perf_counter()
    env = scenario.compiled()
    compile_s = time.perf_counter() - t0
    steps = max_steps if max_steps is not None else scenario.max_steps
    rng = np.random.default_rng(seed)
    t0 = _Clock()
    if semantics == EXACT:
        result = _plan_exact(scenario, formula, planner, gamma, rng, steps, t0)
    else:
        result = _plan_gltl(scenario, formula, mu, gamma, planner, rng, steps, t0)
    result.compile_s = compile_s
    if result.trace:
        result.letters = [scenario.letter(s) for s in result.trace]
        result.satisfied = satisfies(result.letters, formula)
    return result


def _plan_exact(scenario: LabelledScenario, formula: Formula, planner: str, gamma: float,
                rng: np.random.Generator, steps: int, t0: _Clock) -> LTLPlanResult:
    dfa = translate(formula)
    env = scenario.compiled()
    base = dict(formula=formula, semantics=EXACT, specification_states=dfa.states)
    if dfa.is_empty:
        return LTLPlanResult(**base, satisfiable=False, found=False, satisfied=False,
                             message=f"unsatisfiable: no finite trace satisfies {to_infix(formula)}",
                             **t0.spent())
    deterministic = all(len(outs) == 1 for per_action in env.outcomes for outs in per_action)
    if deterministic and planner == "auto":
        plan = breadth_first_plan(env, dfa, 0)
        spent = t0.spent()
        if plan is None:
            return LTLPlanResult(**base, satisfiable=True, found=False, satisfied=False, **spent,
                                 message=f"no trace of {scenario.name} from its start satisfies {to_infix(formula)}")
        return LTLPlanResult(**base, satisfiable=True, found=True, satisfied=False, **spent,
                             message=f"shortest plan: {len(plan.actions)} steps", actions=list(plan.actions),
                             trace=[env.states[s] for s in plan.states], product_states=plan.expanded)
    product = ProductDomain(env, dfa)
    problem = Problem(product, AutomatonTask(dfa), product.start(0), gamma)
    return _solve_and_run(problem, scenario, base, steps, rng, t0,
                          unreachable=f"no policy in {scenario.name} reaches a state satisfying {to_infix(formula)}")


def _plan_gltl(scenario: LabelledScenario, formula: Formula, mu: float, gamma: float, planner: str,
               rng: np.random.Generator, steps: int, t0: _Clock) -> LTLPlanResult:
    """GLTL: ``planner="auto"`` solves the product as sparse matrices (:mod:`.gltl_sparse`), ``"vi"`` with the
    planning core's value iteration on the product domain (the reference it is measured against). A formula no
    finite trace satisfies is reported unsatisfiable without planning (a geometric operator's expiry would
    otherwise count as meeting it)."""
    if translate(formula).is_empty:
        return LTLPlanResult(formula=formula, semantics=f"{GLTL}(mu={mu:g})", satisfiable=False, found=False,
                             satisfied=False, message=f"unsatisfiable: no finite trace satisfies {to_infix(formula)}",
                             **t0.spent())
    spec = SpecificationMDP(formula, mu)
    base = dict(formula=formula, semantics=f"{GLTL}(mu={mu:g})", specification_states=len(spec))
    product = GLTLProduct(scenario.compiled(), spec)
    unreachable = f"unsatisfiable under GLTL: no policy reaches acceptance of {to_infix(formula)}"
    if planner == "vi":
        problem = Problem(product, SpecificationTask(spec), (0, 0), gamma)
        return _solve_and_run(problem, scenario, base, steps, rng, t0, unreachable=unreachable, lagging=True)
    solution = solve_gltl(scenario.compiled(), spec, gamma)
    if not solution.accepts:
        return LTLPlanResult(**base, satisfiable=False, found=False, satisfied=False, message=unreachable,
                             **t0.spent())
    spent = t0.spent()
    task = SpecificationTask(spec)
    episode = run_episode(product, (0, 0), SolutionActor(solution), task.is_goal, rng, steps,
                          backups=lambda: solution.backups)
    return _run_result(episode, scenario, base, spent, int(solution.reachable.sum()), lagging=True)


def _solve_and_run(problem: Problem, scenario: LabelledScenario, base: dict[str, Any], steps: int,
                   rng: np.random.Generator, t0: _Clock, unreachable: str, lagging: bool = False) -> LTLPlanResult:
    """Value iteration on the product, then one sampled run. ``lagging``: the task state
    reads a state's letter on leaving it (GLTL), so the run's last state was never read."""
    planner = ValueIteration()
    try:
        policy = planner.plan(problem)
    except PlanningFailure:
        return LTLPlanResult(**base, satisfiable=False, found=False, satisfied=False, message=unreachable,
                             **t0.spent())
    spent = t0.spent()
    actor = PolicyActor(planner, problem)
    actor.policy = policy
    episode = run_episode(problem.domain, problem.initial_state, actor, problem.task.is_goal, rng, steps,
                          backups=lambda: planner.stats.backups)
    return _run_result(episode, scenario, base, spent, planner.stats.backups, lagging)


def _run_result(episode, scenario: LabelledScenario, base: dict[str, Any], spent: dict[str, float], product_states: int,
                lagging: bool) -> LTLPlanResult:
    env = scenario.compiled()
    states, actions = [env.states[s] for s, _ in episode.trajectory], list(episode.actions)
    if lagging:  # the specification has read every state but the last: the run ends there
        states, actions = states[:-1] or states, actions[:-1]
    verdict = "specification met" if episode.success else episode.reason
    return LTLPlanResult(**base, satisfiable=True, found=episode.success, satisfied=False, **spent,
                         message=f"{verdict} after {len(actions)} steps", actions=actions, trace=states,
                         product_states=product_states)
