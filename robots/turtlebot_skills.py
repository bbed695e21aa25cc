"""The Turtlebot's skills: leaf subtasks of the Cleanup AMDP turned into motion.

- :class:`Navigate` (``agentToRegion``): an OMPL Reeds-Shepp path for the
  robot's footprint against the walls and the block, timed by ruckig and
  tracked by a Kanayama controller.
- :class:`GridStep` and :class:`BackAway`: one closed-loop cell move, and the
  short reverse that frees the footprint after repeated failures.
- :class:`~.turtlebot_push.PushBlock` (``blockToRegion``), in its own module.

Each skill is stepped at the control rate with an :class:`Observation` and
returns a (v, omega) command and its status; it holds still
only while it waits for a plan (which runs off the control tick).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from ..planning.motion.occupancy import Footprint, OccupancyMap, Rectangle
from ..planning.motion.paths import Path, PathPlanningFailure, plan_path
from ..planning.motion.se2 import wrap_angle
from ..planning.motion.timing import TimedPath, time_path
from ..planning.motion.tracking import StraightLineController, TurnController, UnicycleTracker
from ..planning.deferred import deferred_call
from .skills import Observation, Skill, SkillStatus
from .turtlebot import TURTLEBOT_FOOTPRINT


@dataclass(frozen=True)
class SkillConfig:
    v_max: float = 0.2
    push_v_max: float = 0.12
    a_max: float = 0.5
    j_max: float = 2.0
    omega_max: float = 1.5
    turning_radius: float = 0.15
    push_turning_radius: float = 0.25
    margin: float = 0.02
    push_margin: float = 0.01
    approach_clearance: float = 0.05
    door_lead_in: float = 0.25
    keep_out_margin: float = 0.02
    plan_edge_checks: int = 1500
    plan_time_s: float = 5.0
    engage_distance: float = 0.16
    release_distance: float = 0.12
    goal_tolerance: float = 0.05
    replan_error: float = 0.12
    settle_s: float = 1.5


class FollowPath:
    """Track one timed path; report when its end is reached or tracking is lost."""

    def __init__(self, timed: TimedPath, start_time: float, tracker: UnicycleTracker, config: SkillConfig):
        self.timed, self.start, self.tracker, self.config = timed, start_time, tracker, config

    def step(self, obs: Observation) -> tuple[tuple[float, float], SkillStatus]:
        t = obs.time - self.start
        ref = self.timed.sample(min(t, self.timed.duration))
        error = float(np.hypot(*(ref.pose[:2] - obs.robot[:2])))
        if error > self.config.replan_error:
            return (0.0, 0.0), SkillStatus.FAILED
        if t >= self.timed.duration:
            yaw_error = abs(wrap_angle(ref.pose[2] - obs.robot[2]))
            if (error < self.config.goal_tolerance and yaw_error < 0.2) or t > self.timed.duration + self.config.settle_s:
                return (0.0, 0.0), SkillStatus.DONE
        return self.tracker.command(obs.robot, ref), SkillStatus.RUNNING


class MotionSkill(Skill):
    """A Turtlebot skill that plans paths (through :func:`deferred_call`, off the control tick) and tracks them."""

    def __init__(self, world: OccupancyMap, config: SkillConfig, seed: int):
        self.world, self.config, self.seed = world, config, seed
        self.tracker = UnicycleTracker(v_max=config.v_max, omega_max=config.omega_max)
        self.path: Path | None = None
        self.plans = 0
        self.failure: str | None = None

    def _plan(self, footprint: Footprint, world: OccupancyMap, start, goals, space: str, radius: float,
              margin: float | None = None) -> Path:
        self.plans += 1
        return deferred_call(plan_path, world, footprint, tuple(float(v) for v in start), list(goals), space=space,
                             turning_radius=radius, margin=self.config.margin if margin is None else margin,
                             time_limit=self.config.plan_time_s, max_edge_checks=self.config.plan_edge_checks,
                             seed=self.seed + self.plans)

    def _timed(self, path: Path, v_max: float) -> TimedPath:
        return time_path(path, v_max=v_max, a_max=self.config.a_max, j_max=self.config.j_max, omega_max=self.config.omega_max)


def block_obstacles(blocks: Mapping[str, np.ndarray], size: float, exclude: Sequence[str] = ()) -> list[Rectangle]:
    return [Rectangle(p[0], p[1], p[2], size / 2, size / 2) for name, p in blocks.items() if name not in exclude]


class Navigate(MotionSkill):
    """Drive to the first reachable of ``goals`` (poses in W) along a Reeds-Shepp path."""

    name = "navigate"
    footprint = TURTLEBOT_FOOTPRINT
    """The outline the path is planned for (a subclass plans for another robot's)."""

    def __init__(self, world, config, seed, goals: Sequence[tuple[float, float, float]], block_size: float):
        super().__init__(world, config, seed)
        self.goals, self.block_size = list(goals), block_size
        self._follow: FollowPath | None = None
        self._attempts = 0

    def step(self, obs):
        if self._follow is None:
            if self._attempts >= 3:
                return (0.0, 0.0), SkillStatus.FAILED
            self._attempts += 1
            world = self.world.with_obstacles(block_obstacles(obs.objects, self.block_size))
            try:
                self.path = self._plan(self.footprint, world, obs.robot, self.goals, "reeds_shepp",
                                       self.config.turning_radius)
            except PathPlanningFailure as err:
                self.failure = str(err)
                return (0.0, 0.0), SkillStatus.FAILED
            self._follow = FollowPath(self._timed(self.path, self.config.v_max), obs.time, self.tracker, self.config)
        command, status = self._follow.step(obs)
        if status is SkillStatus.FAILED:
            self._follow = None
            return (0.0, 0.0), SkillStatus.RUNNING
        return command, status


def straight_move(start: np.ndarray, distance: float, speed: float) -> StraightLineController:
    """A closed-loop one-cell-style move of ``distance`` m along the current heading (negative: reverse)."""
    return StraightLineController(tuple(float(v) for v in start), distance, v_max=speed, tolerance=0.01)


HEADING_YAW = {"east": 0.0, "north": math.pi / 2, "west": math.pi, "south": -math.pi / 2}


class GridStep(MotionSkill):
    """A level-0 grid action: quarter turn(s) to face ``direction``, then a closed-loop one-cell move.

    Refuses (fails) when the turn or the move would sweep the footprint into a
    wall: with the prongs, point turns are impossible in most places.
    """

    name = "grid step"
    completes_after_goal = True

    def __init__(self, world, config, seed, direction: str, cell_size: float):
        super().__init__(world, config, seed)
        self.direction, self.cell_size = direction, cell_size
        self._turn: TurnController | None = None
        self._move: StraightLineController | None = None

    def _sweep_is_free(self, pose: np.ndarray, target_yaw: float) -> bool:
        turn = wrap_angle(target_yaw - pose[2])
        yaws = pose[2] + np.linspace(0.0, float(turn), 16)
        turning = np.column_stack([np.full(16, pose[0]), np.full(16, pose[1]), yaws])
        ahead = np.array([pose[0] + self.cell_size * math.cos(target_yaw), pose[1] + self.cell_size * math.sin(target_yaw), target_yaw])
        return bool(self.world.free_mask(TURTLEBOT_FOOTPRINT, np.vstack([turning, ahead]), 0.0).all())

    def step(self, obs):
        target_yaw = HEADING_YAW[self.direction]
        if self._turn is None:
            if not self._sweep_is_free(obs.robot, target_yaw):
                self.failure = f"no room to turn {self.direction} and move one cell at {np.round(obs.robot, 2)}"
                return (0.0, 0.0), SkillStatus.FAILED
            self._turn = TurnController(target_yaw, omega_max=self.config.omega_max)
        if self._move is None:
            step = self._turn.command(obs.robot)
            if not step.done:
                return (step.v, step.omega), SkillStatus.RUNNING
            self._move = straight_move(obs.robot, self.cell_size, self.config.v_max)
        step = self._move.command(obs.robot)
        return ((step.v, step.omega), SkillStatus.DONE if step.done else SkillStatus.RUNNING)


class BackAway(MotionSkill):
    """Recovery after repeated failures: reverse a short way, closed loop, to free the footprint.

    Only where the reversed footprint stays free in ``world`` (walls, and the
    rooms the current leaf keeps out of); otherwise it ends at once, unmoved.
    """

    name = "back away"

    def __init__(self, world, config, seed, distance: float = 0.15):
        super().__init__(world, config, seed)
        self.distance = distance
        self._move: StraightLineController | None = None

    def step(self, obs):
        if self._move is None:
            c, s = math.cos(obs.robot[2]), math.sin(obs.robot[2])
            back = np.linspace(0.0, -self.distance, 16)
            sweep = np.column_stack([obs.robot[0] + back * c, obs.robot[1] + back * s, np.full(16, obs.robot[2])])
            if not self.world.free_mask(TURTLEBOT_FOOTPRINT, sweep, 0.0).all():
                return (0.0, 0.0), SkillStatus.DONE
            self._move = straight_move(obs.robot, -self.distance, 0.1)
            self._until = obs.time + 4.0
        step = self._move.command(obs.robot)
        if step.done or obs.time > self._until:
            return (0.0, 0.0), SkillStatus.DONE
        return (step.v, step.omega), SkillStatus.RUNNING
