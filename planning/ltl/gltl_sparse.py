"""The GLTL product solved without building it: sparse environment matrices, dense specification steps.

The product of an environment MDP and a GLTL specification MDP (Littman et
al. 2017; dissertation 5.2; :mod:`.gltl`) moves from ``(s, i)`` under action
``a`` to ``(s', j)`` with probability ``P(s' | s, a) * P(j | i, letter(s))``.
The two factors are applied one after the other, so a Bellman backup of
every product state at once is, per action, one sparse ``N x N`` matrix
(the environment's, :meth:`.labelled.CompiledDomain.transition_matrices`)
times the ``N x M`` value table, then, for each letter, a dense ``M x M``
specification step: ``Q_a[s, i] = sum_j P(j | i, letter(s)) (r_j + gamma
(P_a V)[s, j])`` with ``r_j = 1`` when ``j`` accepts. No product state is
ever a Python object.

:func:`solve_gltl` does what the planning core's
:class:`~groundplan.planning.planners.ValueIteration` does on the
:class:`~.gltl.GLTLProduct` domain (the reference path, ``plan_ltl(...,
planner="vi")``): the product states reachable from the start (breadth
first, one layer per matrix product), values from the upper bound 1, reward
1 on entering acceptance, synchronous sweeps over the reachable
non-terminal states to a max residual of ``epsilon``, and the greedy policy
keeping the first action of a tie. The iterates are the reference's up to
rounding; the Cleanup formulas plan in milliseconds instead of seconds
(``groundplan bench ltl``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from threadpoolctl import threadpool_limits

from ..mdp import Action
from .gltl import GLTLState, SpecificationMDP
from .labelled import CompiledDomain


@dataclass
class GLTLSolution:
    """Values and greedy actions over the product, as ``N x M`` tables (``[s, i]`` for state ``(s, i)``).

    ``reachable[s, i]``: reachable from the start; ``greedy`` is -1 at
    terminal (accepting or rejecting) and unreachable states.
    """

    spec: SpecificationMDP
    reachable: np.ndarray
    values: np.ndarray
    greedy: np.ndarray
    action_names: tuple[Action, ...]
    sweeps: int
    backups: int

    def value(self, state: GLTLState) -> float:
        return float(self.values[state])

    def action(self, state: GLTLState) -> Action | None:
        a = int(self.greedy[state])
        return None if a < 0 else self.action_names[a]

    @property
    def accepts(self) -> bool:
        """Whether acceptance is reachable at all from the start (the reference planner's goal check)."""
        return bool(self.reachable[:, self.spec.accept].any())


class SolutionActor:
    """Follows a :class:`GLTLSolution` (an actor for :func:`groundplan.planning.execution.run_episode`)."""

    def __init__(self, solution: GLTLSolution):
        self.solution = solution

    def act(self, state: GLTLState) -> Action | None:
        return self.solution.action(state)


def letter_groups(env: CompiledDomain, spec: SpecificationMDP) -> tuple[np.ndarray, list[tuple[slice, np.ndarray]]]:
    """The environment states ordered by letter, and for each letter its slice of that order with the
    specification's step ``P(j | i, letter)`` as a dense ``M x M`` matrix (terminal rows empty: never expanded)."""
    letters = env.letters(spec.propositions)
    order = np.argsort(letters, kind="stable")
    groups, lo = [], 0
    for letter, count in zip(*np.unique(letters, return_counts=True)):
        step = np.zeros((len(spec), len(spec)))
        for i, row in enumerate(spec.step):
            if i not in (spec.accept, spec.reject):
                for p, j in row[int(letter)]:
                    step[i, j] += p
        groups.append((slice(lo, lo + int(count)), step))
        lo += int(count)
    return order, groups


def _reachable(moves: sparse.csr_matrix, groups, shape: tuple[int, int], start: tuple[int, int]) -> np.ndarray:
    """``[s, i]`` (``s`` in letter order): product state ``(s, i)`` is reachable from ``start``."""
    seen = np.zeros(shape, dtype=bool)
    seen[start] = True
    frontier = seen.copy()
    back = moves.T.tocsr()
    read = np.zeros(shape)
    while frontier.any():
        for rows, step in groups:
            read[rows] = frontier[rows].astype(np.float64) @ (step > 0)
        frontier = ((back @ read) > 0) & ~seen
        seen |= frontier
    return seen


def solve_gltl(env: CompiledDomain, spec: SpecificationMDP, gamma: float, start: GLTLState = (0, 0),
               epsilon: float = 1e-6, max_sweeps: int = 100_000) -> GLTLSolution:
    """Value iteration on the product over the states reachable from ``start`` (see the module docstring)."""
    n, m = len(env), len(spec)
    order, groups = letter_groups(env, spec)
    rank = np.empty(n, dtype=np.int64)
    rank[order] = np.arange(n)
    matrices = [matrix[order][:, order] for matrix in env.transition_matrices()]
    k = len(matrices)
    # per letter: every action's rows of the states with that letter, stacked (action-major)
    blocks = [(rows, step.T.copy(), sparse.vstack([matrix[rows] for matrix in matrices]).tocsr())
              for rows, step in groups]
    terminal = np.zeros(m, dtype=bool)
    terminal[[spec.accept, spec.reject]] = True
    reachable = _reachable(sum(matrices).tocsr(), groups, (n, m), (int(rank[start[0]]), start[1]))
    live = reachable & ~terminal[None, :]
    entering = np.where(np.arange(m) == spec.accept, 1.0, 0.0)[None, :]
    values = np.where(terminal[None, :], 0.0, np.ones((n, m)))
    q = np.empty((k, n, m))

    def backups(v: np.ndarray) -> np.ndarray:
        target = entering + gamma * v
        for rows, step_t, moves in blocks:  # Q_a[rows] = P_a[rows] (target S_l^T)
            q[:, rows] = (moves @ (target @ step_t)).reshape(k, -1, m)
        return q

    sweeps = 0
    with threadpool_limits(1):  # products this small run slower on several BLAS threads, much slower on busy cores
        for sweeps in range(1, max_sweeps + 1):
            new = np.where(live, backups(values).max(axis=0), values)
            residual = float(np.max(np.abs(new - values)))
            values = new
            if residual < epsilon:
                break
        q = backups(values)
    greedy = np.argmax(q >= q.max(axis=0) - 1e-12, axis=0)  # the first action within 1e-12 of the best
    greedy[~live] = -1
    return GLTLSolution(spec, reachable[rank], values[rank], greedy[rank], env.action_names, sweeps,
                        sweeps * int(live.sum()))
