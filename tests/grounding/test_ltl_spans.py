"""The referring-expression spans the LTL generator records (for a Lang2LTL-style lifting tagger)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.ltl_corpus_gen import GENERATORS, RSS2017_NAME
from groundplan.grounding.ltl_spans import Token, render, spans_overlap, tokens_of, mark
from groundplan.planning.domains import cleanup_4room, pick_place

# Colour words a crowd uses, written here independently of the generator's pools: a span of value v must
# hold a word within one letter edit of one of v's words, and of no other colour's.
COLOUR_WORDS = {
    "red": {"red", "pink", "crimson", "maroon", "scarlet", "rose", "magenta", "orange"},
    "green": {"green", "lime", "olive", "emerald", "mint"},
    "blue": {"blue", "purple", "navy", "violet", "azure", "aqua", "cyan", "indigo", "teal", "lilac", "lavender"},
    "yellow": {"yellow", "gold", "golden", "amber", "mustard"},
}
OBJECT_WORDS = {"chair", "seat", "object", "block", "box", "thing", "item", "stool", "armchair", "furniture", "toy",
                "backpack", "bag", "dog", "puppy", "duck", "doll"}


def _one_edit(a: str, b: str) -> bool:
    """Whether ``a`` equals ``b`` up to one insertion, deletion, substitution or swap of adjacent letters."""
    if a == b:
        return True
    if abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        return len(diff) == 1 or (len(diff) == 2 and diff[1] == diff[0] + 1
                                  and a[diff[0]] == b[diff[1]] and a[diff[1]] == b[diff[0]])
    short, long_ = sorted((a, b), key=len)
    return any(long_[:i] + long_[i + 1:] == short for i in range(len(long_)))


def _names(text: str, words: set[str]) -> bool:
    """A word of ``text`` is one of ``words``, up to one slip or joined to its neighbour ("redroom")."""
    return any((_one_edit(w, v) and (len(v) > 3 or w == v)) or w.startswith(v) or w.endswith(v)
               for w in (w.strip(",.").lower() for w in text.split()) for v in words)


@pytest.mark.parametrize("domain", [cleanup_4room.NAME, RSS2017_NAME, pick_place.NAME])
def test_every_span_is_a_referring_expression_of_its_value_and_spans_do_not_overlap(domain):
    pairs = GENERATORS[domain](300, seed=11)
    kinds = {"colour"} if domain == pick_place.NAME else {"room", "object"}
    seen = set()
    for pair in pairs:
        assert not spans_overlap(pair.spans), pair
        for span in pair.spans:
            text = span.text(pair.command)
            seen.add(span.kind)
            assert span.kind in kinds, pair
            assert 0 <= span.start < span.end <= len(pair.command), pair
            assert text == text.strip() and (span.start == 0 or pair.command[span.start - 1] == " "), pair
            assert span.end == len(pair.command) or not pair.command[span.end].isalnum(), pair
            if span.kind == "object":
                assert span.value == "chair" and _names(text, OBJECT_WORDS), (text, pair)
            else:
                assert _names(text, COLOUR_WORDS[span.value]), (text, pair)
                others = set().union(*(w for c, w in COLOUR_WORDS.items() if c != span.value))
                assert not any(w.strip(",.").lower() in others for w in text.split()), (text, pair)
    assert seen == kinds


def test_cleanup_spans_name_exactly_the_colours_of_the_formula():
    props = {c: (p, f"chair_in_{c}") for _, c, p in cleanup_4room.ROOMS}
    for pair in GENERATORS[cleanup_4room.NAME](300, seed=5):
        named = {c for c, ps in props.items() if set(ps) & set(pair.formula.split())}
        assert {s.value for s in pair.spans if s.kind == "room"} == named, pair
        assert any(s.kind == "object" for s in pair.spans) == ("chair_in_" in pair.formula), pair


def test_a_corrupted_or_shortened_span_still_covers_its_words():
    words, referents = tokens_of(f"ok robot, go to {mark('room', 'red', 'the pink room')}, then stop")
    assert [w.text for w in words] == ["ok", "robot", ",", "go", "to", "the", "pink", "room", ",", "then", "stop"]
    words[6] = Token("pnik", words[6].referent)
    del words[5]
    command, spans = render(words, referents)
    assert command == "ok robot, go to pnik room, then stop"
    assert [(s.kind, s.value, s.text(command)) for s in spans] == [("room", "red", "pnik room")]


def test_ltl_corpus_writes_one_spans_line_per_command(tmp_path):
    out = tmp_path / "c"
    result = CliRunner().invoke(app, ["ltl-corpus", "--domain", "pick-place", "--size", "40", "--out", str(out),
                                      "--name", "pp"])
    assert result.exit_code == 0, result.output
    commands = (out / "pp.en").read_text().splitlines()
    rows = [json.loads(line) for line in (out / "pp.spans.jsonl").read_text().splitlines()]
    assert [r["command"] for r in rows] == commands
    spans = [s for r in rows for s in r["spans"]]
    assert spans and all(r["command"][s["start"]:s["end"]] == s["text"] for r in rows for s in r["spans"])
