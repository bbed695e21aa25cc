"""LTL formulas: the syntax tree, its prefix reader and writer, its infix writer (the reader: :mod:`.infix`).

Operators are those of the published grounding corpora (Gopalan et al.,
RSS 2018; dissertation ch. 5): unary ``! F G X`` and binary ``& | U`` over
propositions that are one letter (``R``, ``B``) or a word
(``chair_in_blue``); ``true`` and ``false`` are the constants. ``X`` is the
*strong* next of LTLf (De Giacomo and Vardi, IJCAI 2013): ``X f`` demands a
next step.

Two notations, each read and written exactly (``parse(write(f)) == f``):

- prefix, space-separated, as in the corpora: ``F & B F C``, ``& F B G ! R``;
- infix, for people: ``F(B & F C)``, ``F B & G !R``. Precedence from tight to
  loose is unary, ``U`` (right-associative), ``&``, ``|`` (both
  left-associative); parentheses group.

A malformed formula raises :class:`FormulaError` naming the token position,
the token, and what was expected; an unknown proposition is refused by name
when the known ones are given.

Depth is bounded: no node nests more than :data:`MAX_DEPTH` operators (a
node knows its depth, set when it is made, so the bound costs one addition).
Readers, writers, hashing, equality, progression and the Spot translation
may then walk a tree recursively without ever meeting Python's recursion
limit, and a formula from a user (``F F F ... a`` ten thousand times, 250
nested parentheses) is refused with :class:`FormulaDepthError`, which names
the limit and the token where it was passed. The readers themselves keep
their own stacks (prefix) or count their nesting (infix), so no input
reaches the interpreter's limit first.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Collection, Iterator, Sequence

import numpy as np

NOT, EVENTUALLY, ALWAYS, NEXT = "!", "F", "G", "X"
AND, OR, UNTIL = "&", "|", "U"
UNARY = (NOT, EVENTUALLY, ALWAYS, NEXT)
BINARY = (AND, OR, UNTIL)
TEMPORAL = (EVENTUALLY, ALWAYS, NEXT, UNTIL)
OPERATORS = UNARY + BINARY
TRUE_TOKEN, FALSE_TOKEN = "true", "false"

PROPOSITION_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
MAX_DEPTH = 128
"""The deepest operator nesting a formula may have (the published corpora's deepest is under 10)."""


class FormulaError(ValueError):
    """A formula that cannot be read: ``position`` is the 0-based index of the
    offending token (``len(tokens)`` when the text ended too early) and
    ``token`` the token itself (``None`` at the end)."""

    def __init__(self, message: str, position: int, token: str | None):
        super().__init__(message)
        self.position = position
        self.token = token


class FormulaDepthError(FormulaError):
    """A formula nested deeper than :data:`MAX_DEPTH` operators."""


def too_deep(where: str = "") -> FormulaDepthError:
    """The error of a formula past :data:`MAX_DEPTH` (placed at its token by :func:`at_token`)."""
    return FormulaDepthError(f"the formula nests more than {MAX_DEPTH} operators{where} (the depth limit "
                             f"MAX_DEPTH = {MAX_DEPTH})", 0, None)


class Formula:
    """Base of the syntax tree. Nodes are immutable, hashable and compare structurally.

    ``depth``: operator nesting, 0 for an atom or a constant, at most :data:`MAX_DEPTH`.
    """

    depth = 0

    def __deepcopy__(self, memo) -> "Formula":
        """A formula tree is immutable: share it."""
        return self

    def __str__(self) -> str:
        return to_infix(self)

    def __repr__(self) -> str:
        return f"Formula({to_prefix(self)!r})"


@dataclass(frozen=True, repr=False)
class Atom(Formula):
    """A proposition, true in a state when the domain's labelling says so."""

    name: str


@dataclass(frozen=True, repr=False)
class Constant(Formula):
    """``true`` or ``false``."""

    value: bool


@dataclass(frozen=True, repr=False)
class Unary(Formula):
    """``! f``, ``F f``, ``G f`` or ``X f``."""

    op: str
    operand: Formula

    def __post_init__(self) -> None:
        _set_depth(self, self.operand.depth + 1)


@dataclass(frozen=True, repr=False)
class Binary(Formula):
    """``l & r``, ``l | r`` or ``l U r``."""

    op: str
    left: Formula
    right: Formula

    def __post_init__(self) -> None:
        _set_depth(self, max(self.left.depth, self.right.depth) + 1)


def _set_depth(node: Formula, value: int) -> None:
    if value > MAX_DEPTH:
        raise too_deep()
    object.__setattr__(node, "depth", value)


TRUE, FALSE = Constant(True), Constant(False)


def atoms(formula: Formula) -> frozenset[str]:
    """The propositions a formula mentions."""
    return frozenset(n.name for n in walk(formula) if isinstance(n, Atom))


def walk(formula: Formula) -> Iterator[Formula]:
    """Every node, parents before children."""
    stack = [formula]
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, Unary):
            stack.append(node.operand)
        elif isinstance(node, Binary):
            stack.extend((node.right, node.left))


def depth(formula: Formula) -> int:
    """Operator nesting depth: 0 for an atom or constant."""
    return formula.depth


# --------------------------------------------------------------------------- prefix

def to_prefix(formula: Formula) -> str:
    """The space-separated prefix form of the corpora: ``F & B F C``."""
    out: list[str] = []
    stack = [formula]
    while stack:
        node = stack.pop()
        if isinstance(node, Atom):
            out.append(node.name)
        elif isinstance(node, Constant):
            out.append(TRUE_TOKEN if node.value else FALSE_TOKEN)
        elif isinstance(node, Unary):
            out.append(node.op)
            stack.append(node.operand)
        else:
            out.append(node.op)
            stack.extend((node.right, node.left))
    return " ".join(out)


def parse_prefix(text: str, propositions: Collection[str] | None = None) -> Formula:
    """Read a space-separated prefix formula such as ``& F B G ! R``.

    ``propositions``, when given, are the only names allowed.
    """
    tokens = text.split()
    if not tokens:
        raise FormulaError("empty formula: expected a proposition or one of " + " ".join(OPERATORS), 0, None)
    reader = _PrefixReader(tokens, propositions)
    formula = reader.formula("a formula")
    if reader.index < len(tokens):
        raise FormulaError(
            f"unexpected {tokens[reader.index]!r} at token {reader.index} after a complete formula "
            f"({' '.join(tokens[:reader.index])}): expected the end", reader.index, tokens[reader.index])
    return formula


class _PrefixReader:
    """Prefix tokens read with an explicit stack of open operators (no recursion)."""

    def __init__(self, tokens: Sequence[str], propositions: Collection[str] | None):
        self.tokens = tokens
        self.propositions = propositions
        self.index = 0

    def formula(self, expected: str) -> Formula:
        # Each frame: (operator, operands read so far).
        frames: list[tuple[str, list[Formula]]] = []
        need = expected
        while True:
            if self.index >= len(self.tokens):
                raise FormulaError(f"the formula ends after token {self.index - 1}: expected {need}",
                                   self.index, None)
            token = self.tokens[self.index]
            self.index += 1
            if token in UNARY or token in BINARY:
                if len(frames) == MAX_DEPTH:
                    raise at_token(too_deep(), self.index - 1, token)
                frames.append((token, []))
                need = f"the operand of {token!r} (token {self.index - 1})" if token in UNARY else \
                    f"the first operand of {token!r} (token {self.index - 1})"
                continue
            node = read_leaf(token, self.index - 1, self.propositions, need)
            while frames:
                op, done = frames[-1]
                done.append(node)
                arity = 1 if op in UNARY else 2
                if len(done) < arity:
                    need = f"the second operand of {op!r}"
                    break
                frames.pop()
                node = Unary(op, done[0]) if arity == 1 else Binary(op, done[0], done[1])
            else:
                return node


def at_token(error: FormulaError, position: int, token: str | None) -> FormulaError:
    """``error`` placed at token ``position``."""
    return type(error)(f"{error} at token {position} ({token!r})", position, token)


def read_leaf(token: str, position: int, propositions: Collection[str] | None, expected: str) -> Formula:
    """The constant or proposition ``token`` (at token ``position``) names; anything else, or a proposition
    not among ``propositions`` when they are given, is a :class:`FormulaError` saying what was ``expected``."""
    if token == TRUE_TOKEN:
        return TRUE
    if token == FALSE_TOKEN:
        return FALSE
    if not PROPOSITION_PATTERN.match(token):
        raise FormulaError(f"unexpected {token!r} at token {position}: expected {expected} "
                           f"(a proposition or one of {' '.join(OPERATORS)})", position, token)
    if propositions is not None and token not in propositions:
        known = ", ".join(sorted(propositions)) or "none"
        raise FormulaError(f"unknown proposition {token!r} at token {position}; known propositions: {known}",
                           position, token)
    return Atom(token)


# --------------------------------------------------------------------------- infix writer (reader: .infix)

_LOOSENESS = {OR: 3, AND: 2, UNTIL: 1}


def to_infix(formula: Formula) -> str:
    """A readable infix form with as few parentheses as reading it back needs."""
    return _infix(formula, 4)


def _infix(node: Formula, room: int) -> str:
    """``room``: the loosest binary operator that may stand here unparenthesised."""
    if isinstance(node, Atom):
        return node.name
    if isinstance(node, Constant):
        return TRUE_TOKEN if node.value else FALSE_TOKEN
    if isinstance(node, Unary):
        inner = _infix(node.operand, 0)
        if node.op == NOT:
            return NOT + inner
        return f"{node.op}({inner[1:-1]})" if inner.startswith("(") and _wrapped(inner) else f"{node.op} {inner}"
    level = _LOOSENESS[node.op]
    if node.op == UNTIL:  # right-associative
        text = f"{_infix(node.left, level - 1)} U {_infix(node.right, level)}"
    else:  # left-associative
        text = f"{_infix(node.left, level)} {node.op} {_infix(node.right, level - 1)}"
    return text if level <= room else f"({text})"


def _wrapped(text: str) -> bool:
    """Whether the first parenthesis of ``text`` closes at its last character."""
    depth_ = 0
    for i, ch in enumerate(text):
        depth_ += ch == "("
        depth_ -= ch == ")"
        if depth_ == 0:
            return i == len(text) - 1
    return False


# --------------------------------------------------------------------------- generation

def random_formula(rng: np.random.Generator, propositions: Sequence[str], max_depth: int,
                   constants: bool = False) -> Formula:
    """A random formula of depth at most ``max_depth`` (for cross-checks and tests).

    Each node is a leaf with probability growing as depth runs out; operators
    are drawn uniformly from the seven.
    """
    def grow(budget: int) -> Formula:
        if budget == 0 or rng.random() < 0.25:
            if constants and rng.random() < 0.1:
                return TRUE if rng.random() < 0.5 else FALSE
            return Atom(propositions[int(rng.integers(len(propositions)))])
        op = OPERATORS[int(rng.integers(len(OPERATORS)))]
        if op in UNARY:
            return Unary(op, grow(budget - 1))
        return Binary(op, grow(budget - 1), grow(budget - 1))

    return grow(max_depth)
