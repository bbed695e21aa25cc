"""The parser's learning curve: cross-validated F1 against the number of training commands.

Williams et al. (ICRA 2018) reached F1 0.82 trained on 1,619 commands
(``datasets/cleanup-icra2018/README.md``); the shipped corpus has 407. Each
point of the curve is the same ``k`` folds (:func:`~.evaluation.fold_jobs`)
with every fold's training part cut to a share of its sets of state pairs,
the test folds unchanged. A least-squares line of F1 against the log of the
mean training commands per fold (:func:`log_fit`) summarises the points; its
value at 1,619 commands is an extrapolation of that line, not a measurement.
"""

from __future__ import annotations

import math
import statistics
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ...sweep import collect_sweep
from .corpus import Example
from .evaluation import FoldJob, Scores, fold_jobs, fold_line, pooled, run_fold
from .model import ParserSettings

PUBLISHED_COMMANDS = 1619
"""Training commands behind the published F1 (Williams et al., ICRA 2018; the pruned set)."""
PUBLISHED_F1 = 0.82


@dataclass
class CurvePoint:
    """Cross-validation at one training share: scores pooled over its folds and one row per fold."""

    share: float
    overall: Scores
    folds: list[dict]

    @property
    def train_commands_mean(self) -> float:
        return statistics.fmean(f["train"] for f in self.folds)

    def to_dict(self) -> dict:
        return {"share": self.share, "train_commands_mean": self.train_commands_mean,
                "precision": self.overall.precision, "recall": self.overall.recall, "f1": self.overall.f1,
                "failures": dict(self.overall.failures), "folds": self.folds}


@dataclass
class LearningCurve:
    """The points whose folds all finished, in share order, and whether Ctrl-C stopped the rest."""

    points: list[CurvePoint]
    wall_s: float
    interrupted: bool = False


@dataclass(frozen=True)
class LogFit:
    """``f1 ≈ slope * ln(commands) + intercept``, least squares over ``points`` curve points."""

    slope: float
    intercept: float
    points: int

    def at(self, commands: float) -> float:
        return self.slope * math.log(commands) + self.intercept

    def to_dict(self) -> dict:
        return {"slope": self.slope, "intercept": self.intercept, "points": self.points,
                "extrapolated_commands": PUBLISHED_COMMANDS, "extrapolated_f1": self.at(PUBLISHED_COMMANDS)}


def learning_curve(examples: list[Example], k: int, shares: Sequence[float],
                   settings: ParserSettings = ParserSettings(), pairs: int = 3, seed: int = 0,
                   progress: Callable[[str], None] | None = None, workers: int = 1, backend: str = "local",
                   address: str | None = None) -> LearningCurve:
    """:func:`~.evaluation.cross_validate` at each training share on the same folds, all folds in one sweep.

    A share is kept when every one of its ``k`` folds finished; Ctrl-C drops a share caught half done."""
    start = time.perf_counter()
    per_share = [fold_jobs(examples, k, settings, pairs, seed, share) for share in shares]
    jobs: list[FoldJob] = [job for share_jobs in per_share for job in share_jobs]

    def announce(index: int, result: tuple[Scores, float, int]) -> None:
        if progress is not None:
            progress(f"share {shares[index // k]:g}, {fold_line(jobs[index], k, result)}")

    done, stopped = collect_sweep(run_fold, jobs, workers, backend, address, announce)
    points = []
    for s, (share, share_jobs) in enumerate(zip(shares, per_share)):
        finished = {f: done[s * k + f] for f in range(k) if s * k + f in done}
        if len(finished) == k:
            points.append(CurvePoint(share, *pooled(share_jobs, finished)))
    return LearningCurve(points, time.perf_counter() - start, stopped)


def log_fit(points: Sequence[CurvePoint]) -> LogFit | None:
    """The least-squares line of F1 against ln(mean training commands), or ``None`` below two distinct sizes."""
    sizes = [p.train_commands_mean for p in points]
    if len(set(sizes)) < 2:
        return None
    slope, intercept = np.polyfit(np.log(sizes), [p.overall.f1 for p in points], 1)
    return LogFit(float(slope), float(intercept), len(points))


def plot_curve(points: Sequence[CurvePoint], fit: LogFit | None, path: str | Path) -> Path:
    """F1 and recall against mean training commands (log axis), the fit extended to 1,619 commands, and the
    published F1 there."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure, axes = plt.subplots(figsize=(6, 4))
    sizes = [p.train_commands_mean for p in points]
    axes.plot(sizes, [p.overall.f1 for p in points], "o-", label="F1 (cross-validated)")
    axes.plot(sizes, [p.overall.recall for p in points], "s-", alpha=0.7, label="recall")
    if fit is not None:
        xs = np.geomspace(min(sizes), max(*sizes, PUBLISHED_COMMANDS), 50)
        axes.plot(xs, [fit.at(x) for x in xs], "--", color="grey",
                  label=f"fit {fit.slope:.3f} ln(n) {fit.intercept:+.3f} (extrapolated past the points)")
    axes.plot([PUBLISHED_COMMANDS], [PUBLISHED_F1], "*", markersize=12, color="black",
              label=f"published F1 {PUBLISHED_F1} ({PUBLISHED_COMMANDS:,} commands)")
    axes.set_xscale("log")
    axes.set_xlabel("training commands per fold (mean)")
    axes.set_ylabel("score on the held-out folds")
    axes.set_ylim(0, 1)
    axes.grid(alpha=0.3, which="both")
    axes.legend(fontsize=8, loc="lower right")
    axes.set_title("CCG parser learning curve")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path
