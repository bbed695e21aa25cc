"""A robot's symbol-learning profile turned into the symbol pipeline's configuration (dissertation ch. 7).

One pipeline (:mod:`.recorder`, :mod:`.pipeline`, :mod:`.planning`) runs on
every robot; what differs (its behaviours, its demonstrator, its scanner,
its symbol features, its shortest skill) is declared by the robot's own
module as a :class:`groundplan.robots.base.SymbolProfile` (the Turtlebot's
and the Movo's say why their values are what they are). :func:`demo_robot`
reads one into the configuration types of this package; the caller (the
CLI) takes the profile from the robot module, so symbols/ never imports
robots/.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Mapping

from ..grounding.seq2seq.training import TrainingConfig
from ..planning.motion.raycast import ScanModel
from .classifiers import SymbolConfig
from .hmm import StickyHmmConfig
from .pipeline import PipelineConfig
from .recorder import ExpertConfig
from .translator import EPOCHS


@dataclass(frozen=True)
class DemoRobot:
    """A robot's behaviours, its scripted demonstrator, its scanner, its symbol features and minimum skill length;
    ``demonstrations`` is its published training set's size, ``default_demonstrations`` its default model's."""

    name: str
    behaviours: tuple[str, ...]
    expert: ExpertConfig
    scanner: ScanModel
    symbols: SymbolConfig
    min_skill_s: float
    demonstrations: int
    default_demonstrations: int
    published: Mapping[str, Any]

    def pipeline_config(self, seed: int = 0, kernel: str = "rbf", eps: float | None = None,
                        min_skill_s: float | None = None, epochs: int | None = None,
                        encoder: str = "gru") -> PipelineConfig:
        """The pipeline's configuration for this robot, seeded, with any of its defaults overridden (``epochs``:
        the translator's, by default its ``encoder``'s :data:`.translator.EPOCHS`)."""
        symbols = dataclasses.replace(self.symbols, kernel=kernel, **({} if eps is None else {"eps": eps}))
        return PipelineConfig(hmm=StickyHmmConfig(seed=seed), symbols=symbols,
                              training=TrainingConfig(epochs=EPOCHS[encoder] if epochs is None else epochs,
                                                      batch_size=16, seed=seed),
                              min_skill_s=self.min_skill_s if min_skill_s is None else min_skill_s, encoder=encoder)


def demo_robot(name: str, profile) -> DemoRobot:
    """The pipeline's description of robot ``name`` from its :class:`~groundplan.robots.base.SymbolProfile`."""
    return DemoRobot(name, tuple(profile.behaviours), ExpertConfig(**profile.demonstrator), profile.scanner,
                     SymbolConfig(**profile.features), profile.min_skill_s, profile.demonstrations,
                     profile.default_demonstrations, dict(profile.published))
