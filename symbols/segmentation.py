"""Demonstrations cut into skills: the action streams segmented by the sticky HDP-AR-HMM (dissertation 7.2).

All demonstrations' twist streams (each dimension scaled by its standard
deviation over the set) are fitted jointly by :func:`.hmm.fit_sticky_ar_hmm`,
so one HMM state is one skill wherever it occurs; states the chain left as
duplicates of one mode are merged. Runs shorter than the minimum skill
length (1 s on the Turtlebot, 0.5 s on the Movo) are absorbed by their neighbours; the HMM states left
in use are the skills, numbered by how much of the data they explain. Each
:class:`Segment` keeps its time span, its skill and the mean twist over it;
a skill's nominal motion (:class:`LearnedSkill`) is its mean twist, used by the
symbol planner to roll the skill out on a map.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .demos import Demonstration
from .hmm import ArHmmFit, StickyHmmConfig, boundary_f1, enforce_min_length, fit_sticky_ar_hmm, segments_of


@dataclass(frozen=True)
class Segment:
    """One skill execution in demonstration ``demo``: action rows [start, end), time span, skill."""

    demo: int
    start: int
    end: int
    t_start: float
    t_end: float
    skill: int


@dataclass(frozen=True)
class LearnedSkill:
    """A learned skill: its id, how many segments it has, its mean twist (v m/s, omega rad/s), its mean and
    longest duration."""

    id: int
    count: int
    mean_action: tuple[float, ...]
    mean_duration_s: float
    max_duration_s: float


@dataclass
class Segmentation:
    segments: list[Segment]
    skills: list[LearnedSkill]
    fit: ArHmmFit

    def of_demo(self, demo: int) -> list[Segment]:
        return [s for s in self.segments if s.demo == demo]


def duplicate_states(fit: ArHmmFit, used: np.ndarray, threshold: float) -> dict[int, int]:
    """state -> representative: states whose emissions (Gaussians at their fixed points) lie within Bhattacharyya
    distance ``threshold`` of a more used state's are one skill (a Gibbs chain leaves duplicates of one mode)."""
    means = fit.state_means()
    order = [int(k) for k in np.argsort(-used, kind="stable") if used[k] > 0]
    parent: dict[int, int] = {}
    for k in order:
        for r in order:
            if r == k or r in parent or order.index(r) > order.index(k) or not np.all(np.isfinite(means[[k, r]])):
                continue
            cov = (fit.covariances[k] + fit.covariances[r]) / 2
            diff = means[k] - means[r]
            distance = diff @ np.linalg.solve(cov, diff) / 8 + 0.5 * np.log(
                np.linalg.det(cov) / np.sqrt(np.linalg.det(fit.covariances[k]) * np.linalg.det(fit.covariances[r])))
            if distance < threshold:
                parent[k] = r
                break
    return parent


def segment_demos(demos: Sequence[Demonstration], config: StickyHmmConfig = StickyHmmConfig(),
                  min_skill_s: float = 1.0, merge_distance: float = 0.5) -> Segmentation:
    """Segment every demonstration's actions into skills shared across the set; states of one mode merged
    (:func:`duplicate_states`), runs under ``min_skill_s`` absorbed."""
    scale = np.concatenate([d.actions for d in demos]).std(axis=0)
    scale[scale < 1e-9] = 1.0
    fit = fit_sticky_ar_hmm([d.actions / scale for d in demos], config)
    parent = duplicate_states(fit, np.bincount(np.concatenate(fit.states), minlength=config.states), merge_distance)
    runs = []
    for i, (demo, states) in enumerate(zip(demos, fit.states)):
        min_length = max(1, int(round(min_skill_s * demo.action_rate_hz)))
        merged = np.array([parent.get(int(k), int(k)) for k in states])
        runs.append((i, enforce_min_length(merged, min_length)))
    used = np.bincount(np.concatenate([s for _, s in runs]), minlength=config.states)
    order = [int(k) for k in np.argsort(-used, kind="stable") if used[k] > 0]
    relabel = {state: skill for skill, state in enumerate(order)}
    segments = []
    for i, states in runs:
        demo = demos[i]
        dt = 1.0 / demo.action_rate_hz
        for a, b, state in segments_of(states):
            segments.append(Segment(i, a, b, float(demo.t_actions[a]), float(demo.t_actions[b - 1] + dt), relabel[state]))
    skills = []
    for skill in range(len(order)):
        mine = [s for s in segments if s.skill == skill]
        actions = np.concatenate([demos[s.demo].actions[s.start:s.end] for s in mine])
        durations = [s.t_end - s.t_start for s in mine]
        skills.append(LearnedSkill(skill, len(mine), tuple(float(v) for v in actions.mean(axis=0)),
                            float(np.mean(durations)), float(np.max(durations))))
    return Segmentation(segments, skills, fit)


def true_change_points(demo: Demonstration) -> list[int]:
    """The action rows where a labelled phase ends and the next begins (scoring only)."""
    if demo.label is None:
        return []
    return [int(np.searchsorted(demo.t_actions, t - 1e-9)) for t in demo.label.phase_ends[:-1]]


def segmentation_f1(demos: Sequence[Demonstration], segmentation: Segmentation, tolerance: int = 3) -> float:
    """Mean boundary F1 over the labelled demonstrations (change points within ``tolerance`` action steps)."""
    scores = []
    for i, demo in enumerate(demos):
        if demo.label is None:
            continue
        found = [s.start for s in segmentation.of_demo(i)][1:]
        scores.append(boundary_f1(found, true_change_points(demo), tolerance))
    return float(np.mean(scores)) if scores else float("nan")


def ruptures_f1(demos: Sequence[Demonstration], min_skill_s: float = 1.0, tolerance: int = 3) -> float:
    """The change-point baseline: binary segmentation with an L2 cost (``ruptures``, Truong et al. 2020) on each scaled twist
    stream, a BIC penalty from the noise variance (estimated from first differences), scored like the HMM."""
    import ruptures

    scale = np.concatenate([d.actions for d in demos]).std(axis=0)
    scale[scale < 1e-9] = 1.0
    scores = []
    for demo in demos:
        if demo.label is None:
            continue
        x = demo.actions / scale
        noise = (np.median(np.abs(np.diff(x, axis=0)), axis=0) / 0.6745) ** 2 / 2
        penalty = 2 * x.shape[1] * float(noise.mean()) * np.log(len(x))
        min_size = max(2, int(round(min_skill_s * demo.action_rate_hz)))
        found = ruptures.Binseg(model="l2", min_size=min_size, jump=1).fit(x).predict(pen=penalty)[:-1]
        scores.append(boundary_f1(found, true_change_points(demo), tolerance))
    return float(np.mean(scores)) if scores else float("nan")
