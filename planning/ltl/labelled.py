"""Labelled domains: an environment MDP whose states make propositions true.

A temporal task needs the environment to say which propositions hold in a
state (the labelling function of the LTL-on-MDP literature). A
:class:`LabelledScenario` is a domain, a start state and that labelling;
:class:`CompiledDomain` enumerates the states reachable from the start once
into integer tables, so that products with automata and specification MDPs
index arrays instead of rebuilding OO-MDP states (DESIGN.md, conventions 7).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
from scipy import sparse

from ..mdp import Action, Domain, State


@dataclass
class LabelledScenario:
    """An environment for temporal tasks.

    ``propositions`` maps each proposition a formula may name to its test on
    a state. ``idle_action`` is what the agent does while its task is met and
    the world may still change (the pick-and-place robot waits for blocks);
    ``None`` means a met task ends the episode.
    """

    name: str
    description: str
    domain: Domain
    initial_state: State
    propositions: dict[str, Callable[[State], bool]]
    describe_state: Callable[[State], str] = repr
    idle_action: Action | None = None
    max_steps: int = 200
    examples: tuple[tuple[str, str], ...] = ()
    _compiled: "CompiledDomain | None" = field(default=None, repr=False)

    def letter(self, state: State) -> frozenset[str]:
        """The propositions true in ``state``."""
        return frozenset(name for name, test in self.propositions.items() if test(state))

    def compiled(self) -> "CompiledDomain":
        """The reachable states as integer tables, built on first use and kept."""
        if self._compiled is None:
            self._compiled = CompiledDomain(self.domain, self.initial_state, self.propositions)
        return self._compiled


class CompiledDomain(Domain):
    """The states reachable from a start, numbered, with tabulated transitions.

    It is itself a domain over state numbers (so the planning core's planners
    run on it); ``most_likely[s, a]`` is the determinised successor that
    breadth-first search uses, and ``truth[p][s]`` whether proposition ``p``
    holds in state ``s``.
    """

    def __init__(self, domain: Domain, initial_state: State, propositions: dict[str, Callable[[State], bool]],
                 max_states: int = 500_000):
        self.states: list[State] = [initial_state]
        self.index: dict[State, int] = {initial_state: 0}
        self.action_names: tuple[Action, ...] = tuple(domain.actions(initial_state))
        self.outcomes: list[list[list[tuple[float, int]]]] = []
        frontier = 0
        while frontier < len(self.states):
            state = self.states[frontier]
            frontier += 1
            if tuple(domain.actions(state)) != self.action_names:
                raise ValueError("a compiled domain needs the same actions in every state")
            per_action = []
            for action in self.action_names:
                outs = []
                for p, nxt in domain.transitions(state, action):
                    j = self.index.get(nxt)
                    if j is None:
                        if len(self.states) >= max_states:
                            raise ValueError(f"more than {max_states} reachable states: too many to compile")
                        j = self.index[nxt] = len(self.states)
                        self.states.append(nxt)
                    outs.append((p, j))
                per_action.append(outs)
            self.outcomes.append(per_action)
        self.most_likely = np.array([[max(outs, key=lambda o: o[0])[1] for outs in per_action]
                                     for per_action in self.outcomes], dtype=np.int64)
        self.truth = {name: np.array([bool(test(s)) for s in self.states]) for name, test in propositions.items()}
        self._action_index = {a: i for i, a in enumerate(self.action_names)}
        self._matrices: list[sparse.csr_matrix] | None = None

    def __len__(self) -> int:
        return len(self.states)

    def letters(self, propositions: Sequence[str]) -> np.ndarray:
        """Each state's letter as a bit mask over ``propositions`` (bit ``i``: ``propositions[i]``)."""
        masks = np.zeros(len(self.states), dtype=np.int64)
        for i, name in enumerate(propositions):
            masks |= self.truth[name].astype(np.int64) << i
        return masks

    def transition_matrices(self) -> list[sparse.csr_matrix]:
        """``P(s' | s, a)`` as one sparse ``N x N`` matrix per action (in ``action_names`` order), built once."""
        if self._matrices is None:
            n = len(self.states)
            self._matrices = []
            for a in range(len(self.action_names)):
                rows, cols, probs = [], [], []
                for s, per_action in enumerate(self.outcomes):
                    for p, nxt in per_action[a]:
                        rows.append(s)
                        cols.append(nxt)
                        probs.append(p)
                self._matrices.append(sparse.csr_matrix((probs, (rows, cols)), shape=(n, n)))
        return self._matrices

    def actions(self, state: int) -> Sequence[Action]:
        return self.action_names

    def transitions(self, state: int, action: Action) -> list[tuple[float, int]]:
        return self.outcomes[state][self._action_index[action]]
