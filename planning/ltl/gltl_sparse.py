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

:func:`solve_gltl` gives what the planning core's
:class:`~groundplan.planning.planners.ValueIteration` gives on the
:class:`~.gltl.GLTLProduct` domain (the reference path, ``plan_ltl(...,
planner="vi")``): values over the product states reachable from the start
(breadth first, one layer per matrix product), reward 1 on entering
acceptance, and the greedy policy keeping the first action of a tie. It
solves the specification's states in layers (:func:`spec_layers`: an
obligation only moves on to later ones or stays), each after the layers it
leads to, by value iteration from the upper bound 1, which in a layer of
``F`` obligations ends within the sweeps its longest path needs; a layer
still changing after ``vi_sweeps`` (a ``G`` obligation's values are
geometric series that sweeps approach at the rate ``gamma * mu``) finishes
by policy iteration, every policy evaluated exactly by a sparse LU solve of
``(I - gamma P_pi) v = r`` (``scipy.sparse.linalg.splu``). Its values are
the reference's within the reference's own tolerance, its actions the
same; the Cleanup formulas plan in milliseconds (``groundplan bench ltl``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph
from scipy.sparse.linalg import splu
from threadpoolctl import threadpool_limits

from ..mdp import Action
from .gltl import GLTLState, SpecificationMDP
from .labelled import CompiledDomain


MAX_POLICY_ITERATIONS = 100
"""Policy iteration's bound per layer (it ends in a handful: each step improves the policy strictly)."""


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


def spec_layers(spec: SpecificationMDP) -> list[np.ndarray]:
    """The specification's states in strongly connected components, each after every component it can reach.

    Obligations only move on (``F B`` to ``true``) or come back to themselves,
    so the components are mostly single states; the terminal ones come first."""
    pairs = np.array([(i, j) for i, row in enumerate(spec.step) for outs in row for _, j in outs], dtype=np.int64)
    m = len(spec)
    edges = sparse.csr_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(m, m))
    count, label = csgraph.connected_components(edges, directed=True, connection="strong")
    links = np.unique(label[pairs], axis=0)  # component -> component, once each
    links = links[links[:, 0] != links[:, 1]]
    waiting = np.bincount(links[:, 0], minlength=count)  # components each one leads to, not yet placed
    before = [[] for _ in range(count)]
    for c, d in links:
        before[d].append(c)
    order, ready = [], list(np.flatnonzero(waiting == 0))
    while ready:  # Kahn's algorithm on the reversed condensation: sinks first
        d = ready.pop()
        order.append(d)
        for c in before[d]:
            waiting[c] -= 1
            if waiting[c] == 0:
                ready.append(c)
    members = np.argsort(label, kind="stable")
    bounds = np.searchsorted(label[members], np.arange(count + 1))
    return [members[bounds[c]:bounds[c + 1]] for c in order]


def solve_gltl(env: CompiledDomain, spec: SpecificationMDP, gamma: float, start: GLTLState = (0, 0),
               epsilon: float = 1e-6, vi_sweeps: int = 64) -> GLTLSolution:
    """Values and the greedy policy on the product over the states reachable from ``start``, layer by layer.

    The layers are :func:`spec_layers`, solved sinks first, so the values a
    layer reads from later ones are final. In a layer, synchronous sweeps
    from the upper bound 1 run to a max residual of ``epsilon`` (the
    reference's stopping rule), at most ``vi_sweeps`` of them; a layer still
    changing then finishes by policy iteration (:func:`_policy_iteration`).
    The greedy policy keeps the first action within 1e-12 of the best, as
    the reference does. ``sweeps`` counts the sweeps of every layer.
    """
    n, m = len(env), len(spec)
    order, groups = letter_groups(env, spec)
    rank = np.empty(n, dtype=np.int64)
    rank[order] = np.arange(n)
    matrices = [matrix[order][:, order] for matrix in env.transition_matrices()]
    k = len(matrices)
    blocks = [(rows, step.T.copy(), sparse.vstack([matrix[rows] for matrix in matrices]).tocsr())
              for rows, step in groups]
    terminal = np.zeros(m, dtype=bool)
    terminal[[spec.accept, spec.reject]] = True
    reachable = _reachable(sum(matrices).tocsr(), groups, (n, m), (int(rank[start[0]]), start[1]))
    live = reachable & ~terminal[None, :]
    entering = np.where(np.arange(m) == spec.accept, 1.0, 0.0)[None, :]
    values = np.zeros((n, m))
    sweeps = backups = 0
    with threadpool_limits(1):  # products this small run slower on several BLAS threads, much slower on busy cores
        for layer in spec_layers(spec):
            if not live[:, layer].any():
                continue
            layer_sweeps = _solve_layer(blocks, matrices, layer, live, values, entering, gamma, epsilon, vi_sweeps)
            sweeps += layer_sweeps
            backups += layer_sweeps * int(live[:, layer].sum())
        q = np.empty((k, n, m))
        target = entering + gamma * values
        for rows, step_t, moves in blocks:
            q[:, rows] = (moves @ (target @ step_t)).reshape(k, -1, m)
    greedy = np.argmax(q >= q.max(axis=0) - 1e-12, axis=0)  # the first action within 1e-12 of the best
    greedy[~live] = -1
    return GLTLSolution(spec, reachable[rank], values[rank], greedy[rank], env.action_names, sweeps, backups)


def _solve_layer(blocks, matrices, layer: np.ndarray, live: np.ndarray, values: np.ndarray, entering: np.ndarray,
                 gamma: float, epsilon: float, vi_sweeps: int) -> int:
    """Solve the product states of spec states ``layer`` in place in ``values`` (later layers final); sweeps done.

    Within the layer ``Q_a[s, i] = fixed_a[s, i] + gamma sum_j S_l(s)[i, j] (P_a v)[s, j]`` over the layer's
    ``c`` spec states, ``fixed_a`` what acceptance and the later layers give."""
    k, n, c = len(matrices), values.shape[0], len(layer)
    outside = entering + gamma * values
    outside[:, layer] = 0.0
    parts = [(rows, gamma * step_t[layer][:, layer], _applier(moves),
              (moves @ (outside @ step_t[:, layer])).reshape(k, -1, c))
             for rows, step_t, moves in blocks]  # the discount folded into the layer's specification steps
    here = live[:, layer]
    q = np.empty((k, n, c))

    def backup(v: np.ndarray) -> np.ndarray:
        for rows, inner_t, apply, fixed in parts:
            np.add(fixed, apply(v @ inner_t).reshape(k, -1, c), out=q[:, rows])
        return q

    v = here.astype(np.float64)  # the upper bound 1 on the layer's live states, as the reference starts
    for sweep in range(1, vi_sweeps + 1):
        new = np.where(here, backup(v).max(axis=0), 0.0)
        residual = float(np.max(np.abs(new - v)))
        v = new
        if residual < epsilon:
            values[:, layer] = v
            return sweep
    values[:, layer] = _policy_iteration(parts, matrices, here, backup, v)
    return vi_sweeps


def _applier(moves: sparse.csr_matrix):
    """``x -> moves @ x``; where every row of ``moves`` is one certain successor (a deterministic
    environment), the same as a gather of those rows, several times faster than the sparse product."""
    if np.all(np.diff(moves.indptr) == 1) and np.all(moves.data == 1.0):
        successor = moves.indices.copy()
        return lambda x: np.take(x, successor, axis=0)  # np.take: a fraction of x[successor]'s time
    return lambda x: moves @ x


def _policy_iteration(parts, matrices, here: np.ndarray, backup, v: np.ndarray) -> np.ndarray:
    """A layer's values by policy iteration from the greedy policy of ``v``: each policy evaluated exactly by a
    sparse LU solve of ``(I - gamma P_pi) v = r`` on the layer's live states, improved where an action is better
    by more than 1e-12, until none is."""
    k, (n, c) = len(matrices), here.shape
    fixed = np.concatenate([part[3] for part in parts], axis=1).reshape(k, n * c)
    # gamma P within the layer (the steps in ``parts`` carry the discount), Q_a's row a * n * c + x
    stacked = sparse.vstack([sparse.vstack([sparse.kron(matrix[rows], sparse.csr_matrix(inner_t.T))
                                            for rows, inner_t, _, _ in parts]) for matrix in matrices]).tocsr()
    index = np.flatnonzero(here.ravel())  # product state (s, layer[i]) is x = s * c + i
    live = here.ravel()
    policy = np.argmax(backup(v), axis=0).ravel()
    for _ in range(MAX_POLICY_ITERATIONS):
        chosen = policy[index]
        system = sparse.identity(len(index), format="csc") - stacked[chosen * n * c + index][:, index].tocsc()
        flat = np.zeros(n * c)
        flat[index] = splu(system).solve(fixed[chosen, index])
        v = flat.reshape(n, c)
        q = backup(v).reshape(k, n * c)
        better = live & (q.max(axis=0) > q[policy, np.arange(n * c)] + 1e-12)
        if not better.any():
            break
        policy = np.where(better, np.argmax(q, axis=0), policy)
    return v
