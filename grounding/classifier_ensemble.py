"""Several seeds of one reward-function classifier, their probabilities averaged.

Seeds of the RSS 2017 classifiers (Arumugam et al.; dissertation 4.4)
trained on the same commands disagree: on one validation split of a
training fold (2468 commands to train, 274 held out), two seeds of
Single-RNN, Single-RNN + MiniLM or Multi-RNN + MiniLM gave different
labels to 7-10% of the held-out commands, and three seeds of Single-RNN
scored 83.9%, 85.4% and 86.1% reward grounding. Averaging the members'
probabilities of every (level, lifted goal) (the usual combination of
classifiers, Dietterich 2000, "Ensemble methods in machine learning") and
deciding once, by the members' own rule (the multi-level models' two
stages, or the most probable joint label), is the cheap way past one
model: under 10-fold cross validation (3 runs), five seeds raise reward
grounding from 82.12% to 83.15% (Single-RNN) and from 81.83% to 82.89%
(Multi-RNN + MiniLM). Member ``i`` is trained with seed ``seed + i``, so
member 0 is the single model the same seed trains.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .prediction import Prediction, decide, probabilities
from .vocabulary import LabelSpace, Vocabulary

ENSEMBLE = "ensemble"
MAX_MEMBERS = 20


@dataclass
class ClassifierEnsemble:
    """Trained classifiers of one architecture and label space, voting by their mean probabilities."""

    members: Sequence

    def __post_init__(self) -> None:
        if not self.members:
            raise ValueError("an ensemble needs at least one member")
        first = self.members[0]
        for m in self.members[1:]:
            if m.architecture != first.architecture or m.labels.labels != first.labels.labels:
                raise ValueError(f"ensemble members differ: {m.architecture} over {len(m.labels)} labels beside "
                                 f"{first.architecture} over {len(first.labels)}")

    @property
    def architecture(self) -> str:
        return self.members[0].architecture

    @property
    def labels(self) -> LabelSpace:
        return self.members[0].labels

    @property
    def vocabulary(self) -> Vocabulary:
        return self.members[0].vocabulary

    def log_joint(self, texts: Sequence[str]) -> np.ndarray:
        """Log of the members' mean joint probabilities (one row per text, one column per label)."""
        if not texts:
            return np.zeros((0, len(self.labels)))
        mean = np.mean([probabilities(m.log_joint(texts)) for m in self.members], axis=0)
        return np.log(np.maximum(mean, 1e-300))

    def predict(self, texts: Sequence[str]) -> list[Prediction]:
        decisions = decide(self.log_joint(texts), self.labels, two_stage=self.architecture.startswith("multi"))
        return [Prediction(*self.labels.labels[i], p, p_level, self.vocabulary.known_fraction(t))
                for t, (i, p, p_level) in zip(texts, decisions)]
