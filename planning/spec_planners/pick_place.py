"""LTL and GLTL formulas at Baxter's table: a standing instruction planned in the pick-and-place domain.

The formula spec planner of a table-top station (dissertation 5.3.2): the
formula is solved once in the product of its automaton with the
pick-and-place MDP (:mod:`groundplan.planning.domains.pick_place`) by
:func:`groundplan.planning.ltl.standing.solve_standing` (exact LTLf: Spot's
DFA; GLTL: the specification MDP with expiry ``mu``). The
:class:`StandingTask` reads the domain state the table-top projection
builds from the wrist camera (:class:`groundplan.planning.domains.pick_place.TabletopState`),
advances its task state on every change of it (the automaton state, or
under GLTL the specification's state, drawn with the task's seeded
generator), and returns the policy's action as the leaf: ``scan()``,
``bin(block)``, ``aside(block)`` or ``wait()``, the block being the one the
projection holds in the workspace. A standing instruction never ends by
itself: the episode ends it (the last block revealed and handled).

Formulas in the RSS 2018 corpus's letters (``G & U S ! R F R``) are renamed
onto the domain's propositions first (:func:`~groundplan.planning.domains.pick_place.from_corpus_letters`).
"""

from __future__ import annotations

import copy

import numpy as np

from ..amdp import Invocation, SolverStatus
from ..domains.pick_place import ASIDE, BIN, TabletopState, from_corpus_letters, labelled_scenario
from ..ltl.standing import StandingPolicy, solve_standing
from ..planners import PlanningFailure
from ..task_spec import FormulaSpec
from .base import SpecPlanner


class StandingTask:
    """One standing instruction being followed; ``act`` gives the leaf for the projected table-top state."""

    def __init__(self, standing: StandingPolicy, text: str, seed: int):
        self.standing, self.text = standing, text
        self.index = standing.scenario.compiled().index
        self.rng = np.random.default_rng(seed)
        self.env: int | None = None
        self.task_state: int | None = None
        self.status = SolverStatus()
        self.task_stack = [f"{standing.semantics.upper()} {text}"]

    def __deepcopy__(self, memo) -> "StandingTask":
        """A copy with its own task state and generator; the solved product (never changed) is shared."""
        twin = copy.copy(self)
        twin.rng = copy.deepcopy(self.rng)
        twin.task_stack = list(self.task_stack)
        return twin

    def act(self, state: TabletopState) -> Invocation:
        s = self.index.get(state.symbolic)
        if s is None:
            raise ValueError(f"the table-top state {state.symbolic} is not a state of the pick-and-place domain")
        if self.env is None:
            self.env, self.task_state = s, self.standing.first_task_state(s)
        elif s != self.env:
            self.task_state = self.standing.advance(self.task_state, self.env, s, self.rng)
            self.env = s
        action = self.standing.act(s, self.task_state)
        if action in (BIN, ASIDE) and state.workspace_block is not None:
            return Invocation(action, (state.workspace_block,))
        return Invocation(action)


class PickPlaceFormulaPlanner(SpecPlanner):
    """Formulas (exact or GLTL) over the pick-and-place propositions, as standing instructions."""

    kind = "formula"

    def __init__(self, seed: int = 0):
        self.seed = seed
        self._solved: dict[tuple[str, str, float], StandingPolicy] = {}

    def __deepcopy__(self, memo) -> "PickPlaceFormulaPlanner":
        return self  # its cache of solved products only ever grows

    def start(self, spec: FormulaSpec, state: TabletopState) -> StandingTask:
        formula = from_corpus_letters(spec.formula)
        key = (str(formula), spec.semantics, spec.mu)
        if key not in self._solved:
            try:
                self._solved[key] = solve_standing(labelled_scenario(), formula, spec.semantics, mu=spec.mu)
            except PlanningFailure as err:
                raise ValueError(f"the formula {spec} cannot be planned at the table: {err}") from None
        return StandingTask(self._solved[key], str(spec), self.seed)
