"""Soak: one Turtlebot diagram driven for hours of sim time, a random goal every few minutes, random pushes.

A long run finds what short episodes hide: state that grows without bound
(logs, caches, Meshcat-free systems that still keep history), a planner that
stops answering after many preemptions, a failure that leaves the station
unable to take the next task. :func:`run_soak` is a configuration of
:func:`.episode.run_station_episode`: it builds the station of a Cleanup
scenario once (headless) and its :class:`GoalSchedule`, every
``goal_every_s`` of sim time, gives the planner a new random goal (the
block, or the robot, into a room of a random colour), preempting whatever
runs; on a random half of the goals, a person lifts the block out of the
prongs mid-push (Figure 3.6, :class:`.perturbations.BlockLift`). Each goal's outcome (success, or the
failure with its reason) and the process's resident memory, sampled at
every goal, are reported; ``groundplan bench soak`` prints and plots them.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

import numpy as np

from ..planning.domains.cleanup_binding import bound
from ..planning.task_spec import parse_goal
from ..systems.station import build_station
from ..worlds.scenario import Scenario
from .checks import PlannerVerdict, Verdict
from .episode import run_station_episode
from .perturbations import BlockLift, EpisodePerturbation

if TYPE_CHECKING:
    from .episode import Episode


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


class GoalSchedule(EpisodePerturbation):
    """The soak's person at the keyboard: every ``every_s`` of sim time (until ``sim_s``) ends the goal that
    runs, if it has not ended ("not reached"), samples resident memory into ``report``, tells ``on_goal`` of
    the goal's outcome, and gives a new random goal; each goal arms ``lift`` with chance ``push_chance``."""

    def __init__(self, scenario: Scenario, sim_s: float, every_s: float, push_chance: float,
                 rng: np.random.Generator, lift: BlockLift, report: SoakReport,
                 on_goal: Callable[[SoakGoal, float], None] | None):
        self.scenario, self.sim_s, self.every_s, self.push_chance = scenario, sim_s, every_s, push_chance
        self.rng, self.lift, self.report, self.on_goal = rng, lift, report, on_goal
        self.next_at: float | None = None
        self.finished = False
        self.goals: list[str] = []
        self.acted_at: list[float] = []
        self.wall0 = time.perf_counter()

    @property
    def more_tasks(self) -> bool:
        return not self.finished

    def step(self, episode: "Episode") -> None:
        now = episode.now
        if self.next_at is None:
            self.report.memory.append((0.0, 0.0, resident_mb()))
        elif self.next_at - now > 0.5 / episode.station.robot.control_rate_hz:
            return
        else:
            self._close(episode)
        if self.sim_s - now > 0.5 / episode.station.robot.control_rate_hz:
            goal = random_goal(self.scenario, self.rng)
            spec = bound(parse_goal(goal), episode.symbolic_state())
            self.lift.armed = bool(self.rng.random() < self.push_chance)
            self.goals.append(goal)
            self.acted_at.append(now)
            episode.give_task(spec)
        else:
            self.finished = True
        self.next_at = min(now + self.every_s, self.sim_s)

    def _close(self, episode: "Episode") -> None:
        """The window's end: the goal's outcome (ended by now, or not reached) and a memory sample."""
        if episode.spec is not None:
            history = episode.planner.history
            doing = " > ".join(history.last()[1]) if history else "no subtask"
            episode.end_task(Verdict(False, f"not reached within {self.every_s:g} s of sim time (then: {doing})"))
        task = episode.tasks[-1]
        pushed = any(task.given_at <= t <= task.ended_at for t in self.lift.acted_at)
        outcome = SoakGoal(self.goals[-1], task.given_at, task.ended_at, task.success, task.reason, pushed)
        self.report.goals.append(outcome)
        self.report.memory.append((episode.now, time.perf_counter() - self.wall0, resident_mb()))
        if self.on_goal is not None:
            self.on_goal(outcome, self.report.memory[-1][2])


def run_soak(scenario: Scenario, sim_s: float, goal_every_s: float = 180.0, push_chance: float = 0.5,
             seed: int = 0, on_goal: Callable[[SoakGoal, float], None] | None = None) -> SoakReport:
    """Drive ``scenario``'s station for ``sim_s`` of sim time (see the module docstring); deterministic in ``seed``."""
    report = SoakReport()
    lift = BlockLift(armed=False)
    schedule = GoalSchedule(scenario, sim_s, goal_every_s, push_chance, np.random.default_rng(seed), lift, report,
                            on_goal)
    episode = run_station_episode(build_station(scenario, seed=seed), specs=[], seed=seed, checks=[PlannerVerdict()],
                                  perturbations=[schedule, lift], max_sim_s=math.inf, record_trajectory=False)
    report.sim_s, report.wall_s = episode.sim_s, time.perf_counter() - schedule.wall0
    return report
