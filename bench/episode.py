"""Run one episode on a station: simulate until each task ends, with pluggable success checks and perturbations.

:func:`run_station_episode` advances the station's simulator in control
periods, optionally paced to wall clock. Before each period every
perturbation may act (:mod:`.perturbations`: Figure 3.6's block lift, the
table's scripted person, the soak's goal schedule); after it, the task ends
on the planner's error, on the skill executor giving up on a leaf (the
skill's reason), on the first verdict of its success checks (:mod:`.checks`;
by default a Cleanup goal's: the planner's verdict and the true poses in
the goal regions) or at its sim-time limit. Several task specs run one after
another in the same simulation, until one fails. The report has sim and
wall time, planner tick times, the subtasks it went through and the
executor's typed skill events. :func:`random_starts` draws the seeded
episodes of ``groundplan bench turtlebot``.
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

from ..planning.task_spec import TaskSpec
from ..robots import robot_module
from ..robots.skills import SkillEvent
from ..systems.station import AGENT, Station, build_station
from ..worlds.scenario import Scenario, Start
from .checks import GoalReached
from .episode_state import Episode, SuccessCheck, TaskResult
from .perturbations import BLOCK_CLEARANCE, EpisodePerturbation


@dataclass
class EpisodeReport:
    """A whole episode: success is every task given succeeding; ``reason`` and ``true_goal_holds`` are the last
    task's; ``events`` are the skill executor's typed events, oldest first."""

    success: bool
    true_goal_holds: bool
    sim_s: float
    wall_s: float
    reason: str
    tick_ms: np.ndarray
    stack_history: list[tuple[float, tuple[str, ...]]]
    events: list[SkillEvent]
    perturbed_at: float | None = None
    trajectory: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))
    tasks: list[TaskResult] = field(default_factory=list)
    plan_waits: int = 0

    @property
    def failures(self) -> list[str]:
        """Every skill failure and give-up, as "leaf: reason"."""
        return [str(e) for e in self.events if e.reason]

    @property
    def realtime_factor(self) -> float:
        return self.sim_s / self.wall_s if self.wall_s > 0 else math.inf


def run_station_episode(station_or_scenario: Station | Scenario, specs: Sequence[TaskSpec] | None = None,
                        seed: int = 0, checks: Sequence[SuccessCheck] | None = None,
                        perturbations: Sequence[EpisodePerturbation] = (), max_sim_s: float | None = None,
                        pace: bool = False, meshcat: Meshcat | None = None, record_html: str | None = None,
                        record_trajectory: bool = True,
                        on_stack: Callable[[float, tuple[str, ...]], None] | None = None,
                        on_task: Callable[[int, TaskSpec], None] | None = None,
                        on_end: Callable[[object], None] | None = None) -> EpisodeReport:
    """Run ``specs`` (default: the scenario's task; none: the perturbations give the tasks) one after another.

    A scenario is built into a station (``meshcat``, ``seed``). ``checks``
    default to :class:`.checks.GoalReached`; ``max_sim_s`` (default the
    scenario's; ``math.inf``: none) limits each task. ``pace`` paces the
    simulation to wall clock; plans then arrive when the worker finishes
    them, otherwise at their modelled sim-time latency (deterministic).
    ``record_html`` writes a self-contained Meshcat replay; ``record_trajectory``
    keeps (t, robot x, y, yaw, first block x, y) every period; ``on_stack(t,
    stack)`` is told of every change of the planner's task stack,
    ``on_task(index, spec)`` of every task given, ``on_end(context)`` sees the
    final root Context.
    """
    station = station_or_scenario if isinstance(station_or_scenario, Station) else build_station(
        station_or_scenario, meshcat=meshcat, seed=seed)
    queue = list(specs) if specs is not None else [station.scenario.task_spec()]
    checks = list(checks) if checks is not None else [GoalReached()]
    limit = max_sim_s if max_sim_s is not None else station.scenario.max_sim_s
    context = station.create_context(queue[0] if queue else None, blocking=not pace)
    simulator = Simulator(station.diagram, context)
    simulator.set_target_realtime_rate(1.0 if pace else 0.0)
    if station.visualizer is not None and record_html:
        station.visualizer.StartRecording()
    simulator.Initialize()
    episode = Episode(station, context, checks, on_task)
    first_block = next(iter(station.block_joints), None)
    period = 1.0 / station.robot.control_rate_hz
    trajectory, shown = [], 0
    wall0 = time.perf_counter()
    def idle() -> bool:
        """No task runs and none will be given: the episode is over."""
        return episode.spec is None and not any(p.more_tasks for p in perturbations)

    while True:
        if episode.spec is None and queue and all(t.success for t in episode.tasks):
            episode.give_task(queue.pop(0))
        if idle():
            break
        for perturbation in perturbations:
            perturbation.step(episode)
        if idle():
            break
        simulator.AdvanceTo(context.get_time() + period)
        history = episode.planner.history
        if on_stack is not None and shown < len(history):
            for entry in history.since(shown):
                on_stack(*entry)
            shown = len(history)
        if record_trajectory:
            block = episode.true_pose(first_block) if first_block else np.full(3, np.nan)
            trajectory.append((context.get_time(), *episode.true_pose(AGENT), block[0], block[1]))
        verdict = episode.verdict(limit) if episode.spec is not None else None
        if verdict is not None:
            episode.end_task(verdict)
    wall = time.perf_counter() - wall0
    if station.visualizer is not None and record_html:
        station.visualizer.StopRecording()
        station.visualizer.PublishRecording()
        with open(record_html, "w") as f:
            f.write(station.meshcat.StaticHtml())
    if on_end is not None:
        on_end(context)
    memory, executor, results = episode.planner, station.executor.memory(context), episode.tasks
    last = results[-1] if results else TaskResult(None, False, False, "no task was given", 0.0, context.get_time())
    acted = [p.acted_at[0] for p in perturbations if p.acted_at]
    return EpisodeReport(success=bool(results) and not queue and all(r.success for r in results),
                         true_goal_holds=last.true_goal_holds, sim_s=context.get_time(), wall_s=wall,
                         reason=last.reason, tick_ms=np.asarray(list(memory.tick_wall_s)) * 1e3,
                         stack_history=list(memory.history), events=list(executor.events),
                         perturbed_at=min(acted) if acted else None, trajectory=np.asarray(trajectory),
                         tasks=results, plan_waits=executor.plan_waits)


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

