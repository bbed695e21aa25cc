"""Crowd-language rates: measured on the real RSS 2017 commands, held by the generator's defaults and output."""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.ltl_corpus_gen import CLEANUP_COLOUR_OF, RSS2017_RATES, generate_rss2017, write_corpus
from groundplan.grounding.ltl_corpus_gen.crowd_rates import edit_kind, measure_rates, minilm_dictionary
from groundplan.grounding.ltl_corpus_gen.noise import corrupt
from groundplan.grounding.ltl_corpus_gen.phrasing import Phrasing
from groundplan.grounding.ltl_corpus_gen.rss2017_patterns import FORMULA_PRIOR
from groundplan.grounding.ltl_corpus_gen.rss2017_routes import ROOM_COLOUR, START, legs_of, route_for, run
from groundplan.grounding.ltl_spans import render, tokens_of

REAL = Path(__file__).resolve().parents[2] / "datasets" / "cleanup-rss2017-ltl"


@pytest.fixture(scope="module")
def dictionary():
    return minilm_dictionary()


def test_the_generator_defaults_are_what_the_rates_command_measures_on_the_real_commands(dictionary):
    commands = (REAL / "rss2017.en").read_text().splitlines()
    formulas = (REAL / "rss2017.ml").read_text().splitlines()
    assert measure_rates(commands, formulas, CLEANUP_COLOUR_OF, dictionary) == RSS2017_RATES


def test_each_slip_is_named_by_the_edit_that_makes_it():
    assert [edit_kind(w, k) for w, k in (("cahir", "chair"), ("roo", "room"), ("lleft", "left"),
                                         ("rioght", "right"), ("greeb", "green"), ("grene", "blue"))] == [
        "swap", "drop", "double", "insert", "substitute", None]


def test_the_generated_rss2017_commands_show_the_measured_rates(dictionary):
    pairs = generate_rss2017(1000, seed=4)
    rates = measure_rates([p.command for p in pairs], [p.formula for p in pairs], CLEANUP_COLOUR_OF, dictionary)
    words = {c: dict(w) for c, w in rates.colour_words}
    for colour, measured in RSS2017_RATES.colour_words:
        for word, share in measured:
            assert abs(words[colour].get(word, 0.0) - share) < 0.05, (colour, word)
    assert abs(rates.route_only - RSS2017_RATES.route_only) < 0.08
    assert abs(rates.room_without_article - RSS2017_RATES.room_without_article) < 0.05
    assert abs(rates.screen_directions - RSS2017_RATES.screen_directions) < 0.08
    assert 0.4 * RSS2017_RATES.out_of_dictionary < rates.out_of_dictionary < 2.5 * RSS2017_RATES.out_of_dictionary
    assert rates.polite < 0.06 and rates.multi_sentence < 0.06
    shares = Counter(p.formula for p in pairs)
    assert shares["F R"] > shares["F C"] > shares["F B"] and shares["F & chair_in_blue F C"] > 150


def test_corrupting_at_a_high_rate_misspells_that_share_of_words_and_keeps_spans_on_them():
    rates = replace(RSS2017_RATES, out_of_dictionary=0.2, typo_kinds=(("swap", 1.0),), missing_preposition=0.0)
    rng = np.random.default_rng(0)
    text = "\x01room\x04red\x02the pink room\x03 is where the chair should go and stay there"
    changed = total = 0
    for _ in range(300):
        words, referents = tokens_of(text)
        corrupted = corrupt(rng, words, rates)
        command, (span,) = render(corrupted, referents)
        assert len(corrupted) == len(words) and span.text(command).count(" ") == 2
        eligible = [a for a in words if len(a.text) >= 3]
        changed += sum(a.text != b.text for a, b in zip(words, corrupted) if len(a.text) >= 3)
        total += len(eligible)
    assert 0.15 < changed / total < 0.25


@pytest.mark.parametrize("chair, robot", [(c, r) for c, r, _ in FORMULA_PRIOR])
def test_a_simulated_route_makes_its_goal_true_on_the_rss2017_map(chair, robot):
    for seed in range(15):
        say = Phrasing(np.random.default_rng(seed), RSS2017_RATES)
        moves = route_for(say, chair, robot)
        states = run(START, moves)
        agent, chair_cell = states[-1]
        assert ROOM_COLOUR.get(chair_cell) == (chair or "red")
        if robot is not None:
            assert ROOM_COLOUR.get(agent) == robot
        if chair is None:
            assert all(s[1] == START[1] for s in states), "a robot-only route never pushes the chair"
        legs = legs_of(moves, states)
        assert sum(leg.count for leg in legs) == len(moves) and all(a.move != b.move for a, b in zip(legs, legs[1:]))


def test_rates_command_prints_and_writes_the_rates_and_names_a_bad_corpus(tmp_path):
    write_corpus([("go to the pink room please", "F R"), ("push the chair to the purple room", "F chair_in_blue"),
                  ("go to the pink room", "F R"), ("go to the pink room now", "F R"), ("go down three", "F R")],
                 tmp_path / "c", "x")
    runner = CliRunner()
    result = runner.invoke(app, ["ltl-corpus", "--rates", str(tmp_path / "c"), "--json", str(tmp_path / "r.json")],
                           env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "words for the red room" in result.output and "pink" in result.output
    rates = json.loads((tmp_path / "r.json").read_text())["rates"]
    assert rates["commands"] == 5 and rates["route_only"] == 0.2 and rates["polite"] == 0.4
    assert rates["colour_words"] == [["red", [["pink", 1.0]]]]
    result = runner.invoke(app, ["ltl-corpus", "--rates", str(tmp_path / "nothing")])
    assert result.exit_code == 2 and "nothing" in result.output
