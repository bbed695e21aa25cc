"""What is left to get right: the ceiling no model can pass, and the errors a model makes, by kind.

- :func:`ceiling`: a grounding model is a function of the command text, so
  when the corpus pairs one text with several gold labels, at most the most
  frequent of them can be right for that text. The share of commands a
  text-only model could get right at best bounds its accuracy (on the RSS
  2017 corpus of Arumugam et al. 2017, about 2.3% of commands cannot be
  right for any model). :func:`unreachable` counts it for any labels (the
  seq2seq's formulas too).
- :func:`error_kind` names what a wrong (level, lifted goal) prediction got
  wrong: a swapped single step (``goNorth`` for ``goSouth``, dissertation
  4.5: crowd workers disagreed on which way the robot faced), the agent for
  the block (or a conjunction for one of its parts), the room or doorway,
  or only the level of a goal that exists at both.
- :func:`ltl_reading_accuracy`: a classifier scored as the seq2seq is on
  the derived LTL corpus (:mod:`.ltl_from_goals`): on the commands whose
  gold goal has an LTL reading, is the predicted goal's reading the same
  formula (levels disappear)? The two kinds of model then meet on the
  same commands and the same labels.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

from ..planning.task_spec import STEPS, parse_reward_function
from .ltl_from_goals import formula_of
from .reward_functions import ACROSS_LEVELS

# Error kinds, in the order the table shows them.
LEVEL_ONLY = "level only (same goal)"
DIRECTION = "direction swap"
STEP_VS_GOAL = "step vs goal"
AGENT_VS_BLOCK = "agent vs block"
ROOM = "room/door confusion"
KINDS = (LEVEL_ONLY, DIRECTION, STEP_VS_GOAL, AGENT_VS_BLOCK, ROOM)


@dataclass(frozen=True)
class Ceiling:
    """The best accuracy any model of the command text alone can reach on a corpus."""

    commands: int
    ambiguous_texts: int
    unreachable: int
    level_unreachable: int

    @property
    def accuracy(self) -> float:
        return 1.0 - self.unreachable / self.commands if self.commands else 1.0

    @property
    def level_accuracy(self) -> float:
        return 1.0 - self.level_unreachable / self.commands if self.commands else 1.0

    def to_dict(self) -> dict:
        return {"commands": self.commands, "ambiguous_texts": self.ambiguous_texts,
                "unreachable": self.unreachable, "level_unreachable": self.level_unreachable,
                "reward_ceiling": self.accuracy, "level_ceiling": self.level_accuracy}


def unreachable(texts: Iterable[str], labels: Iterable) -> tuple[int, int, int]:
    """(commands, texts with two or more gold labels, commands no text-only model can get right) of
    parallel ``texts`` and ``labels``: per distinct text, every command whose label is not that text's most
    frequent one is unreachable. Any label will do: a (level, goal) pair, a level, an LTL formula."""
    counts: dict[str, Counter] = defaultdict(Counter)
    for text, label in zip(texts, labels, strict=True):
        counts[text][label] += 1
    commands = sum(sum(c.values()) for c in counts.values())
    lost = sum(sum(c.values()) - max(c.values()) for c in counts.values())
    return commands, sum(len(c) > 1 for c in counts.values()), lost


def ceiling(examples: Iterable) -> Ceiling:
    """The bound for examples with ``text``, ``level`` and ``lifted`` (:func:`unreachable` of their
    (level, goal) labels, and of their levels alone)."""
    examples = list(examples)
    texts = [e.text for e in examples]
    commands, ambiguous, lost = unreachable(texts, [(e.level, e.lifted) for e in examples])
    return Ceiling(commands, ambiguous, lost, unreachable(texts, [e.level for e in examples])[2])


def _atoms(lifted: str) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """A lifted goal's atoms with the L1/L2 ``...InRegion`` names read as L0's ``...InRoom``."""
    back = {v: k for k, v in ACROSS_LEVELS.items()}
    return tuple(sorted((back.get(a.function, a.function), a.args)
                        for a in parse_reward_function(lifted, grounded=False).atoms))


def error_kind(gold: tuple[int, str], predicted: tuple[int, str]) -> str | None:
    """The kind of error of ``predicted`` (level, lifted goal) against ``gold``; ``None`` when it is right."""
    if gold == predicted:
        return None
    g, p = _atoms(gold[1]), _atoms(predicted[1])
    if g == p:
        return LEVEL_ONLY
    g_steps, p_steps = [f in STEPS for f, _ in g], [f in STEPS for f, _ in p]
    if any(g_steps) and any(p_steps):
        return DIRECTION
    if any(g_steps) or any(p_steps):
        return STEP_VS_GOAL
    if [f for f, _ in g] != [f for f, _ in p]:
        return AGENT_VS_BLOCK
    return ROOM


@dataclass(frozen=True)
class ErrorRow:
    kind: str
    count: int
    level_wrong: int
    example: tuple[str, str] | None

    def to_dict(self) -> dict:
        return {"kind": self.kind, "count": self.count, "level_also_wrong": self.level_wrong,
                "most_common": None if self.example is None else {"gold": self.example[0],
                                                                  "predicted": self.example[1]}}


def error_table(confusion: Mapping[tuple[tuple[int, str], tuple[int, str]], int]) -> list[ErrorRow]:
    """Counts of every error kind over ``{(gold, predicted): count}``, with how many also got the level
    wrong and the most common (gold, predicted) pair of the kind."""
    counts: Counter = Counter()
    level_wrong: Counter = Counter()
    worst: dict[str, tuple[int, tuple[str, str]]] = {}
    for (gold, predicted), n in confusion.items():
        kind = error_kind(gold, predicted)
        if kind is None:
            continue
        counts[kind] += n
        level_wrong[kind] += n if gold[0] != predicted[0] else 0
        pair = (_text(gold), _text(predicted))
        if kind not in worst or n > worst[kind][0]:
            worst[kind] = (n, pair)
    return [ErrorRow(k, counts[k], level_wrong[k], worst[k][1] if k in worst else None) for k in KINDS]


def _text(label: tuple[int, str]) -> str:
    return f"L{label[0]} {label[1]}"


def errors_of(golds: Sequence, predictions: Sequence[tuple[int, str]]) -> Counter:
    """The ``{(gold, predicted): count}`` confusion of examples (``level``, ``lifted``) and their predictions."""
    return Counter(((g.level, g.lifted), p) for g, p in zip(golds, predictions))


def ltl_reading_accuracy(confusion: Mapping[tuple[tuple[int, str], tuple[int, str]], int]) -> tuple[int, int]:
    """(commands whose predicted goal reads as the gold goal's LTL formula, commands whose gold goal has one)
    over ``{(gold, predicted): count}``; a predicted step or doorway is wrong."""
    right = total = 0
    for (gold, predicted), n in confusion.items():
        formula = formula_of(gold[1])
        if formula is not None:
            total += n
            right += n if formula_of(predicted[1]) == formula else 0
    return right, total
