"""Robots (one module each): models built into a MultibodyPlant, their drivers, sensors and skills."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Callable

from ..worlds.scenario import Scenario, read_scenario
from ..worlds.schema import ScenarioError

if TYPE_CHECKING:
    from .base import RobotModule


def _turtlebot() -> "RobotModule":
    from .turtlebot_module import TurtlebotModule

    return TurtlebotModule()


def _baxter() -> "RobotModule":
    from .baxter_module import BaxterModule

    return BaxterModule()


def _movo() -> "RobotModule":
    from .movo_module import MovoModule

    return MovoModule()


ROBOTS: dict[str, Callable[[], "RobotModule"]] = {"turtlebot": _turtlebot, "baxter": _baxter, "movo": _movo}


def robot_module(name: str) -> "RobotModule":
    """The robot module called ``name``; an unknown name raises KeyError listing the known ones."""
    try:
        return ROBOTS[name]()
    except KeyError:
        raise KeyError(f"no robot {name!r} (known: {', '.join(ROBOTS)})") from None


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
