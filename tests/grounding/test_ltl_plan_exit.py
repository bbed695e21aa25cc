"""``ground --plan`` with a formula grounding: exit 1 when the planned trace does not satisfy the formula."""

from types import SimpleNamespace

import pytest
import typer

from groundplan.commands.seq2seq import print_ltl_plan
from groundplan.planning.task_spec import parse_formula_spec


def test_a_trace_that_satisfies_the_formula_returns_normally(capsys):
    print_ltl_plan(SimpleNamespace(spec=parse_formula_spec("F B")))


@pytest.mark.parametrize("text", ["& F R G ! R", "& G ! B F B"])
def test_an_unsatisfiable_formula_exits_1(text):
    with pytest.raises(typer.Exit) as raised:
        print_ltl_plan(SimpleNamespace(spec=parse_formula_spec(text)))
    assert raised.value.exit_code == 1
