"""The parser's ceiling: commands of the shipped corpus whose pairs some goal of the ontology validates."""

from __future__ import annotations

from groundplan.datasets import ICRA2018_CORPUS
from groundplan.grounding.parser.ceiling import expressible
from groundplan.grounding.parser.corpus import Example, load_corpus

EXAMPLES = load_corpus(ICRA2018_CORPUS)


def first(text: str) -> Example:
    return next(e for e in EXAMPLES if e.text == text)


def test_a_consistent_command_is_expressible():
    assert expressible(first("Move next to the red chair"))
    assert expressible(first("Go to the smallest room"))


def test_pairs_where_nothing_changes_are_not():
    ex = first("Move to the blue room")
    still = Example(ex.text, ex.words, [(a, a) for a, _ in ex.states], [(a, a) for a, _ in ex.models], ex.pair_key)
    assert not expressible(still)


def test_pairs_of_two_different_tasks_are_not():
    room, green = first("Move to the blue room"), first("Move to the green room")
    mixed = Example("mixed", (), room.states[:2] + green.states[:1], room.models[:2] + green.models[:1], "x")
    assert expressible(room.with_pairs(2)) and expressible(green.with_pairs(1))
    assert not expressible(mixed)


def test_the_ceiling_of_the_shipped_corpus_is_below_all_of_it():
    reachable = sum(expressible(e) for e in EXAMPLES)
    assert 300 < reachable < len(EXAMPLES)
