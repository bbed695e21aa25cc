"""The unseen-formula experiment of Gopalan et al. (RSS 2018, dissertation ch. 5).

Can the translator produce a formula it never saw? In each trial a random
fraction of the corpus's distinct formulas is kept for training; the model
trains on the commands of those formulas and is tested on the commands of
all the others. Ten trials per fraction give a mean exact-match accuracy and
a 95% confidence interval (Student's t), plotted against the fraction.

Each (attention, fraction, trial) is an independent job of the shared sweep
runner (:mod:`groundplan.sweep`), trained and translated by the
cross-validation's own :func:`.evaluation.fit_and_predict` (so with early
stopping, ``training.patience``, on a held-out share of its training pairs)
and placed by its index, so any worker count gives the same points.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np
from scipy import stats

from ...sweep import collect_sweep
from .evaluation import FoldResult, fold_job
from .training import TrainingConfig

DEFAULT_FRACTIONS = (0.2, 0.4, 0.6, 0.8)


@dataclass(frozen=True)
class UnseenPoint:
    """Accuracies on held-out formulas at one training fraction, and the epochs each trial's model kept."""

    fraction: float
    accuracies: tuple[float, ...]
    epochs_used: tuple[int, ...] = ()

    @property
    def mean(self) -> float:
        return float(np.mean(self.accuracies))

    @property
    def ci95(self) -> float:
        """Half-width of the 95% confidence interval of the mean (0 for a single trial)."""
        n = len(self.accuracies)
        if n < 2:
            return 0.0
        return float(stats.t.ppf(0.975, n - 1) * np.std(self.accuracies, ddof=1) / np.sqrt(n))

    def to_dict(self) -> dict:
        return {"fraction": self.fraction, "accuracy_mean": self.mean, "ci95": self.ci95,
                "accuracies": list(self.accuracies), "epochs_used": list(self.epochs_used)}


@dataclass(frozen=True)
class UnseenExperiment:
    """One curve of points per attention; ``interrupted``: Ctrl-C stopped the trials, and the points hold
    the ``trials_finished`` of ``trials_total`` that finished (a fraction with none is left out)."""

    curves: dict[str, list[UnseenPoint]]
    trials_finished: int
    trials_total: int
    interrupted: bool = False


def split_by_formula(formulas: Sequence[str], fraction: float, rng: np.random.Generator) -> tuple[list[int], list[int]]:
    """Indices of the commands whose formula is among a random ``fraction`` of the distinct ones, and the rest."""
    distinct = sorted(set(formulas))
    keep = max(1, min(len(distinct) - 1, int(round(fraction * len(distinct)))))
    seen = {distinct[i] for i in rng.permutation(len(distinct))[:keep]}
    train = [i for i, f in enumerate(formulas) if f in seen]
    return train, [i for i, f in enumerate(formulas) if f not in seen]


def unseen_formula_experiment(commands: Sequence[str], formulas: Sequence[str],
                              fractions: Sequence[float] = DEFAULT_FRACTIONS, trials: int = 10,
                              attentions: Sequence[str] = ("none",), training: TrainingConfig = TrainingConfig(),
                              seed: int = 0, constrained: bool = True,
                              on_trial: Optional[Callable[[str, float, int, FoldResult], None]] = None,
                              workers: int = 1, backend: str = "local", address: str | None = None,
                              threads: int | None = None, **fit_options) -> UnseenExperiment:
    """Accuracy on never-seen formulas for each attention and training fraction; trial ``t`` of fraction ``i``
    uses seed ``seed + 1000 i + t`` for the split and for training, whatever the attention. ``on_trial``
    (attention, fraction, trial, result) sees trials as they finish; ``workers``, ``backend``, ``address``:
    :func:`groundplan.sweep.run_sweep` (``threads``: torch threads in each job). Ctrl-C ends the sweep
    with the trials that finished (``interrupted``)."""
    if len(set(formulas)) < 2:
        raise ValueError("the unseen-formula experiment needs at least two distinct formulas")
    for fraction in fractions:
        if not 0.0 < fraction < 1.0:
            raise ValueError(f"fractions must lie strictly between 0 and 1, got {fraction}")
    cells, jobs = [], []
    for attention in attentions:
        for i, fraction in enumerate(fractions):
            for trial in range(trials):
                trial_seed = seed + 1000 * i + trial
                train, test = split_by_formula(formulas, fraction, np.random.default_rng(trial_seed))
                config = TrainingConfig(**{**training.to_dict(), "seed": trial_seed})
                cells.append((attention, i, trial))
                jobs.append((threads, (tuple(commands), tuple(formulas), train, test, attention, config),
                             fit_options))
    decoding = "constrained" if constrained else "greedy"

    def finished(index: int, result: FoldResult) -> None:
        if on_trial is not None:
            attention, i, trial = cells[index]
            on_trial(attention, float(fractions[i]), trial, result)

    done, stopped = collect_sweep(fold_job, jobs, workers, backend, address, finished)
    curves = {}
    for attention in attentions:
        points = []
        for i, fraction in enumerate(fractions):
            kept = [done[k] for k, cell in enumerate(cells) if cell[:2] == (attention, i) and k in done]
            if kept:
                points.append(UnseenPoint(float(fraction), tuple(r.accuracy(formulas, decoding) for r in kept),
                                          tuple(r.epochs_used for r in kept)))
        curves[attention] = points
    return UnseenExperiment(curves, len(done), len(jobs), stopped)


def plot_unseen(curves: dict[str, list[UnseenPoint]], path: str | Path, title: str = "") -> Path:
    """Mean accuracy with 95% confidence bars against the fraction of formulas seen, one line per model."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure, axes = plt.subplots(figsize=(5.5, 4))
    for label, points in curves.items():
        axes.errorbar([p.fraction for p in points], [100 * p.mean for p in points],
                      yerr=[100 * p.ci95 for p in points], marker="o", capsize=3, label=label)
    axes.set_xlabel("fraction of distinct formulas seen in training")
    axes.set_ylabel("exact match on unseen formulas (%)")
    axes.set_ylim(0, 100)
    axes.grid(alpha=0.3)
    axes.legend()
    axes.set_title(title or "unseen-formula generalisation (95% CI)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path
