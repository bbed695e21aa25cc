"""Robots (one module each): models built into a MultibodyPlant, their drivers, sensors and skills."""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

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
