"""The "all but red" experiment of dissertation 5.3.2 on the pick-and-place domain.

A standing instruction, "scan for blocks and bin every one but the red
ones" (:data:`~.pick_place.ALL_BUT_RED`), runs while the human keeps placing
blocks; :func:`all_but_red_experiment` counts what each temporal semantics
bins. The domain itself is :mod:`.pick_place`; the standing-task planner is
:mod:`groundplan.planning.ltl.standing`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..ltl.standing import run_standing, solve_standing
from .pick_place import ALL_BUT_RED, COLOURS, WAIT, PickPlaceState, labelled_scenario, revealed_block


@dataclass
class BinningRecord:
    """What a standing pick-and-place instruction did: blocks revealed and binned, by colour."""

    semantics: str
    revealed: dict[str, int]
    binned: dict[str, int]
    first_red_binned: int | None  # how many blocks had been revealed when the first red one was binned
    steps: int
    planning_s: float

    @property
    def non_red_binned_all(self) -> bool:
        return all(self.binned[c] == self.revealed[c] for c in COLOURS if c != "red")


def all_but_red_experiment(semantics: str, blocks: int = 100, seed: int = 0, mu: float = 0.99,
                           gamma: float = 0.99, max_steps: int = 20_000) -> BinningRecord:
    """Run "scan for blocks and bin every one but the red ones" until ``blocks`` blocks are revealed.

    Under GLTL the never-red operator expires with probability ``1 - mu``
    per step, after which binning a red block is the quicker way to clear
    the workspace; the exact LTLf policy never does (dissertation 5.3.2).
    """
    scenario = labelled_scenario()
    standing = solve_standing(scenario, ALL_BUT_RED, semantics, mu=mu, gamma=gamma)
    revealed = dict.fromkeys(COLOURS, 0)
    binned = dict.fromkeys(COLOURS, 0)
    first_red: list[int] = []
    last_revealed: list[str] = []

    def on_step(before: PickPlaceState, action: str, after: PickPlaceState) -> bool:
        colour = revealed_block(before, after)
        if colour is not None:
            revealed[colour] += 1
            last_revealed.append(colour)
        if after.just_binned is not None:
            binned[after.just_binned] += 1
            if after.just_binned == "red" and not first_red:
                first_red.append(sum(revealed.values()))
        done = sum(revealed.values()) >= blocks
        return done and after.workspace is None or (done and action == WAIT)

    steps = run_standing(standing, np.random.default_rng(seed), max_steps, on_step)
    label = semantics if semantics == "exact" else f"gltl(mu={mu:g})"
    return BinningRecord(label, revealed, binned, first_red[0] if first_red else None, steps, standing.planning_s)
