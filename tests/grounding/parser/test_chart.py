"""CCG categories and the CKY chart on the seed lexicon."""

from __future__ import annotations

import pytest

from groundplan.grounding.parser.categories import (category_text, forward_apply, forward_compose, parse_category,
                                                    semantic_type)
from groundplan.grounding.parser.chart import parse, tokenize
from groundplan.grounding.parser.lexicon import SEED, TEMPLATES, Lexicon, candidate_lexemes, check_templates
from groundplan.grounding.parser.model import ParserModel, ParserSettings
from groundplan.planning.logical_form import LogicError, parse_term, to_text


def test_categories_read_back_and_have_their_types():
    cat = parse_category("((N\\N)/NP)")
    assert category_text(cat) == "(N\\N)/NP"
    assert semantic_type(cat) == ("e", (("e", "t"), ("e", "t")))
    with pytest.raises(LogicError):
        parse_category("S/(NP")


def test_every_template_is_well_typed():
    check_templates()
    assert len({t.name for t in TEMPLATES}) == len(TEMPLATES)


def test_application_and_composition():
    verb, prep = parse_category("S/PP"), parse_category("PP/NP")
    v = parse_term("(lambda $0 <e,t> ($0 agent))")
    p = parse_term("(lambda $0 e (lambda $1 e (near $1 $0)))")
    cat, sem = forward_compose(verb, v, prep, p)
    assert category_text(cat) == "S/NP"
    assert to_text(forward_apply(cat, sem, "NP", parse_term("block0"))[1]) == "(near agent block0)"
    assert forward_apply(verb, v, "NP", parse_term("block0")) is None


def test_the_seed_lexicon_parses_a_command_with_the_right_form_among_its_parses():
    model = ParserModel.initial(ParserSettings())
    result = model.parse("Go to the red chair!")
    forms = [to_text(p.semantics) for p in result.parses]
    assert "(near agent (the (lambda $0 e (and (chair $0) (red $0)))))" in forms
    assert "(in agent (the (lambda $0 e (and (chair $0) (red $0)))))" in forms
    assert all(a.score >= b.score for a, b in zip(result.parses, result.parses[1:]))


def test_an_unknown_word_is_skipped_at_a_cost():
    model = ParserModel.initial(ParserSettings())
    plain, padded = model.parse("go to the blue room"), model.parse("please go to the blue room")
    assert to_text(plain.parses[0].semantics) == to_text(padded.parses[0].semantics)
    assert padded.parses[0].score < plain.parses[0].score


def test_no_parse_gives_the_closest_partial_parses():
    words = tokenize("next to wibble")
    result = parse(words, Lexicon(SEED).spans(words), {}, beam=10)
    assert not result.parses
    assert result.partial and all(span == (0, 3) for span, _ in result.partial)  # "wibble" skipped at the end
    assert "(lambda" in to_text(result.partial[0][1].semantics) and result.partial[0][1].category != "S"


def test_a_verbless_command_is_a_goal_of_being_in_or_near_its_noun_phrase():
    words = tokenize("robot into the red room")
    result = parse(words, Lexicon(SEED).spans(words), ParserModel.initial(ParserSettings()).weights, beam=10)
    forms = {to_text(p.semantics) for p in result.parses}
    assert "(in agent (the (lambda $0 e (and (room $0) (red $0)))))" in forms
    shifted = [p for p in result.parses if p.features()["shift|PP->S"]]
    assert shifted and all(p.semantics[1][1] == ("c", "in") for p in shifted)


def test_genlex_candidates_cover_every_ngram_and_constant():
    spans = candidate_lexemes(("go", "left", "now"), max_ngram=2)
    assert set(spans) == {(0, 1), (1, 2), (2, 3), (0, 2), (1, 3)}
    assert any(lx.constants == ("left_of",) for lx in spans[(1, 2)])
