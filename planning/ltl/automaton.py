"""LTLf formulas compiled to deterministic finite automata by Spot.

Spot (Duret-Lutz et al., "From Spot 2.0 to Spot 2.10", CAV 2022) reads an
LTLf formula through ``from_ltlf`` (LTL over an ``alive`` proposition,
De Giacomo and Vardi 2013), ``translate`` gives a deterministic, complete,
state-based Büchi automaton, and ``to_finite`` drops ``alive`` to leave the
DFA. Our ``X`` is the strong next, Spot's ``X[!]``; Spot's plain ``X`` in
LTLf is the weak next.

The automaton is then tabulated: a *letter* is a bit mask over the
formula's propositions (bit ``i`` set when ``propositions[i]`` holds) and
``delta[q, letter]`` the successor, so running it on a trace is indexing.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Collection, Iterable

import numpy as np

from .formula import Atom, Binary, Constant, Formula, Unary, atoms
from .progression import holds_at_end, progress, satisfies

MAX_PROPOSITIONS = 12
SHORT_TRACE_CHECK = 3
"""Up to this many propositions, Spot's DFA is checked against progression on every trace of at most three
letters, and replaced by the progression DFA where they differ: Spot's translation applies identities of
infinite traces to subformulas that speak of the trace's end (``! X true``, "this is the last state": its DFA
came out accepting only the empty word)."""


class LTLfTranslationError(ValueError):
    """A formula Spot cannot turn into a tabulated DFA (too many propositions)."""


@dataclass(frozen=True)
class FiniteAutomaton:
    """A complete DFA over letters of ``propositions``; a trace is accepted when
    the state reached after reading its last letter is accepting."""

    propositions: tuple[str, ...]
    initial: int
    accepting: np.ndarray
    delta: np.ndarray
    live: np.ndarray = field(init=False)
    steps_to_accept: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        distance = _distance_to(self.delta, self.accepting)
        object.__setattr__(self, "steps_to_accept", distance)
        object.__setattr__(self, "live", distance < np.iinfo(np.int64).max)

    @property
    def states(self) -> int:
        return len(self.accepting)

    @property
    def is_empty(self) -> bool:
        """No trace is accepted: the formula is unsatisfiable on finite traces."""
        return not bool(self.live[self.initial])

    def letter(self, true_propositions: Collection[str]) -> int:
        return sum(1 << i for i, p in enumerate(self.propositions) if p in true_propositions)

    def run(self, letters: Iterable[int]) -> int:
        q = self.initial
        for letter in letters:
            q = int(self.delta[q, letter])
        return q

    def accepts(self, trace: Iterable[Collection[str]]) -> bool:
        return bool(self.accepting[self.run(self.letter(t) for t in trace)])


def _distance_to(delta: np.ndarray, accepting: np.ndarray) -> np.ndarray:
    """Fewest letters from each state to an accepting one (int64 max: never)."""
    never = np.iinfo(np.int64).max
    distance = np.where(accepting, 0, never).astype(np.int64)
    frontier = accepting.copy()
    step = 0
    while frontier.any():
        step += 1
        reaches = np.isin(delta, np.flatnonzero(frontier)).any(axis=1) & (distance == never)
        distance[reaches] = step
        frontier = reaches
    return distance


def to_spot_syntax(f: Formula) -> str:
    """Spot's LTL syntax, propositions double-quoted (so ``G`` or ``R`` stay atoms), ``X`` as ``X[!]``."""
    if isinstance(f, Atom):
        return f'"{f.name}"'
    if isinstance(f, Constant):
        return "1" if f.value else "0"
    if isinstance(f, Unary):
        op = "X[!]" if f.op == "X" else f.op
        return f"{op}({to_spot_syntax(f.operand)})"
    assert isinstance(f, Binary)
    return f"({to_spot_syntax(f.left)}) {f.op} ({to_spot_syntax(f.right)})"


@lru_cache(maxsize=1024)
def translate(f: Formula) -> FiniteAutomaton:
    """The DFA of an LTLf formula, over the formula's propositions in sorted order."""
    import spot
    from spot import buddy

    propositions = tuple(sorted(atoms(f)))
    if len(propositions) > MAX_PROPOSITIONS:
        raise LTLfTranslationError(f"{len(propositions)} propositions: at most {MAX_PROPOSITIONS} are tabulated")
    ltl = spot.from_ltlf(spot.formula(to_spot_syntax(f)))
    dfa = spot.to_finite(spot.translate(ltl, "deterministic", "complete", "sbacc"))
    variables = [buddy.bdd_ithvar(dfa.register_ap(p)) for p in propositions]
    minterms = []
    for letter in range(1 << len(propositions)):
        term = buddy.bddtrue
        for i, var in enumerate(variables):
            term = term & (var if letter >> i & 1 else buddy.bdd_not(var))
        minterms.append(term)
    n = dfa.num_states()
    sink = n  # edges to_finite removed (towards dead states) go to an explicit sink
    delta = np.full((n + 1, len(minterms)), sink, dtype=np.int64)
    for q in range(n):
        for edge in dfa.out(q):
            for letter, term in enumerate(minterms):
                if (edge.cond & term) != buddy.bddfalse:
                    delta[q, letter] = edge.dst
    accepting = np.array([bool(dfa.state_is_accepting(q)) for q in range(n)] + [False])
    automaton = FiniteAutomaton(propositions, int(dfa.get_init_state_number()), accepting, delta)
    if len(propositions) <= SHORT_TRACE_CHECK and not _agrees_on_short_traces(automaton, f):
        return _progression_automaton(f, propositions)
    return automaton



def _progression_automaton(f: Formula, propositions: tuple[str, ...]) -> FiniteAutomaton:
    """The DFA of ``f`` built by progression (:mod:`.progression`), over letters of ``propositions``.

    A state is the pair (what the rest of the trace must satisfy, whether the
    trace may end here); reading letter ``l`` from ``(g, _)`` leads to
    ``(progress(g, l), holds_at_end(g, l))``; the start ``(f, False)`` (a
    trace is non-empty).
    """
    letters = [frozenset(p for i, p in enumerate(propositions) if mask >> i & 1)
               for mask in range(1 << len(propositions))]
    states = [(f, False)]
    index = {states[0]: 0}
    delta = []
    frontier = 0
    while frontier < len(states):
        g, _ = states[frontier]
        frontier += 1
        row = []
        for letter in letters:
            nxt = (progress(g, letter), holds_at_end(g, letter))
            if nxt not in index:
                index[nxt] = len(states)
                states.append(nxt)
            row.append(index[nxt])
        delta.append(row)
    return FiniteAutomaton(propositions, 0, np.array([ok for _, ok in states]), np.array(delta, dtype=np.int64))


def _agrees_on_short_traces(dfa: FiniteAutomaton, f: Formula, length: int = 3) -> bool:
    """Whether ``dfa`` and progression judge every trace of at most ``length`` letters alike."""
    letters = [frozenset(p for i, p in enumerate(dfa.propositions) if mask >> i & 1)
               for mask in range(1 << len(dfa.propositions))]
    traces = [[letter] for letter in letters]
    for _ in range(length):
        for trace in traces:
            if dfa.accepts(trace) != satisfies(trace, f):
                return False
        traces = [trace + [letter] for trace in traces for letter in letters]
    return True
