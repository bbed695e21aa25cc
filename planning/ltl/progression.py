"""Formula progression: LTLf semantics without an automaton, and GLTL's geometric steps.

Progression (Bacchus and Kabanza, AIJ 2000) rewrites a formula after one
step into what the rest of the trace must satisfy. On finite traces
(De Giacomo and Vardi, IJCAI 2013) a trace ``s0 .. sn`` satisfies ``f`` iff
``n == 0`` and :func:`holds_at_end` holds of ``f`` in ``s0``, or ``n > 0``
and ``s1 .. sn`` satisfies ``progress(f, s0)``.

GLTL (Littman et al., "Environment-independent task specifications via
GLTL", 2017) gives every temporal operator a constant chance of expiring each
step; :func:`geometric_progress` returns the distribution over residual
formulas, with ``mu`` the chance that an operator is still active at the next
step (its expected horizon is ``1 / (1 - mu)``).

Residuals are kept canonical (conjunctions and disjunctions flattened,
deduplicated, sorted; constants absorbed) so that the set of formulas
reachable by progression stays finite.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Collection, Iterable, Sequence

from .formula import (AND, EVENTUALLY, FALSE, NEXT, NOT, OR, TRUE, Atom, Binary, Constant, Formula,
                      Unary, to_prefix)

Letter = frozenset  # the propositions true in one state
MAX_OUTCOMES = 4096
"""The most residual formulas one geometric step may weigh (nested operators multiply them)."""


class SpecificationTooLarge(ValueError):
    """GLTL's progression met more residual formulas than its limits allow."""


def negation(f: Formula) -> Formula:
    if isinstance(f, Constant):
        return FALSE if f.value else TRUE
    if isinstance(f, Unary) and f.op == NOT:
        return f.operand
    return Unary(NOT, f)


def _operands(op: str, f: Formula) -> Iterable[Formula]:
    if isinstance(f, Binary) and f.op == op:
        yield from _operands(op, f.left)
        yield from _operands(op, f.right)
    else:
        yield f


def junction(op: str, items: Iterable[Formula]) -> Formula:
    """The canonical conjunction (``op == '&'``) or disjunction of ``items``."""
    unit, zero = (TRUE, FALSE) if op == AND else (FALSE, TRUE)
    parts: set[Formula] = set()
    for item in items:
        for part in _operands(op, item):
            if part == zero:
                return zero
            if part != unit:
                parts.add(part)
    if not parts:
        return unit
    ordered = sorted(parts, key=to_prefix)
    node = ordered[0]
    for part in ordered[1:]:
        node = Binary(op, node, part)
    return node


def conjunction(*items: Formula) -> Formula:
    return junction(AND, items)


def disjunction(*items: Formula) -> Formula:
    return junction(OR, items)


@lru_cache(maxsize=200_000)
def progress(f: Formula, letter: Letter) -> Formula:
    """What the rest of a trace must satisfy once a state labelled ``letter`` is read (LTLf)."""
    if isinstance(f, Constant):
        return f
    if isinstance(f, Atom):
        return TRUE if f.name in letter else FALSE
    if isinstance(f, Unary):
        if f.op == NOT:
            return negation(progress(f.operand, letter))
        if f.op == NEXT:
            return f.operand
        if f.op == EVENTUALLY:
            return disjunction(progress(f.operand, letter), f)
        return conjunction(progress(f.operand, letter), f)  # ALWAYS
    if f.op == AND:
        return conjunction(progress(f.left, letter), progress(f.right, letter))
    if f.op == OR:
        return disjunction(progress(f.left, letter), progress(f.right, letter))
    return disjunction(progress(f.right, letter), conjunction(progress(f.left, letter), f))  # UNTIL


def holds_at_end(f: Formula, letter: Letter) -> bool:
    """Whether ``f`` holds of the one-state trace ``letter`` (the last state of a trace)."""
    if isinstance(f, Constant):
        return f.value
    if isinstance(f, Atom):
        return f.name in letter
    if isinstance(f, Unary):
        if f.op == NOT:
            return not holds_at_end(f.operand, letter)
        if f.op == NEXT:
            return False  # strong next: there is no next state
        return holds_at_end(f.operand, letter)  # F and G on one state
    if f.op == AND:
        return holds_at_end(f.left, letter) and holds_at_end(f.right, letter)
    if f.op == OR:
        return holds_at_end(f.left, letter) or holds_at_end(f.right, letter)
    return holds_at_end(f.right, letter)  # UNTIL


def satisfies(trace: Sequence[Collection[str]], f: Formula) -> bool:
    """LTLf satisfaction of a non-empty finite trace of letters (sets of true propositions)."""
    if not trace:
        raise ValueError("LTLf traces are non-empty")
    for letter in trace[:-1]:
        f = progress(f, frozenset(letter))
        if isinstance(f, Constant):
            return f.value
    return holds_at_end(f, frozenset(trace[-1]))


@lru_cache(maxsize=200_000)
def geometric_progress(f: Formula, letter: Letter, mu: float) -> tuple[tuple[float, Formula], ...]:
    """GLTL's step: the residual formulas after reading ``letter``, with probabilities.

    ``F g`` holds now if ``g`` does, otherwise stays active with probability
    ``mu`` and fails when it expires; ``G g`` fails now if ``g`` does,
    otherwise stays active with probability ``mu`` and is met when it expires;
    ``g U h`` holds if ``h`` does, fails if neither does, and otherwise stays
    active with probability ``mu`` and fails when it expires. ``X g`` does
    not expire. Every operator expires independently.
    """
    if isinstance(f, Constant):
        return ((1.0, f),)
    if isinstance(f, Atom):
        return ((1.0, TRUE if f.name in letter else FALSE),)
    if isinstance(f, Unary):
        if f.op == NEXT:
            return ((1.0, f.operand),)
        inner = geometric_progress(f.operand, letter, mu)
        if f.op == NOT:
            return tuple((p, negation(g)) for p, g in inner)
        if f.op == EVENTUALLY:
            return _mix([(p * q, disjunction(g, rest)) for p, g in inner for q, rest in ((mu, f), (1 - mu, FALSE))])
        return _mix([(p * q, conjunction(g, rest)) for p, g in inner for q, rest in ((mu, f), (1 - mu, TRUE))])
    left = geometric_progress(f.left, letter, mu)
    right = geometric_progress(f.right, letter, mu)
    if len(left) * len(right) > MAX_OUTCOMES:
        raise _too_many()
    if f.op == AND:
        return _mix([(p * q, conjunction(a, b)) for p, a in left for q, b in right])
    if f.op == OR:
        return _mix([(p * q, disjunction(a, b)) for p, a in left for q, b in right])
    return _mix([(p * q * r, disjunction(b, conjunction(a, rest)))
                 for p, a in left for q, b in right for r, rest in ((mu, f), (1 - mu, FALSE))])


def _too_many() -> SpecificationTooLarge:
    return SpecificationTooLarge(f"one GLTL step weighs more than {MAX_OUTCOMES} residual formulas (the limit "
                                 "MAX_OUTCOMES): too many nested temporal operators for GLTL")


def _mix(outcomes: list[tuple[float, Formula]]) -> tuple[tuple[float, Formula], ...]:
    merged: dict[Formula, float] = {}
    for p, g in outcomes:
        if p > 0.0:
            merged[g] = merged.get(g, 0.0) + p
    if len(merged) > MAX_OUTCOMES:
        raise _too_many()
    return tuple(sorted(((p, g) for g, p in merged.items()), key=lambda o: to_prefix(o[1])))
