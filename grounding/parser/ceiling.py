"""The ceiling of the weakly supervised parser: commands whose state pairs some goal of the ontology validates.

Williams et al. (ICRA 2018) learn from pairs alone, so a command counts as
right only when its top parse validates on all of its pairs; when no
logical form of the ontology (:mod:`groundplan.planning.logical_eval`)
validates on them (a worker's pairs that disagree with each other or with
any goal the ontology can state), no parser can get it right. This module
measures that, as the grounding evaluation reports its ceiling.

The search space: references ``the`` / ``argmax`` / ``argmin`` over a class,
shape or colour predicate or a coherent conjunction of two of them, and the
agent; goals ``(R x y)`` for every relation ``R`` between the agent or a
reference and a reference, and conjunctions of two such goals. References
that name the same object in every start state are one, so the search runs
over the few distinct tuples of referents rather than every form.
"""

from __future__ import annotations

import itertools

from ...planning.logical_eval import CLASSES, COLOURS, RELATIONS, SHAPES, SIZES, SUPERLATIVES, THE, StateModel
from ...planning.logical_eval import coherent, evaluate
from ...planning.logical_form import Term, canonical, parse_term
from .corpus import Example


def _predicates() -> list[Term]:
    singles = CLASSES + SHAPES + COLOURS + SIZES
    texts = [f"(lambda $0 e ({p} $0))" for p in singles]
    texts += [f"(lambda $0 e (and ({a} $0) ({b} $0)))" for a, b in itertools.combinations(singles, 2)]
    terms = [canonical(parse_term(t)) for t in texts]
    return [t for t in terms if coherent(t)]


REFERENCES: tuple[Term, ...] = tuple(("a", ("c", d), p) for p in _predicates() for d in (THE, *SUPERLATIVES))
"""Every reference of the search space (a determiner over a predicate)."""


def _referents(pres: list[StateModel]) -> set[tuple]:
    """The distinct tuples (one object per start state) the agent and the references name."""
    out = {tuple(m.agent for m in pres)}
    for ref in REFERENCES:
        names = tuple(evaluate(ref, m) for m in pres)
        if None not in names:
            out.add(names)
    return out


def _atoms(models: list[tuple[StateModel, StateModel]]) -> tuple[list, list]:
    """The goals ``(R x y)`` over referent tuples: those true in every end state, with per pair whether they
    hold in the start state."""
    pres = [pre for pre, _ in models]
    referents = _referents(pres)
    true_after, before = [], []
    for relation in RELATIONS:
        for xs, ys in itertools.permutations(referents, 2):
            if all(post.relation(relation, x, y) for (_, post), x, y in zip(models, xs, ys)):
                true_after.append((relation, xs, ys))
                before.append(tuple(pre.relation(relation, x, y) for pre, x, y in zip(pres, xs, ys)))
    return true_after, before


def expressible(example: Example) -> bool:
    """Whether some goal of the search space (a relation, or two conjoined) validates on all the pairs."""
    atoms, before = _atoms(example.models)
    if any(not any(b) for b in before):
        return True
    return any(not any(a and b for a, b in zip(before[i], before[j]))
               for i, j in itertools.combinations(range(len(atoms)), 2))


def ceiling(examples: list[Example]) -> int:
    """How many of ``examples`` some goal of the search space validates on (the most a parser can get right)."""
    return sum(expressible(ex) for ex in examples)
