"""Each robot's side of the symbol pipeline, as data: its behaviours, its demonstrator, its scanner, its features.

One pipeline (:mod:`.recorder`, :mod:`.pipeline`, :mod:`.planning`) runs on
every robot; what differs is written down here (dissertation ch. 7):

- the Turtlebot (7.4): five behaviours (turns on the spot, the corridor's
  end, straight then left or right at the intersection), twist at 20 Hz,
  its LIDAR (270 degrees) at 30 Hz on the base's centre, symbols learned on
  the whole scan in metres (DBSCAN eps 4 m), skills of at least 1 s;
- the Movo (7.4-7.5): five behaviours (straight then left or right at the
  intersection, holonomic turns in place, go to the intersection), twist at
  45 Hz (its (v_x, omega) logged, as published), its front LIDAR at 15 Hz
  on the base's front edge, symbols learned on the forward 90 degrees of
  the scan, skills under 0.5 s dropped, DBSCAN min 5 as published. The
  published eps 88 does not fit our features: in centimetres (90 rays
  clipped at 2 m) a straight skill's ends at one crossing have their 5th
  nearest neighbour 80-110 cm away, a turn's 140-330 cm (the demonstrator's
  3-degree turn noise moves the grazing rays along the corridor walls), so
  at eps 88 most turn ends are noise: 3 symbols of 7-45 ends, the in-place
  turns reach none, 36% success planned on the unseen maps. We use eps 200
  (cm): 3 symbols (the straight skill's end at a crossing, the left and the
  right turn's), 97% planned success (``bench symbols --robot movo``). Each
  skill ends in one kind of place here, so eps only has to keep outliers out.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..planning.domains.corridor import BEHAVIOURS, MOVO_BEHAVIOURS
from ..planning.motion.raycast import ScanModel
from ..grounding.seq2seq.training import TrainingConfig
from .classifiers import SymbolConfig
from .hmm import StickyHmmConfig
from .pipeline import PipelineConfig
from .recorder import ExpertConfig


@dataclass(frozen=True)
class DemoRobot:
    """A robot's behaviours, its scripted demonstrator, its scanner, its symbol features and minimum skill length;
    ``demonstrations`` is its published training set's size."""

    name: str
    behaviours: tuple[str, ...]
    expert: ExpertConfig
    scanner: ScanModel
    symbols: SymbolConfig
    min_skill_s: float
    demonstrations: int

    def pipeline_config(self, seed: int = 0, kernel: str = "rbf", eps: float | None = None,
                        min_skill_s: float | None = None, epochs: int = 40) -> PipelineConfig:
        """The pipeline's configuration for this robot, seeded, with any of its defaults overridden."""
        symbols = dataclasses.replace(self.symbols, kernel=kernel, **({} if eps is None else {"eps": eps}))
        return PipelineConfig(hmm=StickyHmmConfig(seed=seed), symbols=symbols,
                              training=TrainingConfig(epochs=epochs, batch_size=16, seed=seed),
                              min_skill_s=self.min_skill_s if min_skill_s is None else min_skill_s)


TURTLEBOT = DemoRobot("turtlebot", BEHAVIOURS, ExpertConfig(), ScanModel(), SymbolConfig(), 1.0, 26)
MOVO = DemoRobot(
    "movo", MOVO_BEHAVIOURS,
    ExpertConfig(control_hz=45.0, v_max=0.3, omega_max=0.8, a_max=1.0, k_lateral=0.8, holonomic=True),
    ScanModel(rate_hz=15.0, offset_x=0.22),
    SymbolConfig(eps=200.0, min_samples=5, crop_deg=90.0, feature_scale=100.0), 0.5, 75)
DEMO_ROBOTS = {r.name: r for r in (TURTLEBOT, MOVO)}


def demo_robot(name: str) -> DemoRobot:
    """The symbol pipeline's description of robot ``name``; an unknown one raises KeyError naming the known."""
    try:
        return DEMO_ROBOTS[name]
    except KeyError:
        raise KeyError(f"no symbol-learning robot {name!r} (known: {', '.join(DEMO_ROBOTS)})") from None
