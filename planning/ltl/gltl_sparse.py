"""The GLTL product solved without building it: the environment's moves, dense specification steps.

The product of an environment MDP and a GLTL specification MDP (Littman et
al. 2017; dissertation 5.2; :mod:`.gltl`) moves from ``(s, i)`` under action
``a`` to ``(s', j)`` with probability ``P(s' | s, a) * P(j | i, letter(s))``.
The two factors are applied one after the other, so a Bellman backup of
every product state at once is one small dense product of the value table
with every letter's specification step side by side, then, per action, the
environment's moves (:class:`LetterMoves`): a gather of the rows of each
state's successor under its own letter in a deterministic environment, a
sparse product otherwise. ``Q_a[s, i] = sum_j P(j | i, letter(s)) (r_j +
gamma (P_a V)[s, j])`` with ``r_j = 1`` when ``j`` accepts. No product
state is ever a Python object.

:func:`solve_gltl` gives what the planning core's
:class:`~groundplan.planning.planners.ValueIteration` gives on the
:class:`~.gltl.GLTLProduct` domain (the reference path, ``plan_ltl(...,
planner="vi")``): values over the product states reachable from the start
(:func:`.gltl_reachable.reachable_states`, breadth first with each environment state's
specification states as the bits of one integer), reward 1 on entering
acceptance, and the greedy policy keeping the first action of a tie. It
solves the specification's states in layers (:func:`spec_layers`: an
obligation only moves on to later ones or stays), each after the layers it
leads to, by value iteration from the upper bound 1, which in a layer of
``F`` obligations ends within the sweeps its longest path needs. The
sweeps run in single precision (half the memory traffic) to the stopping
rule, then in double precision from there to it again. A layer still
changing after ``vi_sweeps`` (a ``G`` obligation's values are geometric
series that sweeps approach at the rate ``gamma * mu``) finishes by policy
iteration, every policy evaluated exactly by a sparse LU solve of ``(I -
gamma P_pi) v = r`` (``scipy.sparse.linalg.splu``). Its values are the
reference's within the reference's own tolerance, its actions the same;
the Cleanup formulas plan in milliseconds (``groundplan bench ltl``, which
times the reference beside it).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph
from scipy.sparse.linalg import splu
from threadpoolctl import ThreadpoolController

from ..mdp import Action
from .gltl import GLTLState, SpecificationMDP
from .gltl_reachable import reachable_states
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


@cache
def _blas() -> ThreadpoolController:
    """The BLAS thread pools, found once (inspecting the loaded libraries takes about a millisecond)."""
    return ThreadpoolController()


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


def solve_gltl(env: CompiledDomain, spec: SpecificationMDP, gamma: float, start: GLTLState | None = (0, 0),
               epsilon: float = 1e-6, vi_sweeps: int = 64) -> GLTLSolution:
    """Values and the greedy policy on the product over the states reachable from ``start``, layer by layer
    (``None``: from every environment state with the specification at its start, where a standing
    instruction may be issued again).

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
    moves = LetterMoves(env.transition_matrices(), order, groups)
    terminal = np.zeros(m, dtype=bool)
    terminal[[spec.accept, spec.reject]] = True
    first = (slice(None), 0) if start is None else (int(rank[start[0]]), start[1])
    reachable = reachable_states(moves.union, groups, m, first)
    live = reachable & ~terminal[None, :]
    entering = np.where(np.arange(m) == spec.accept, 1.0, 0.0)[None, :]
    values = np.zeros((n, m))
    sweeps = backups = 0
    with _blas().limit(limits=1):  # products this small run slower on several BLAS threads, much slower on busy cores
        for layer in spec_layers(spec):
            if not live[:, layer].any():
                continue
            layer_sweeps = _solve_layer(moves, [step for _, step in groups], layer, live, values, entering, gamma,
                                        epsilon, vi_sweeps)
            sweeps += layer_sweeps
            backups += layer_sweeps * int(live[:, layer].sum())
        target = moves.per_letter(entering + gamma * values, [step.T for _, step in groups])
        q = moves.apply_all(target)
    greedy = np.argmax(q >= q.max(axis=0) - 1e-12, axis=0)  # the first action within 1e-12 of the best
    greedy[~live] = -1
    return GLTLSolution(spec, reachable[rank], values[rank], greedy[rank], env.action_names, sweeps, backups)


class LetterMoves:
    """The environment's moves over its states in letter order, applied to tables with one block per letter.

    A table ``T`` of ``N * L`` rows (``L`` letters) holds at row ``t * L + g`` what state ``t`` is worth to
    a state of letter ``g`` moving into it (each letter reads the specification its own way);
    ``apply(a, T)[s] = sum_t P_a(s, t) T[t * L + letter(s)]``. In a deterministic environment (one
    certain successor per state and action) that is a gather of rows, several times faster than a sparse
    product.
    """

    def __init__(self, matrices: list[sparse.csr_matrix], order: np.ndarray, groups: list[tuple[slice, np.ndarray]]):
        """``matrices``: ``P_a`` over the environment's own numbering; ``order``: its states in letter order."""
        self.k, self.n, self.letters = len(matrices), len(order), len(groups)
        rank = np.empty(self.n, dtype=np.intp)
        rank[order] = np.arange(self.n)
        self.matrices = []
        for p in matrices:  # rows picked in order, columns renumbered: far faster than p[order][:, order]
            rows = p[order]
            self.matrices.append(sparse.csr_matrix((rows.data, rank[rows.indices], rows.indptr), shape=p.shape))
        self.letter = np.empty(self.n, dtype=np.intp)
        for g, (rows, _) in enumerate(groups):
            self.letter[rows] = g
        deterministic = all(np.all(np.diff(p.indptr) == 1) and np.all(p.data == 1.0) for p in self.matrices)
        if deterministic:
            successor = np.stack([p.indices for p in self.matrices])
            self.index = successor * self.letters + self.letter
            self.union = sparse.csr_matrix((np.ones(successor.size), (np.tile(np.arange(self.n), self.k),
                                                                       successor.ravel())), shape=(self.n,) * 2)
        else:
            self.index = None
            self.union = sum(self.matrices).tocsr()

    def per_letter(self, table: np.ndarray, steps: list[np.ndarray]) -> np.ndarray:
        """``table @ steps[g]`` for every letter ``g``, as the ``N * L``-row table :meth:`apply` reads."""
        joined = table @ np.hstack(steps)
        return joined.reshape(self.n * self.letters, -1)

    def apply(self, a: int, table: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """``sum_t P_a(s, t) table[t * L + letter(s)]`` for every state ``s`` (into ``out`` when given)."""
        if self.index is not None:
            return np.take(table, self.index[a], axis=0, out=out)  # np.take: a fraction of table[index]'s time
        moved = (self.matrices[a] @ table.reshape(self.n, -1)).reshape(self.n, self.letters, -1)
        if out is None:
            return moved[np.arange(self.n), self.letter]
        out[...] = moved[np.arange(self.n), self.letter]
        return out

    def apply_all(self, table: np.ndarray) -> np.ndarray:
        """:meth:`apply` for every action, as a ``k x N x width`` array."""
        q = np.empty((self.k, self.n, table.shape[1]), dtype=table.dtype)
        for a in range(self.k):
            self.apply(a, table, out=q[a])
        return q

    def outcomes(self, actions: np.ndarray, states: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every outcome of taking ``actions[x]`` in ``states[x]``, flattened: ``(x, t, p)`` arrays."""
        if self.index is not None:
            return np.arange(len(states)), self.index[actions, states] // self.letters, np.ones(len(states))
        stacked = sparse.vstack(self.matrices).tocsr()
        return _row_entries(stacked, actions * self.n + states)


def _row_entries(matrix: sparse.csr_matrix, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The stored entries of ``matrix``'s ``rows`` (repeats allowed), flattened: ``(x, column, value)`` with
    ``x`` the entry's position in ``rows``."""
    start = matrix.indptr[rows]
    count = matrix.indptr[rows + 1] - start
    pair = np.repeat(np.arange(len(rows)), count)
    entry = start[pair] + np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
    return pair, matrix.indices[entry], matrix.data[entry]


def _solve_layer(moves: LetterMoves, steps: list[np.ndarray], layer: np.ndarray, live: np.ndarray,
                 values: np.ndarray, entering: np.ndarray, gamma: float, epsilon: float, vi_sweeps: int) -> int:
    """Solve the product states of spec states ``layer`` in place in ``values`` (later layers final); sweeps done.

    Within the layer ``Q_a[s, i] = fixed_a[s, i] + gamma sum_j S_l(s)[i, j] (P_a v)[s, j]`` over the layer's
    ``c`` spec states, ``fixed_a`` what acceptance and the later layers give. The sweeps run in single
    precision (half the memory traffic) until the residual is below ``epsilon``, then in double precision
    from there until it is again: the values are double precision value iteration's."""
    outside = entering + gamma * values
    outside[:, layer] = 0.0
    backup = _LayerBackup(moves, outside, [step.T for step in steps], layer, gamma)
    here = live[:, layer]
    masks = {np.float32: here.astype(np.float32), np.float64: here.astype(np.float64)}
    v = masks[np.float32].copy()  # the upper bound 1 on the layer's live states, as the reference starts
    sweep, precise = 0, False
    while sweep < vi_sweeps:
        sweep += 1
        new = backup.best(v)
        new *= masks[v.dtype.type]
        change = np.subtract(new, v, out=v)  # the old values are not needed again
        residual = max(float(change.max()), -float(change.min()))
        v = new
        if residual < epsilon:
            if precise:
                values[:, layer] = v
                return sweep
            v, precise = v.astype(np.float64), True
    values[:, layer] = _policy_iteration(backup, here, v.astype(np.float64))
    return vi_sweeps


class _LayerBackup:
    """A layer's Bellman backup in either precision: ``Q_a = fixed_a + P_a (v @ inner)`` per letter, with
    the discount folded into the layer's specification steps ``inner[g] = gamma S_g^T`` (layer x layer)."""

    def __init__(self, moves: LetterMoves, outside: np.ndarray, steps_t: list[np.ndarray], layer: np.ndarray,
                 gamma: float):
        self.moves = moves
        exits = moves.per_letter(outside, [step_t[:, layer] for step_t in steps_t])
        fixed = moves.apply_all(exits)
        self.inner = [gamma * step_t[layer][:, layer] for step_t in steps_t]
        joined = np.hstack(self.inner)
        self.fixed = {np.float64: fixed, np.float32: fixed.astype(np.float32)}
        self.joined = {np.float64: joined, np.float32: joined.astype(np.float32)}

    def best(self, v: np.ndarray) -> np.ndarray:
        """``max_a Q_a`` in ``v``'s precision, action by action (the running maximum stays in cache)."""
        dtype, moves = v.dtype.type, self.moves
        u, fixed = (v @ self.joined[dtype]).reshape(moves.n * moves.letters, -1), self.fixed[dtype]
        out = moves.apply(0, u)
        out += fixed[0]
        for a in range(1, moves.k):
            q = moves.apply(a, u)
            q += fixed[a]
            np.maximum(out, q, out=out)
        return out

    def q(self, v: np.ndarray) -> np.ndarray:
        """``Q_a`` for every action (``k x N x c``), double precision."""
        moves = self.moves
        u = (v @ self.joined[np.float64]).reshape(moves.n * moves.letters, -1)
        return self.fixed[np.float64] + moves.apply_all(u)


def _policy_iteration(backup: _LayerBackup, here: np.ndarray, v: np.ndarray) -> np.ndarray:
    """A layer's values by policy iteration from the greedy policy of ``v``: each policy evaluated exactly by a
    sparse LU solve of ``(I - gamma P_pi) v = r`` on the layer's live states, improved where an action is better
    by more than 1e-12, until none is."""
    moves, (n, c) = backup.moves, here.shape
    k = moves.k
    weights = sparse.vstack([sparse.csr_matrix(inner.T) for inner in backup.inner]).tocsr()  # row g * c + i
    index = np.flatnonzero(here.ravel())  # product state (s, layer[i]) is x = s * c + i
    position = np.full(n * c, -1)
    position[index] = np.arange(len(index))
    states, spec_states = np.divmod(index, c)
    live = here.ravel()
    fixed = backup.fixed[np.float64].reshape(k, n * c)
    policy = np.argmax(backup.q(v), axis=0).ravel()
    for _ in range(MAX_POLICY_ITERATIONS):
        chosen = policy[index]
        pair, successor, p = moves.outcomes(chosen, states)  # the environment's outcomes of the live states
        outcome, j, w = _row_entries(weights, moves.letter[states[pair]] * c + spec_states[pair])  # spec steps
        entries = (w * p[outcome], (pair[outcome], position[successor[outcome] * c + j]))
        system = sparse.identity(len(index), format="csc") - sparse.csc_matrix(entries, shape=(len(index),) * 2)
        flat = np.zeros(n * c)
        flat[index] = splu(system).solve(fixed[chosen, index])
        v = flat.reshape(n, c)
        q = backup.q(v).reshape(k, n * c)
        better = live & (q.max(axis=0) > q[policy, np.arange(n * c)] + 1e-12)
        if not better.any():
            break
        policy = np.where(better, np.argmax(q, axis=0), policy)
    return v
