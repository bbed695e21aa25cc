"""Choosing the fine-tuned encoder's learning rate and epochs once, never on a test fold.

The training part of ONE cross-validation fold (fold 0 of run 0, the same
split :func:`.evaluation.cross_validate` makes) is cut again: a seeded
``validation`` share is held out, ``minilm-ft`` is trained on the rest at
each candidate learning rate, and after every epoch its reward-grounding
and level accuracy on the held-out share are recorded (the schedule is
constant after its warm-up, so the score after epoch k is that of a k-epoch
run). The best (learning rate, epochs) is then fixed for every fold
(:class:`.finetuned.FineTuneSettings`); the test folds are never looked at.
:func:`held_out_scores` trains other models (the frozen-encoder rows) on the
same split, so the gain of fine-tuning is measured in the same run.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable, Sequence

import numpy as np

from .evaluation import fold_indices
from .finetuned import FineTunedGrounder, FineTuneSettings
from .prediction import LiftedExample
from .vocabulary import LabelSpace


@dataclass(frozen=True)
class Trial:
    """Held-out accuracy of one learning rate after one epoch."""

    learning_rate: float
    epoch: int
    reward_accuracy: float
    level_accuracy: float
    train_loss: float

    def to_dict(self) -> dict:
        return {"learning_rate": self.learning_rate, "epochs": self.epoch, "reward_accuracy": self.reward_accuracy,
                "level_accuracy": self.level_accuracy, "train_loss": self.train_loss}


def selection_split(examples: Sequence[LiftedExample], folds: int, seed: int,
                    validation: float) -> tuple[list[LiftedExample], list[LiftedExample]]:
    """(train, held out): the training part of fold 0 of the run seeded ``seed``, cut by ``validation``."""
    test = set(fold_indices(len(examples), folds, seed)[0].tolist())
    training = [e for i, e in enumerate(examples) if i not in test]
    order = np.random.default_rng([seed, 2]).permutation(len(training))
    held = int(round(validation * len(training)))
    return [training[i] for i in sorted(order[held:])], [training[i] for i in sorted(order[:held])]


def held_out_scores(names: Sequence[str], train: Sequence[LiftedExample], held: Sequence[LiftedExample],
                    labels: LabelSpace, seed: int = 0) -> dict[str, tuple[float, float]]:
    """(reward, level) accuracy on ``held`` of each named model trained on ``train``."""
    from .training import train_classifier

    out = {}
    for name in names:
        predicted = train_classifier(name, train, labels, seed=seed).predict([e.text for e in held])
        out[name] = (float(np.mean([p.level == e.level and p.lifted == e.lifted for p, e in zip(predicted, held)])),
                     float(np.mean([p.level == e.level for p, e in zip(predicted, held)])))
    return out


def select_settings(examples: Sequence[LiftedExample], labels: LabelSpace, learning_rates: Sequence[float],
                    max_epochs: int, folds: int = 10, seed: int = 0, validation: float = 0.1,
                    base: FineTuneSettings = FineTuneSettings(),
                    on_trial: Callable[[Trial], None] | None = None,
                    on_step: Callable[[], None] | None = None) -> tuple[FineTuneSettings, list[Trial]]:
    """The settings with the best held-out reward accuracy (ties: fewer epochs, then the smaller rate)."""
    train, held = selection_split(examples, folds, seed, validation)
    trials: list[Trial] = []
    for rate in learning_rates:
        settings = replace(base, learning_rate=rate, epochs=max_epochs, seed=seed)
        losses: list[float] = []

        def score(epoch: int, model: FineTunedGrounder, rate: float = rate, losses: list = losses) -> None:
            predicted = model.predict([e.text for e in held])
            level = float(np.mean([p.level == e.level for p, e in zip(predicted, held)]))
            reward = float(np.mean([p.level == e.level and p.lifted == e.lifted for p, e in zip(predicted, held)]))
            trial = Trial(rate, epoch + 1, reward, level, losses[-1])
            trials.append(trial)
            if on_trial is not None:
                on_trial(trial)

        FineTunedGrounder.fit(train, labels, settings, on_epoch=lambda e, loss: losses.append(loss),
                              on_step=on_step, after_epoch=score)
    best = max(trials, key=lambda t: (t.reward_accuracy, -t.epoch, -t.learning_rate))
    return replace(base, learning_rate=best.learning_rate, epochs=best.epoch), trials
