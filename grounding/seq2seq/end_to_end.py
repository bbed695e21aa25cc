"""A sentence in, a formula and a satisfying plan out (dissertation ch. 5, end to end).

The translator turns the command into a prefix formula (grammar-constrained,
so it always parses): :func:`ground_formula` gives it as a
:class:`FormulaGrounding` (a :class:`FormulaSpec` over the translator's
propositions, the decoder's probability, and ``unsure`` for a command with no
known word or below the threshold); the formula's propositions pick the labelled scenario
of :mod:`groundplan.planning.domains.labelled_scenarios` that defines them all, and
:func:`groundplan.planning.ltl.planner.plan_ltl` plans it and checks the
executed trace against the formula.
"""

from __future__ import annotations

from typing import Optional

from ...planning.ltl.formula import Formula, atoms, parse_prefix, to_infix, to_prefix
from ...planning.ltl.planner import LTLPlanResult, plan_ltl
from ...planning.domains.labelled_scenarios import LABELLED_SCENARIOS, labelled_scenario
from ...planning.ltl.labelled import LabelledScenario
from ...planning.task_spec import FormulaSpec
from ..result import DEFAULT_THRESHOLD, FormulaGrounding
from .propositions import parse_declared
from .translator import LtlTranslator


class NoScenarioForFormula(ValueError):
    """No labelled scenario defines every proposition of a formula; the message names them."""


def scenario_for(formula: Formula | str, name: Optional[str] = None) -> LabelledScenario:
    """The named scenario, or the first whose propositions include all of the formula's (prefix text or parsed)."""
    needed = atoms(parse_prefix(formula) if isinstance(formula, str) else formula)
    names = [name] if name is not None else list(LABELLED_SCENARIOS)
    for candidate in names:
        scenario = labelled_scenario(candidate)
        if needed <= set(scenario.propositions):
            return scenario
    where = f"scenario {name!r}" if name is not None else f"any scenario ({', '.join(LABELLED_SCENARIOS)})"
    text = formula if isinstance(formula, str) else to_prefix(formula)
    raise NoScenarioForFormula(f"formula {text!r} uses {', '.join(sorted(needed))}: not all defined in {where}")


def ground_formula(translator: LtlTranslator, command: str, threshold: float = DEFAULT_THRESHOLD) -> FormulaGrounding:
    """The formula ``command`` names (constrained decoding) as a :class:`FormulaSpec`, with its probability."""
    ((formula, probability),) = translator.translate_scored([command], constrained=True)
    parsed = parse_declared(formula, translator.declared, translator.propositions)
    return FormulaGrounding(command, FormulaSpec(parsed), probability, translator.known_fraction(command), threshold,
                            to_infix(parsed))


def plan_formula(spec: FormulaSpec, scenario: Optional[str] = None,
                 seed: int = 0) -> tuple[LabelledScenario, LTLPlanResult]:
    """Plan ``spec`` in the named labelled scenario (or the first that defines its propositions) and run it once."""
    labelled = scenario_for(spec.formula, scenario)
    return labelled, plan_ltl(labelled, spec.formula, spec.semantics, spec.mu, seed=seed)
