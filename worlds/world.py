"""The world protocol: what every kind of world declares, so nothing outside its module branches on its class.

A world is robot-independent data read from a file that names its kind
(``kind: cleanup | corridor | table``, :mod:`.kinds`). Each kind is one
module: :mod:`.cleanup` (rooms, doorways and pushable blocks),
:mod:`.corridor` (boxes of free floor, for learned symbols), :mod:`.table`
(a table with a bin and an aside area, blocks a person puts down). The
station asks a world for what differs (its regions, the propositions its
formulas use, its symbolic state) and looks its Drake parts up by ``kind``
(:mod:`groundplan.systems.world_parts`); a robot says which kinds it fits
(:attr:`groundplan.robots.base.RobotModule.world_kinds`).
"""

from __future__ import annotations

from typing import Iterable, Mapping, Protocol

import numpy as np

from ..planning.oomdp import OOState


class World(Protocol):
    """Every world kind."""

    kind: str
    """``cleanup``, ``corridor`` or ``table``: declared by the world's file."""
    name: str
    needs_task: bool
    """Whether a scenario in this world must give its task (a corridor scenario's come from the command line)."""

    def region_of(self, x: float, y: float) -> str | None:
        """The named region (room, doorway, corridor, bin, aside, table) containing (x, y) in W, or None."""

    def formula_propositions(self) -> tuple[str, ...] | None:
        """The propositions LTL formulas over this world may use (declared, they win over operator letters)."""

    def validate(self, where: str) -> None:
        """Refuse a world that cannot be built, naming ``where`` (its file) and the key."""


class PlanarWorld(World, Protocol):
    """A world a mobile base drives in, seen from above: walls, a symbolic state projected from planar poses."""

    overhead_camera: object
    blocks: tuple

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the map in W."""

    def wall_rectangles(self) -> list:
        """Every wall slab once (W frame)."""

    def floor_patches(self) -> list:
        """(colour, rectangle) floor areas (rooms, corridors), for pictures."""

    def wall_facings(self) -> Iterable[tuple[str, str, object]]:
        """(region, colour, rectangle) coloured facings of the walls, if any."""

    def state_template(self, agent: str = "agent0", at: tuple[float, float, float] | None = None) -> OOState:
        """The symbolic state's objects, the agent at ``at`` (x, y, yaw in W) when given."""

    def ground_state(self, agent: str, poses: Mapping[str, np.ndarray], template: OOState) -> OOState | None:
        """The symbolic state of planar ``poses`` (entity name -> x, y, yaw in W); None until all are seen."""
