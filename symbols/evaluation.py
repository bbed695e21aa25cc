"""Scoring learned symbols: translation accuracy (k-fold, unseen phrasings) and success on unseen maps.

- :func:`cross_validate_translation`: ``runs`` x ``folds`` cross-validation
  of the translator on the demonstrations' (instruction, symbol sequence)
  pairs, exact sequence match, as published (dissertation 7.4: 5 x 5-fold,
  52.8% +- 4.6 on 26 demonstrations).
- :func:`unseen_phrasing_accuracy`: instructions of test phrasings (never
  in training) against the symbol sequence most demonstrations of their
  behaviour reached.
- :func:`map_success`: each (command, behaviour) on each map from its start,
  planned on the map alone (:func:`.planning.plan_sequence`): success when
  the last target lies in the behaviour's ground-truth region.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np

from ..grounding.seq2seq.training import TrainingConfig
from ..planning.domains.corridor import CorridorMap, GoalRegion
from ..planning.motion.occupancy import Footprint
from .planning import NoSymbolTarget, plan_sequence
from .translator import SymbolTranslator


@dataclass(frozen=True)
class CrossValidation:
    accuracies: tuple[float, ...]

    @property
    def mean(self) -> float:
        return float(np.mean(self.accuracies))

    @property
    def std(self) -> float:
        return float(np.std(self.accuracies))


def cross_validate_translation(instructions: Sequence[str], sequences: Sequence[tuple[str, ...]], folds: int = 5,
                               runs: int = 5, training: TrainingConfig = TrainingConfig(epochs=40, batch_size=16),
                               seed: int = 0, on_fold: Callable[[], None] | None = None,
                               encoder: str = "gru") -> CrossValidation:
    """Per run, the exact-match accuracy over all held-out folds (folds from ``seed + run``) of the translator on
    ``encoder``."""
    usable = [i for i, s in enumerate(sequences) if s]
    accuracies = []
    for run in range(runs):
        order = np.random.default_rng(seed + run).permutation(usable)
        parts = np.array_split(order, folds)
        correct = 0
        for k, test in enumerate(parts):
            train = np.concatenate([p for j, p in enumerate(parts) if j != k])
            translator = SymbolTranslator.fit([instructions[i] for i in train], [sequences[i] for i in train],
                                              TrainingConfig(**{**training.to_dict(), "seed": seed + run}),
                                              encoder=encoder)
            predicted = translator.translate([instructions[i] for i in test])
            correct += sum(p == sequences[i] for p, i in zip(predicted, test))
            if on_fold is not None:
                on_fold()
        accuracies.append(correct / len(usable))
    return CrossValidation(tuple(accuracies))


def unseen_phrasing_accuracy(translate: Callable[[Sequence[str]], list[tuple[str, ...]]],
                             commands: Sequence[tuple[str, str]], references: Mapping[str, tuple[str, ...]]
                             ) -> tuple[float, dict[str, float]]:
    """Exact-match accuracy of (command, behaviour) pairs against each behaviour's reference sequence, overall
    and per behaviour."""
    predicted = translate([c for c, _ in commands])
    hits = [p == references.get(b) for p, (_, b) in zip(predicted, commands)]
    per = {b: float(np.mean([h for h, (_, bb) in zip(hits, commands) if bb == b]))
           for b in sorted({b for _, b in commands})}
    return float(np.mean(hits)), per


@dataclass(frozen=True)
class MapRun:
    world: str
    behaviour: str
    command: str
    symbols: tuple[str, ...]
    translated_right: bool
    success: bool
    end: tuple[float, float, float] | None
    reason: str


def map_success(model, commands: Sequence[tuple[str, str]], worlds: Mapping[str, tuple[CorridorMap, tuple, Mapping[str, GoalRegion]]],
                footprint: Footprint, references: Mapping[str, tuple[str, ...]] | None = None) -> list[MapRun]:
    """Every command in every world, planned on the map from the world's start (``worlds``: name -> (map,
    start pose, behaviour regions))."""
    translated = model.translator.translate([c for c, _ in commands])
    runs = []
    for name, (corridor, start, regions) in worlds.items():
        for (command, behaviour), symbols in zip(commands, translated):
            right = references is not None and symbols == references.get(behaviour)
            try:
                targets = plan_sequence(model, symbols, corridor, footprint, start) if symbols else []
            except (NoSymbolTarget, KeyError) as err:
                runs.append(MapRun(name, behaviour, command, symbols, right, False, None, str(err)))
                continue
            end = targets[-1] if targets else None
            ok = end is not None and regions[behaviour].holds(*end)
            runs.append(MapRun(name, behaviour, command, symbols, right, ok, end,
                               "ends in the behaviour's region" if ok else "ends outside the behaviour's region"))
    return runs


def success_table(runs: Sequence) -> dict:
    """Success rate overall, per world and per behaviour, of runs with ``world``, ``behaviour``, ``success``."""
    def rate(rows) -> float:
        return float(np.mean([r.success for r in rows])) if rows else float("nan")
    return {"success_rate": rate(runs),
            "per_world": {w: rate([r for r in runs if r.world == w]) for w in sorted({r.world for r in runs})},
            "per_behaviour": {b: rate([r for r in runs if r.behaviour == b]) for b in sorted({r.behaviour for r in runs})}}
