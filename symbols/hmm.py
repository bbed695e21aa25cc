"""A sticky HDP-HMM with autoregressive emissions, weak-limit blocked Gibbs sampler (Fox et al. 2011).

Fox, Sudderth, Jordan and Willsky, "A sticky HDP-HMM with application to
speaker diarization" (Ann. Appl. Stat. 2011) and "Bayesian nonparametric
inference of switching dynamic linear models" (IEEE TSP 2011): the
weak-limit approximation with ``L`` states, global weights
beta ~ Dir(gamma / L), transition rows pi_j ~ Dir(alpha beta + kappa e_j)
(``kappa`` is the self-transition bias that keeps segments long), and per
state an AR(1) emission x_t = A_k x_{t-1} + b_k + e, e ~ N(0, Sigma_k) with a
matrix-normal inverse-Wishart prior (mean 0; its precision
``dynamics_strength`` on A_k and ``offset_strength`` on b_k, so a state is
told apart by the action it holds unless the data show dynamics). One sweep (their Algorithm 3):
states of every sequence by forward filtering, backward sampling (batched
over sequences); the emission parameters from their MNIW posteriors; the
auxiliary table counts m (Chinese restaurant table draws), the override
counts w of the sticky model, and beta and pi from their Dirichlet
posteriors. bnpy (the reference implementation) does not install on our
numpy 2, hence this compact version; it is checked on synthetic switching
data with known change points (tests/symbols/test_hmm.py).
"""

from __future__ import annotations

import contextlib

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.stats import invwishart


@dataclass(frozen=True)
class StickyHmmConfig:
    states: int = 10
    alpha: float = 1.0
    gamma: float = 1.0
    kappa: float = 1000.0
    sweeps: int = 60
    prior_scale: float = 0.05
    dynamics_strength: float = 10.0
    offset_strength: float = 0.01
    seed: int = 0


@dataclass
class ArHmmFit:
    """The last sweep's sample: states per sequence, AR parameters (W_k = [A_k, b_k]) and covariances."""

    states: list[np.ndarray]
    weights: np.ndarray
    covariances: np.ndarray
    transitions: np.ndarray
    log_likelihood: float

    def state_means(self) -> np.ndarray:
        """Each state's fixed point (I - A_k)^-1 b_k: the steady action it emits (NaN if A_k has eigenvalue 1)."""
        d = self.weights.shape[1]
        out = np.full((len(self.weights), d), np.nan)
        for k, w in enumerate(self.weights):
            with contextlib.suppress(np.linalg.LinAlgError):  # singular: the state has no fixed point, NaN
                out[k] = np.linalg.solve(np.eye(d) - w[:, :d], w[:, d])
        return out


def _regressors(sequences: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Stacked targets y_t and regressors z_t = [x_{t-1}, 1] (x_{-1} = 0: every demonstration starts at rest)."""
    ys, zs = [], []
    for x in sequences:
        previous = np.vstack([np.zeros((1, x.shape[1])), x[:-1]])
        ys.append(x)
        zs.append(np.hstack([previous, np.ones((len(x), 1))]))
    return np.vstack(ys), np.vstack(zs)


def _log_emissions(y: np.ndarray, z: np.ndarray, weights: np.ndarray, covariances: np.ndarray) -> np.ndarray:
    """(N, L) log N(y_t; W_k z_t, Sigma_k)."""
    n, d = y.shape
    out = np.empty((n, len(weights)))
    for k, (w, cov) in enumerate(zip(weights, covariances)):
        chol = np.linalg.cholesky(cov)
        r = np.linalg.solve(chol, (y - z @ w.T).T)
        out[:, k] = -0.5 * np.sum(r * r, axis=0) - np.log(np.diag(chol)).sum() - 0.5 * d * np.log(2 * np.pi)
    return out


def _sample_states(log_lik: list[np.ndarray], pi: np.ndarray, pi0: np.ndarray, rng: np.random.Generator):
    """Forward filtering, backward sampling, batched over the sequences; returns states and the log likelihood."""
    lengths = np.array([len(l) for l in log_lik])
    batch, horizon, big = len(log_lik), int(lengths.max()), pi.shape[0]
    lik = np.ones((batch, horizon, big))
    total = 0.0
    for b, l in enumerate(log_lik):
        shift = l.max(axis=1, keepdims=True)
        lik[b, :len(l)] = np.exp(l - shift)
        total += float(shift.sum())
    alpha = np.empty((batch, horizon, big))
    message = pi0[None, :] * lik[:, 0]
    for t in range(horizon):
        if t:
            message = (alpha[:, t - 1] @ pi) * lik[:, t]
        norm = message.sum(axis=1, keepdims=True)
        alpha[:, t] = message / norm
        total += float(np.log(norm[t < lengths]).sum())
    states = np.zeros((batch, horizon), dtype=int)
    u = rng.random((batch, horizon))
    for t in range(horizon - 1, -1, -1):
        last = lengths - 1 == t
        inside = lengths - 1 > t
        p = alpha[:, t].copy()
        if inside.any():
            p[inside] *= pi[:, states[inside, t + 1]].T
        live = last | inside
        p /= p.sum(axis=1, keepdims=True)
        draws = (np.cumsum(p, axis=1) < u[:, t:t + 1]).sum(axis=1)
        states[live, t] = np.minimum(draws[live], big - 1)
    return [states[b, :n] for b, n in enumerate(lengths)], total


def _table_counts(n: np.ndarray, concentration: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """m_jk ~ CRT(n_jk, concentration_jk): the number of tables n customers occupy."""
    m = np.zeros_like(n)
    for (j, k), count in np.ndenumerate(n):
        if count:
            m[j, k] = int((rng.random(count) < concentration[j, k] / (concentration[j, k] + np.arange(count))).sum())
    return m


def fit_sticky_ar_hmm(sequences: Sequence[np.ndarray], config: StickyHmmConfig = StickyHmmConfig()) -> ArHmmFit:
    """Blocked Gibbs sampling of the weak-limit sticky HDP-AR-HMM on ``sequences`` ((T_i, D) arrays)."""
    rng = np.random.default_rng(config.seed)
    big, d = config.states, sequences[0].shape[1]
    y, z = _regressors(sequences)
    splits = np.cumsum([len(s) for s in sequences])[:-1]
    m0 = np.zeros((d, d + 1))
    k0 = np.diag([config.dynamics_strength] * d + [config.offset_strength])
    nu0 = d + 2
    s0 = (config.prior_scale ** 2) * nu0 * np.eye(d)
    beta = np.full(big, 1.0 / big)
    pi = (config.alpha * beta + config.kappa * np.eye(big)) / (config.alpha + config.kappa)
    # initial emissions: states placed on randomly chosen rows of the data
    weights = np.zeros((big, d, d + 1))
    weights[:, :, d] = y[rng.choice(len(y), size=big, replace=False)]
    covariances = np.stack([s0 / nu0] * big)
    states, log_likelihood = [], -np.inf
    for _ in range(config.sweeps):
        log_lik = np.split(_log_emissions(y, z, weights, covariances), splits)
        states, log_likelihood = _sample_states(log_lik, pi, beta, rng)
        flat = np.concatenate(states)
        for k in range(big):
            rows = flat == k
            yk, zk = y[rows], z[rows]
            kn = k0 + zk.T @ zk
            kn_inv = np.linalg.inv(kn)
            mn = (m0 @ k0 + yk.T @ zk) @ kn_inv
            sn = s0 + yk.T @ yk + m0 @ k0 @ m0.T - mn @ kn @ mn.T
            sn = (sn + sn.T) / 2 + 1e-9 * np.eye(d)
            cov = np.atleast_2d(invwishart.rvs(df=nu0 + rows.sum(), scale=sn, random_state=rng))
            covariances[k] = cov
            weights[k] = mn + np.linalg.cholesky(cov) @ rng.standard_normal((d, d + 1)) @ np.linalg.cholesky(kn_inv).T
        counts = np.zeros((big, big), dtype=int)
        for s in states:
            np.add.at(counts, (s[:-1], s[1:]), 1)
        sticky = config.alpha * beta[None, :] + config.kappa * np.eye(big)
        m = _table_counts(counts, sticky, rng)
        rho = config.kappa / (config.alpha + config.kappa)
        diagonal = np.diag(m).copy()
        override = rng.binomial(diagonal, rho / (rho + beta * (1 - rho)))
        m_bar = m - np.diag(override)
        m_bar[0, :] += np.bincount([s[0] for s in states], minlength=big)
        beta = rng.dirichlet(config.gamma / big + m_bar.sum(axis=0))
        pi = np.stack([rng.dirichlet(config.alpha * beta + config.kappa * np.eye(big)[j] + counts[j]) for j in range(big)])
    return ArHmmFit(states, weights, covariances, pi, log_likelihood)


def segments_of(states: np.ndarray) -> list[tuple[int, int, int]]:
    """(start, end exclusive, state) runs of a state sequence."""
    change = np.flatnonzero(np.diff(states)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(states)]])
    return [(int(a), int(b), int(states[a])) for a, b in zip(starts, ends)]


def enforce_min_length(states: np.ndarray, min_length: int) -> np.ndarray:
    """Runs shorter than ``min_length`` steps taken over by their longer neighbour (a skill lasts at least that)."""
    states = states.copy()
    while True:
        runs = segments_of(states)
        short = [i for i, (a, b, _) in enumerate(runs) if b - a < min_length]
        if not short or len(runs) == 1:
            return states
        i = min(short, key=lambda i: runs[i][1] - runs[i][0])
        a, b, _ = runs[i]
        left = runs[i - 1] if i > 0 else None
        right = runs[i + 1] if i + 1 < len(runs) else None
        pick = max((r for r in (left, right) if r is not None), key=lambda r: r[1] - r[0])
        states[a:b] = pick[2]


def boundary_f1(found: Sequence[int], truth: Sequence[int], tolerance: int) -> float:
    """F1 of change points ``found`` against ``truth`` (indices), a match being within ``tolerance`` steps
    (each true change point matched at most once)."""
    found, truth = sorted(found), sorted(truth)
    if not found and not truth:
        return 1.0
    used, hits = set(), 0
    for f in found:
        best = min((abs(f - t), j) for j, t in enumerate(truth) if j not in used) if len(used) < len(truth) else None
        if best is not None and best[0] <= tolerance:
            used.add(best[1])
            hits += 1
    precision = hits / len(found) if found else 0.0
    recall = hits / len(truth) if truth else 0.0
    return 0.0 if hits == 0 else 2 * precision * recall / (precision + recall)

