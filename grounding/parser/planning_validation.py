"""The planning-based validation baseline (dissertation table 6.3): judge a parse by planning for it.

Instead of checking the goal condition on each end state, plan for it from
each start state with a bounded horizon ``h`` (breadth-first on the
deterministic grid, :func:`groundplan.planning.logical_planning.plan_within`)
and accept the parse when the state planning reaches puts the agent and
every block where the pair's end state has them. Williams et al. (ICRA
2018) report 20 minutes to 13 hours of learning for it against 87 s for
validation on the forms; :mod:`.bench` measures both on the same split.
"""

from __future__ import annotations

from ...planning.domains.cleanup import AGENT, BLOCK, X, Y, CleanupDomain
from ...planning.domains.cleanup_json import layout_from_state
from ...planning.logical_eval import StateModel, resolve
from ...planning.logical_planning import goal_test, plan_within
from ...planning.logical_form import Term
from ...planning.oomdp import OOState
from .corpus import Example
from .learning import Validator


def _placement(state: OOState) -> tuple:
    return tuple(sorted((o.name, o[X], o[Y]) for o in state.objects() if o.cls in (AGENT, BLOCK)))


def planning_validator(examples: list[Example], horizon: int) -> Validator:
    """``valid(form, index)``: planning for ``form`` within ``horizon`` steps reproduces every end state."""
    domains = [[CleanupDomain(layout_from_state(pre)) for pre, _ in ex.states] for ex in examples]
    cache: dict[tuple[Term, int], bool] = {}

    def valid(form: Term, index: int) -> bool:
        key = (form, index)
        if key in cache:
            return cache[key]
        ok = True
        ex = examples[index]
        for (pre, post), domain in zip(ex.states, domains[index]):
            resolved = resolve(form, StateModel(pre))
            if resolved is None:
                ok = False
                break
            reached = plan_within(domain, pre, goal_test(resolved, pre), horizon)
            if reached is None or reached == pre or _placement(reached) != _placement(post):
                ok = False
                break
        cache[key] = ok
        return ok

    return valid
