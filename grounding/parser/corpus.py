"""The weakly supervised corpus: commands with (start state, end state) pairs, in JSON lines.

One line per command, ``{"command": TEXT, "demos": [{"pre": STATE, "post":
STATE}, ...]}`` (DESIGN.md, Data formats; the ICRA 2018 corpus of Williams
et al. in ``datasets/cleanup-icra2018``). A malformed line raises
:class:`CorpusError` naming the file, the line and the key. Each example
keeps its states as OO-MDP states and as first-order models
(:class:`~groundplan.planning.logical_eval.StateModel`), built once.

The corpus repeats texts and sets of state pairs (workers wrote the same
command for the same task), so cross-validation folds group examples by
their set of pairs (:func:`grouped_folds`): a row split would test on pairs
it trained on.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ...planning.domains.cleanup_json import StateFormatError, state_from_json
from ...planning.logical_eval import StateModel
from ...planning.oomdp import OOState
from .chart import tokenize


class CorpusError(ValueError):
    """A corpus file or line that cannot be read; the message names the file, line and key."""


@dataclass
class Example:
    text: str
    words: tuple[str, ...]
    states: list[tuple[OOState, OOState]]
    models: list[tuple[StateModel, StateModel]]
    pair_key: str
    """A digest of the example's state pairs (order-free): examples with equal keys share a task."""

    def with_pairs(self, count: int) -> "Example":
        """The same command with only its first ``count`` pairs (the pairs ablation, Williams et al. table 2)."""
        return Example(self.text, self.words, self.states[:count], self.models[:count], self.pair_key)


def state_line(data: Any, where: str) -> OOState:
    """One state in the corpus schema; :class:`CorpusError` prefixed with ``where`` (``FILE line N``)."""
    try:
        return state_from_json(data)
    except StateFormatError as err:
        raise CorpusError(f"{where}: {err}") from None
    except ValueError as err:  # the layout's own checks (overlapping rooms, a door in no wall, ...)
        raise CorpusError(f"{where}: {err}") from None


def example_from_json(data: Any, where: str) -> Example:
    if not isinstance(data, dict):
        raise CorpusError(f"{where}: a line is an object {{\"command\": ..., \"demos\": [...]}}")
    text = data.get("command")
    if not isinstance(text, str) or not text.strip():
        raise CorpusError(f"{where}, key 'command': missing or not a non-empty string")
    demos = data.get("demos")
    if not isinstance(demos, list) or not demos:
        raise CorpusError(f"{where}, key 'demos': missing or not a non-empty list of pairs")
    states, digests = [], []
    for k, demo in enumerate(demos):
        if not isinstance(demo, dict):
            raise CorpusError(f"{where}, key 'demos[{k}]': not an object with 'pre' and 'post'")
        pair = []
        for side in ("pre", "post"):
            if side not in demo:
                raise CorpusError(f"{where}, key 'demos[{k}].{side}': missing")
            pair.append(state_line(demo[side], f"{where}, key 'demos[{k}].{side}'"))
        states.append(tuple(pair))
        digests.append(json.dumps([demo["pre"], demo["post"]], sort_keys=True))
    key = hashlib.sha256("\n".join(sorted(digests)).encode()).hexdigest()[:16]
    models = [(StateModel(a), StateModel(b)) for a, b in states]
    return Example(text, tokenize(text), states, models, key)


def load_corpus(path: str | Path) -> list[Example]:
    """Every example of a JSON-lines corpus, in file order."""
    path = Path(path)
    if not path.is_file():
        raise CorpusError(f"no corpus file at {path}")
    examples = []
    with path.open("rb") as lines:
        for number, raw in enumerate(lines, 1):
            try:
                line = raw.decode("utf-8")
            except UnicodeDecodeError as err:
                raise CorpusError(f"{path} line {number}: not UTF-8 text (byte {err.start})") from None
            if not line.strip():
                continue
            try:
                data = json.loads(line)
            except json.JSONDecodeError as err:
                raise CorpusError(f"{path} line {number}: not JSON ({err.msg} at column {err.colno})") from None
            examples.append(example_from_json(data, f"{path} line {number}"))
    if not examples:
        raise CorpusError(f"{path} holds no command")
    return examples


def grouped_folds(examples: list[Example], k: int, seed: int = 0) -> list[list[int]]:
    """``k`` folds of example indices, every set of state pairs wholly inside one fold (seeded)."""
    groups: dict[str, list[int]] = {}
    for i, ex in enumerate(examples):
        groups.setdefault(ex.pair_key, []).append(i)
    if len(groups) < k:
        raise CorpusError(f"{k} folds need {k} distinct sets of state pairs; the corpus has {len(groups)}")
    keys = sorted(groups)
    np.random.default_rng(seed).shuffle(keys)
    folds: list[list[int]] = [[] for _ in range(k)]
    for key in sorted(keys, key=lambda g: -len(groups[g])):  # largest groups first, each to the smallest fold
        smallest = min(range(k), key=lambda f: (len(folds[f]), f))
        folds[smallest].extend(groups[key])
    return [sorted(f) for f in folds]
