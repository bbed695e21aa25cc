"""Synthetic command-formula corpora for LTL grounding, and colour-substitution expansion.

Stand-ins for the crowd-sourced corpora of Gopalan et al. (RSS 2018,
dissertation ch. 5), built to transfer to real crowd language as Pan et al.
(ICRA 2023) train translators on generated commands: per domain, weighted
patterns of paraphrase templates (:mod:`.cleanup_4room_patterns`,
:mod:`.pick_place_patterns`, and for the world of the real RSS 2017
commands :mod:`.rss2017_patterns` with its simulated routes), said with the
crowd's words (:mod:`.phrasing`: colour synonyms, object nouns, politeness,
restated goals) and slips (:mod:`.noise`: typos, dropped words) at the rates
:mod:`.crowd_rates` measures on real commands (:data:`.measured.RSS2017_RATES`,
the defaults). Every command records the spans of its referring
expressions (:mod:`..ltl_spans`).

- ``cleanup-4room``: four rooms and a chair (:mod:`...planning.domains.cleanup_4room`):
  goals, sequences, via, avoidance, until, patrol, the chair to a room.
- ``cleanup-rss2017``: the three rooms and chair of the RSS 2017 world, its
  goals (robot in a room, chair in a room, both) at the derived corpus's shares.
- ``pick-place`` (dissertation 5.3.2, :mod:`...planning.domains.pick_place`):
  patrol-and-bin, all-but-colour, never-bin-colour, scanning.

:func:`expand_colours` is the published augmentation for any corpus.
"""

from __future__ import annotations

from typing import Callable, Mapping

from ...planning.domains import cleanup_4room, pick_place
from ..ltl_spans import Span
from .cleanup_4room_patterns import CLEANUP_PATTERNS
from .colour_expansion import expand_colours
from .corpus_files import write_corpus
from .crowd_rates import CrowdRates
from .generation import CommandPair, generate
from .measured import RSS2017_RATES
from .pick_place_patterns import PICK_PLACE_PATTERNS
from .propositions import (CLEANUP_CHAIR_PROPOSITIONS, CLEANUP_COLOUR_OF, CLEANUP_ROOM_PROPOSITIONS,
                           PICK_PLACE_ALL_BINNED, PICK_PLACE_ALL_BUT, PICK_PLACE_BINNED, PICK_PLACE_SCANNED)
from .rss2017_patterns import RSS2017_PATTERNS

RSS2017_NAME = "cleanup-rss2017"
RSS2017_COLOURS = ("red", "green", "blue")
_CLEANUP_PROPS = {**CLEANUP_ROOM_PROPOSITIONS, "chair": CLEANUP_CHAIR_PROPOSITIONS}
_PICK_PLACE_PROPS = {"scanned": PICK_PLACE_SCANNED, "all": PICK_PLACE_ALL_BINNED, "all_but": PICK_PLACE_ALL_BUT,
                     "binned": PICK_PLACE_BINNED}


def generate_cleanup(count: int = 3000, seed: int = 0, rates: CrowdRates = RSS2017_RATES) -> list[CommandPair]:
    """``count`` Cleanup World commands over the four-room domain's propositions."""
    return generate(CLEANUP_PATTERNS, tuple(CLEANUP_ROOM_PROPOSITIONS), _CLEANUP_PROPS, count, seed, rates)


def generate_rss2017(count: int = 3000, seed: int = 0, rates: CrowdRates = RSS2017_RATES) -> list[CommandPair]:
    """``count`` commands in the RSS 2017 world, over the Cleanup propositions of its rooms and chair."""
    return generate(RSS2017_PATTERNS, RSS2017_COLOURS, _CLEANUP_PROPS, count, seed, rates,
                    object_colours=("yellow", "red"))


def generate_pick_place(count: int = 1000, seed: int = 0, rates: CrowdRates = RSS2017_RATES) -> list[CommandPair]:
    """``count`` pick-and-place commands over the domain's propositions."""
    return generate(PICK_PLACE_PATTERNS, tuple(PICK_PLACE_ALL_BUT), _PICK_PLACE_PROPS, count, seed, rates)


GENERATORS: Mapping[str, Callable[..., list[CommandPair]]] = {
    cleanup_4room.NAME: generate_cleanup,
    RSS2017_NAME: generate_rss2017,
    pick_place.NAME: generate_pick_place,
}
SCENARIO_OF: Mapping[str, str] = {cleanup_4room.NAME: cleanup_4room.NAME, RSS2017_NAME: cleanup_4room.NAME,
                                  pick_place.NAME: pick_place.NAME}
"""Generator -> the labelled scenario its formulas are planned in (its propositions)."""
# Per generator: colour word -> the propositions naming that colour, for :func:`expand_colours`.
COLOUR_PROPOSITIONS: Mapping[str, Mapping[str, tuple[str, ...]]] = {
    cleanup_4room.NAME: {c: (p, CLEANUP_CHAIR_PROPOSITIONS[c]) for c, p in CLEANUP_ROOM_PROPOSITIONS.items()},
    RSS2017_NAME: {c: (CLEANUP_ROOM_PROPOSITIONS[c], CLEANUP_CHAIR_PROPOSITIONS[c]) for c in RSS2017_COLOURS},
    pick_place.NAME: {c: (PICK_PLACE_ALL_BUT[c], PICK_PLACE_BINNED[c]) for c in PICK_PLACE_ALL_BUT},
}

__all__ = ["CLEANUP_CHAIR_PROPOSITIONS", "CLEANUP_COLOUR_OF", "CLEANUP_PATTERNS", "CLEANUP_ROOM_PROPOSITIONS",
           "COLOUR_PROPOSITIONS", "CommandPair", "CrowdRates", "GENERATORS", "PICK_PLACE_ALL_BINNED",
           "PICK_PLACE_ALL_BUT", "PICK_PLACE_BINNED", "PICK_PLACE_PATTERNS", "PICK_PLACE_SCANNED", "RSS2017_NAME",
           "RSS2017_PATTERNS", "RSS2017_RATES", "SCENARIO_OF", "Span", "expand_colours", "generate_cleanup",
           "generate_pick_place", "generate_rss2017", "write_corpus"]
