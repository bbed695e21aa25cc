"""LTL formulas in a continuous Cleanup World: the exact product planner over the world's region graph.

The formula spec planner of the station (dissertation ch. 5; Gopalan et al.,
"Sequence-to-sequence language grounding of non-Markovian task
specifications", RSS 2018): an exact LTLf formula is compiled by Spot to a
DFA (:func:`groundplan.planning.ltl.automaton.translate`) and planned in the
product of that DFA with the world's *region graph*: rooms and doorways of
``world.layout``, the agent moving from a region to an adjacent one, and a
proposition letter (``world.labels``: ``B`` -> ``room_blue``) holding while
the agent is in that letter's room (the product construction of
dissertation 5.2, searched breadth-first as in
:func:`groundplan.planning.ltl.product.breadth_first_plan`).

The :class:`FormulaTask` reads the agent's region from the projected grid
state, advances its automaton state on every change of region (the state is
kept in the task, which the planner system copies into the Context) and
returns the next leaf along a shortest accepting product path:
``agentToRegion(next_region, *keep_out)``. The extra arguments are the rooms
the motion must keep the robot's whole footprint out of: those whose entry
would make the automaton reject, before or after the move (for ``G ! R``,
the red room). A doorway is a region the centre can stand in, but a robot in
a doorway reaches into both its rooms, so a doorway next to a room the move
must keep out of is never chosen.

GLTL specs are refused (``ValueError``): in this world only the exact
semantics is planned.
"""

from __future__ import annotations

import copy
from collections import deque

from ..amdp import Invocation, SolverStatus
from ..domains.cleanup import X, Y
from ..domains.cleanup_amdp import AGENT_TO_REGION
from ..ltl.automaton import FiniteAutomaton, translate
from ..ltl.formula import Formula, atoms
from ..oomdp import OOState
from ..task_spec import EXACT, FormulaSpec
from .base import SpecPlanner


class RegionProduct:
    """A DFA over the world's room letters times the world's region graph (rooms and doorways)."""

    def __init__(self, world, dfa: FiniteAutomaton):
        layout = world.layout
        self.dfa, self.adjacent = dfa, layout.adjacent
        self.rooms = tuple(layout.rooms)
        self.doors = frozenset(layout.door_at.values())
        letters = {room: [p for p in dfa.propositions if world.labels.get(p) == room] for room in self.rooms}
        self.letter = {region: dfa.letter(letters.get(region, ())) for region in self.adjacent}

    def step(self, q: int, region: str) -> int:
        """The automaton state after the agent enters ``region`` in state ``q``."""
        return int(self.dfa.delta[q, self.letter[region]])

    def forbidden(self, q: int) -> frozenset[str]:
        """The rooms whose entry in state ``q`` makes the automaton reject (no accepting state reachable)."""
        return frozenset(r for r in self.rooms if not self.dfa.live[self.step(q, r)])

    def keep_out(self, here: str, q: int, there: str, q_there: int) -> tuple[str, ...]:
        """The rooms the move ``here`` -> ``there`` must keep the footprint out of, sorted."""
        return tuple(sorted((self.forbidden(q) | self.forbidden(q_there)) - {here, there}))

    def move_allowed(self, here: str, q: int, there: str) -> bool:
        """``there`` keeps the automaton live, and as a doorway it reaches into no room to keep out of."""
        q_there = self.step(q, there)
        if not self.dfa.live[q_there]:
            return False
        return there not in self.doors or not set(self.adjacent[there]) & set(self.keep_out(here, q, there, q_there))

    def plan(self, region: str, q: int) -> list[str] | None:
        """A shortest region path from ``region`` (automaton state ``q``, its letter read) to acceptance,
        the start included; None when no accepting product state is reachable."""
        if self.dfa.accepting[q]:
            return [region]
        parent: dict[tuple[str, int], tuple[str, int] | None] = {(region, q): None}
        frontier = deque([(region, q)])
        while frontier:
            node = here, qh = frontier.popleft()
            for there in self.adjacent[here]:
                q_there = self.step(qh, there)
                nxt = (there, q_there)
                if nxt in parent or not self.move_allowed(here, qh, there):
                    continue
                parent[nxt] = node
                if self.dfa.accepting[q_there]:
                    path = [nxt]
                    while parent[path[-1]] is not None:
                        path.append(parent[path[-1]])
                    return [r for r, _ in reversed(path)]
                frontier.append(nxt)
        return None


class FormulaTask:
    """One formula being satisfied: the automaton state follows the agent's region; ``act`` gives the next leaf."""

    def __init__(self, product: RegionProduct, formula: str, agent: str, region_at):
        self.product, self.formula, self.agent, self.region_at = product, formula, agent, region_at
        self.q = product.dfa.initial
        self.region: str | None = None
        self.visited: list[str] = []
        self.status = SolverStatus()
        self.task_stack = [f"LTL {formula}"]

    def __deepcopy__(self, memo) -> "FormulaTask":
        """A copy with its own automaton state and history; the product and the layout (immutable) are shared."""
        twin = copy.copy(self)
        twin.visited, twin.task_stack = list(self.visited), list(self.task_stack)
        return twin

    def observe(self, state: OOState) -> str:
        """Read the agent's region; on a change of region, advance the automaton by the new region's letter."""
        agent = state.object(self.agent)
        region = self.region_at[(agent[X], agent[Y])]
        if region != self.region:
            self.q, self.region = self.product.step(self.q, region), region
            self.visited.append(region)
        return region

    def end(self, success: bool, reason: str) -> None:
        """Stop with ``reason``: the formula is met (``success``) or can no longer be."""
        self.status = SolverStatus(True, success, reason)
        self.task_stack = [f"LTL {self.formula} ({'met' if success else 'failed'})"]

    def act(self, state: OOState) -> Invocation | None:
        here = self.observe(state)
        if self.status.done:
            return None
        product, q = self.product, self.q
        if product.dfa.accepting[q]:
            return self.end(True, f"the formula holds on {' > '.join(self.visited)}")
        if not product.dfa.live[q]:
            return self.end(False, f"the trace {' > '.join(self.visited)} violates {self.formula}")
        path = product.plan(here, q)
        if path is None:
            return self.end(False, f"no region path from {here} satisfies {self.formula}")
        there = path[1]
        self.task_stack = [f"LTL {self.formula} (automaton state {q})", "route " + " > ".join(path[1:])]
        return Invocation(AGENT_TO_REGION, (there, *product.keep_out(here, q, there, product.step(q, there))))


class FormulaPlanner(SpecPlanner):
    """Exact LTLf formula specs over ``world.labels``, planned in the region product."""

    kind = FormulaSpec.kind

    def __init__(self, world, agent: str):
        self.world, self.agent = world, agent

    def product(self, formula: Formula) -> RegionProduct:
        """The region product of ``formula``'s DFA; raises ``ValueError`` for propositions no room carries."""
        unknown = sorted(atoms(formula) - set(self.world.labels))
        if unknown:
            raise ValueError(f"{', '.join(unknown)}: no room of world {self.world.name!r} carries "
                             f"{'this letter' if len(unknown) == 1 else 'these letters'} "
                             f"(labels: {', '.join(f'{k} {v}' for k, v in self.world.labels.items())})")
        return RegionProduct(self.world, translate(formula))

    def start(self, spec: FormulaSpec, state: OOState) -> FormulaTask:
        if spec.semantics != EXACT:
            raise ValueError(f"GLTL (mu {spec.mu}) is not planned in a continuous world; plan {spec} as an exact "
                             "LTLf formula")
        task = FormulaTask(self.product(spec.formula), str(spec), self.agent, self.world.layout.region_at)
        if task.product.dfa.is_empty:
            task.end(False, f"{spec} is unsatisfiable: no finite trace meets it")
        return task


def formula_planner(world, agent: str) -> FormulaPlanner | None:
    """The formula spec planner for ``world``, or None when the world labels no rooms."""
    return FormulaPlanner(world, agent) if world.labels else None
