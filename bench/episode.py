"""Run one episode on a station: simulate until each task ends or time runs out.

:func:`run_episode` advances the station's simulator in control periods,
optionally paced to wall clock, applies the Figure 3.6 perturbation (a person
lifts the block out of the prongs and puts it elsewhere) and reports success
(the planner's root goal holds in the projected state, and the true poses
lie in the goal regions), sim and wall time, planner tick times and the
subtasks it went through. Several task specs run one after another in the
same simulation. :func:`random_starts` draws the seeded episodes of
``groundplan bench turtlebot``.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
from pydrake.geometry import Meshcat
from pydrake.systems.analysis import Simulator

from ..planning.domains.cleanup_binding import bind_goal
from ..planning.task_spec import GoalSpec, TaskSpec
from ..robots import robot_module
from ..robots.turtlebot import body_pose_2d
from ..robots.turtlebot_push import PushBlock
from ..worlds.scenario import Perturbation, Scenario, Start
from ..systems.station import AGENT, Station, build_station


BLOCK_CLEARANCE = 0.45
"""How far from every wall line random blocks are placed (m): the robot must fit behind a block to push it."""


@dataclass
class TaskResult:
    """How one task of an episode ended: success is the planner's verdict and the ground truth."""

    spec: TaskSpec
    success: bool
    true_goal_holds: bool
    reason: str
    ended_at: float


@dataclass
class EpisodeReport:
    success: bool
    true_goal_holds: bool
    sim_s: float
    wall_s: float
    reason: str
    tick_ms: np.ndarray
    stack_history: list[tuple[float, tuple[str, ...]]]
    skill_log: list[tuple[float, str, str]]
    failures: list[str]
    perturbed_at: float | None = None
    trajectory: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))
    tasks: list[TaskResult] = field(default_factory=list)
    plan_waits: int = 0

    @property
    def realtime_factor(self) -> float:
        return self.sim_s / self.wall_s if self.wall_s > 0 else math.inf


def _goal_regions(station: Station, spec: TaskSpec) -> list[tuple[str, str]]:
    """(entity, region) pairs of a goal spec, for the ground-truth check (none for steps and formulas)."""
    if not isinstance(spec, GoalSpec) or spec.step is not None:
        return []
    props = bind_goal(spec, station.world.state_template(AGENT))
    return [tuple(p.arguments) for p in props]


def _perturb_target(scenario: Scenario, robot: np.ndarray, block: np.ndarray) -> tuple[float, float]:
    """Where the person puts the block: the given point, or the spot of its room farthest from the robot
    (0.1 m farther from the walls than :data:`BLOCK_CLEARANCE`)."""
    p = scenario.perturbation or Perturbation()
    if p.x is not None and p.y is not None:
        return p.x, p.y
    world = scenario.world_data
    room = world.region_of(block[0], block[1])
    if room not in world.layout.rooms:
        room = world.rooms[0].name
    r, c = world.layout.rooms[room], world.cell_size
    margin = BLOCK_CLEARANCE + 0.1
    xs = np.linspace(r.left * c + margin, r.right * c - margin, 9)
    ys = np.linspace(r.bottom * c + margin, r.top * c - margin, 5)
    candidates = np.array([(x, y) for x in xs for y in ys])
    far = np.hypot(candidates[:, 0] - robot[0], candidates[:, 1] - robot[1])
    x, y = candidates[int(np.argmax(far))]
    return float(x), float(y)


def move_block_if_due(station: Station, root_context) -> float | None:
    """Figure 3.6's person: once the robot has pushed a block for the scenario's ``after_push_s``, lift it
    out of the prongs and put it elsewhere (:func:`_perturb_target`); returns when it happened, else None."""
    skill = station.executor.memory(root_context).skill
    after = (station.scenario.perturbation or Perturbation()).after_push_s
    now = root_context.get_time()
    if not (isinstance(skill, PushBlock) and skill.phase == "push" and skill.pushed_for(now) >= after):
        return None
    plant = station.plant
    plant_context = plant.GetMyContextFromRoot(root_context)
    base = plant.GetBodyByName(station.robot_model.base_body, station.robot_model.instance)
    block_body = plant.GetBodyByName("block", plant.GetModelInstanceByName(skill.block))
    robot = body_pose_2d(plant.EvalBodyPoseInWorld(plant_context, base))
    block = body_pose_2d(plant.EvalBodyPoseInWorld(plant_context, block_body))
    x, y = _perturb_target(station.scenario, robot, block)
    station.set_block_pose(root_context, skill.block, x, y, 0.0)
    return now


def run_episode(scenario: Scenario, seed: int = 0, perturb: bool = False, meshcat: Meshcat | None = None,
                realtime: bool = False, specs: Sequence[TaskSpec] | None = None, record_html: str | None = None,
                on_stack: Callable[[float, tuple[str, ...]], None] | None = None,
                station: Station | None = None, on_task: Callable[[int, TaskSpec], None] | None = None,
                on_end: Callable[[object], None] | None = None) -> EpisodeReport:
    """Simulate ``scenario`` until its task (or each of ``specs`` in turn, in the same simulation) ends.

    ``realtime`` paces the simulation to wall clock; plans then arrive when
    the worker finishes them, otherwise at their modelled sim-time latency
    (deterministic). ``record_html`` writes a self-contained Meshcat replay; ``on_end(context)`` sees the
    final root Context (what the station's systems logged).
    """
    if perturb and scenario.perturbation is None:
        scenario = scenario.replace(perturbation=Perturbation())
    station = station or build_station(scenario, meshcat=meshcat, seed=seed)
    specs = list(specs) if specs else [scenario.task_spec()]
    context = station.create_context(specs[0], blocking=not realtime)
    simulator = Simulator(station.diagram, context)
    simulator.set_target_realtime_rate(1.0 if realtime else 0.0)
    if station.visualizer is not None and record_html:
        station.visualizer.StartRecording()
    simulator.Initialize()
    plant, plant_context = station.plant, station.plant.GetMyMutableContextFromRoot(context)
    base = plant.GetBodyByName(station.robot_model.base_body, station.robot_model.instance)
    block_bodies = {name: plant.GetBodyByName("block", plant.GetModelInstanceByName(name)) for name in station.block_joints}
    period = 1.0 / station.robot.control_rate_hz
    perturbed_at, shown, results = None, 0, []
    trajectory = []
    wall0 = time.perf_counter()
    for index, spec in enumerate(specs):
        if index:
            station.set_task(context, spec)
        if on_task is not None:
            on_task(index, spec)
        finished_at, deadline = None, context.get_time() + scenario.max_sim_s
        while context.get_time() < deadline:
            simulator.AdvanceTo(context.get_time() + period)
            memory = station.planner.memory(context)
            robot = body_pose_2d(plant.EvalBodyPoseInWorld(plant_context, base))
            blocks = [body_pose_2d(plant.EvalBodyPoseInWorld(plant_context, b)) for b in block_bodies.values()]
            first = blocks[0] if blocks else np.full(3, np.nan)
            trajectory.append((context.get_time(), *robot, first[0], first[1]))
            if on_stack is not None and shown < len(memory.history):
                for entry in list(memory.history)[shown:]:
                    on_stack(*entry)
                shown = len(memory.history)
            skill = station.executor.memory(context).skill
            if memory.spec != spec:
                continue  # the planner has not taken the new task yet (its next tick does)
            if memory.error or (memory.done and (skill is None or context.get_time() > (finished_at or 1e18) + 5.0)):
                break
            if memory.done and finished_at is None:
                finished_at = context.get_time()
            if perturb and perturbed_at is None:
                perturbed_at = move_block_if_due(station, context)
        memory = station.planner.memory(context)
        truth = memory.success
        for entity, region in _goal_regions(station, spec) if memory.error is None else []:
            body = base if entity == AGENT else block_bodies[entity]
            final = body_pose_2d(plant.EvalBodyPoseInWorld(plant_context, body))
            truth = truth and station.world.region_of(final[0], final[1]) == region
        reason = memory.error or (memory.task.status.reason if memory.task is not None and memory.done else
                                  f"time out after {scenario.max_sim_s:.0f} s of sim time")
        results.append(TaskResult(spec, memory.success and truth, truth, reason, context.get_time()))
        if not results[-1].success:
            break
    wall = time.perf_counter() - wall0
    if station.visualizer is not None and record_html:
        station.visualizer.StopRecording()
        station.visualizer.PublishRecording()
        with open(record_html, "w") as f:
            f.write(station.meshcat.StaticHtml())
    if on_end is not None:
        on_end(context)
    memory = station.planner.memory(context)
    executor = station.executor.memory(context)
    last = results[-1]
    return EpisodeReport(success=len(results) == len(specs) and all(r.success for r in results),
                         true_goal_holds=last.true_goal_holds, sim_s=context.get_time(), wall_s=wall,
                         reason=last.reason, tick_ms=np.asarray(list(memory.tick_wall_s)) * 1e3,
                         stack_history=list(memory.history), skill_log=list(executor.log),
                         failures=list(executor.failures), perturbed_at=perturbed_at,
                         trajectory=np.asarray(trajectory), tasks=results, plan_waits=executor.plan_waits)


def random_starts(scenario: Scenario, seed: int, block_room: str | None = None,
                  block_clearance: float = BLOCK_CLEARANCE, robot_outside: Sequence[str] = ()) -> Scenario:
    """A seeded episode: the robot anywhere its module allows, with any heading, outside the rooms
    ``robot_outside``; the world's first block (if any) in ``block_room`` (default: the first room).

    The block is at least ``block_clearance`` from every wall line: the robot
    can only push, so it must fit behind the block (the grid domain's pull
    has no counterpart on this robot).
    """
    rng = np.random.default_rng(seed)
    world, module = scenario.world_data, robot_module(scenario.robot)
    xmin, ymin, xmax, ymax = world.bounds
    c = world.cell_size
    r = world.layout.rooms[block_room or world.rooms[0].name]
    for _ in range(1000):
        blocks = list(world.blocks)
        if blocks:
            bx = rng.uniform(r.left * c + block_clearance, r.right * c - block_clearance)
            by = rng.uniform(r.bottom * c + block_clearance, r.top * c - block_clearance)
            blocks[0] = dataclasses.replace(blocks[0], x=float(bx), y=float(by),
                                            yaw_deg=math.degrees(float(rng.uniform(-0.3, 0.3))))
        rx, ry, yaw = rng.uniform(xmin, xmax), rng.uniform(ymin, ymax), rng.uniform(-math.pi, math.pi)
        if world.region_of(rx, ry) in (None, *robot_outside):
            continue
        if blocks and math.hypot(rx - blocks[0].x, ry - blocks[0].y) < 0.45:
            continue
        placed = dataclasses.replace(world, blocks=blocks)
        start = Start(float(rx), float(ry), math.degrees(float(yaw)))
        if module.check_start(placed, start, margin=0.03) is None:
            return scenario.replace(start=start, world_data=placed)
    raise RuntimeError(f"no free start found for seed {seed}")

