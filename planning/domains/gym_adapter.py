"""Any Gymnasium discrete environment with a model as a Domain and a Task.

Toy-text environments (Taxi, FrozenLake, CliffWalking) expose their model as
``env.unwrapped.P[s][a] = [(p, s', r, terminated), ...]`` over integer
states. :class:`GymDomain` reads it once into transition lists; an outcome
flagged ``terminated`` leads to :class:`Terminated` ``(s')``, an absorbing
state of the adapter, because Gymnasium ends the episode on the transition
while its table still lists moves out of ``s'``. Outcomes with the same
successor are merged, their rewards averaged by probability, so expected
rewards (all a planner backs up) are kept exactly.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Hashable, Sequence

from ..mdp import Domain


@dataclass(frozen=True)
class Terminated:
    """The absorbing state an episode ends in, remembering the state Gymnasium reports."""

    state: int


class GymDomain(Domain):
    """The transition model of ``env.unwrapped.P`` (every action applies in every live state)."""

    def __init__(self, env: Any):
        model = getattr(getattr(env, "unwrapped", env), "P", None)
        if model is None:
            raise ValueError(f"{env!r} exposes no model: a discrete environment needs env.unwrapped.P")
        self.env = env
        self._transitions: dict[tuple[int, int], list[tuple[float, Hashable]]] = {}
        self._rewards: dict[tuple[int, int, Hashable], float] = {}
        self._actions: dict[int, tuple[int, ...]] = {}
        for s, by_action in model.items():
            self._actions[int(s)] = tuple(int(a) for a in sorted(by_action))
            for a, outcomes in by_action.items():
                mass: dict[Hashable, float] = {}
                weighted: dict[Hashable, float] = {}
                for p, nxt, r, terminated in outcomes:
                    if p <= 0.0:
                        continue
                    key = Terminated(int(nxt)) if terminated else int(nxt)
                    mass[key] = mass.get(key, 0.0) + float(p)
                    weighted[key] = weighted.get(key, 0.0) + float(p) * float(r)
                self._transitions[(int(s), int(a))] = [(m, k) for k, m in mass.items()]
                for k, m in mass.items():
                    self._rewards[(int(s), int(a), k)] = weighted[k] / m

    @property
    def states(self) -> list[int]:
        return list(self._actions)

    def actions(self, state: Hashable) -> Sequence[int]:
        return () if isinstance(state, Terminated) else self._actions[state]

    def transitions(self, state: Hashable, action: int) -> list[tuple[float, Hashable]]:
        return self._transitions[(state, action)]

    def reward(self, state: Hashable, action: int, next_state: Hashable) -> float:
        return self._rewards[(state, action, next_state)]


class GymTask:
    """The environment's own rewards; an episode ends in :class:`Terminated` states.

    ``goal(s)`` decides which terminal outcomes count as success (default:
    every one, as in Taxi where only a delivery terminates).
    """

    def __init__(self, domain: GymDomain, goal: Callable[[Terminated], bool] | None = None):
        self.domain = domain
        self._goal = goal

    def reward(self, state: Hashable, action: int, next_state: Hashable) -> float:
        return self.domain.reward(state, action, next_state)

    def is_terminal(self, state: Hashable) -> bool:
        return isinstance(state, Terminated)

    def is_goal(self, state: Hashable) -> bool:
        return isinstance(state, Terminated) and (self._goal is None or self._goal(state))

    def value_bounds(self, gamma: float) -> tuple[float, float]:
        rewards = list(self.domain._rewards.values()) or [0.0]
        horizon = 1.0 / (1.0 - gamma) if gamma < 1.0 else 1e4
        lo, hi = min(rewards), max(rewards)
        return min(lo, 0.0) * horizon, max(hi, 0.0) * horizon

    def __str__(self) -> str:
        return f"the episode of {self.domain.env}"
