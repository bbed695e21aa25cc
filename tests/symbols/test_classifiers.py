"""Symbol classifiers: the numpy decision matches sklearn's, DBSCAN clusters, and the merge rule."""

import numpy as np
from sklearn.svm import OneClassSVM

from groundplan.symbols.classifiers import SymbolConfig, _merge_groups, fit_symbol, learn_symbols


def blob(rng, centre, n=30, spread=0.05, dim=20):
    return np.clip(centre + rng.normal(0, spread, (n, dim)), 0.0, 2.0)


def test_numpy_decision_equals_sklearn_decision_function():
    rng = np.random.default_rng(0)
    points = blob(rng, np.full(20, 1.0))
    for kernel in ("rbf", "sigmoid"):
        config = SymbolConfig(kernel=kernel)
        symbol = fit_symbol("s", 0, points, config, float(points.var()))
        svm = OneClassSVM(kernel=kernel, gamma=symbol.gamma, nu=config.nu).fit(points - points.mean(axis=0))
        probe = blob(rng, np.full(20, 0.9), n=10, spread=0.2)
        np.testing.assert_allclose(symbol.decision(probe), svm.decision_function(probe - symbol.mean), atol=1e-9)


def test_two_places_of_one_skill_give_two_symbols_and_noise_none():
    rng = np.random.default_rng(1)
    near, far = blob(rng, np.full(20, 0.5)), blob(rng, np.full(20, 1.8))
    stray = np.full((2, 20), 1.2)
    scans = np.vstack([near, far, stray])
    symbols, assignment, _ = learn_symbols(scans, np.zeros(len(scans), dtype=int), SymbolConfig(eps=1.0))
    assert len(symbols) == 2
    assert len(set(assignment[:30])) == 1 and len(set(assignment[30:60])) == 1
    assert assignment[0] != assignment[30] and list(assignment[60:]) == ["", ""]
    assert symbols[0].fires(near).mean() > 0.8 and symbols[0].fires(far).mean() < 0.1


def test_merge_rule_merges_mutually_overlapping_classifiers_only():
    rng = np.random.default_rng(2)
    a, b, c = (blob(rng, np.full(5, level), n=150, dim=5) for level in (1.0, 1.0, 1.6))
    features = np.vstack([a, b, c])
    groups = [np.arange(0, 150), np.arange(150, 300), np.arange(300, 450)]
    log = []
    merged = _merge_groups(0, groups, features, SymbolConfig(), float(features.var()), log)
    assert sorted(len(g) for g in merged) == [150, 300]
    assert len(log) == 1 and log[0].merged and min(log[0].first_in_second, log[0].second_in_first) > 0.85


def test_symbols_of_different_skills_are_never_merged():
    rng = np.random.default_rng(3)
    a, b = blob(rng, np.full(20, 1.0)), blob(rng, np.full(20, 1.0))
    symbols, _, log = learn_symbols(np.vstack([a, b]), np.array([0] * 30 + [1] * 30), SymbolConfig(eps=1.0))
    assert [s.skill for s in symbols] == [0, 1]
    assert all(not r.merged for r in log)
