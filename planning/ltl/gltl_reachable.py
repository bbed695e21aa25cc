"""Which product states of an environment and a GLTL specification MDP are reachable from the start.

Breadth first over the product without building it (Littman et al. 2017;
:mod:`.gltl_sparse` solves the product over these states). With at most
:data:`MASK_BITS` specification states, each environment state's reached
specification states are the bits of one machine word: a letter's step of
a mask is an OR of table lookups by byte, and a level moves every mask to
the environment successors at once; larger specifications step a boolean
``N x M`` table by matrix products.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse

MASK_BITS = 64
"""Specifications of up to this many states are searched with one machine word per environment state."""


def reachable_states(moves: sparse.csr_matrix, groups, m: int, start: tuple[int | slice, int]) -> np.ndarray:
    """``[s, i]`` (``s`` in letter order): product state ``(s, i)`` is reachable from ``start`` (``s`` a
    slice: from each of those states); ``moves`` has ``moves[s, s'] > 0`` where some action can move ``s`` to
    ``s'``; ``groups`` each letter's slice of the states and specification step (:func:`.gltl_sparse.letter_groups`)."""
    n = moves.shape[0]
    if m > MASK_BITS:
        return _reachable_by_products(moves, groups, (n, m), start)
    nbytes = (m + 7) // 8
    bit = np.left_shift(np.uint64(1), np.arange(m, dtype=np.uint64))
    values = np.arange(256)
    tables = np.zeros((len(groups), nbytes, 256), dtype=np.uint64)  # [letter, byte, value]: the step's mask
    letter = np.empty(n, dtype=np.intp)
    for g, (rows, step) in enumerate(groups):
        letter[rows] = g
        after = np.bitwise_or.reduce(np.where(step > 0, bit[None, :], np.uint64(0)), axis=1)  # per state i
        for i in range(m):
            tables[g, i // 8] |= np.where(values >> (i % 8) & 1, after[i], np.uint64(0))
    flat = tables.ravel()
    base = [letter * (nbytes * 256) + b * 256 for b in range(nbytes)]  # each state's letter's table, by byte
    shifts, low = [np.uint64(8 * b) for b in range(nbytes)], np.uint64(255)
    into = moves.T.tocsr()  # into[s', s] > 0: s can move to s'
    sources = into.indices.astype(np.intp)
    has_source = np.diff(into.indptr) > 0
    heads = into.indptr[:-1][has_source]
    seen = np.zeros(n, dtype=np.uint64)
    seen[start[0]] = bit[start[1]]
    frontier, arrived = seen.copy(), np.zeros(n, dtype=np.uint64)
    while frontier.any():
        stepped = np.take(flat, base[0] + (frontier & low).astype(np.intp))
        for b in range(1, nbytes):
            stepped |= np.take(flat, base[b] + ((frontier >> shifts[b]) & low).astype(np.intp))
        arrived[has_source] = np.bitwise_or.reduceat(np.take(stepped, sources), heads)
        frontier = arrived & ~seen
        seen |= frontier
    return (seen[:, None] & bit[None, :]) != 0


def _reachable_by_products(moves: sparse.csr_matrix, groups, shape: tuple[int, int],
                           start: tuple[int | slice, int]) -> np.ndarray:
    """:func:`reachable_states` for any number of specification states: boolean tables stepped by products."""
    seen = np.zeros(shape, dtype=bool)
    seen[start] = True
    frontier = seen.copy()
    into = moves.T.tocsr()
    read = np.zeros(shape)
    while frontier.any():
        for rows, step in groups:
            read[rows] = frontier[rows].astype(np.float64) @ (step > 0)
        frontier = ((into @ read) > 0) & ~seen
        seen |= frontier
    return seen
