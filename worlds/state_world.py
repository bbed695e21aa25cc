"""A Turtlebot scenario built from one Cleanup state in the ICRA 2018 schema (JSON lines).

The corpus's states (:mod:`groundplan.planning.domains.cleanup_json`;
Williams et al., ICRA 2018) are grids: rooms of any rectangle, one-cell
doors, blocks with a shape and a colour, an agent with a heading. This
module lays such a state out in metres as a :class:`~.cleanup.CleanupWorld` (cell
``(i, j)`` centred at ``(i, j) * cell_size`` in W, as every world is), puts
the robot at the agent's cell facing its heading, and gives the scenario the
embedded ``cleanup-3room`` scenario's robot, plant, sensors and rates, so a
parsed command can run in Drake on the very state it was given for.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..planning.domains.cleanup import AGENT, BLOCK, DOOR, ROOM
from ..planning.domains.cleanup_json import StateFormatError, config_from_json
from .scenario import Scenario, ScenarioTask, Start, read_scenario
from .cleanup import Block, CleanupWorld, Door, Room
from .schema import ScenarioError

BASE_SCENARIO = "cleanup-3room"
YAW_DEG = {"east": 0.0, "north": 90.0, "west": 180.0, "south": -90.0}


def read_state(path: str | Path) -> dict:
    """The one state a file holds (one JSON line); :class:`ScenarioError` names the file, line and key."""
    path = Path(path)
    try:
        lines = [ln for ln in path.read_text(encoding="utf-8").splitlines() if ln.strip()]
    except OSError as err:
        raise ScenarioError(f"cannot read state {path}: {err.strerror}") from None
    except UnicodeDecodeError as err:
        raise ScenarioError(f"cannot read state {path}: not UTF-8 text (byte {err.start})") from None
    if len(lines) != 1:
        raise ScenarioError(f"{path}: one state on one line expected, found {len(lines)} lines")
    try:
        data = json.loads(lines[0])
    except json.JSONDecodeError as err:
        raise ScenarioError(f"{path} line 1: not JSON ({err.msg} at column {err.colno})") from None
    try:
        config_from_json(data)
    except StateFormatError as err:
        raise ScenarioError(f"{path} line 1: {err}") from None
    return data


def world_from_state(data: dict, name: str, cell_size: float = 0.3429) -> CleanupWorld:
    """The continuous world of a corpus state; blocks at their cells' centres, tags numbered from 1."""
    objects = data["objects"]
    rooms = [Room(n, o["colour"], o["left"], o["bottom"], o["right"], o["top"])
             for n, o in sorted(objects.items()) if o["class"] == ROOM]
    doors = [Door(n, o["left"], o["bottom"]) for n, o in sorted(objects.items()) if o["class"] == DOOR]
    blocks = [Block(n, o["x"] * cell_size, o["y"] * cell_size, 0.0, 0.11, o["shape"], o["colour"], tag)
              for tag, (n, o) in enumerate(sorted((n, o) for n, o in objects.items() if o["class"] == BLOCK), 1)]
    return CleanupWorld(name=name, cell_size=cell_size, rooms=rooms, doors=doors, blocks=blocks)


def scenario_from_state(path: str | Path, robot: str | None = None) -> Scenario:
    """The scenario of the state in ``path``: its world, the robot at the agent; :class:`ScenarioError` if bad.
    The robot's own checks are :func:`groundplan.robots.check_robot`'s."""
    data = read_state(path)
    base = read_scenario(BASE_SCENARIO, robot=robot)
    world = world_from_state(data, Path(path).stem, base.world_data.cell_size)
    world.validate(str(path))
    agent = next(o for o in data["objects"].values() if o["class"] == AGENT)
    c = world.cell_size
    room = world.layout.region_at.get((agent["x"], agent["y"]))
    if room is None:
        raise ScenarioError(f"{path} line 1: the agent at ({agent['x']}, {agent['y']}) is outside every room")
    task = ScenarioTask(goal=f"agentInRegion agent0 {room}")
    return base.replace(name=Path(path).stem, world=str(path), world_data=world, task=task,
                        start=Start(agent["x"] * c, agent["y"] * c, YAW_DEG[agent["direction"]]))
