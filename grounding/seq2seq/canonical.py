"""Formulas compared by meaning up to operand order: the equivalence-aware exact match.

Exact match (Gopalan et al., RSS 2018) counts ``& F B F C`` wrong against
``& F C F B``, though both say "eventually blue and eventually green". A
corpus whose labels order commutative operands arbitrarily (crowd workers'
word order, or a derivation's convention) would then charge the model for
notation. :func:`canonical` rewrites a formula into a normal form under the
identities that hold in LTL whatever the trace: ``&`` and ``|`` are
commutative, associative and idempotent (operands flattened, sorted and
deduplicated), and ``! ! f`` is ``f``; ``F F f`` is ``F f`` and ``G G f`` is
``G f``. Two formulas with the same canonical form are equivalent; the
converse does not hold (``! F f`` and ``G ! f`` stay apart), so the measure
is a lower bound of semantic accuracy, and cheap (no automaton).
"""

from __future__ import annotations

from typing import Collection

from ...planning.ltl.formula import (ALWAYS, AND, EVENTUALLY, NOT, OR, Atom, Binary, Constant, Formula,
                                     FormulaError, Unary)
from .propositions import parse_declared

_COMMUTATIVE = (AND, OR)
_IDEMPOTENT_UNARY = (EVENTUALLY, ALWAYS)


def _operands(node: Formula, op: str) -> list[Formula]:
    """The flattened operands of a chain of ``op``."""
    if isinstance(node, Binary) and node.op == op:
        return _operands(node.left, op) + _operands(node.right, op)
    return [node]


def _key(node: Formula) -> str:
    if isinstance(node, Atom):
        return node.name
    if isinstance(node, Constant):
        return "true" if node.value else "false"
    if isinstance(node, Unary):
        inner = node.operand
        if node.op == NOT and isinstance(inner, Unary) and inner.op == NOT:
            return _key(inner.operand)
        if node.op in _IDEMPOTENT_UNARY and isinstance(inner, Unary) and inner.op == node.op:
            return _key(inner)
        return f"{node.op} {_key(inner)}"
    if node.op in _COMMUTATIVE:
        keys = sorted({_key(o) for o in _operands(node, node.op)})
        if len(keys) == 1:
            return keys[0]
        return f"{node.op}({', '.join(keys)})"
    return f"{node.op}({_key(node.left)}, {_key(node.right)})"


def canonical(text: str, declared: Collection[str] = ()) -> str | None:
    """The normal form of a prefix formula (``declared`` names read as propositions), or ``None`` when it
    does not parse."""
    try:
        return _key(parse_declared(text, declared))
    except FormulaError:
        return None


def equivalent(reference: str, prediction: str, declared: Collection[str] = ()) -> bool:
    """Whether ``prediction`` equals ``reference`` up to the identities of :func:`canonical`."""
    if prediction == reference:
        return True
    form = canonical(prediction, declared)
    return form is not None and form == canonical(reference, declared)
