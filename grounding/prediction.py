"""What a grounding model predicts for a command, and the decision rule from joint label probabilities."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .vocabulary import LabelSpace


@dataclass(frozen=True)
class LiftedExample:
    """A training or test example for the classifiers: a command, its level and lifted reward function,
    and where it came from (``file:line``, not compared)."""

    text: str
    level: int
    lifted: str
    where: str = field(default="", compare=False)


@dataclass(frozen=True)
class Prediction:
    """The label chosen for one command.

    ``probability`` is the model's probability of the chosen (level, goal);
    ``level_probability`` that of the level alone; ``known_words`` the
    share of the command's words the model's vocabulary has.
    """

    level: int
    lifted: str
    probability: float
    level_probability: float
    known_words: float

    def unsure(self, threshold: float) -> bool:
        """Below the probability threshold, or not one known word: ask again rather than act."""
        return self.probability < threshold or self.known_words == 0.0


def probabilities(log_joint: np.ndarray) -> np.ndarray:
    """Rows of (unnormalised) log probabilities as probabilities summing to one, computed stably."""
    probs = np.exp(log_joint - log_joint.max(axis=1, keepdims=True))
    return probs / probs.sum(axis=1, keepdims=True)


def decide(log_joint: np.ndarray, labels: LabelSpace, two_stage: bool) -> list[tuple[int, float, float]]:
    """Per row of joint log probabilities: (label index, its probability, its level's probability).

    ``two_stage`` is the multi-level models' rule (Arumugam et al. 2017,
    Multi-NN and Multi-RNN): pick the most probable level, then its most
    probable goal. Otherwise the most probable joint label (Single-RNN, IBM2).
    """
    probs = probabilities(log_joint)
    groups = labels.per_level()
    level_of = np.array([level for level, _ in labels.labels])
    level_mass = {level: probs[:, idx].sum(axis=1) for level, idx in groups.items()}
    out = []
    for row in range(probs.shape[0]):
        if two_stage:
            level = max(groups, key=lambda lv: level_mass[lv][row])
            idx = groups[level]
            best = idx[int(np.argmax(probs[row, idx]))]
        else:
            best = int(np.argmax(probs[row]))
        out.append((best, float(probs[row, best]), float(level_mass[int(level_of[best])][row])))
    return out
