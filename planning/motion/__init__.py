"""Motion layer: occupancy and footprints, OMPL paths, ruckig timing, tracking.

Pure numpy/scipy plus OMPL and ruckig; nothing here imports ``pydrake.systems``.
"""

from .occupancy import Footprint, OccupancyMap, Rectangle
from .paths import Path, PathPlanningFailure, plan_path
from .se2 import wrap_angle
from .timing import Reference, TimedPath, time_path
from .tracking import Command, StraightLineController, TurnController, UnicycleTracker

__all__ = [
    "Command",
    "Reference",
    "StraightLineController",
    "TimedPath",
    "TurnController",
    "UnicycleTracker",
    "time_path",
    "Footprint",
    "OccupancyMap",
    "Path",
    "PathPlanningFailure",
    "Rectangle",
    "plan_path",
    "wrap_angle",
]
