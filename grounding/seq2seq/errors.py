"""What the translator gets wrong: invalid outputs, swapped atoms, and accuracy by length.

Every wrong prediction falls in one class: ``invalid`` (does not parse),
``swapped atoms`` (the reference's operator skeleton with its propositions
permuted, e.g. ``F & C F B`` for ``F & B F C``: the order in the command was
misread), ``wrong atoms`` (same skeleton, other propositions) or ``wrong
structure`` (another skeleton). Gopalan et al. (RSS 2018) discuss these
confusions; accuracy by command and formula length shows where longer
inputs hurt. Which propositions go wrong is tabulated too: the most common
(reference, prediction) pairs, and per wrong prediction the propositions it
lost and gained (``C -> R``: the green room read as the red one;
``chair_in_blue -> -``: a conjunct dropped; ``- -> C``: one added).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Sequence

from ...planning.ltl.formula import OPERATORS
from .evaluation import is_valid_formula
from .vocabulary import tokenize_command

ERROR_CLASSES = ("invalid", "swapped atoms", "wrong atoms", "wrong structure")
LENGTH_BUCKETS = ((0, 5), (6, 10), (11, 15), (16, 20), (21, None))


def _operator(token: str, declared: Sequence[str]) -> bool:
    return token in OPERATORS and token not in declared


def _skeleton(tokens: Sequence[str], declared: Sequence[str]) -> tuple[str, ...]:
    return tuple(t if _operator(t, declared) else "p" for t in tokens)


def classify_error(reference: str, prediction: str, declared: Sequence[str] = ()) -> str | None:
    """The error class of ``prediction`` against ``reference``, or None when they are equal
    (``declared``: proposition names that win over operator letters)."""
    if prediction == reference:
        return None
    if not is_valid_formula(prediction, declared):
        return "invalid"
    ref, pred = reference.split(), prediction.split()
    if _skeleton(ref, declared) != _skeleton(pred, declared):
        return "wrong structure"
    ref_atoms = [t for t in ref if not _operator(t, declared)]
    pred_atoms = [t for t in pred if not _operator(t, declared)]
    return "swapped atoms" if Counter(ref_atoms) == Counter(pred_atoms) else "wrong atoms"


@dataclass(frozen=True)
class LengthRow:
    label: str
    count: int
    accuracy: float


@dataclass(frozen=True)
class ErrorReport:
    total: int
    correct: int
    by_class: dict[str, int]
    by_command_length: list[LengthRow]
    by_formula_length: list[LengthRow]
    examples: dict[str, list[tuple[str, str, str]]]
    confusions: list[tuple[str, str, int]] = ()
    substitutions: list[tuple[str, str, int]] = ()

    def to_dict(self) -> dict:
        def rows(table: list[LengthRow]) -> list[dict]:
            return [{"length": r.label, "count": r.count, "accuracy": r.accuracy} for r in table]

        return {"total": self.total, "correct": self.correct, "errors": self.by_class,
                "by_command_length": rows(self.by_command_length),
                "by_formula_length": rows(self.by_formula_length),
                "examples": {k: [{"command": c, "reference": r, "prediction": p} for c, r, p in v]
                             for k, v in self.examples.items()},
                "confusions": [{"reference": r, "prediction": p, "count": n} for r, p, n in self.confusions],
                "substitutions": [{"lost": a, "gained": b, "count": n} for a, b, n in self.substitutions]}


def substitution(reference: str, prediction: str, declared: Sequence[str] = ()) -> tuple[str, str]:
    """The propositions ``prediction`` lost and gained against ``reference`` (``-`` for none), each
    space-separated in the reference's (prediction's) order."""
    ref = Counter(t for t in reference.split() if not _operator(t, declared))
    pred = Counter(t for t in prediction.split() if not _operator(t, declared))
    lost, gained = ref - pred, pred - ref
    return (" ".join(lost.elements()) or "-", " ".join(gained.elements()) or "-")


def _bucket(length: int) -> str:
    for low, high in LENGTH_BUCKETS:
        if length >= low and (high is None or length <= high):
            return f"{low}+" if high is None else f"{low}-{high}"
    raise ValueError(length)


def error_report(commands: Sequence[str], references: Sequence[str], predictions: Sequence[str],
                 examples_per_class: int = 5, declared: Sequence[str] = (), top: int = 10) -> ErrorReport:
    """Classify every prediction, tabulate accuracy by command words and formula tokens, and the ``top``
    most common wrong (reference, prediction) pairs and proposition substitutions."""
    if not len(commands) == len(references) == len(predictions):
        raise ValueError(f"{len(commands)} commands, {len(references)} references, {len(predictions)} predictions")
    by_class = {c: 0 for c in ERROR_CLASSES}
    examples: dict[str, list[tuple[str, str, str]]] = {c: [] for c in ERROR_CLASSES}
    command_buckets: dict[str, list[bool]] = {}
    formula_buckets: dict[int, list[bool]] = {}
    for command, reference, prediction in zip(commands, references, predictions):
        kind = classify_error(reference, prediction, declared)
        if kind is not None:
            by_class[kind] += 1
            if len(examples[kind]) < examples_per_class:
                examples[kind].append((command, reference, prediction))
        command_buckets.setdefault(_bucket(len(tokenize_command(command))), []).append(kind is None)
        formula_buckets.setdefault(len(reference.split()), []).append(kind is None)
    order = [_bucket(low) for low, _ in LENGTH_BUCKETS]
    command_rows = [LengthRow(b, len(command_buckets[b]), sum(command_buckets[b]) / len(command_buckets[b]))
                    for b in order if b in command_buckets]
    formula_rows = [LengthRow(str(n), len(v), sum(v) / len(v)) for n, v in sorted(formula_buckets.items())]
    correct = sum(p == r for p, r in zip(predictions, references))
    wrong = [(r, p) for r, p in zip(references, predictions) if r != p]
    confusions = [(r, p, n) for (r, p), n in Counter(wrong).most_common(top)]
    substitutions = [(a, b, n) for (a, b), n in Counter(substitution(r, p, declared) for r, p in wrong
                                                          if is_valid_formula(p, declared)).most_common(top)]
    return ErrorReport(len(predictions), correct, by_class, command_rows, formula_rows, examples, confusions,
                       substitutions)
