"""Scenarios as data: a world, a robot, its start and its task (the MIT manipulation course's ``Scenario``).

A scenario names a world (:mod:`.kinds`: robot-independent, of the kind its
file declares) and a robot (by its registry name, :mod:`groundplan.robots`), the robot's start pose, the task (a goal or an
LTL formula, parsed at this edge into the typed task spec), the plant
(Drake's ``MultibodyPlantConfig``), the planner's rate and modelled latency,
the robot's LIDAR and the Figure 3.6 perturbation; a corridor scenario also
writes down each behaviour's ground truth (``behaviours``: the region the
robot must end in, dissertation ch. 7). Scenario files are YAML 1.2
read by Drake's ``yaml_load_typed`` (:mod:`.files`: unknown keys and wrong
types refused), with this layer's checks on top (values, budget, the task
against the world); the robot's own checks (it exists, fits the world, its
start is free) are the robot layer's, :func:`groundplan.robots.load_scenario`,
since worlds/ never imports robots/. Embedded scenarios live in
``models/scenarios/`` and are addressed by name.
"""

# No `from __future__ import annotations`: Drake's yaml_load_typed needs real type objects.
import dataclasses
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path

from pydrake.multibody.plant import MultibodyPlantConfig

from ..planning.domains.cleanup_binding import BindingError, bound
from ..planning.domains.corridor import ALL_BEHAVIOURS, Box, GoalRegion
from ..planning.task_spec import GoalSpec, TaskSpec, TaskSpecError, parse_formula_spec, parse_goal
from .files import SCENARIOS, immutable, positive, read_yaml, resolve_embedded
from .kinds import load_world
from .schema import ScenarioError, check_budget
from .world import World

DEFAULT_SCENARIO = "cleanup-3room"


@immutable
@dataclass
class Start:
    """The robot's start pose in W."""

    x: float = 0.0
    y: float = 0.0
    yaw_deg: float = 0.0

    @property
    def yaw(self) -> float:
        return math.radians(self.yaw_deg)


@immutable
@dataclass
class ScenarioTask:
    """Exactly one of ``goal`` (a reward function, lifted or grounded) or ``ltl`` (prefix or infix)."""

    goal: str = ""
    ltl: str = ""
    gltl_mu: typing.Optional[float] = None


@immutable
@dataclass
class Lidar:
    enabled: bool = True
    rays: int = 270
    fov_deg: float = 270.0
    range_max: float = 5.6
    noise_std: float = 0.01
    rate_hz: float = 30.0


@immutable
@dataclass
class Perturbation:
    """Figure 3.6: after ``after_push_s`` of pushing, a person lifts the block and puts it elsewhere
    (at (x, y) when both are given, else at the free spot of its room farthest from the robot)."""

    after_push_s: float = 3.0
    x: typing.Optional[float] = None
    y: typing.Optional[float] = None


@immutable
@dataclass
class BehaviourGoal:
    """A behaviour's ground truth in a corridor scenario: the robot ends in the box (x0, y0)-(x1, y1) (W, m)
    heading within ``yaw_tol_deg`` of ``yaw_deg`` (:class:`groundplan.planning.domains.corridor.GoalRegion`);
    the scripted demonstrator's route: ``straight_m`` ahead from the start, then a turn of ``turn_deg``
    (left positive)."""

    x0: float = 0.0
    y0: float = 0.0
    x1: float = 0.0
    y1: float = 0.0
    yaw_deg: float = 0.0
    yaw_tol_deg: float = 30.0
    straight_m: float = 0.0
    turn_deg: float = 0.0

    def region(self) -> GoalRegion:
        return GoalRegion(Box(self.x0, self.y0, self.x1, self.y1), self.yaw_deg, self.yaw_tol_deg)


@immutable
@dataclass
class Scenario:
    """Everything a station is built from. ``world`` names an embedded world or a world file."""

    name: str = ""
    world: str = ""
    robot: str = "turtlebot"
    start: Start = field(default_factory=Start)
    task: ScenarioTask = field(default_factory=ScenarioTask)
    plant: MultibodyPlantConfig = field(default_factory=lambda: MultibodyPlantConfig(time_step=0.004))
    planner_rate_hz: float = 10.0
    planning_latency_s: float = 0.1
    max_sim_s: float = 300.0
    skill_retries: int = 9
    """How many times a leaf's failed skill is started again before the task fails with the skill's reason (the
    executor runs the robot's recovery skill after failures 3, 5, 7 and 9: four chances).
    With 3, ``bench turtlebot --episodes 10`` fell from 20/20 to 16/20: its doorway pushes that went through
    only after 5 to 7 failed tries (and two recoveries) were given up on."""
    lidar: Lidar = field(default_factory=Lidar)
    perturbation: typing.Optional[Perturbation] = None
    behaviours: typing.Dict[str, BehaviourGoal] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.world_data: World | None = None
        self.source = ""
        self.bound_task: TaskSpec | None = None

    def task_spec(self) -> TaskSpec | None:
        """The scenario's task as a typed spec: parsed at the edge and a goal bound to the world's objects, once,
        when the scenario was checked (:func:`validate`)."""
        return self.bound_task

    def replace(self, **changes) -> "Scenario":
        """A copy with some fields changed (``start=Start(...)``, ``world_data=...``), validated again."""
        world = changes.pop("world_data", self.world_data)
        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        values.update(changes)
        copy = Scenario(**values)
        copy.source = self.source
        copy.world_data = world
        validate(copy)
        return copy


def task_spec_of(task: ScenarioTask, world: World, where: str) -> TaskSpec | None:
    """The task's spec; None for a scenario without one where the world needs none (a corridor world's
    commands come from the command line)."""
    if not task.goal and not task.ltl and not world.needs_task:
        return None
    if bool(task.goal) == bool(task.ltl):
        raise ScenarioError(f"{where}: give exactly one of goal or ltl")
    try:
        if task.goal:
            return parse_goal(task.goal)
        semantics = "gltl" if task.gltl_mu is not None else "exact"
        return parse_formula_spec(task.ltl, world.formula_propositions(), semantics,
                                  task.gltl_mu if task.gltl_mu is not None else 0.99)
    except (TaskSpecError, ValueError) as err:
        raise ScenarioError(f"{where}: {err}") from None


def embedded_scenarios() -> list[str]:
    return sorted(p.stem for p in SCENARIOS.glob("*.yaml"))


def read_scenario(name_or_path: str | Path | None = None, robot: str | None = None) -> Scenario:
    """An embedded scenario by name or a scenario YAML file, its world loaded, checked at this layer;
    ``robot`` swaps its robot (checked against it by :func:`groundplan.robots.load_scenario`)."""
    path = resolve_embedded(name_or_path or DEFAULT_SCENARIO, SCENARIOS, "scenario")
    scenario = read_yaml(path, Scenario, "scenario")
    scenario.source = str(path)
    if not scenario.world:
        raise ScenarioError(f"{path}: missing key 'world' (an embedded world's name or a world file)")
    world_ref = scenario.world
    if not Path(world_ref).is_absolute() and (path.parent / world_ref).exists():
        world_ref = str(path.parent / world_ref)
    try:
        scenario.world_data = load_world(world_ref)
    except ScenarioError as err:
        raise ScenarioError(f"{path}: world: {err}") from None
    if robot is not None:
        scenario.robot = robot
    validate(scenario)
    return scenario


def validate(scenario: Scenario) -> None:
    """The scenario's own values, its budget, its behaviours and its task against its world."""
    where = scenario.source or scenario.name
    positive(where, planner_rate_hz=scenario.planner_rate_hz, max_sim_s=scenario.max_sim_s,
              **{"plant.time_step": scenario.plant.time_step})
    if scenario.planning_latency_s < 0:
        raise ScenarioError(f"{where}: planning_latency_s must not be negative")
    try:
        check_budget(scenario)
    except ScenarioError as err:
        raise ScenarioError(f"{where}: {err}") from None
    for name, goal in scenario.behaviours.items():
        if name not in ALL_BEHAVIOURS:
            raise ScenarioError(f"{where}: behaviours: {name!r} is no behaviour (known: {', '.join(ALL_BEHAVIOURS)})")
        if not (goal.x1 > goal.x0 and goal.y1 > goal.y0):
            raise ScenarioError(f"{where}: behaviours: {name}: the box ({goal.x0}, {goal.y0})-({goal.x1}, {goal.y1}) "
                                "is empty")
    spec = task_spec_of(scenario.task, scenario.world_data, f"{where}: task")
    if isinstance(spec, GoalSpec):
        try:
            spec = bound(spec, scenario.world_data.state_template())
        except BindingError as err:
            raise ScenarioError(f"{where}: task: {err}") from None
    scenario.bound_task = spec
