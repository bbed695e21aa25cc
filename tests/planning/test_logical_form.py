"""The typed lambda calculus of logical goals: beta reduction, capture, types, the s-expression form."""

from __future__ import annotations

import pytest

from groundplan.planning.logical_eval import signature
from groundplan.planning.logical_form import (LogicError, apply_reduce, beta_reduce, canonical, compose, parse_term,
                                              to_text, type_of)

ADJ = parse_term("(lambda $0 <e,t> (lambda $1 e (and ($0 $1) (red $1))))")
THE = parse_term("(lambda $0 <e,t> (the $0))")


def test_application_reduces_to_normal_form():
    phrase = apply_reduce(THE, apply_reduce(ADJ, parse_term("chair")))
    assert to_text(phrase) == "(the (lambda $0 e (and (chair $0) (red $0))))"
    assert type_of(phrase, signature) == "e"


def test_reduction_does_not_capture_a_free_variable():
    # (lambda $1. lambda $2. ($1 $2)) applied to $2 (free) must rename the inner binder.
    term = parse_term("((lambda $1 <e,t> (lambda $2 e ($1 $2))) $2)")
    reduced = beta_reduce(term)
    assert reduced[0] == "l" and reduced[1] != 2
    assert reduced[3] == ("a", ("v", 2), ("v", reduced[1]))


def test_alpha_equivalent_terms_are_equal_once_canonical():
    a = parse_term("(lambda $7 e (red $7))")
    b = parse_term("(lambda $3 e (red $3))")
    assert a != b and canonical(a) == canonical(b)


def test_composition_builds_the_composed_function():
    verb = parse_term("(lambda $0 <e,t> ($0 agent))")
    prep = parse_term("(lambda $0 e (lambda $1 e (near $1 $0)))")
    composed = compose(verb, prep, "e")
    assert to_text(apply_reduce(composed, parse_term("block0"))) == "(near agent block0)"


@pytest.mark.parametrize("text, message", [
    ("(near agent chair)", "takes e"),
    ("(red agent block0)", "applied to an argument"),
    ("(in agent $4)", "free"),
    ("(teleport agent)", "no constant"),
])
def test_type_errors_name_the_part(text, message):
    with pytest.raises(LogicError, match=message):
        type_of(parse_term(text), signature)


@pytest.mark.parametrize("text", ["(near agent", "(lambda x e (red x))", "(red $0))", "(lambda $0 q (red $0))"])
def test_unreadable_text_is_refused(text):
    with pytest.raises(LogicError):
        parse_term(text)


def test_text_round_trip():
    text = "(in agent (argmax (lambda $0 e (and (room $0) (in (the chair) $0)))))"
    assert to_text(parse_term(text)) == text
