"""The multi-level Cleanup corpus, in one pass: its files read, each label checked and lifted, once.

A corpus directory holds ``Lk.en``/``Lk.ml`` pairs, commands at level ``k``
of the AMDP hierarchy and their grounded reward functions, and optionally
``Lk.commands``, every reward function of the level (Arumugam et al., RSS
2017). :func:`load_multilevel_corpus` reads the lines
(:mod:`.corpus`), checks each label against its level
(:mod:`.reward_functions`) and lifts it in the corpus's world
(:mod:`groundplan.planning.domains.cleanup_binding`), giving the typed examples every classifier trains on and
the label space they predict over.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Sequence

from ..planning.domains.cleanup import CleanupLayout
from ..planning.domains.cleanup_scenarios import TASKS
from ..planning.oomdp import OOState
from .corpus import load_parallel
from ..planning.domains.cleanup_binding import BindingError, lift
from .prediction import LiftedExample
from .reward_functions import load_label_space, reward_label
from .vocabulary import LabelSpace

# The Cleanup configuration the crowd workers saw (cleanup-rss2017/README.md).
CORPUS_SCENARIO = "cleanup-rss2017"


@lru_cache(maxsize=None)
def corpus_layout() -> CleanupLayout:
    return CleanupLayout(TASKS[CORPUS_SCENARIO].config)


def corpus_world() -> OOState:
    """The initial state of the corpus's world: the objects its reward functions name."""
    return corpus_layout().initial_state()


@dataclass(frozen=True)
class MultiLevelCorpus:
    """Where a corpus came from, its lifted examples (file order) and their label space."""

    path: Path
    examples: tuple[LiftedExample, ...]
    labels: LabelSpace


def load_multilevel_corpus(path: str | Path, world: OOState | None = None) -> MultiLevelCorpus:
    """Read, check and lift a multi-level corpus (``world``: the corpus's world by default).

    A label that is not a reward function of its level raises
    :class:`~.reward_functions.LabelError`, one the world cannot lift a
    :class:`~groundplan.planning.domains.cleanup_binding.BindingError`; both name file and line.
    """
    world = corpus_world() if world is None else world
    listed = load_label_space(path)
    known = {level: set(rewards) for level, rewards in listed.items()}
    lifted: dict[str, str] = {}
    examples = []
    for example in load_parallel(path):
        level, reward = reward_label(example, known)
        if reward not in lifted:
            try:
                lifted[reward] = str(lift(reward, world))
            except BindingError as err:
                raise type(err)(f"{example.where}: {err}") from None
        examples.append(LiftedExample(example.text, level, lifted[reward], example.where))
    return MultiLevelCorpus(Path(path), tuple(examples), label_space_of(listed, examples, world))


def label_space_of(label_space: dict[int, Sequence[str]], examples: Sequence[LiftedExample],
                   world: OOState | None = None) -> LabelSpace:
    """Every listed reward function of every level, lifted, plus any level/goal the examples use."""
    world = corpus_world() if world is None else world
    pairs = {(level, str(lift(reward, world))) for level, rewards in label_space.items() for reward in rewards}
    pairs |= {(e.level, e.lifted) for e in examples}
    return LabelSpace.from_pairs(pairs)
