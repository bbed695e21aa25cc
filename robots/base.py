"""The robot module protocol: what a robot brings to the one station builder (design card, Station).

A robot module adds its model to the plant, connects its drivers (the
system behind its command port), adds its sensors with their mounts and
rates, and supplies its skill table and control rate; it says whether it
fits a world and where it may start. :func:`groundplan.systems.station.build_station`
builds any robot's diagram from these; Turtlebot, Baxter and Movo are three
modules, not three stations. ``Scenario``, ``World`` and ``Start`` in the annotations are the
dataclasses of :mod:`groundplan.worlds.scenario` and :mod:`groundplan.worlds.cleanup` (not imported:
the systems import the robots).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Mapping

from pydrake.math import RigidTransform

from ..planning.motion.occupancy import Footprint
from ..planning.motion.raycast import ScanModel
from ..worlds.scenario import Scenario, Start
from ..worlds.world import World
from .skills import SkillFactory, SkillTable

if TYPE_CHECKING:
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.systems.framework import DiagramBuilder, InputPort, OutputPort


@dataclass(frozen=True)
class RobotModel:
    """What a robot put into the plant: its model instance, the body its tag and base pose refer to, its joints."""

    instance: Any
    base_body: str
    joints: Mapping[str, Any]


@dataclass(frozen=True)
class TagMount:
    """The fiducial tag on the robot, seen by the overhead camera: id, edge (m) and pose X_BT on the base body."""

    tag_id: int
    size: float
    X_BT: RigidTransform


@dataclass(frozen=True)
class LidarMount:
    """A planar LIDAR on body ``body`` at ``height`` m above its frame and ``forward`` m ahead of it, configured
    by the scenario's ``lidar`` section (rays, field of view, range, noise, rate; ``rate_hz``, when set, is the
    robot's own sensor rate and wins); the station builds it."""

    body: str
    height: float
    forward: float = 0.0
    rate_hz: float | None = None

    def X_BS(self) -> RigidTransform:
        """The sensor's pose in the body's frame."""
        return RigidTransform([self.forward, 0.0, self.height])


@dataclass(frozen=True)
class WristCameraMount:
    """A wrist camera on body ``body`` at pose ``X_BC``, rendered only when the robot's driver asks for a scan
    (``scan_request``, a 1-wide output port: a new non-zero value is a new scan); the station builds it
    (:class:`groundplan.systems.wrist_perception.WristPerception`) and exports ``detections``,
    ``scan_count`` and ``scan_camera``."""

    body: str
    scan_request: Any
    X_BC: RigidTransform = RigidTransform()


@dataclass(frozen=True)
class LidarLocalisationMount:
    """Localisation by ICP on the robot's LIDAR ``lidar`` against the world's map, seeded by the odometry of the
    planar joint ``planar_joint``; ``outline`` (length, width, m) is the box drawn at the estimate. The station
    builds it (:class:`groundplan.systems.lidar_localisation.LidarLocaliser`) and exports ``localisation``
    (detections of the robot's tag, which replace the overhead camera's) and ``pose_estimate``."""

    lidar: str
    planar_joint: str
    outline: tuple[float, float]


@dataclass(frozen=True)
class DemoDefaults:
    """What ``groundplan demo --robot NAME`` runs when nothing else is given: the robot's scenario, and a
    command with the grounder that reads it (None: the scenario's own task)."""

    scenario: str
    command: str | None = None
    grounder: str | None = None


@dataclass(frozen=True)
class SymbolProfile:
    """The robot's side of symbol learning (dissertation ch. 7), as data the symbol pipeline reads
    (:func:`groundplan.symbols.robots.demo_robot`): the behaviours it demonstrates, its scripted demonstrator
    (:class:`groundplan.symbols.recorder.ExpertConfig` fields), the scanner its symbols see, the symbol
    features (:class:`groundplan.symbols.classifiers.SymbolConfig` fields), the shortest skill kept, its
    published training set's size and the demonstrations its default model is trained on; ``published``
    holds the paper's figures (symbols found, translation accuracy) the benchmark prints beside ours."""

    behaviours: tuple[str, ...]
    scanner: ScanModel
    demonstrator: Mapping[str, Any] = field(default_factory=dict)
    features: Mapping[str, Any] = field(default_factory=dict)
    min_skill_s: float = 1.0
    demonstrations: int = 26
    default_demonstrations: int = 150
    published: Mapping[str, Any] = field(default_factory=dict)


class RobotModule(ABC):
    """One robot. Subclasses set ``name``, ``control_rate_hz``, ``command_size`` (a zero command holds the
    robot still) and ``tag``."""

    name: str
    control_rate_hz: float
    command_size: int
    tag: TagMount
    hand: str | None = None
    """The body of the robot's working hand (a scripted person keeps clear of it), or None."""
    gripper_closed_m: float | None = None
    """The finger opening (m) below which the robot's gripper has closed, on a block or on nothing (None: it has
    no gripper); the table's projection reads it to know a grasp was tried."""
    footprint: Footprint | None = None
    """A mobile base's outline for planning (None: the base is welded)."""
    demo: DemoDefaults
    """What ``groundplan demo`` runs with this robot."""
    symbol_profile: SymbolProfile | None = None
    """How the robot learns symbols from demonstrations (None: it does not)."""

    world_kinds: tuple[str, ...] = ()
    """The kinds of world (:attr:`groundplan.worlds.world.World.kind`) the robot works in."""

    def fits(self, world: World) -> str | None:
        """Why this robot cannot work in ``world``, or None: by default, whether it works in that kind of world
        (a module adds what else it needs, such as doorways its body passes)."""
        if world.kind in self.world_kinds:
            return None
        return f"it works in {' or '.join(self.world_kinds)} worlds, and {world.name!r} is a {world.kind} world"

    @abstractmethod
    def check_start(self, world: World, start: Start, margin: float = 0.0) -> str | None:
        """Why the robot cannot start at ``start`` in ``world`` (``margin`` m clear of walls), or None."""

    @abstractmethod
    def add_model(self, plant: "MultibodyPlant", scenario: Scenario) -> RobotModel:
        """Add the robot to ``plant`` (before Finalize), at the scenario's start by default."""

    @abstractmethod
    def set_start(self, plant: "MultibodyPlant", model: RobotModel, plant_context, x: float, y: float,
                  yaw: float) -> None:
        """Put the robot's base at (x, y, yaw) in W, at rest, in ``plant_context``."""

    @abstractmethod
    def add_drivers(self, builder: "DiagramBuilder", plant: "MultibodyPlant", model: RobotModel) -> "InputPort":
        """Add the driver systems after Finalize; returns the command input port (``command_size`` wide)."""

    def lidar_mounts(self, scenario: Scenario) -> Mapping[str, LidarMount]:
        """The robot's planar LIDARs by the name the diagram exports their ranges under."""
        return {}

    def add_sensors(self, builder: "DiagramBuilder", plant: "MultibodyPlant", scene_graph, model: RobotModel,
                    scenario: Scenario, seed: int) -> Mapping[str, "OutputPort"]:
        """Add any other sensors of the robot (cameras); returns their outputs by exported name."""
        return {}

    def wrist_camera(self) -> WristCameraMount | None:
        """The robot's wrist camera, asked after :meth:`add_drivers` (its scan request comes from a driver)."""
        return None

    def lidar_localisation(self, scenario: Scenario) -> LidarLocalisationMount | None:
        """How the robot localises itself on its LIDAR in ``scenario``, or None (the world's camera sees it)."""
        return None

    @abstractmethod
    def skill_table(self, scenario: Scenario) -> SkillTable:
        """Leaf node name -> skill factory for this robot in this scenario."""

    def recovery_skill(self, scenario: Scenario) -> SkillFactory | None:
        """The skill the executor runs after repeated failures to free the robot (built like any skill, from
        the leaf it failed at, the observation and a seed); None: the robot has none."""
        return None
