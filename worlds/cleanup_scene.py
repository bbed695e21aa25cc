"""The static world of a continuous Cleanup World as an SDF model.

Walls (collision and grey visuals), each room's wall facings in its colour
(blue walls mark the blue room) and the floor, generated from the world
data so that the same code builds any room layout.
"""

from __future__ import annotations

from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from ..planning.motion.occupancy import Rectangle
from .world import PlanarWorld

RGBA = {
    "red": "0.85 0.2 0.2 1", "green": "0.2 0.7 0.3 1", "blue": "0.2 0.35 0.9 1", "yellow": "0.95 0.85 0.2 1",
    "orange": "0.95 0.55 0.15 1", "purple": "0.6 0.3 0.75 1", "grey": "0.55 0.55 0.55 1", "white": "0.95 0.95 0.95 1",
}
WALL_RGBA = "0.7 0.7 0.68 1"
FLOOR_RGBA = "0.93 0.92 0.88 1"


def _box(kind: str, name: str, rect: Rectangle, z: float, height: float, rgba: str | None = None, extra: str = "") -> str:
    material = f"<material><diffuse>{rgba}</diffuse></material>" if rgba else ""
    return (f'<{kind} name="{name}"><pose>{rect.cx:.5f} {rect.cy:.5f} {z:.5f} 0 0 {rect.yaw:.5f}</pose>'
            f"<geometry><box><size>{2 * rect.half_length:.5f} {2 * rect.half_width:.5f} {height:.5f}</size></box></geometry>"
            f"{material}{extra}</{kind}>")


def world_sdf(world: PlanarWorld) -> str:
    """The static world (walls, facings, floor) as SDF text."""
    h = world.wall_height
    friction = ("<drake:proximity_properties><drake:mu_dynamic>0.3</drake:mu_dynamic>"
                "<drake:mu_static>0.3</drake:mu_static></drake:proximity_properties>")
    parts = []
    for i, rect in enumerate(world.wall_rectangles()):
        parts.append(_box("collision", f"wall{i}", rect, h / 2, h, extra=friction))
        parts.append(_box("visual", f"wall{i}", rect, h / 2, h, WALL_RGBA))
    for i, (room, colour, rect) in enumerate(world.wall_facings()):
        parts.append(_box("visual", f"{room}_facing{i}", rect, h / 2 + 0.001, h + 0.002, RGBA.get(colour, WALL_RGBA)))
    xmin, ymin, xmax, ymax = world.bounds
    floor = Rectangle((xmin + xmax) / 2, (ymin + ymax) / 2, 0.0, (xmax - xmin) / 2 + 0.1, (ymax - ymin) / 2 + 0.1)
    parts.append(_box("visual", "floor", floor, -0.005, 0.01, FLOOR_RGBA))
    body = "\n      ".join(parts)
    return f"""<?xml version="1.0"?>
<sdf version="1.9">
  <model name="cleanup_world">
    <static>true</static>
    <link name="walls">
      {body}
    </link>
  </model>
</sdf>
"""


def add_world(plant: MultibodyPlant, world: PlanarWorld):
    """Add the world's static world to ``plant``; returns its model instance."""
    instance, = Parser(plant).AddModelsFromString(world_sdf(world), "sdf")
    return instance
