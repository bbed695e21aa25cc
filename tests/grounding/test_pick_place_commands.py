"""The hand-written pick-and-place commands: well-formed formulas over the domain's propositions, enough of
them and enough long ones, and hand-annotated spans that lie in their commands."""

import json
from pathlib import Path

import pytest

import groundplan
from groundplan.grounding.seq2seq.evaluation import load_ltl_corpus
from groundplan.grounding.vocabulary import tokenize
from groundplan.planning.domains import pick_place
from groundplan.planning.domains.labelled_scenarios import labelled_scenario
from groundplan.planning.ltl.formula import parse_prefix

FOLDER = Path(groundplan.__file__).resolve().parent / "datasets" / "pick-place-commands"
GROUPS = {"commands": (FOLDER / "commands", 60, 30), "events": (FOLDER / "events" / "binning-events", 24, 12)}


@pytest.mark.parametrize("group", list(GROUPS))
def test_every_formula_is_well_formed_over_the_domain_propositions(group):
    prefix, at_least, long_at_least = GROUPS[group]
    examples = load_ltl_corpus(prefix)
    propositions = set(labelled_scenario(pick_place.NAME).propositions)
    for example in examples:
        parse_prefix(example.label, propositions)  # raises FormulaError naming the token
    assert len(examples) >= at_least
    assert sum(len(tokenize(e.text)) >= 16 for e in examples) >= long_at_least
    assert len({e.text for e in examples}) == len(examples), "no command twice"


def test_the_main_set_keeps_to_the_domain_shapes_and_says_every_colour():
    formulas = [e.label for e in load_ltl_corpus(GROUPS["commands"][0])]
    shapes = set()
    for formula in formulas:
        shape = formula
        for colour in pick_place.COLOURS:
            shape = shape.replace(f"_{colour}", "_c")
        shapes.add(shape)
    assert shapes == {"& G F & S N_c G ! binned_c", "G F & S A", "G ! binned_c", "G F S", "G & U S ! A F A"}
    assert all(any(f"N_{c}" in f for f in formulas) for c in pick_place.COLOURS)


@pytest.mark.parametrize("group", list(GROUPS))
def test_annotated_spans_lie_in_their_commands_and_name_domain_colours(group):
    prefix, *_ = GROUPS[group]
    rows = [json.loads(line) for line in prefix.with_name(prefix.name + ".spans.jsonl").read_text().splitlines()]
    texts = [e.text for e in load_ltl_corpus(prefix)]
    assert [" ".join(r["command"].split()) for r in rows] == texts
    formulas = [e.label for e in load_ltl_corpus(prefix)]
    for row, formula in zip(rows, formulas):
        for span in row["spans"]:
            assert row["command"][span["start"]:span["end"]] == span["text"]
            assert span["kind"] == "colour" and span["value"] in pick_place.COLOURS
            assert span["value"] in formula, (row, formula)
