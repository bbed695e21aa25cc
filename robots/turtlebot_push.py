"""The Turtlebot's push skill, the leaf subtask ``blockToRegion`` of the Cleanup AMDP turned into motion.

:class:`PushBlock`: approach behind the block (a navigation), a closed-loop
straight move that takes the block between the prongs, a forward-only
(Dubins) path for the robot-with-block footprint that brings the block into
the target region, and a straight reverse move that releases it. If the
block leaves the prongs (it slipped, or a person moved it) the skill plans
again from where things are. A push under way when the goal comes to hold
runs to its end, so a block is not left in a doorway. The other skills, and
the planning and tracking they share with it, are in :mod:`.turtlebot_skills`.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ..planning.motion.occupancy import Footprint, OccupancyMap
from ..planning.motion.paths import Path, PathPlanningFailure
from ..planning.motion.se2 import wrap_angle
from ..planning.motion.tracking import StraightLineController
from .skills import Observation, SkillStatus
from .turtlebot import TURTLEBOT_FOOTPRINT, held_block_x, pushing_footprint
from .turtlebot_skills import FollowPath, MotionSkill, Navigate, block_obstacles, straight_move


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
        self._follow: FollowPath | None = None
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
                self.phase, self._straight = "back_off", straight_move(obs.robot, -self.config.release_distance, 0.1)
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
        self._follow = FollowPath(self._timed(self._push_path, self.config.push_v_max), obs.time, self.tracker, self.config)

    @property
    def completes_after_goal(self) -> bool:
        """A push under way ends at its target (the goal holds at the wall line: the block would stay in the door)."""
        return self.phase in ("push", "release")

    @property
    def pushing_since(self) -> float | None:
        """When the current push phase began (None outside it)."""
        return self._push_started if self.phase == "push" else None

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
            self.phase, self._straight = "engage", straight_move(obs.robot, self.config.engage_distance + 0.02, 0.08)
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
            self.phase, self._straight = "release", straight_move(obs.robot, -self.config.release_distance, 0.1)
        step = self._straight.command(obs.robot)
        if not step.done:
            return (step.v, step.omega), SkillStatus.RUNNING
        return (0.0, 0.0), SkillStatus.DONE
