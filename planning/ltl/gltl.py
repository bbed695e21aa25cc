"""GLTL: geometric temporal operators, their specification MDPs, and the product.

After Littman et al., "Environment-independent task specifications via
GLTL" (2017), as used in dissertation 5.2: every temporal operator expires
with probability ``1 - mu`` at each step, so a formula is a *specification
MDP* whose states are the obligations still open, with an initial state (the
formula), an accepting state (``true``) and a rejecting one (``false``).

- ``F_mu p``: ``p`` now accepts; otherwise stay with probability ``mu``, reject on expiry.
- ``G_mu p``: ``!p`` now rejects; otherwise stay with probability ``mu``, accept on expiry.
- ``p U_mu q``: ``q`` accepts; ``p & !q`` stays with probability ``mu`` (rejects on expiry); else reject.

Composition follows the formula: the specification MDP of a compound
formula is the product of its operands' ones, which geometric progression
builds state by state (``progression.geometric_progress``). The product with
an environment MDP rewards 1 on reaching acceptance; its value is the
(discounted) probability that the specification is met, and the planning
core's planners solve it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

from ..mdp import Action, Domain, GoalReward
from .formula import FALSE, TRUE, Formula, atoms
from .labelled import CompiledDomain
from .progression import SpecificationTooLarge, geometric_progress

GLTLState = tuple[int, int]  # (environment state, specification state)
__all__ = ["GLTLProduct", "GLTLState", "SpecificationMDP", "SpecificationTask", "SpecificationTooLarge"]


@dataclass
class SpecificationMDP:
    """A GLTL formula's specification MDP over letters of its propositions.

    ``formulas[i]`` is state ``i`` (0: the formula itself);
    ``step[i][letter]`` lists ``(p, j)``: reading ``letter`` in state ``i``
    leads to ``j`` with probability ``p``. ``accept`` and ``reject`` are the
    indices of ``true`` and ``false``, both absorbing.
    """

    formula: Formula
    mu: float
    max_states: int = 20_000
    propositions: tuple[str, ...] = field(init=False)
    formulas: list[Formula] = field(init=False)
    step: list[list[tuple[tuple[float, int], ...]]] = field(init=False)

    def __post_init__(self) -> None:
        if not 0.0 < self.mu < 1.0:
            raise ValueError(f"the GLTL parameter mu must be in (0, 1), got {self.mu}")
        self.propositions = tuple(sorted(atoms(self.formula)))
        letters = [frozenset(p for i, p in enumerate(self.propositions) if mask >> i & 1)
                   for mask in range(1 << len(self.propositions))]
        self.formulas = [self.formula]
        index = {self.formula: 0}
        for terminal in (TRUE, FALSE):
            if terminal not in index:
                index[terminal] = len(self.formulas)
                self.formulas.append(terminal)
        self.step = []
        frontier = 0
        while frontier < len(self.formulas):
            f = self.formulas[frontier]
            frontier += 1
            row = []
            for letter in letters:
                outs = []
                for p, g in geometric_progress(f, letter, self.mu):
                    j = index.get(g)
                    if j is None:
                        if len(self.formulas) >= self.max_states:
                            raise SpecificationTooLarge(
                                f"the GLTL specification MDP of {self.formula} has more than {self.max_states} states")
                        j = index[g] = len(self.formulas)
                        self.formulas.append(g)
                    outs.append((p, j))
                row.append(tuple(outs))
            self.step.append(row)
        self.accept, self.reject = index[TRUE], index[FALSE]

    def __len__(self) -> int:
        return len(self.formulas)


class GLTLProduct(Domain):
    """An environment MDP and a specification MDP stepping together.

    In ``(s, i)`` the specification reads ``s``'s letter while the
    environment takes the action, so the product moves to ``(s', j)`` with
    probability ``P(s' | s, a) * P(j | i, letter(s))``.
    """

    def __init__(self, env: CompiledDomain, spec: SpecificationMDP):
        self.env = env
        self.spec = spec
        self.letters = env.letters(spec.propositions)

    def actions(self, state: GLTLState) -> Sequence[Action]:
        return self.env.action_names

    def transitions(self, state: GLTLState, action: Action) -> list[tuple[float, GLTLState]]:
        s, i = state
        spec_outs = self.spec.step[i][self.letters[s]]
        return [(p * q, (nxt, j)) for p, nxt in self.env.transitions(s, action) for q, j in spec_outs]


@dataclass(frozen=True)
class SpecificationTask(GoalReward):
    """Reward 1 for reaching the accepting specification state; rejection ends the episode with 0."""

    spec: SpecificationMDP
    goal_reward: float = 1.0
    step_reward: float = 0.0
    failure_reward: float = 0.0

    def is_goal(self, state: GLTLState) -> bool:
        return state[1] == self.spec.accept

    def is_failure(self, state: GLTLState) -> bool:
        return state[1] == self.spec.reject

    def value_bounds(self, gamma: float) -> tuple[float, float]:
        return 0.0, 1.0

    def __str__(self) -> str:
        return f"GLTL(mu={self.spec.mu}) {self.spec.formula}"
