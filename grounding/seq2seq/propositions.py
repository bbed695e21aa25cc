"""Declared propositions: a corpus's names that win over LTL operators of the same letter.

Published LTL corpora use single letters as proposition names, and some of
them are operator letters: the RSS 2018 Cleanup corpus of Gopalan et al.
names rooms or conditions ``X`` and ``Z`` (``F X`` is "go to room X", not
"next"). A corpus declares such names with ``--propositions X,Z`` or a
sidecar ``NAME.props`` beside ``NAME.ml`` (one name a line); a declared name
is then read as a proposition wherever it appears, and the translator keeps
the declaration in its model file. Without a declaration, a label that only
parses when an operator letter is read as a proposition fails with an error
that says so and gives the fix.
"""

from __future__ import annotations

from itertools import combinations
from pathlib import Path
from typing import Collection, Iterable

from ...planning.ltl.formula import (FALSE_TOKEN, OPERATORS, PROPOSITION_PATTERN, TRUE_TOKEN, Atom, Binary, Formula,
                                     FormulaError, Unary, parse_prefix)
from ..corpus import CorpusError, find_parallel_files, read_lines

SIDECAR_SUFFIX = ".props"
# Placeholder names a declared operator letter is read under (never a corpus's own name).
_PLACEHOLDER = "declared__{}"


def parse_propositions(text: str, where: str = "--propositions") -> tuple[str, ...]:
    """``"X,Z"`` -> ``("X", "Z")``; an empty entry, a constant (``true``, ``false``) or a name that is not a
    proposition name is an error naming it."""
    if not text.strip():
        return ()
    names = tuple(n.strip() for n in text.split(","))
    for position, name in enumerate(names, start=1):
        _check_name(name, f"{where}: name {position} of {text!r}")
    return tuple(dict.fromkeys(names))


def _check_name(name: str, where: str) -> None:
    if not name:
        raise CorpusError(f"{where} is empty (names are separated by single commas)")
    if name in (TRUE_TOKEN, FALSE_TOKEN):
        raise CorpusError(f"{where}: {name!r} is a constant of the formula language, not a proposition")
    if not PROPOSITION_PATTERN.match(name):
        raise CorpusError(f"{where}: {name!r} is not a proposition name (letters, digits, _)")


def sidecar_propositions(corpus: str | Path) -> tuple[str, ...]:
    """The names declared in the ``NAME.props`` files beside the corpus's ``NAME.ml`` files (none: ``()``)."""
    names: dict[str, None] = {}
    for files in find_parallel_files(corpus):
        sidecar = files.label_path.with_name(files.group + SIDECAR_SUFFIX)
        if not sidecar.is_file():
            continue
        for number, line in enumerate(read_lines(sidecar), start=1):
            name = line.strip()
            if not name:
                continue
            _check_name(name, f"{sidecar}:{number}")
            names.setdefault(name, None)
    return tuple(names)


def _rename(node: Formula, names: dict[str, str]) -> Formula:
    if isinstance(node, Atom):
        return Atom(names.get(node.name, node.name))
    if isinstance(node, Unary):
        return Unary(node.op, _rename(node.operand, names))
    if isinstance(node, Binary):
        return Binary(node.op, _rename(node.left, names), _rename(node.right, names))
    return node


def parse_declared(text: str, declared: Collection[str] = (),
                   propositions: Collection[str] | None = None) -> Formula:
    """:func:`parse_prefix` with every ``declared`` name read as a proposition, operator letter or not.

    ``propositions``, when given, are the only names allowed (as in :func:`parse_prefix`).
    """
    clashing = {name: _PLACEHOLDER.format(name) for name in declared if name in OPERATORS}
    if not clashing:
        return parse_prefix(text, propositions)
    tokens = [clashing.get(t, t) for t in text.split()]
    allowed = None if propositions is None else {clashing.get(p, p) for p in propositions}
    parsed = parse_prefix(" ".join(tokens), allowed)
    return _rename(parsed, {v: k for k, v in clashing.items()})


def is_valid(text: str, declared: Collection[str] = ()) -> bool:
    """Whether ``text`` parses as one prefix formula with ``declared`` names as propositions."""
    try:
        parse_declared(text, declared)
    except FormulaError:
        return False
    return True


# Operator letters by how often published corpora use them as names (X, U first: rooms, conditions).
_LIKELY_NAMES = ("X", "U", "G", "F")


def operator_letters_as_propositions(text: str, declared: Collection[str] = ()) -> list[tuple[str, ...]]:
    """Every smallest set of operator letters of ``text`` that, declared as propositions, makes it parse
    (``[]``: none does), the likelier names first (``& F X G ! B``: ``X``, else ``F``)."""
    letters = sorted({t for t in text.split() if t in _LIKELY_NAMES and t not in declared}, key=_LIKELY_NAMES.index)
    for size in range(1, len(letters) + 1):
        found = [chosen for chosen in combinations(letters, size) if is_valid(text, (*declared, *chosen))]
        if found:
            return found
    return []


def check_label(text: str, where: str, declared: Iterable[str] = ()) -> None:
    """Raise :class:`CorpusError` naming ``where`` when ``text`` is not a prefix formula; when it only parses
    with operator letters read as propositions, the message says which and how to declare them."""
    declared = tuple(declared)
    try:
        parse_declared(text, declared)
    except FormulaError as error:
        choices = operator_letters_as_propositions(text, declared)
        hint = ""
        if choices:
            readings = " or if ".join(" and ".join(c) + (" is a proposition" if len(c) == 1 else " are propositions")
                                      for c in choices)
            hint = (f"; it parses only if {readings} here: declare the names with --propositions "
                    f"{','.join(choices[0])} or a NAME{SIDECAR_SUFFIX} file beside NAME.ml, one name a line")
        raise CorpusError(f"{where}: {text!r} is not a prefix LTL formula: {error}{hint}") from None
