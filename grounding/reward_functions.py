"""Reward functions as labels: parsing, the label space of each level, validation of a corpus.

A reward function is a conjunction of atoms written flat, e.g.
``agentInRegion agent0 room1 blockInRegion block0 room2``: each atom is a
function name followed by its arguments (Arumugam et al., RSS 2017; the
Cleanup World corpus of MacGlashan et al., RSS 2015). A corpus group
``Lk`` (``L0.en``/``L0.ml``) holds commands at level ``k`` of the AMDP
hierarchy; ``Lk.commands`` beside it, when present, lists every reward
function that level has.
"""

from __future__ import annotations

import re
from pathlib import Path

from ..planning.task_spec import (AGENT_IN_REGION, AGENT_IN_ROOM, BLOCK_IN_REGION, BLOCK_IN_ROOM, Atom,
                                   RewardFunction, parse_reward_function)
from .corpus import CorpusError, Example, read_lines

# Level-0 names of the functions that also exist at the higher levels (README of cleanup-rss2017).
ACROSS_LEVELS = {AGENT_IN_ROOM: AGENT_IN_REGION, BLOCK_IN_ROOM: BLOCK_IN_REGION}
LEVEL_GROUP = re.compile(r"^L(\d+)$")


class LabelError(CorpusError):
    """A label that is not a reward function of its level; the message names file and line."""


def level_of(group: str) -> int:
    """The hierarchy level a corpus group names: ``L2`` -> 2."""
    match = LEVEL_GROUP.match(group)
    if match is None:
        raise CorpusError(f"corpus group {group!r} names no level: reward-function corpora are L0, L1, L2, ...")
    return int(match.group(1))


def across_levels(reward: str, level: int) -> str:
    """The same goal written in ``level``'s vocabulary (``agentInRoom`` at L0, ``agentInRegion`` above)."""
    rf = parse_reward_function(reward)
    if level == 0:
        back = {v: k for k, v in ACROSS_LEVELS.items()}
        return str(RewardFunction(tuple(Atom(back.get(a.function, a.function), a.args) for a in rf.atoms)))
    return str(RewardFunction(tuple(Atom(ACROSS_LEVELS.get(a.function, a.function), a.args) for a in rf.atoms)))


def load_label_space(corpus: str | Path) -> dict[int, tuple[str, ...]]:
    """Every reward function per level from the ``Lk.commands`` files of a corpus directory (empty if none)."""
    folder = Path(corpus) if Path(corpus).is_dir() else Path(corpus).parent
    space = {}
    for path in sorted(folder.glob("L*.commands")):
        level = level_of(path.stem)
        labels = []
        for number, line in enumerate(read_lines(path), start=1):
            if not line.strip():
                continue
            try:
                labels.append(str(parse_reward_function(line)))
            except ValueError as err:
                raise LabelError(f"{path}:{number}: {err}") from None
        space[level] = tuple(labels)
    return space


def reward_label(example: Example, known: dict[int, set[str]]) -> tuple[int, str]:
    """The level an example's group names and its label as a reward function of that level; a bad one
    raises :class:`LabelError` naming file and line. ``known``: the listed reward functions per level
    (levels without a list are checked by grammar only)."""
    level = level_of(example.group)
    try:
        reward = str(parse_reward_function(example.label))
    except ValueError as err:
        raise LabelError(f"{example.where}: {err}") from None
    if level in known and reward not in known[level]:
        raise LabelError(f"{example.where}: unknown reward function {reward!r} at level {level} "
                         f"(not among the {len(known[level])} listed in L{level}.commands)")
    return level, reward
