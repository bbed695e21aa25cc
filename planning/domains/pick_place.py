"""Baxter pick-and-place with blocks a human keeps placing (dissertation 5.3.2).

A table, a bin and a side table. At random times (probability
``place_probability`` per step, while no placed block waits unseen) a human
puts a block of one of four colours on the table; ``scan`` reveals it into
the robot's workspace, ``bin`` picks it and places it in the bin, ``aside``
places it on the side table (a careful place that succeeds with probability
``aside_success``), and ``wait`` does nothing. The number of blocks is
unbounded; the symbolic state keeps only what the propositions need.

Propositions: ``S`` (scanned: no placed block is unseen), ``A`` (every
revealed block is in the bin), ``N_<colour>`` (every revealed block not of
that colour is in the bin; none of that colour is), and ``binned_<colour>``
(a block of that colour was just put in the bin).

The crowd-sourced corpus of Gopalan et al. (RSS 2018) writes these tasks
with single letters, "all blocks" as ``G & U S ! A F A`` and "all but red"
as ``G & U S ! R F R``: :data:`CORPUS_LETTERS` maps its letters onto the
propositions here (a colour letter ``R`` is ``N_red``). Read over finite
traces (LTLf, the exact planner's semantics) both are unsatisfiable: at the
last step ``S U ! A`` needs ``! A`` and ``F A`` needs ``A``; the exact
planner reports them so, and plans this domain's own formulas above.

The "all but red" experiment run on this domain is :mod:`.pick_place_experiment`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable, Sequence

from ..mdp import Domain
from ..ltl.formula import Atom, Binary, Formula, Unary
from ..ltl.labelled import LabelledScenario

NAME = "pick-place"
COLOURS = ("red", "green", "blue", "yellow")
SCAN, BIN, ASIDE, WAIT = "scan", "bin", "aside", "wait"
ACTIONS = (SCAN, BIN, ASIDE, WAIT)

ALL_BUT_RED = "& G F & S N_red G ! binned_red"
CORPUS_LETTERS = {"S": "S", "A": "A", "R": "N_red", "G": "N_green", "B": "N_blue", "Y": "N_yellow"}
"""The RSS 2018 pick-and-place corpus's proposition letters -> this domain's propositions."""
CORPUS_ALL, CORPUS_ALL_BUT_RED = "G & U S ! A F A", "G & U S ! R F R"
EXAMPLE_FORMULAS = (
    ("all blocks", "G F & S A"),
    ("all but red", ALL_BUT_RED),
    ("scan until", "G & U S ! A F A"),
)


@dataclass(frozen=True, order=True)
class PickPlaceState:
    """``pending``: a placed block not yet seen; ``workspace``: the revealed block awaiting a place;
    ``aside``: colours on the side table; ``just_binned``: the colour binned by the last action."""

    pending: bool = False
    workspace: str | None = None
    aside: frozenset[str] = frozenset()
    just_binned: str | None = None


class PickPlaceDomain(Domain):
    """The stochastic dynamics: the robot's action, then possibly a new block from the human."""

    def __init__(self, place_probability: float = 0.3, aside_success: float = 0.3):
        for name, p in (("place_probability", place_probability), ("aside_success", aside_success)):
            if not 0.0 < p <= 1.0:
                raise ValueError(f"{name} must be in (0, 1], got {p}")
        self.place_probability = place_probability
        self.aside_success = aside_success

    def actions(self, state: PickPlaceState) -> Sequence[str]:
        return ACTIONS

    def _act(self, state: PickPlaceState, action: str) -> list[tuple[float, PickPlaceState]]:
        settled = replace(state, just_binned=None)
        if action == SCAN and state.pending and state.workspace is None:
            return [(1.0 / len(COLOURS), replace(settled, pending=False, workspace=c)) for c in COLOURS]
        if action == BIN and state.workspace is not None:
            return [(1.0, replace(settled, workspace=None, just_binned=state.workspace))]
        if action == ASIDE and state.workspace is not None:
            placed = replace(settled, workspace=None, aside=state.aside | {state.workspace})
            if self.aside_success == 1.0:
                return [(1.0, placed)]
            return [(self.aside_success, placed), (1.0 - self.aside_success, settled)]
        return [(1.0, settled)]

    def transitions(self, state: PickPlaceState, action: str) -> list[tuple[float, PickPlaceState]]:
        outcomes: dict[PickPlaceState, float] = {}
        for p, nxt in self._act(state, action):
            if nxt.pending:
                outcomes[nxt] = outcomes.get(nxt, 0.0) + p
                continue
            placed = replace(nxt, pending=True)
            outcomes[placed] = outcomes.get(placed, 0.0) + p * self.place_probability
            outcomes[nxt] = outcomes.get(nxt, 0.0) + p * (1.0 - self.place_probability)
        return [(p, s) for s, p in outcomes.items()]


def revealed_block(before: PickPlaceState, after: PickPlaceState) -> str | None:
    """The colour a step revealed, if it revealed one."""
    return after.workspace if before.workspace is None and after.workspace is not None else None


def propositions() -> dict[str, Callable[[PickPlaceState], bool]]:
    """The propositions of the module docstring, by name, as tests of a state."""
    tests: dict[str, Callable[[PickPlaceState], bool]] = {
        "S": lambda s: not s.pending,
        "A": lambda s: s.workspace is None and not s.aside,
    }
    for colour in COLOURS:
        tests[f"N_{colour}"] = lambda s, c=colour: s.workspace in (None, c) and s.aside <= {c}
        tests[f"binned_{colour}"] = lambda s, c=colour: s.just_binned == c
    return tests


def from_corpus_letters(formula: Formula) -> Formula:
    """``formula`` with the corpus's letters (:data:`CORPUS_LETTERS`) renamed to this domain's propositions;
    raises ``ValueError`` naming a letter the domain has no proposition for."""
    if isinstance(formula, Atom):
        if formula.name in propositions():
            return formula
        if formula.name not in CORPUS_LETTERS:
            raise ValueError(f"proposition {formula.name!r} means nothing in the pick-and-place domain "
                             f"(letters: {', '.join(CORPUS_LETTERS)}; propositions: {', '.join(propositions())})")
        return Atom(CORPUS_LETTERS[formula.name])
    if isinstance(formula, Unary):
        return Unary(formula.op, from_corpus_letters(formula.operand))
    if isinstance(formula, Binary):
        return Binary(formula.op, from_corpus_letters(formula.left), from_corpus_letters(formula.right))
    return formula


def describe(state: PickPlaceState) -> str:
    """One line for a state: the unseen block, the workspace, the side table, the last binned colour."""
    parts = ["a placed block unseen" if state.pending else "no unseen block",
             f"workspace: {state.workspace or 'empty'}",
             f"side table: {', '.join(sorted(state.aside)) or 'empty'}"]
    if state.just_binned:
        parts.append(f"just binned {state.just_binned}")
    return "; ".join(parts)


def labelled_scenario(place_probability: float = 0.3, aside_success: float = 0.3) -> LabelledScenario:
    """The ``pick-place`` scenario temporal formulas are planned in (``plan --domain pick-place --ltl ...``)."""
    return LabelledScenario(
        name=NAME, description="Baxter pick-and-place: blocks appear at random; scan, bin or set aside "
                               "(dissertation 5.3.2).",
        domain=PickPlaceDomain(place_probability, aside_success), initial_state=PickPlaceState(),
        propositions=propositions(), describe_state=describe, idle_action=WAIT, max_steps=100,
        examples=EXAMPLE_FORMULAS)


@dataclass(frozen=True)
class TabletopState:
    """The pick-and-place domain state and the block the workspace colour is of."""

    symbolic: PickPlaceState
    workspace_block: str | None = None

    def __deepcopy__(self, memo) -> "TabletopState":
        return self
