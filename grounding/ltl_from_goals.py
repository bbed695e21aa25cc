"""Real LTL language: the RSS 2017 commands whose goals have an LTL reading, paired with that formula.

The seq2seq translator of Gopalan et al. (RSS 2018, dissertation ch. 5) is
measured on a synthetic corpus we generate; its crowd-sourced corpora are
not shipped. The crowd-sourced Cleanup commands of Arumugam et al. (RSS
2017, dissertation 4.3) are real language, and most of their goals read as
LTL over the propositions of the synthetic Cleanup corpus
(:mod:`.ltl_corpus_gen`: ``R``, ``C``, ``B`` for the red, green and blue
rooms, ``chair_in_<colour>`` for the chair):

- the agent in a room: ``F C`` (eventually in the green room);
- the chair in a room: ``F chair_in_blue``;
- both: ``F & chair_in_blue F R`` (the chair brought to the blue room, and
  then the robot in the red one), the synthetic corpus's reading of "take
  the chair to the blue room then go to the red room". A goal-state
  conjunction ``F & chair_in_blue R`` would also hold after it as long as
  the chair is not moved again; we keep the synthetic corpus's convention so
  zero-shot transfer tests language, not notation.

Single steps (``goNorth``) and doorways (L1's ``door0``) have no room
proposition and are left out. :func:`derive_ltl_pairs` is the whole
derivation; ``datasets/cleanup-rss2017-ltl`` ships its output.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

from ..planning.task_spec import STEPS, parse_reward_function
from .ltl_corpus_gen import CLEANUP_CHAIR_PROPOSITIONS, CLEANUP_ROOM_PROPOSITIONS
from .prediction import LiftedExample

ROOM_PREFIX, CHAIR = "roomIs", "blockIsChair"


@dataclass(frozen=True)
class DerivedPair:
    """A corpus command, the formula its goal reads as, and the line it came from."""

    text: str
    formula: str
    where: str


def _room(token: str) -> str | None:
    """``roomIsGreen`` -> ``green`` when the synthetic corpus has that colour."""
    if not token.startswith(ROOM_PREFIX):
        return None
    colour = token[len(ROOM_PREFIX):].lower()
    return colour if colour in CLEANUP_ROOM_PROPOSITIONS else None


def formula_of(lifted: str) -> str | None:
    """The prefix formula of a lifted goal (``agentInRegion roomIsGreen`` -> ``F C``), or ``None`` when it has
    no LTL reading over rooms and the chair (a single step, a doorway, another object)."""
    agent, chair = None, None
    for atom in parse_reward_function(lifted, grounded=False).atoms:
        if atom.function in STEPS:
            return None
        if atom.function.startswith("agent") and len(atom.args) == 1 and agent is None:
            agent = _room(atom.args[0])
            if agent is None:
                return None
        elif atom.function.startswith("block") and atom.args[:1] == (CHAIR,) and len(atom.args) == 2 and chair is None:
            chair = _room(atom.args[1])
            if chair is None:
                return None
        else:
            return None
    if chair is None:
        return f"F {CLEANUP_ROOM_PROPOSITIONS[agent]}"
    if agent is None:
        return f"F {CLEANUP_CHAIR_PROPOSITIONS[chair]}"
    return f"F & {CLEANUP_CHAIR_PROPOSITIONS[chair]} F {CLEANUP_ROOM_PROPOSITIONS[agent]}"


def derive_ltl_pairs(examples: Iterable[LiftedExample]) -> list[DerivedPair]:
    """Every example (corpus order) whose lifted goal has an LTL reading, with its formula."""
    out = []
    for e in examples:
        formula = formula_of(e.lifted)
        if formula is not None:
            out.append(DerivedPair(e.text, formula, e.where))
    return out
