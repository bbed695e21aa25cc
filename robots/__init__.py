"""Robots (one module each): models built into a MultibodyPlant, their drivers, sensors and skills.

:data:`ROBOTS` is the registry: a robot's name and the module and class that
define it, one line a robot. A module is imported when its robot is first
asked for, so naming the robots (``--help``, an unknown ``--robot``) loads
no robot's model code.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import TYPE_CHECKING

from ..worlds.scenario import Scenario, read_scenario
from ..worlds.schema import ScenarioError

if TYPE_CHECKING:
    from .base import RobotModule

ROBOTS: dict[str, str] = {
    "turtlebot": "turtlebot_module.TurtlebotModule",
    "baxter": "baxter_module.BaxterModule",
    "movo": "movo_module.MovoModule",
    "panda": "panda_module.PandaModule",
}
"""Robot name -> ``module.Class`` of its robot module in this package."""


def robot_module(name: str) -> "RobotModule":
    """The robot module called ``name``; an unknown name raises KeyError listing the known ones."""
    if name not in ROBOTS:
        raise KeyError(f"no robot {name!r} (known: {', '.join(ROBOTS)})")
    module, _, cls = ROBOTS[name].rpartition(".")
    return getattr(importlib.import_module(f"{__name__}.{module}"), cls)()


def check_robot(scenario: Scenario) -> Scenario:
    """``scenario`` if its robot exists, fits its world and may start where it says; else :class:`ScenarioError`
    naming the file and the key."""
    where = scenario.source or scenario.name
    try:
        module = robot_module(scenario.robot)
    except KeyError as err:
        raise ScenarioError(f"{where}: robot: {err.args[0]}") from None
    problem = module.fits(scenario.world_data)
    if problem:
        raise ScenarioError(f"{where}: robot {scenario.robot!r} does not fit world "
                            f"{scenario.world_data.name!r}: {problem}")
    problem = module.check_start(scenario.world_data, scenario.start)
    if problem:
        raise ScenarioError(f"{where}: start: {problem}")
    return scenario


def load_scenario(name_or_path: str | Path | None = None, robot: str | None = None) -> Scenario:
    """An embedded scenario by name or a scenario YAML file, checked against its robot; ``robot`` swaps it."""
    return check_robot(read_scenario(name_or_path, robot))
