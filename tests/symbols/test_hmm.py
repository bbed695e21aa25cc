"""The sticky HDP-AR-HMM on synthetic switching data with known change points."""

import numpy as np

from groundplan.symbols.hmm import StickyHmmConfig, boundary_f1, enforce_min_length, fit_sticky_ar_hmm, segments_of


def switching_data(seed: int, sequences: int = 12):
    """2-D AR(1) sequences switching among three regimes, and their true change points."""
    rng = np.random.default_rng(seed)
    a = [np.diag([0.5, 0.5]), np.array([[0.3, 0.1], [0.0, 0.3]]), np.array([[0.6, 0.0], [0.1, 0.2]])]
    b = [np.array([1.0, 0.0]), np.array([0.0, 1.5]), np.array([0.0, -1.5])]
    data, truth = [], []
    for _ in range(sequences):
        x, xs, cps, k = np.zeros(2), [], [], int(rng.integers(3))
        for part in range(int(rng.integers(2, 5))):
            if part:
                cps.append(len(xs))
            for _ in range(int(rng.integers(30, 120))):
                x = a[k] @ x + b[k] + rng.normal(0, 0.1, 2)
                xs.append(x)
            k = (k + int(rng.integers(1, 3))) % 3
        data.append(np.array(xs))
        truth.append(cps)
    return data, truth


def test_change_points_found_within_three_steps():
    data, truth = switching_data(1)
    fit = fit_sticky_ar_hmm(data, StickyHmmConfig(sweeps=30, kappa=100, prior_scale=0.1, dynamics_strength=0.1))
    scores = []
    for states, cps in zip(fit.states, truth):
        found = [start for start, _, _ in segments_of(enforce_min_length(states, 10))][1:]
        scores.append(boundary_f1(found, cps, 3))
    assert np.mean(scores) >= 0.9
    assert len(set(np.concatenate(fit.states))) >= 3


def test_same_seed_same_segmentation():
    data, _ = switching_data(2, sequences=4)
    config = StickyHmmConfig(sweeps=5)
    first, second = fit_sticky_ar_hmm(data, config), fit_sticky_ar_hmm(data, config)
    assert all(np.array_equal(a, b) for a, b in zip(first.states, second.states))


def test_short_runs_are_absorbed_by_their_longer_neighbour():
    states = np.array([0] * 20 + [1] * 3 + [2] * 30)
    assert segments_of(enforce_min_length(states, 5)) == [(0, 20, 0), (20, 53, 2)]


def test_boundary_f1_counts_each_true_change_once():
    assert boundary_f1([10, 11], [10], 3) == 2 * 0.5 * 1.0 / 1.5
    assert boundary_f1([20], [10], 3) == 0.0
    assert boundary_f1([], [], 3) == 1.0


def test_the_change_point_baseline_scores_the_recorded_demonstrations(tiny_demos):
    from groundplan.symbols.demos import load_demos
    from groundplan.symbols.segmentation import ruptures_f1

    score = ruptures_f1(load_demos(tiny_demos))
    assert 0.3 < score < 1.0  # it also cuts where the expert speeds up and slows down: no notion of a skill
