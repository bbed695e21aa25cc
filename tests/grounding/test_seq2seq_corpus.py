"""The synthetic LTL corpora and the colour-substitution expansion (Gopalan et al. RSS 2018)."""

from __future__ import annotations

import pytest

from groundplan.grounding.corpus import CorpusError
from dataclasses import replace

from groundplan.grounding.ltl_corpus_gen import (CLEANUP_PATTERNS, COLOUR_PROPOSITIONS, GENERATORS,
                                                 PICK_PLACE_PATTERNS, RSS2017_NAME, RSS2017_PATTERNS, RSS2017_RATES,
                                                 SCENARIO_OF, expand_colours, generate_cleanup, generate_pick_place,
                                                 write_corpus)
from groundplan.grounding.seq2seq.evaluation import load_ltl_corpus
from groundplan.grounding.seq2seq.vocabulary import tokenize_command
from groundplan.planning.ltl.formula import atoms, parse_prefix
from groundplan.planning.domains.labelled_scenarios import labelled_scenario


@pytest.mark.parametrize("name", list(GENERATORS))
def test_generated_formulas_parse_over_the_domain_propositions(name):
    pairs = GENERATORS[name](600, seed=3)
    propositions = set(labelled_scenario(SCENARIO_OF[name]).propositions)
    patterns = {p for p, *_ in {"cleanup-4room": CLEANUP_PATTERNS, RSS2017_NAME: RSS2017_PATTERNS}.get(
        name, PICK_PLACE_PATTERNS)}
    assert {p.pattern for p in pairs} == patterns
    for pair in pairs:
        assert atoms(parse_prefix(pair.formula, propositions))
        assert pair.command and "\n" not in pair.command
    assert len({p.command for p in pairs}) > 0.9 * len(pairs), "commands should be varied"


def test_generation_is_seeded():
    assert generate_cleanup(50, seed=1) == generate_cleanup(50, seed=1)
    assert generate_cleanup(50, seed=1) != generate_cleanup(50, seed=2)
    assert generate_pick_place(20, seed=0) == generate_pick_place(20, seed=0)


def test_colour_words_and_their_propositions_agree_in_every_cleanup_command():
    colours = COLOUR_PROPOSITIONS["cleanup-4room"]
    words = {w: c for c, ws in RSS2017_RATES.colour_words for w, _ in ws} | {c: c for c in colours}
    for pair in generate_cleanup(300, seed=0, rates=replace(RSS2017_RATES, out_of_dictionary=0.0)):
        mentioned = {words[w] for w in tokenize_command(pair.command) if w in words}
        named = {c for c, props in colours.items() if set(props) & atoms(parse_prefix(pair.formula))}
        assert mentioned == named, pair


def test_colour_expansion_swaps_words_and_propositions_together():
    pairs = [("go to the blue room but avoid the red room", "& F B G ! R"), ("scan the table", "G F S")]
    expanded = expand_colours(pairs, {"red": ("R",), "green": ("C",), "blue": ("B",), "yellow": ("Y",)})
    assert expanded[0] == pairs[0]
    assert ("go to the yellow room but avoid the green room", "& F Y G ! C") in expanded
    assert len(expanded) == 4 * 3 + 1  # ordered colour pairs, and the colourless command once
    assert len(set(expanded)) == len(expanded)
    chair = expand_colours([("take the chair to the blue room", "F chair_in_blue")],
                           COLOUR_PROPOSITIONS["cleanup-4room"])
    assert ("take the chair to the red room", "F chair_in_red") in chair
    limited = expand_colours(pairs, {"red": ("R",), "blue": ("B",), "green": ("C",)}, per_pair=2, seed=0)
    assert limited[0] == pairs[0] and len(limited) == 3
    with pytest.raises(ValueError, match="share a proposition"):
        expand_colours(pairs, {"red": ("R",), "blue": ("R",)})


def test_written_corpus_loads_and_bad_formulas_are_named_by_file_and_line(tmp_path):
    pairs = [(p.command, p.formula) for p in generate_pick_place(30, seed=0)]
    write_corpus(pairs, tmp_path / "ok", "pp")
    examples = load_ltl_corpus(tmp_path / "ok")
    assert [(e.text, e.label) for e in examples] == [(" ".join(c.split()), f) for c, f in pairs]
    write_corpus([("go to red", "F R"), ("go", "F & R")], tmp_path / "bad", "x")
    with pytest.raises(CorpusError, match=r"x\.ml:2: 'F & R' is not a prefix LTL formula"):
        load_ltl_corpus(tmp_path / "bad")
