"""From demonstrations to a symbol model: segment, learn symbols, read off each demonstration's symbols, translate.

The whole unsupervised pipeline of dissertation 7.2-7.3 (labels, when the
demonstrations have them, are used only for the scores in the report):

1. segment every action stream into skills (:mod:`.segmentation`);
2. cluster each skill's end scans and fit a classifier per cluster, merging
   overlapping ones (:mod:`.classifiers`);
3. a demonstration's symbol sequence is the symbols its segments end in, in
   order (segments ending in no symbol, DBSCAN noise, are skipped);
4. train the translator on (instruction, symbol sequence) (:mod:`.translator`, with the encoder the
   configuration names).
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
from sklearn.metrics import adjusted_rand_score

from ..grounding.seq2seq.training import TrainingConfig
from ..planning.motion.raycast import ScanModel
from .classifiers import MergeRecord, SymbolConfig, end_scans, learn_symbols
from .demos import Demonstration
from .hmm import StickyHmmConfig
from .model import SymbolModel
from .segmentation import Segmentation, segment_demos, segmentation_f1
from .translator import SymbolTranslator


class NoSymbolsLearned(ValueError):
    """Training found no symbol any demonstration ends in (too few, or too unlike, demonstrations)."""


@dataclass(frozen=True)
class PipelineConfig:
    hmm: StickyHmmConfig = StickyHmmConfig()
    symbols: SymbolConfig = SymbolConfig()
    training: TrainingConfig = TrainingConfig(epochs=40, batch_size=16)
    min_skill_s: float = 1.0
    attention: str = "bahdanau"
    encoder: str = "gru"
    """The translator's encoder (:data:`.translator.ENCODERS`)."""


@dataclass
class TrainingReport:
    segmentation: Segmentation
    sequences: list[tuple[str, ...]]
    end_symbols: np.ndarray
    true_places: list[str]
    merges: list[MergeRecord]
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def symbol_count(self) -> int:
        return len({s for s in self.end_symbols if s})

    def adjusted_rand(self) -> float:
        """ARI of each segment end's symbol (noise its own class) against the labelled place it ends at."""
        rows = [i for i, place in enumerate(self.true_places) if place]
        if not rows:
            return float("nan")
        found = [self.end_symbols[i] or "noise" for i in rows]
        return float(adjusted_rand_score([self.true_places[i] for i in rows], found))


def true_places(demos: Sequence[Demonstration], segmentation: Segmentation) -> list[str]:
    """Per segment, the labelled place of the demonstration phase whose end is nearest its end ("" unlabelled)."""
    out = []
    for s in segmentation.segments:
        label = demos[s.demo].label
        if label is None or not label.phase_ends:
            out.append("")
            continue
        out.append(label.phase_places[int(np.argmin(np.abs(np.array(label.phase_ends) - s.t_end)))])
    return out


def demo_sequences(demos: Sequence[Demonstration], segmentation: Segmentation, end_symbols: np.ndarray
                   ) -> list[tuple[str, ...]]:
    sequences: list[list[str]] = [[] for _ in demos]
    for s, symbol in zip(segmentation.segments, end_symbols):
        if symbol:
            sequences[s.demo].append(str(symbol))
    return [tuple(s) for s in sequences]


def reference_sequences(demos: Sequence[Demonstration], sequences: Sequence[tuple[str, ...]]) -> dict[str, tuple[str, ...]]:
    """Per labelled behaviour, the symbol sequence most of its demonstrations reached (for scoring)."""
    by_behaviour: dict[str, Counter] = {}
    for demo, sequence in zip(demos, sequences):
        if demo.label is not None:
            by_behaviour.setdefault(demo.label.behaviour, Counter())[sequence] += 1
    return {b: counts.most_common(1)[0][0] for b, counts in by_behaviour.items()}


def train_symbol_model(demos: Sequence[Demonstration], config: PipelineConfig = PipelineConfig(),
                       scanner: ScanModel = ScanModel(), embeddings=None,
                       on_stage: Callable[[str], None] | None = None) -> tuple[SymbolModel, TrainingReport]:
    """The symbol model of ``demos`` and what each stage found and took."""
    seconds = {}
    stage = on_stage or (lambda name: None)

    stage("segmenting the action streams (sticky HDP-AR-HMM)")
    t0 = time.perf_counter()
    segmentation = segment_demos(demos, config.hmm, config.min_skill_s)
    seconds["segmentation"] = time.perf_counter() - t0

    stage("clustering skill ends and fitting symbol classifiers")
    t0 = time.perf_counter()
    skills = np.array([s.skill for s in segmentation.segments])
    symbols, end_symbols, merges = learn_symbols(end_scans(demos, segmentation.segments), skills, config.symbols)
    seconds["symbols"] = time.perf_counter() - t0
    sequences = demo_sequences(demos, segmentation, end_symbols)

    stage("training the translator (seq2seq, instruction -> symbols)")
    t0 = time.perf_counter()
    usable = [i for i, s in enumerate(sequences) if s]
    if not usable:
        raise NoSymbolsLearned("no demonstration ends in a learned symbol: too few demonstrations per place "
                         f"(DBSCAN needs {config.symbols.min_samples} alike ends)")
    translator = SymbolTranslator.fit([demos[i].instruction for i in usable], [sequences[i] for i in usable],
                                      config.training, config.attention, embeddings, config.encoder)
    seconds["translator"] = time.perf_counter() - t0
    model = SymbolModel(segmentation.skills, symbols, config.symbols, scanner, translator,
                        reference_sequences(demos, sequences))
    report = TrainingReport(segmentation, sequences, end_symbols, true_places(demos, segmentation), merges, seconds)
    return model, report


def report_f1(demos: Sequence[Demonstration], report: TrainingReport, tolerance: int = 3) -> float:
    return segmentation_f1(demos, report.segmentation, tolerance)
