"""The infix reader of LTL formulas, for people: ``F(B & F C)``, ``F B & G !R`` (the writer is
:func:`.formula.to_infix`; ``parse_infix(to_infix(f)) == f``).

Precedence from tight to loose is unary, ``U`` (right-associative), ``&``,
``|`` (both left-associative); parentheses group. The reader counts its
nesting, so a formula nested past :data:`.formula.MAX_DEPTH` is refused
with :class:`.formula.FormulaDepthError` at the token where it was passed;
other malformed input raises :class:`.formula.FormulaError` naming the
token, its column and what was expected (the syntax tree and the prefix
notation of the corpora: :mod:`.formula`).
"""

from __future__ import annotations

import re
from typing import Callable, Collection

from .formula import (AND, MAX_DEPTH, OPERATORS, OR, UNARY, UNTIL, Binary, Formula, FormulaDepthError, FormulaError,
                      Unary, at_token, read_leaf, too_deep)

_INFIX_TOKEN = re.compile(r"\s*(?:([A-Za-z_][A-Za-z0-9_]*)|([!&|()]))")


def parse_infix(text: str, propositions: Collection[str] | None = None) -> Formula:
    """Read an infix formula such as ``F(B & F C)`` or ``F B & G !R``."""
    tokens, columns = _infix_tokens(text)
    reader = _InfixReader(tokens, columns, propositions)
    try:
        formula = reader.disjunction()
    except FormulaDepthError as deep:
        if deep.position or deep.token is not None:
            raise
        at = min(reader.index, len(tokens)) - 1
        raise at_token(deep, at, tokens[at] if at >= 0 else None) from None
    if reader.index < len(tokens):
        reader.fail("an operator '&', '|' or 'U', or the end")
    return formula


def _infix_tokens(text: str) -> tuple[list[str], list[int]]:
    tokens, columns = [], []
    at = 0
    while at < len(text):
        if text[at:].strip() == "":
            break
        match = _INFIX_TOKEN.match(text, at)
        if match is None:
            column = len(text[at:]) - len(text[at:].lstrip()) + at
            raise FormulaError(f"unexpected character {text[column]!r} at column {column} (token {len(tokens)}): "
                               "expected a proposition, ( ) or one of " + " ".join(OPERATORS),
                               len(tokens), text[column])
        tokens.append(match.group(1) or match.group(2))
        columns.append(match.start(1) if match.group(1) else match.start(2))
        at = match.end()
    return tokens, columns


class _InfixReader:
    """Precedence climbing: disjunction > conjunction > until > unary > primary.

    ``nesting`` counts the operators and parentheses open around the token
    being read; past :data:`MAX_DEPTH` the reader stops (a depth error at
    that token) long before the interpreter's recursion limit.
    """

    def __init__(self, tokens: list[str], columns: list[int], propositions: Collection[str] | None):
        self.tokens = tokens
        self.columns = columns
        self.propositions = propositions
        self.index = 0
        self.nesting = 0

    def enter(self) -> None:
        self.nesting += 1
        if self.nesting > MAX_DEPTH:
            raise at_token(too_deep(), self.index, self.peek())

    def peek(self) -> str | None:
        return self.tokens[self.index] if self.index < len(self.tokens) else None

    def fail(self, expected: str) -> None:
        token = self.peek()
        if token is None:
            raise FormulaError(f"the formula ends after token {self.index - 1}: expected {expected}", self.index, None)
        raise FormulaError(f"unexpected {token!r} at token {self.index} (column {self.columns[self.index]}): "
                           f"expected {expected}", self.index, token)

    def disjunction(self) -> Formula:
        return self._left_associative(OR, self.conjunction)

    def conjunction(self) -> Formula:
        return self._left_associative(AND, self.until)

    def _left_associative(self, op: str, operand: Callable[[], Formula]) -> Formula:
        """``operand (op operand)*``, grouped from the left."""
        node = operand()
        while self.peek() == op:
            self.index += 1
            node = Binary(op, node, operand())
        return node

    def until(self) -> Formula:
        node = self.unary()
        if self.peek() == UNTIL:
            self.index += 1
            self.enter()
            right = self.until()
            self.nesting -= 1
            return Binary(UNTIL, node, right)
        return node

    def unary(self) -> Formula:
        token = self.peek()
        if token in UNARY:
            self.index += 1
            self.enter()
            operand = self.unary()
            self.nesting -= 1
            return Unary(token, operand)
        if token == "(":
            self.index += 1
            self.enter()
            node = self.disjunction()
            if self.peek() != ")":
                self.fail("')' or an operator '&', '|' or 'U'")
            self.index += 1
            self.nesting -= 1
            return node
        if token is None or token in (")", AND, OR, UNTIL):
            self.fail("a proposition, '(' or one of ! F G X")
        self.index += 1
        return read_leaf(token, self.index - 1, self.propositions, "a proposition")
