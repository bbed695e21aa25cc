"""The Turtlebot's skills: leaf subtasks of the Cleanup AMDP turned into motion.

- :class:`Navigate` (``agentToRegion``): an OMPL Reeds-Shepp path for the
  robot's footprint against the walls and the block, timed by ruckig and
  tracked by a Kanayama controller.
- :class:`PushBlock` (``blockToRegion``): approach behind the block (a
  navigation), a closed-loop straight move that takes the block between the
  prongs, a forward-only (Dubins) path for the robot-with-block footprint that
  brings the block into the target region, and a straight reverse move that
  releases it. If the block leaves the prongs (it slipped, or a person moved
  it) the skill plans again from where things are. A push under way when the
  goal comes to hold runs to its end, so a block is not left in a doorway.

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
from .turtlebot import TURTLEBOT_FOOTPRINT, held_block_x, pushing_footprint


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


class _Follow:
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
        self._follow: _Follow | None = None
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
            self._follow = _Follow(self._timed(self.path, self.config.v_max), obs.time, self.tracker, self.config)
        command, status = self._follow.step(obs)
        if status is SkillStatus.FAILED:
            self._follow = None
            return (0.0, 0.0), SkillStatus.RUNNING
        return command, status


def _straight(start: np.ndarray, distance: float, speed: float) -> StraightLineController:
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
            self._move = _straight(obs.robot, self.cell_size, self.config.v_max)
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
            self._move = _straight(obs.robot, -self.distance, 0.1)
            self._until = obs.time + 4.0
        step = self._move.command(obs.robot)
        if step.done or obs.time > self._until:
            return (0.0, 0.0), SkillStatus.DONE
        return (step.v, step.omega), SkillStatus.RUNNING


class PushBlock(MotionSkill):
    """Take ``block`` so that its centre reaches one of ``targets`` ((x, y, final yaw of the push) in W)."""

    name = "push"

    def __init__(self, world, config, seed, block: str, block_size: float, targets: Sequence[tuple[float, float, float]],
                 lead_in: float = 0.0):
        super().__init__(world, config, seed)
        self.block, self.block_size, self.targets = block, block_size, list(targets)
        self.lead_in = lead_in
        self.held_x = held_block_x(block_size)
        self.phase = "plan"
        self._approach: Navigate | None = None
        self._straight: StraightLineController | None = None
        self._follow: _Follow | None = None
        self._push_path: Path | None = None
        self._candidates: list[Path] = []
        self._lost_since: float | None = None
        self._restarts = 0
        self._push_started = 0.0

    def holds_block(self, obs: Observation) -> bool:
        """Is the block between the prongs, against (or near) the bumper?"""
        p = obs.objects[self.block]
        c, s = math.cos(obs.robot[2]), math.sin(obs.robot[2])
        dx, dy = p[0] - obs.robot[0], p[1] - obs.robot[1]
        x_B, y_B = c * dx + s * dy, -s * dx + c * dy
        return self.held_x - 0.03 < x_B < self.held_x + 0.08 and abs(y_B) < 0.05

    def _push_goals(self, lead_in: float = 0.0) -> list[tuple[float, float, float]]:
        """Robot poses that put the block on each target, ``lead_in`` m short of it along the push heading."""
        back = self.held_x + lead_in
        return [(x - back * math.cos(yaw), y - back * math.sin(yaw), yaw) for x, y, yaw in self.targets]

    def _with_lead_in(self, path: Path) -> Path:
        """Append the straight final stretch that squares the block up with its target (a doorway, say)."""
        if self.lead_in <= 0:
            return path
        x, y, yaw = path.poses[-1]
        n = max(2, int(self.lead_in / 0.01) + 1)
        d = np.linspace(0.0, self.lead_in, n)[1:]
        line = np.column_stack([x + d * math.cos(yaw), y + d * math.sin(yaw), np.full(len(d), yaw)])
        return Path(np.vstack([path.poses, line]), np.ones(len(path.poses) + len(line), dtype=int), path.goal_index)

    def _engaged_candidates(self, obs: Observation) -> list[np.ndarray]:
        """Poses with the block against the bumper, best aligned with the way to the target first."""
        p = obs.objects[self.block]
        tx, ty, _ = self.targets[0]
        toward = math.atan2(ty - p[1], tx - p[0])
        headings = sorted((toward + k * math.pi / 8 for k in range(16)), key=lambda a: abs(wrap_angle(a - toward)))
        return [np.array([p[0] - self.held_x * math.cos(a), p[1] - self.held_x * math.sin(a), wrap_angle(a)]) for a in headings]

    def _push_from(self, start: np.ndarray, footprint: Footprint, world: OccupancyMap) -> Path | None:
        """A forward-only push path from the engaged pose ``start``: straight if free, else Dubins."""
        path = self._line_push(footprint, world, start)
        if path is not None:
            return path
        try:
            return self._with_lead_in(self._plan(footprint, world, start, self._push_goals(self.lead_in), "dubins",
                                                 self.config.push_turning_radius, margin=self.config.push_margin))
        except PathPlanningFailure as err:
            self.failure = str(err)
            return None

    def _plan_push(self, obs: Observation) -> bool:
        """Push paths from up to three engaged poses, and an approach to whichever is reachable.

        Holding the block already, push from where the robot is (or back off
        and start over when no push path exists from there). Otherwise the
        approach navigates to the back-off pose of any candidate; the one it
        reaches decides the push. False if no candidate has a push path.
        """
        others = block_obstacles(obs.objects, self.block_size, exclude=(self.block,))
        pushing_world = self.world.with_obstacles(others)
        footprint = pushing_footprint(self.block_size)
        if self.holds_block(obs):
            self._push_path = self._push_from(obs.robot.copy(), footprint, pushing_world)
            if self._push_path is None:
                self.phase, self._straight = "back_off", _straight(obs.robot, -self.config.release_distance, 0.1)
            else:
                self.path = self._push_path
                self._start_push(obs)
            return True
        with_block = self.world.with_obstacles(block_obstacles(obs.objects, self.block_size))
        self._candidates = []
        for clearance in (self.config.approach_clearance, self.config.margin):
            for engaged in self._engaged_candidates(obs):
                if len(self._candidates) == 3:
                    break
                if not (pushing_world.is_free(footprint, engaged, self.config.margin)
                        and with_block.is_free(TURTLEBOT_FOOTPRINT, self._back_off(engaged), clearance)):
                    continue
                path = self._push_from(engaged, footprint, pushing_world)
                if path is not None and not any(np.allclose(path.poses[0], c.poses[0]) for c in self._candidates):
                    self._candidates.append(path)
            if self._candidates:
                break
        if not self._candidates:
            self.failure = self.failure or "no free pose behind the block"
            return False
        self.phase, self.path = "approach", self._candidates[0]
        self._approach = Navigate(self.world, self.config, self.seed + 1000 * self.plans,
                                  [tuple(self._back_off(c.poses[0])) for c in self._candidates], self.block_size)
        return True

    def _line_push(self, footprint: Footprint, world: OccupancyMap, start: np.ndarray) -> Path | None:
        """A straight push from ``start`` to a target the block can reach head-on, if one is free."""
        for tx, ty, _ in self.targets:
            heading = math.atan2(ty - start[1] - self.held_x * math.sin(start[2]), tx - start[0] - self.held_x * math.cos(start[2]))
            if abs(wrap_angle(heading - start[2])) > math.radians(20):
                continue
            end = np.array([tx - self.held_x * math.cos(heading), ty - self.held_x * math.sin(heading), heading])
            n = max(2, int(np.hypot(*(end[:2] - start[:2])) / 0.01) + 1)
            poses = np.column_stack([np.linspace(start[0], end[0], n), np.linspace(start[1], end[1], n), np.full(n, heading)])
            if world.free_mask(footprint, poses, self.config.margin).all():
                return Path(poses, np.ones(n, dtype=int))
        return None

    def _back_off(self, engaged: np.ndarray) -> np.ndarray:
        d = self.config.engage_distance
        return np.array([engaged[0] - d * math.cos(engaged[2]), engaged[1] - d * math.sin(engaged[2]), engaged[2]])

    def _start_push(self, obs: Observation) -> None:
        self.phase, self._push_started = "push", obs.time
        self._follow = _Follow(self._timed(self._push_path, self.config.push_v_max), obs.time, self.tracker, self.config)

    @property
    def completes_after_goal(self) -> bool:
        """A push under way ends at its target (the goal holds at the wall line: the block would stay in the door)."""
        return self.phase in ("push", "release")

    def pushed_for(self, now: float) -> float:
        """Seconds the current push phase has been running (0 outside it)."""
        return now - self._push_started if self.phase == "push" else 0.0

    def _restart(self) -> None:
        self._restarts += 1
        self.phase, self._lost_since = "plan", None

    def step(self, obs):
        if self._restarts > 6:
            self.failure = self.failure or "the block kept slipping away"
            return (0.0, 0.0), SkillStatus.FAILED
        if self.phase == "plan":
            if not self._plan_push(obs):
                return (0.0, 0.0), SkillStatus.FAILED
        if self.phase == "approach":
            command, status = self._approach.step(obs)
            self.path = self._approach.path
            if status is SkillStatus.FAILED:
                self.failure = self._approach.failure
                self._restart()
                return (0.0, 0.0), SkillStatus.RUNNING
            if status is SkillStatus.RUNNING:
                return command, status
            self._push_path = self._candidates[self._approach.path.goal_index]
            self.phase, self._straight = "engage", _straight(obs.robot, self.config.engage_distance + 0.02, 0.08)
            self.path = self._push_path
        if self.phase == "engage":
            step = self._straight.command(obs.robot)
            if not step.done:
                return (step.v, step.omega), SkillStatus.RUNNING
            if not self.holds_block(obs):
                self._restart()
                return (0.0, 0.0), SkillStatus.RUNNING
            self._plan_push(obs)
            if self.phase != "push":
                return (0.0, 0.0), SkillStatus.RUNNING
        if self.phase == "back_off":
            step = self._straight.command(obs.robot)
            if not step.done:
                return (step.v, step.omega), SkillStatus.RUNNING
            self._restart()
            return (0.0, 0.0), SkillStatus.RUNNING
        if self.phase == "push":
            if not self.holds_block(obs):
                self._lost_since = obs.time if self._lost_since is None else self._lost_since
                if obs.time - self._lost_since > 0.4:
                    self._restart()
                    return (0.0, 0.0), SkillStatus.RUNNING
            else:
                self._lost_since = None
            command, status = self._follow.step(obs)
            if status is SkillStatus.FAILED:
                self._restart()
                return (0.0, 0.0), SkillStatus.RUNNING
            if status is SkillStatus.RUNNING:
                return command, status
            self.phase, self._straight = "release", _straight(obs.robot, -self.config.release_distance, 0.1)
        step = self._straight.command(obs.robot)
        if not step.done:
            return (step.v, step.omega), SkillStatus.RUNNING
        return (0.0, 0.0), SkillStatus.DONE
