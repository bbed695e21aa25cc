"""The corridor world kind: boxes of free floor whose union the walls line, for learned symbols (dissertation ch. 7).

A corridor world (``kind: corridor``) has no rooms and no blocks: a robot
drives it by the symbols it learned from demonstrations
(:mod:`groundplan.symbols`), and a scenario's task comes from the command
line, not the file. Its geometry is :class:`~groundplan.planning.domains.corridor.CorridorMap`;
its symbolic state is the agent's continuous pose (x, y, yaw), to
:data:`RESOLUTION`, which continuous symbol planning reads.
"""

# No `from __future__ import annotations`: Drake's yaml_load_typed needs real type objects.
import functools
import typing
from dataclasses import dataclass, field

import numpy as np

from ..planning.domains.cleanup import AGENT, X, Y
from ..planning.domains.corridor import YAW, Box, CorridorMap
from ..planning.motion.occupancy import Rectangle
from ..planning.oomdp import ObjectInstance, OOState
from .cleanup import OverheadCamera, check_overhead_camera
from .files import immutable, positive
from .schema import ScenarioError

CORRIDOR = "corridor"
"""The one region of a corridor world: anywhere on its free floor."""
RESOLUTION = 0.01
"""A corridor world's state keeps the agent's pose to 1 cm and 0.01 rad."""


@immutable
@dataclass
class Corridor:
    """A box of free floor in a corridor world (W, m); touching or overlapping corridors open into each other."""

    x0: float = 0.0
    y0: float = 0.0
    x1: float = 0.0
    y1: float = 0.0


@immutable
@dataclass
class CorridorWorld:
    """Corridors (boxes of free floor, W frame) lined by walls ``wall_thickness`` thick and ``wall_height`` high."""

    kind: str = "corridor"
    name: str = ""
    wall_thickness: float = 0.05
    wall_height: float = 0.4
    corridors: typing.List[Corridor] = field(default_factory=list)
    overhead_camera: OverheadCamera = field(default_factory=OverheadCamera)

    needs_task = False
    """A corridor scenario's commands come from the command line (symbol sequences), not from its file."""
    blocks = ()
    labels: typing.ClassVar[dict] = {}

    @functools.cached_property
    def corridor_map(self) -> CorridorMap:
        """The corridor geometry (its walls as segments); raises ``ValueError`` for corridors that do not join."""
        return CorridorMap(self.name, tuple(Box(c.x0, c.y0, c.x1, c.y1) for c in self.corridors), self.wall_thickness)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return self.corridor_map.bounds

    def wall_rectangles(self) -> list[Rectangle]:
        return self.corridor_map.wall_rectangles()

    def floor_patches(self) -> list[tuple[str, Rectangle]]:
        """(colour, rectangle) of each corridor's floor, for pictures (W frame)."""
        return [("grey", Rectangle((k.x0 + k.x1) / 2, (k.y0 + k.y1) / 2, 0.0, (k.x1 - k.x0) / 2, (k.y1 - k.y0) / 2))
                for k in self.corridors]

    def wall_facings(self) -> tuple:
        """None: a corridor's walls are all one colour."""
        return ()

    def region_of(self, x: float, y: float) -> str | None:
        """:data:`CORRIDOR` anywhere on the free floor, else None."""
        return CORRIDOR if bool(self.corridor_map.is_free(x, y)) else None

    def formula_propositions(self) -> tuple[str, ...] | None:
        return None

    def state_template(self, agent: str = "agent0", at: tuple[float, float, float] | None = None) -> OOState:
        x, y, yaw = at if at is not None else (0.0, 0.0, 0.0)
        return OOState([ObjectInstance(agent, AGENT, x=float(x), y=float(y), yaw=float(yaw))])

    def ground_state(self, agent: str, poses: typing.Mapping[str, np.ndarray], template: OOState) -> OOState | None:
        """The agent's pose (x, y, yaw to :data:`RESOLUTION`); None until it is seen."""
        pose = poses.get(agent)
        if pose is None:
            return None
        return template.replace(template.object(agent).with_values(
            **{key: round(float(v) / RESOLUTION) * RESOLUTION for key, v in zip((X, Y, YAW), pose)}))

    def validate(self, where: str) -> None:
        positive(where, wall_thickness=self.wall_thickness, wall_height=self.wall_height)
        check_overhead_camera(self.overhead_camera, where)
        if not self.corridors:
            raise ScenarioError(f"{where}: corridors: a corridor world needs at least one corridor")
        try:
            self.corridor_map
        except ValueError as err:
            raise ScenarioError(f"{where}: corridors: {err}") from None
