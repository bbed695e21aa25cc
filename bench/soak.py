"""Soak: one Turtlebot diagram driven for hours of sim time, a random goal every few minutes, random pushes.

A long run finds what short episodes hide: state that grows without bound
(logs, caches, Meshcat-free systems that still keep history), a planner that
stops answering after many preemptions, a failure that leaves the station
unable to take the next task. :func:`run_soak` builds the station of a
Cleanup scenario once (headless) and, every ``goal_every_s`` of sim time,
gives the planner a new random goal (the block, or the robot, into a room
of a random colour), preempting whatever runs; on a random half of the
goals, a person lifts the block out of the prongs mid-push (Figure 3.6,
:func:`.episode.move_block_if_due`). Each goal's outcome (success, or the
failure with its reason) and the process's resident memory, sampled at
every goal, are reported; ``groundplan bench soak`` prints and plots them.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from pydrake.systems.analysis import Simulator

from ..planning.domains.cleanup_binding import bind_goal
from ..planning.task_spec import parse_goal
from .episode import move_block_if_due
from ..worlds.scenario import Perturbation, Scenario
from ..systems.station import build_station


@dataclass
class SoakGoal:
    """One goal of the soak: when it was given (sim s), when it ended, and how."""

    goal: str
    given_s: float
    ended_s: float
    success: bool
    reason: str
    pushed: bool


@dataclass
class SoakReport:
    goals: list[SoakGoal] = field(default_factory=list)
    memory: list[tuple[float, float, float]] = field(default_factory=list)  # (sim s, wall s, resident MB)
    sim_s: float = 0.0
    wall_s: float = 0.0

    @property
    def growth_mb(self) -> float:
        """Resident memory at the end minus after the first goal (the station and its caches built)."""
        return self.memory[-1][2] - self.memory[min(1, len(self.memory) - 1)][2] if self.memory else 0.0


def resident_mb() -> float:
    """This process's resident set size (MB), from ``/proc/self/statm``."""
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def random_goal(scenario: Scenario, rng: np.random.Generator) -> str:
    """The block or the robot into a room of a random colour of the scenario's world."""
    colours = sorted({room.colour for room in scenario.world_data.rooms})
    colour = colours[int(rng.integers(len(colours)))].capitalize()
    blocks = [b.name for b in scenario.world_data.blocks]
    if blocks and rng.random() < 0.5:
        return f"blockInRoom {blocks[int(rng.integers(len(blocks)))]} roomIs{colour}"
    return f"agentInRoom agent0 roomIs{colour}"


def run_soak(scenario: Scenario, sim_s: float, goal_every_s: float = 180.0, push_chance: float = 0.5,
             seed: int = 0, on_goal: Callable[[SoakGoal, float], None] | None = None) -> SoakReport:
    """Drive ``scenario``'s station for ``sim_s`` of sim time (see the module docstring); deterministic in ``seed``."""
    if scenario.perturbation is None:
        scenario = scenario.replace(perturbation=Perturbation())
    rng = np.random.default_rng(seed)
    station = build_station(scenario, seed=seed)
    template = scenario.world_data.state_template()
    period = 1.0 / station.robot.control_rate_hz
    report = SoakReport()
    wall0 = time.perf_counter()
    goal = random_goal(scenario, rng)
    spec = parse_goal(goal)
    bind_goal(spec, template)
    context = station.create_context(spec, blocking=True)
    simulator = Simulator(station.diagram, context)
    simulator.set_target_realtime_rate(0.0)
    simulator.Initialize()
    report.memory.append((0.0, 0.0, resident_mb()))
    while sim_s - context.get_time() > period / 2:
        given = context.get_time()
        window_end = min(given + goal_every_s, sim_s)
        push = bool(rng.random() < push_chance)
        pushed_at, outcome = None, None
        while window_end - context.get_time() > period / 2:
            simulator.AdvanceTo(min(context.get_time() + period, window_end))
            memory = station.planner.memory(context)
            if outcome is None and memory.spec == spec and (memory.error or memory.done):
                outcome = SoakGoal(goal, given, context.get_time(), memory.error is None and memory.success,
                                   memory.error or memory.task.status.reason, pushed_at is not None)
            if push and pushed_at is None and outcome is None:
                pushed_at = move_block_if_due(station, context)
        if outcome is None:
            memory = station.planner.memory(context)
            doing = " > ".join(memory.history.last()[1]) if memory.history else "no subtask"
            outcome = SoakGoal(goal, given, context.get_time(), False,
                               f"not reached within {goal_every_s:g} s of sim time (then: {doing})",
                               pushed_at is not None)
        report.goals.append(outcome)
        report.memory.append((context.get_time(), time.perf_counter() - wall0, resident_mb()))
        if on_goal is not None:
            on_goal(outcome, report.memory[-1][2])
        goal = random_goal(scenario, rng)
        spec = parse_goal(goal)
        bind_goal(spec, template)
        station.set_task(context, spec)
    report.sim_s, report.wall_s = context.get_time(), time.perf_counter() - wall0
    return report
