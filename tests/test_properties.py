"""Property-based tests (hypothesis) of every parser and loader: only the documented error, ever.

Each property runs twice: a few dozen examples in the default suite and
10,000 under the ``fuzz`` marker (``pytest -m fuzz tests/test_properties.py``).
The parsers and loaders, with the one error each documents:

- formulas, prefix and infix (:class:`FormulaError`): written formulas read
  back exactly; any text either parses or raises it; Spot's DFA and
  progression agree on every trace;
- scenario files (:class:`ScenarioError`): the shipped scenario with one
  value replaced, a key added or removed, or random bytes;
- corpora (:class:`CorpusError`, and the label and binding errors that
  name file and line): random lines in ``.en``/``.ml`` files;
- JSON-lines states (:class:`ScenarioError`): random JSON shaped like the
  ICRA 2018 schema;
- model files (:class:`ModelFileError`): random bytes and random payloads
  saved by ``torch.save``.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from groundplan.grounding.corpus import CorpusError
from groundplan.grounding.dataset import load_multilevel_corpus
from groundplan.planning.domains.cleanup_binding import BindingError
from groundplan.grounding.model_file import FORMAT, FORMAT_VERSION, ModelFileError, read_model_file
from groundplan.grounding.reward_functions import LabelError
from groundplan.planning.ltl.automaton import translate
from groundplan.planning.ltl.formula import (BINARY, FALSE, TRUE, UNARY, Atom, Binary, FormulaError, Unary,
                                             parse_prefix, to_infix, to_prefix)
from groundplan.planning.ltl.infix import parse_infix
from groundplan.planning.ltl.planner import parse_formula
from groundplan.planning.ltl.progression import satisfies
from groundplan.robots import load_scenario
from groundplan.worlds.scenario import SCENARIOS
from groundplan.worlds.state_world import scenario_from_state
from groundplan.worlds.schema import ScenarioError

QUICK, FUZZ = 40, 10_000


def both(strategy, quick: int = QUICK):
    """``(default test, fuzz test)`` of one property: ``quick`` examples, and :data:`FUZZ` under the marker."""
    def wrap(prop):
        common = dict(deadline=None, database=None, suppress_health_check=list(HealthCheck))
        quick_test = settings(max_examples=quick, derandomize=True, **common)(given(strategy)(prop))
        fuzz_test = pytest.mark.fuzz(settings(max_examples=FUZZ, **common)(given(strategy)(prop)))
        return quick_test, fuzz_test
    return wrap


# --------------------------------------------------------------------------- formulas

NAMES = ["a", "b", "B", "chair_in_red", "X_", "true_", "F1"]
formulas = st.recursive(
    st.sampled_from([Atom(n) for n in NAMES] + [TRUE, FALSE]),
    lambda inner: st.one_of(st.builds(Unary, st.sampled_from(UNARY), inner),
                            st.builds(Binary, st.sampled_from(BINARY), inner, inner)),
    max_leaves=40)


def _round_trip(f):
    assert parse_prefix(to_prefix(f)) == f
    assert parse_infix(to_infix(f)) == f
    assert hash(parse_prefix(to_prefix(f))) == hash(f)


test_formulas_round_trip, test_formulas_round_trip_fuzz = both(formulas, quick=150)(_round_trip)

tokens = st.sampled_from([*UNARY, *BINARY, "(", ")", "a", "b", "true", "false", "🤖", "1", "$", "", "X Y"])
formula_texts = st.one_of(st.text(max_size=80), st.lists(tokens, max_size=60).map(" ".join),
                          st.lists(tokens, max_size=60).map("".join))


def _any_text(text):
    for reader in (parse_prefix, parse_infix, parse_formula):
        try:
            f = reader(text)
        except FormulaError as err:
            assert str(err) and err.position >= 0
        else:
            assert reader(to_prefix(f) if reader is parse_prefix else to_infix(f)) == f


test_any_text_parses_or_raises_formula_error, test_any_text_parses_or_raises_formula_error_fuzz = \
    both(formula_texts, quick=150)(_any_text)

small_formulas = st.recursive(
    st.sampled_from([Atom("a"), Atom("b"), TRUE, FALSE]),
    lambda inner: st.one_of(st.builds(Unary, st.sampled_from(UNARY), inner),
                            st.builds(Binary, st.sampled_from(BINARY), inner, inner)),
    max_leaves=6)
traces = st.lists(st.frozensets(st.sampled_from(["a", "b"])), min_size=1, max_size=6)


def _spot_agrees_with_progression(case):
    f, trace_list = case
    dfa = translate(f)
    for trace in trace_list:
        assert dfa.accepts(trace) == satisfies(trace, f), (to_prefix(f), trace)


test_spot_and_progression_agree, test_spot_and_progression_agree_fuzz = \
    both(st.tuples(small_formulas, st.lists(traces, min_size=1, max_size=8)))(_spot_agrees_with_progression)


# --------------------------------------------------------------------------- scenario files

BASE = yaml.safe_load((SCENARIOS / "cleanup-3room.yaml").read_text())


def _paths(data, prefix=()):
    for key, value in data.items():
        yield prefix + (key,)
        if isinstance(value, dict):
            yield from _paths(value, prefix + (key,))


PATHS = list(_paths(BASE))
values = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12), st.floats(), st.text(max_size=12),
                   st.lists(st.integers(), max_size=3), st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
                   st.sampled_from(["1e308", "soon", "maybe", "yes", ".inf", "-.nan", "1.0e-12", "0"]))
edits = st.lists(st.tuples(st.sampled_from(PATHS), st.sampled_from(["set", "delete", "add"]), values),
                 min_size=1, max_size=3)


def _edited(edit_list) -> str:
    data = json.loads(json.dumps(BASE))
    for path, how, value in edit_list:
        node = data
        for key in path[:-1]:
            node = node.get(key) if isinstance(node, dict) else None
        if not isinstance(node, dict):
            continue
        if how == "set":
            node[path[-1]] = value
        elif how == "delete":
            node.pop(path[-1], None)
        else:
            node[f"{path[-1]}_extra"] = value
    return yaml.safe_dump(data)


def _load_scenario_text(content):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "s.yaml"
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
        try:
            load_scenario(str(path))
        except ScenarioError as err:
            assert "s.yaml" in str(err)


scenario_files = st.one_of(edits.map(_edited), st.binary(max_size=200), st.text(max_size=200))
test_scenario_files_load_or_raise_scenario_error, test_scenario_files_load_or_raise_scenario_error_fuzz = \
    both(scenario_files)(_load_scenario_text)


# --------------------------------------------------------------------------- corpora

LABELS = ["agentInRoom agent0 room1", "blockInRoom block0 room2", "goNorth", "agentInRegion agent0 room0",
          "blockInRoom", "room1", "", "agentInRoom agent0 roomIsBlue"]
lines = st.lists(st.one_of(st.text(max_size=30), st.sampled_from(LABELS)), max_size=6)


def _load_corpus(case):
    files = case
    with tempfile.TemporaryDirectory() as folder:
        for name, content in files.items():
            (Path(folder) / name).write_text("\n".join(content) + ("\n" if content else ""))
        try:
            load_multilevel_corpus(folder)
        except (CorpusError, LabelError, BindingError) as err:
            assert str(err)


corpus_files = st.dictionaries(st.sampled_from(["L0.en", "L0.ml", "L1.en", "L1.ml", "L2.ml", "x_src.txt"]), lines,
                               min_size=1, max_size=4)
test_corpora_load_or_raise_their_errors, test_corpora_load_or_raise_their_errors_fuzz = \
    both(corpus_files)(_load_corpus)


# --------------------------------------------------------------------------- JSON-lines states

json_values = st.recursive(st.one_of(st.none(), st.booleans(), st.integers(-50, 50), st.floats(allow_nan=False),
                                     st.text(max_size=6)),
                           lambda inner: st.one_of(st.lists(inner, max_size=3),
                                                   st.dictionaries(st.text(max_size=6), inner, max_size=3)),
                           max_leaves=8)
objects = st.dictionaries(
    st.sampled_from(["agent0", "room0", "room1", "door0", "block0", "x"]),
    st.one_of(json_values, st.fixed_dictionaries(
        {"class": st.sampled_from(["agent", "room", "door", "block", "chair", 3])},
        optional={k: st.one_of(st.integers(-3, 12), json_values, st.sampled_from(["north", "red", "chair"]))
                  for k in ("x", "y", "direction", "left", "bottom", "right", "top", "colour", "shape", "locked")})),
    max_size=5)
states = st.one_of(st.fixed_dictionaries({"objects": objects}), json_values)


def _load_state(state):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "state.json"
        path.write_text(json.dumps(state))
        try:
            scenario_from_state(path)
        except ScenarioError as err:
            assert "state.json" in str(err)


test_states_load_or_raise_scenario_error, test_states_load_or_raise_scenario_error_fuzz = both(states)(_load_state)


# --------------------------------------------------------------------------- model files

payloads = st.one_of(
    st.binary(max_size=300),
    st.dictionaries(st.sampled_from(["format", "format_version", "kind", "architecture", "vocabulary", "labels",
                                     "hyperparameters", "weights", "x"]),
                    st.one_of(st.integers(), st.text(max_size=8), st.lists(st.text(max_size=4), max_size=3),
                              st.sampled_from([FORMAT, FORMAT_VERSION, "classifier", "seq2seq-ltl"])), max_size=9))


def _read_model(payload):
    import torch

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "model.pt"
        if isinstance(payload, bytes):
            path.write_bytes(payload)
        else:
            torch.save(payload, path)
        try:
            read_model_file(path)
        except ModelFileError as err:
            assert "model.pt" in str(err)


test_model_files_read_or_raise_model_file_error, test_model_files_read_or_raise_model_file_error_fuzz = \
    both(payloads)(_read_model)
