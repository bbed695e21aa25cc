"""The task spec: the one typed value grounding produces and planning consumes (design card, Key interfaces).

Every grounder (the multi-level classifiers, seq2seq, the semantic parser,
learned symbols) returns a :data:`TaskSpec`; the planner LeafSystem's
``task`` port carries one; strings become one only at the edges (CLI,
files) through :func:`parse_goal` or :func:`parse_formula_spec`. Its kinds:

- :class:`GoalSpec`: a conjunction of goal propositions, written as a
  reward function (Arumugam et al., RSS 2017: ``blockInRoom block0
  roomIsBlue``), each argument an object id or a lifted description, with the
  AMDP level it was grounded at (dissertation 4.3).
- :class:`FormulaSpec`: an LTL formula over the scenario's propositions,
  planned exactly (LTLf automaton x environment) or as GLTL (dissertation ch. 5).
- :class:`SymbolSequenceSpec`: a sequence of learned symbols to reach in
  turn (dissertation ch. 7); filled in by the symbol-learning pipeline.
- :class:`LogicalGoalSpec`: a lambda-calculus goal condition from the
  semantic parser (Williams et al., ICRA 2018; dissertation ch. 6), its
  references resolved in the state planning starts from
  (:mod:`.logical_eval`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Collection, Mapping, Union

from .logical_form import Term, parse_term, to_text
from .oomdp import GroundedProposition
from .ltl.formula import Formula, to_prefix

AGENT_IN_ROOM, BLOCK_IN_ROOM = "agentInRoom", "blockInRoom"
AGENT_IN_REGION, BLOCK_IN_REGION = "agentInRegion", "blockInRegion"
AGENT_IN_DOOR, BLOCK_IN_DOOR = "agentInDoor", "blockInDoor"
STEPS = {"goNorth": "north", "goSouth": "south", "goEast": "east", "goWest": "west"}
"""The level-0 single-step goals of the RSS 2017 corpus and the grid heading each names."""
CLEANUP_GOAL_ARITY = {AGENT_IN_ROOM: 2, BLOCK_IN_ROOM: 2, AGENT_IN_REGION: 2, BLOCK_IN_REGION: 2,
                      AGENT_IN_DOOR: 2, BLOCK_IN_DOOR: 2,
                      **{s: 0 for s in STEPS}}
"""Goal function name -> number of arguments in the grounded form (the Cleanup World goals of the
RSS 2017 corpus README: ``In Room`` at L2 and L0, ``In Region`` (room or doorway) at L1; ``In Door`` of the
Cleanup domain)."""


class TaskSpecError(ValueError):
    """Text that is no task spec of its kind; the message names the token."""


@dataclass(frozen=True)
class Atom:
    """One conjunct: ``agentInRegion agent0 room1`` (grounded) or ``agentInRegion roomIsGreen`` (lifted)."""

    function: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return " ".join((self.function, *self.args))


@dataclass(frozen=True)
class RewardFunction:
    """A conjunction of atoms in the order written: the goal of a reward function that pays on reaching it."""

    atoms: tuple[Atom, ...]

    def __str__(self) -> str:
        return " ".join(map(str, self.atoms))

    def tokens(self) -> list[str]:
        return str(self).split()


def parse_reward_function(text: str, grounded: bool = True,
                          functions: Mapping[str, int] = CLEANUP_GOAL_ARITY) -> RewardFunction:
    """Parse a flat reward function; a token that is not a known function continues the atom before it.

    ``&`` and ``and`` between atoms are accepted and dropped. With
    ``grounded``, each atom must have its function's arity. Raises
    :class:`TaskSpecError` (a ``ValueError``) saying what is wrong.
    """
    tokens = [t for t in text.replace("&", " & ").split() if t not in ("&", "and")]
    if not tokens:
        raise TaskSpecError("an empty reward function")
    if tokens[0] not in functions:
        raise TaskSpecError(f"{tokens[0]!r} is not a reward function name (known: {', '.join(functions)})")
    atoms: list[Atom] = []
    for token in tokens:
        if token in functions:
            atoms.append(Atom(token, ()))
        else:
            atoms[-1] = Atom(atoms[-1].function, atoms[-1].args + (token,))
    if grounded:
        for atom in atoms:
            if len(atom.args) != functions[atom.function]:
                raise TaskSpecError(f"{atom.function} takes {functions[atom.function]} arguments, "
                                    f"got {len(atom.args)} in {text!r}")
    return RewardFunction(tuple(atoms))


@dataclass(frozen=True)
class GoalSpec:
    """Goal propositions at an AMDP level; arguments are object ids or lifted descriptions (bound later).

    ``level`` is the hierarchy level the goal was grounded at (0 grid, 1
    regions, 2 rooms), or None when the planner may choose. ``propositions``
    is the goal bound to the objects of a state, once, where the spec is
    given (:func:`groundplan.planning.domains.cleanup_binding.bound`): the
    planner and the success checks read it instead of binding again; None
    until then. A spec bound to other objects is another task.
    """

    goal: RewardFunction
    level: int | None = None
    propositions: tuple[GroundedProposition, ...] | None = None
    kind = "goal"

    def __str__(self) -> str:
        return str(self.goal)

    @property
    def step(self) -> str | None:
        """The heading of a single level-0 step goal (``goNorth``), else None."""
        atoms = self.goal.atoms
        return STEPS.get(atoms[0].function) if len(atoms) == 1 else None


EXACT, GLTL = "exact", "gltl"


@dataclass(frozen=True)
class FormulaSpec:
    """An LTL formula to satisfy: ``exact`` (LTLf, Spot's automaton) or ``gltl`` with discount ``mu``."""

    formula: Formula
    semantics: str = EXACT
    mu: float = 0.99
    kind = "formula"

    def __post_init__(self) -> None:
        if self.semantics not in (EXACT, GLTL):
            raise TaskSpecError(f"semantics must be {EXACT!r} or {GLTL!r}, not {self.semantics!r}")
        if not 0.0 < self.mu < 1.0:
            raise TaskSpecError(f"GLTL's mu must lie in (0, 1), got {self.mu}")

    def __str__(self) -> str:
        return to_prefix(self.formula)


@dataclass(frozen=True, eq=False)
class SymbolSequenceSpec:
    """Learned symbols to reach one after another (dissertation ch. 7).

    ``model`` is the learned symbol model the ids belong to (its classifiers
    and skills, :class:`groundplan.symbols.model.SymbolModel`). Two specs are
    the same task when they name the same symbols *of the same model*: the
    same ids in another model are other regions, so a new model preempts the
    running task. A model is never copied (its ``__deepcopy__`` shares it, as
    Drake's Context clones do), so the model's identity is compared, not its
    weights."""

    symbols: tuple[str, ...]
    model: object = field(default=None, repr=False)
    kind = "symbols"

    def __eq__(self, other) -> bool:
        return (isinstance(other, SymbolSequenceSpec) and self.symbols == other.symbols
                and self.model is other.model)

    def __hash__(self) -> int:
        return hash((self.symbols, id(self.model)))

    def __str__(self) -> str:
        return " -> ".join(self.symbols)


@dataclass(frozen=True)
class LogicalGoalSpec:
    """A goal condition of type ``t`` over the Cleanup ontology (:mod:`.logical_eval`), e.g. ``(near agent (the
    (lambda $0 e (and (chair $0) (red $0)))))``; ``the``/``argmax``/``argmin`` are resolved where planning starts."""

    form: Term
    kind = "logical"

    def __str__(self) -> str:
        return to_text(self.form)


TaskSpec = Union[GoalSpec, FormulaSpec, SymbolSequenceSpec, LogicalGoalSpec]
TASK_SPEC_TYPES = (GoalSpec, FormulaSpec, SymbolSequenceSpec, LogicalGoalSpec)
"""Every kind of task spec, for checking a value at an edge (a Drake port, a file)."""


def parse_goal(text: str, level: int | None = None,
               functions: Mapping[str, int] = CLEANUP_GOAL_ARITY) -> GoalSpec:
    """A goal spec from its flat text (``blockInRoom block0 roomIsBlue & agentInRegion roomIsRed``).

    Atoms about the agent may leave it out (the lifted form), so the number
    of arguments is checked when the goal is bound to a world
    (:func:`groundplan.planning.domains.cleanup_binding.bind_goal`)."""
    return GoalSpec(parse_reward_function(text, grounded=False, functions=functions), level)


def parse_formula_spec(text: str, propositions: Collection[str] | None = None, semantics: str = EXACT,
                       mu: float = 0.99) -> FormulaSpec:
    """A formula spec from prefix (``& F B G ! R``) or infix (``F B & G !R``) text; see
    :func:`groundplan.planning.ltl.planner.parse_formula` for the errors."""
    from .ltl.planner import parse_formula

    return FormulaSpec(parse_formula(text, propositions), semantics, mu)


def parse_logical_spec(text: str) -> LogicalGoalSpec:
    """A logical goal spec from its s-expression; :class:`TaskSpecError` names a bad token or a type error."""
    from .logical_eval import signature
    from .logical_form import LogicError, type_of

    try:
        form = parse_term(text)
        typ = type_of(form, signature)
    except LogicError as err:
        raise TaskSpecError(str(err)) from None
    if typ != "t":
        raise TaskSpecError(f"a goal condition has type t; {text!r} has type {typ}")
    return LogicalGoalSpec(form)
