"""Logical goals on real ICRA 2018 state pairs: the ontology, references resolved in the start state, validation."""

from __future__ import annotations

import json

import pytest

from groundplan.datasets import ICRA2018_CORPUS
from groundplan.planning.domains.cleanup_json import StateFormatError, state_from_json
from groundplan.planning.logical_eval import StateModel, coherent, holds, resolve, validates
from groundplan.planning.logical_form import parse_term

LINES = [json.loads(line) for line in ICRA2018_CORPUS.read_text().splitlines()]


def pairs_of(command: str):
    row = next(r for r in LINES if r["command"] == command)
    return [(StateModel(state_from_json(d["pre"])), StateModel(state_from_json(d["post"]))) for d in row["demos"]]


RED_CHAIR = "(the (lambda $0 e (and (chair $0) (red $0))))"


@pytest.mark.parametrize("command, right, wrong", [
    ("Move to the blue room", "(in agent (the (lambda $0 e (and (room $0) (blue $0)))))",
     "(in agent (the (lambda $0 e (and (room $0) (red $0)))))"),
    ("Move next to the red chair", f"(near agent {RED_CHAIR})", f"(in agent {RED_CHAIR})"),
    ("Stand to the right of the red chair", f"(right_of agent {RED_CHAIR})", f"(left_of agent {RED_CHAIR})"),
    ("Go to the smallest room", "(in agent (argmin room))", "(in agent (argmax room))"),
])
def test_the_right_form_validates_and_a_near_miss_does_not(command, right, wrong):
    pairs = pairs_of(command)
    assert validates(parse_term(right), pairs)
    assert not validates(parse_term(wrong), pairs)


def test_references_are_resolved_in_the_start_state():
    pre, post = pairs_of("Move the chair to the green room")[0]
    form = parse_term("(in (the chair) (the (lambda $0 e (and (room $0) (green $0)))))")
    resolved = resolve(form, pre)
    assert resolved is not None and "the" not in str(resolved)
    assert not holds(resolved, pre) and holds(resolved, post)


def test_an_ambiguous_reference_resolves_to_nothing():
    pre, _ = pairs_of("Move to the blue room")[0]
    assert resolve(parse_term("(in agent (the room))"), pre) is None  # three rooms


def test_a_malformed_state_names_the_object_and_key():
    state = LINES[0]["demos"][0]["pre"]
    broken = {"objects": {**state["objects"], "agent0": {"class": "agent", "x": 1, "direction": "south"}}}
    with pytest.raises(StateFormatError, match="agent0.*'y'"):
        state_from_json(broken)


@pytest.mark.parametrize("text, ok", [
    ("(in agent (the (lambda $0 e (and (room $0) (red $0)))))", True),
    ("(near agent (the (lambda $0 e (and (chair $0) (large $0)))))", True),
    ("(in agent (the (lambda $0 e (and (room $0) (chair $0)))))", False),  # a room is no chair
    ("(near agent (the (lambda $0 e (and (red $0) (blue $0)))))", False),  # one colour per object
    ("(in agent (the (lambda $0 e (and (room $0) (yellow $0)))))", False),  # no room is yellow
    ("(near agent (the (lambda $0 e (and (door $0) (red $0)))))", False),  # doors have no colour
    ("(near agent (the (lambda $0 e (and (chair $0) (chair $0)))))", False),  # redundant
    ("(near agent (the (lambda $0 e (and (block $0) (chair $0)))))", False),  # a chair is a block
    ("(in (the (lambda $0 e (and (chair $0) (red $0)))) (the (lambda $1 e (and (room $1) (blue $1)))))", True),
])
def test_sortal_constraints_reject_empty_and_redundant_conjunctions(text, ok):
    assert coherent(parse_term(text)) is ok
