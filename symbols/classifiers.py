"""Symbols: where skills end, as one-class classifiers of LIDAR scans (Konidaris et al. 2018; dissertation 7.2).

Per skill, the scans at its segments' ends are clustered by DBSCAN
(scikit-learn; ``min_samples`` 5 as published, ``eps`` for our features:
ranges in metres, misses and everything beyond ``feature_range`` at that
limit, so a place is told by its local geometry; on the Movo the forward
90 degrees of the scan, in centimetres, as :mod:`.robots` describes); each cluster gets a
one-class SVM (gamma ``1 / (D var(X))`` from the variance of the skill's
end scans, on scans centred on the cluster's mean). The published sigmoid
kernel is an option, but on our scans its symbols fire on 77% of an unseen
map's free poses on average (RBF: 0.1%; ``bench symbols``), so the default
is the RBF kernel, whose regions are the places. Two classifiers of one
skill merge when each labels more than ``merge_inlier`` (85%) of the other's
points as inliers. A symbol is (skill, classifier):
the set of poses where that skill ends in that kind of place.

A fitted SVM is kept as plain arrays (support vectors, dual coefficients,
intercept, gamma, coef0, the centring mean) and evaluated in numpy
(:meth:`Symbol.decision`), so a model file needs no pickled sklearn object.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from sklearn.cluster import DBSCAN
from sklearn.svm import OneClassSVM

from ..planning.motion.raycast import clip_misses


@dataclass(frozen=True)
class SymbolConfig:
    """``crop_deg``: learn on the forward ``crop_deg`` of a ``scan_fov_deg`` scan (0: all of it, the Turtlebot;
    90 on the Movo, as published); ``feature_scale``: the features' unit per metre (100: centimetres)."""

    feature_range: float = 2.0
    eps: float = 4.0
    min_samples: int = 5
    kernel: str = "rbf"
    nu: float = 0.1
    merge_inlier: float = 0.85
    crop_deg: float = 0.0
    scan_fov_deg: float = 270.0
    feature_scale: float = 1.0


@dataclass
class Symbol:
    """A learned symbol: its id, the skill whose end it is, and its one-class SVM as arrays."""

    id: str
    skill: int
    kernel: str
    gamma: float
    coef0: float
    mean: np.ndarray
    support_vectors: np.ndarray
    dual_coef: np.ndarray
    intercept: float
    members: np.ndarray = field(repr=False)

    def decision(self, features: np.ndarray) -> np.ndarray:
        """sklearn's ``decision_function``: positive inside the symbol's region, for (N, D) features."""
        x = np.atleast_2d(features) - self.mean
        dots = x @ self.support_vectors.T
        if self.kernel == "sigmoid":
            gram = np.tanh(self.gamma * dots + self.coef0)
        elif self.kernel == "rbf":
            sq = (x * x).sum(axis=1)[:, None] + (self.support_vectors ** 2).sum(axis=1)[None, :] - 2 * dots
            gram = np.exp(-self.gamma * sq)
        else:
            raise ValueError(f"unknown kernel {self.kernel!r}")
        return gram @ self.dual_coef + self.intercept

    def fires(self, features: np.ndarray) -> np.ndarray:
        return self.decision(features) > 0


def fit_symbol(symbol_id: str, skill: int, points: np.ndarray, config: SymbolConfig, variance: float) -> Symbol:
    """A one-class SVM on ``points`` (features) with gamma ``1 / (D variance)``, kept as arrays."""
    mean = points.mean(axis=0)
    centred = points - mean
    gamma = 1.0 / (points.shape[1] * variance) if variance > 0 else 1.0
    svm = OneClassSVM(kernel=config.kernel, gamma=gamma, nu=config.nu).fit(centred)
    return Symbol(symbol_id, skill, config.kernel, gamma, float(svm.coef0), mean, svm.support_vectors_.copy(),
                  svm.dual_coef_[0].copy(), float(svm.intercept_[0]), points)


@dataclass
class MergeRecord:
    """One pair the merge rule looked at: the share of each one's points the other labels inliers."""

    first: str
    second: str
    first_in_second: float
    second_in_first: float
    merged: bool


def learn_symbols(end_scans: np.ndarray, skills: np.ndarray, config: SymbolConfig = SymbolConfig()
                  ) -> tuple[list[Symbol], np.ndarray, list[MergeRecord]]:
    """Symbols from the scans at segment ends (raw ranges) and each segment's skill.

    Returns the symbols, each end's symbol id ("" for DBSCAN noise) and the
    merge log (the merges within a skill, then every pair of final symbols
    with its mutual inlier shares; symbols of different skills never merge:
    a symbol is reached by running its own skill).
    """
    features = symbol_features(end_scans, config)
    assignment = np.full(len(features), "", dtype=object)
    symbols: list[Symbol] = []
    merges: list[MergeRecord] = []
    for skill in sorted(set(int(s) for s in skills)):
        rows = np.flatnonzero(skills == skill)
        labels = DBSCAN(eps=config.eps, min_samples=config.min_samples).fit_predict(features[rows])
        groups = [rows[labels == c] for c in sorted(set(labels) - {-1})]
        variance = float(features[rows].var())
        groups = _merge_groups(skill, groups, features, config, variance, merges)
        for c, group in enumerate(groups):
            symbol = fit_symbol(f"k{skill}.{c}", skill, features[group], config, variance)
            symbols.append(symbol)
            assignment[group] = symbol.id
    log = list(merges)
    for i, a in enumerate(symbols):
        for b in symbols[i + 1:]:
            ab, ba = float(b.fires(a.members).mean()), float(a.fires(b.members).mean())
            log.append(MergeRecord(a.id, b.id, ab, ba, False))
    return symbols, assignment, log


def _merge_groups(skill: int, groups: list[np.ndarray], features: np.ndarray, config: SymbolConfig,
                  variance: float, log: list[MergeRecord]) -> list[np.ndarray]:
    """Merge clusters of one skill while two classifiers label > ``merge_inlier`` of each other's points inliers;
    each merge is appended to ``log``."""
    while True:
        fitted = [fit_symbol("", skill, features[g], config, variance) for g in groups]
        pair = None
        for i in range(len(groups)):
            for j in range(i + 1, len(groups)):
                ij, ji = fitted[j].fires(features[groups[i]]).mean(), fitted[i].fires(features[groups[j]]).mean()
                if pair is None and ij > config.merge_inlier and ji > config.merge_inlier:
                    pair = (i, j)
                    log.append(MergeRecord(f"k{skill} cluster {i}", f"k{skill} cluster {j}", float(ij), float(ji), True))
        if pair is None:
            return groups
        i, j = pair
        groups = [g for k, g in enumerate(groups) if k not in pair] + [np.concatenate([groups[i], groups[j]])]


def symbol_features(scans: np.ndarray, config: SymbolConfig) -> np.ndarray:
    """The features symbols are learned on: misses at the range limit, the forward crop, in the config's unit."""
    scans = np.atleast_2d(scans)
    if config.crop_deg:
        rays = scans.shape[1]
        keep = int(round(rays * config.crop_deg / config.scan_fov_deg))
        first = (rays - keep) // 2
        scans = scans[:, first:first + keep]
    return clip_misses(scans, config.feature_range) * config.feature_scale


def end_scans(demos: Sequence, segments: Sequence) -> np.ndarray:
    """The scan at (or just before) each segment's end."""
    return np.array([demos[s.demo].observation_at(s.t_end) for s in segments])
