"""Temporal task specifications: LTL on finite traces and geometric LTL (dissertation ch. 5).

Formulas (``formula``, ``infix``): an immutable syntax tree over propositions with
``! F G X`` and ``& | U``, read and written in the corpora's prefix notation
and in infix::

    parse_prefix("F & B F C", propositions=None) -> Formula
    parse_infix("F(B & F C)") -> Formula
    to_prefix(f), to_infix(f), atoms(f), depth(f)
    FormulaError(message, position, token)        # position: 0-based token index

Planning (``planner``)::

    plan_ltl(scenario, formula, semantics="exact" | "gltl", mu=0.99, seed=0)
        -> LTLPlanResult(satisfiable, found, actions, trace, letters, satisfied, message, planning_s, ...)

The exact semantics is LTLf (De Giacomo and Vardi 2013): Spot compiles the
formula to a DFA (``automaton``), planning searches the product with the
environment (``product``); formula progression (``progression``) checks the
executed trace independently. GLTL (Littman et al. 2017) builds a
specification MDP (``gltl``) whose product with the environment the planning
core's value iteration solves. ``standing`` runs a task that stays in force
while the world changes (the pick-and-place experiments of 5.3.2).
Scenarios by name: ``cleanup-4room`` and ``pick-place`` (``scenarios``).
"""

from .formula import (ALWAYS, AND, BINARY, EVENTUALLY, NEXT, NOT, OPERATORS, OR, UNARY, UNTIL, Atom, Binary, Constant,
                      Formula, FormulaError, Unary, atoms, depth, parse_prefix, to_infix, to_prefix)
from .infix import parse_infix
from .labelled import LabelledScenario
from .planner import LTLPlanResult, parse_formula, plan_ltl

__all__ = [
    "ALWAYS", "AND", "BINARY", "EVENTUALLY", "NEXT", "NOT", "OPERATORS", "OR", "UNARY", "UNTIL", "Atom", "Binary",
    "Constant", "Formula", "FormulaError", "LTLPlanResult", "LabelledScenario", "Unary", "atoms", "depth",
    "parse_formula", "parse_infix", "parse_prefix", "plan_ltl", "to_infix", "to_prefix",
]
