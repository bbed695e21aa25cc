"""What a grounder made of one command: a task spec with its confidence (design card, Key interfaces).

Every grounder (the multi-level classifiers of Arumugam et al., RSS 2017,
dissertation 4.3; the seq2seq LTL translator, ch. 5; later the semantic
parser and learned symbols) returns a :class:`Grounding`: the command, the
:data:`~groundplan.planning.task_spec.TaskSpec` it names, the model's
probability of it and whether the grounder is unsure (below its threshold,
or not one word of the command known), in which case a robot should ask
again rather than act. Each kind adds its own details.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..planning.task_spec import TaskSpec

DEFAULT_THRESHOLD = 0.5


@dataclass(frozen=True)
class Grounding:
    """A command, its task spec, the probability of that spec and the verdict at ``threshold``.

    ``known_words`` is the share of the command's words the model's
    vocabulary has; ``unsure`` holds when ``probability < threshold`` or
    ``known_words == 0``.
    """

    text: str
    spec: TaskSpec
    probability: float
    known_words: float
    threshold: float

    @property
    def unsure(self) -> bool:
        return self.probability < self.threshold or self.known_words == 0.0

    @property
    def unsure_reason(self) -> str | None:
        """Why the grounding is unsure (``below 0.5``, ``no known word``, or both), None when it is not."""
        reasons = ([f"below {self.threshold:g}"] if self.probability < self.threshold else []) + \
                  (["no known word"] if self.known_words == 0.0 else [])
        return ", ".join(reasons) or None

    def rows(self) -> list[tuple[str, str]]:
        """(label, value) lines to show a person, kind-specific details first."""
        return [("command", repr(self.text)), ("task spec", f"{self.spec.kind} {self.spec}"),
                ("probability", f"{self.probability:.3f}")]


@dataclass(frozen=True)
class GoalGrounding(Grounding):
    """A classifier's grounding: an AMDP level and a lifted goal (``spec`` is its :class:`GoalSpec`,
    ``level`` = the predicted level), bound in the world it was asked about when that succeeded
    (``grounded``, else ``binding_error`` says why)."""

    level: int
    level_probability: float
    lifted: str
    grounded: str | None
    binding_error: str | None

    def rows(self) -> list[tuple[str, str]]:
        return [("command", repr(self.text)), ("level", f"L{self.level} (p = {self.level_probability:.2f})"),
                ("lifted goal", self.lifted),
                ("grounded goal", self.grounded if self.grounded is not None else f"unbound: {self.binding_error}"),
                ("probability", f"{self.probability:.3f}")]


@dataclass(frozen=True)
class FormulaGrounding(Grounding):
    """A translator's grounding: ``spec`` is a :class:`FormulaSpec` (its text, ``str(spec)``, is the
    prefix formula the decoder wrote), ``infix`` the same formula for people."""

    infix: str

    def rows(self) -> list[tuple[str, str]]:
        return [("command", repr(self.text)), ("formula", f"{self.spec}   ({self.infix})"),
                ("probability", f"{self.probability:.3f}")]
