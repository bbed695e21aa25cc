"""The table skills: the pick-and-place domain's ``scan``, ``bin``, ``aside`` and ``wait`` on a real arm.

Each skill steps at its arm's control rate (:class:`~.table_arm.TableArm`:
Baxter's 10 Hz by default) and returns the arm's command
(:data:`COMMAND_SIZE`: a valid flag, the 7 arm joint targets, the finger
opening, a scan request; see :class:`groundplan.robots.baxter_module.BaxterDriver`).
Motion goes through the arm planner (:mod:`.table_arm`) inside
:func:`groundplan.planning.deferred.deferred_call` (in the planner process),
so a plan never holds up a control tick; a skill follows the timed path one
control period ahead.

- ``scan()``: to each scan view (over the table, over the bin) and, once
  the arm has settled there, one scan request to the wrist camera.
- ``bin(block)``: a top-down grasp of the block where it was last seen
  (pre-grasp 10 cm above, straight descent, close, lift), carried over the
  bin and released above it. ``aside(block)``: the same, set down at a free
  spot of the aside area. A grasp that closes on nothing (the fingers
  reach :data:`MISSED_GRASP` of closed) fails with
  :attr:`~.skills.SkillStatus.GRASP_EMPTY`: the next scan finds the block.
- ``wait()``: hold still for :data:`WAIT_S`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..planning.amdp import Invocation
from ..planning.deferred import deferred_call
from ..planning.domains.pick_place import ASIDE, BIN, SCAN, WAIT
from ..planning.motion.joint_space import JointPathFailure, JointTrajectory, time_joint_path
from .table_arm import BAXTER, BlockObstacle, TableArm, arm_planner_for, plan_arm_path, straight, top_down
from .skills import Observation, Skill, SkillStatus

COMMAND_SIZE = 10
PERIOD_S = BAXTER.period_s
SETTLE_S = 0.4
GRIP_S = 0.6
WAIT_S = 1.0
PRE_GRASP = 0.10
MISSED_GRASP = 0.004
CARRY_HEIGHT = 0.14
"""Release height above the table over the bin (m): the walls are 8 cm."""


@dataclass(frozen=True)
class TableGeometry:
    """What the skills need of the world: heights, the bin's and the aside area's extents (xmin, ymin, xmax,
    ymax), the scan poses."""

    table_z: float
    block_size: float
    bin_bounds: tuple[float, float, float, float]
    aside_bounds: tuple[float, float, float, float]
    scan_views: tuple[np.ndarray, ...]


def command(q: np.ndarray, finger: float, scan: float = 0.0) -> tuple[float, ...]:
    return (1.0, *map(float, q), float(finger), float(scan))


def obstacles(obs: Observation, block_size: float, z: float, skip: str | None = None) -> dict[str, BlockObstacle]:
    """The blocks the arm must avoid, where last seen (on the table top)."""
    return {n: BlockObstacle(np.array([p[0], p[1], z + block_size / 2]), float(p[2]))
            for n, p in obs.objects.items() if n != skip and n.startswith(("block", "unknown"))}


class Follow:
    """Following one timed joint path from ``t0``, one control period (``period_s``) ahead."""

    def __init__(self, trajectory: JointTrajectory, t0: float, finger: float, period_s: float):
        self.trajectory, self.t0, self.finger, self.period_s = trajectory, t0, finger, period_s

    def done(self, now: float) -> bool:
        return now - self.t0 >= self.trajectory.duration + SETTLE_S

    def command(self, now: float) -> tuple[float, ...]:
        return command(self.trajectory.sample(now - self.t0 + self.period_s), self.finger)


class GraspMissed(JointPathFailure):
    """The fingers closed on nothing: the skill fails with :attr:`SkillStatus.GRASP_EMPTY`."""


@dataclass(frozen=True)
class Phase:
    """One step of a skill, as data (a skill is copied with the Context every tick, so no closures):
    ``kind`` ``move`` (plan to pose ``key`` and follow), ``straight`` (a straight joint move to ``key``),
    ``hold`` (``seconds`` still, with a scan request when ``scan``), ``poses`` (solve the skill's arm poses)
    or ``check`` (the grasp holds a block); ``finger`` is the opening (m from closed), None: the arm's open."""

    kind: str
    key: str = ""
    finger: float | None = None
    holding: bool = False
    seconds: float = 0.0
    scan: bool = False


class PhasedSkill(Skill):
    """A skill as a list of :class:`Phase` run in order; a phase that cannot be done fails the skill."""

    def __init__(self, world, geometry: TableGeometry, seed: int, phases: Sequence[Phase],
                 poses: dict[str, np.ndarray] | None = None, block: str | None = None, to_bin: bool = True,
                 name: str = "skill", arm: TableArm = BAXTER):
        self.name, self.world, self.geometry, self.seed, self.arm = name, world, geometry, seed, arm
        self.phases, self.poses = tuple(phases), dict(poses or {})
        self.block, self.to_bin = block, to_bin
        self.grasps = block is not None
        self.repeats_while_asked = block is None  # a moved block is only known where it is after the next scan
        self._index, self._follow, self._hold, self._until = 0, None, None, 0.0
        self.failure = None

    def fail(self, reason: str, status: SkillStatus = SkillStatus.FAILED) -> tuple[tuple[float, ...], SkillStatus]:
        self.failure = reason
        return (0.0,) * COMMAND_SIZE, status

    def step(self, obs: Observation) -> tuple[tuple[float, ...], SkillStatus]:
        if obs.joints is None:
            return self.fail("no joint positions in the observation")
        while True:
            if self._follow is not None and not self._follow.done(obs.time):
                return self._follow.command(obs.time), SkillStatus.RUNNING
            if self._hold is not None and obs.time < self._until:
                return self._hold, SkillStatus.RUNNING
            self._follow = self._hold = None
            if self._index >= len(self.phases):
                return command(obs.joints[:7], obs.joints[7]), SkillStatus.DONE
            try:
                self._start(self.phases[self._index], obs)
            except GraspMissed as err:
                return self.fail(str(err), SkillStatus.GRASP_EMPTY)
            except JointPathFailure as err:
                return self.fail(str(err))
            self._index += 1

    def _start(self, phase: Phase, obs: Observation) -> None:
        q = np.asarray(obs.joints[:7])
        g, arm = self.geometry, self.arm
        finger = arm.finger_open if phase.finger is None else phase.finger
        if phase.kind == "move":
            blocks = obstacles(obs, g.block_size, g.table_z, self.block if phase.holding else None)
            vertices = deferred_call(plan_arm_path, self.world, q, self.poses[phase.key], blocks, phase.holding,
                                     self.seed + self._index, arm)
            self._follow = Follow(time_joint_path(vertices, arm.limits), obs.time, finger, arm.period_s)
        elif phase.kind == "straight":
            self._follow = Follow(straight(q, self.poses[phase.key], arm.limits), obs.time, finger, arm.period_s)
        elif phase.kind == "hold":
            self._hold = command(q, finger, 1.0 + round(obs.time * 1000) if phase.scan else 0.0)
            self._until = obs.time + phase.seconds
        elif phase.kind == "poses":
            if self.block not in obs.objects:
                raise JointPathFailure(f"{self.block} has not been seen")
            self.poses = deferred_call(arm_poses, self.world, g, obs, self.block, self.to_bin, arm)
        elif phase.kind == "check" and float(np.max(np.abs(obs.joints[7:]))) < MISSED_GRASP:
            raise GraspMissed(f"the fingers closed on nothing: the grasp of {self.block} missed")


def scan_skill(world, geometry: TableGeometry, seed: int, arm: TableArm = BAXTER) -> PhasedSkill:
    """``scan()``: each scan view in turn, a settled arm, one scan request per view (held a tenth of a second,
    then two more, whatever the arm's rate)."""
    phases, poses = [], {}
    for k, view in enumerate(geometry.scan_views):
        poses[f"view{k}"] = view
        phases += [Phase("move", f"view{k}"), Phase("hold", seconds=PERIOD_S, scan=True),
                   Phase("hold", seconds=2 * PERIOD_S)]
    return PhasedSkill(world, geometry, seed, phases, poses, name=SCAN, arm=arm)


def pick_place_skill(world, geometry: TableGeometry, seed: int, block: str,
                     to_bin: bool, arm: TableArm = BAXTER) -> PhasedSkill:
    """``bin(block)`` / ``aside(block)``: grasp the block from above, carry it, release it."""
    phases = [Phase("poses"), Phase("move", "pre-grasp"), Phase("straight", "grasp"),
              Phase("hold", finger=0.0, seconds=GRIP_S), Phase("straight", "pre-grasp", finger=0.0), Phase("check")]
    if to_bin:
        phases += [Phase("move", "release", finger=0.0, holding=True), Phase("hold", seconds=GRIP_S)]
    else:
        phases += [Phase("move", "above", finger=0.0, holding=True), Phase("straight", "set-down", finger=0.0),
                   Phase("hold", seconds=GRIP_S), Phase("straight", "above")]
    return PhasedSkill(world, geometry, seed, phases, block=block, to_bin=to_bin, name=BIN if to_bin else ASIDE,
                       arm=arm)


def arm_poses(world, g: TableGeometry, obs: Observation, block: str, to_bin: bool,
              arm: TableArm = BAXTER) -> dict[str, np.ndarray]:
    """The arm configurations of one pick-and-place, by IK against the other blocks: pre-grasp, grasp,
    and release over the bin or above and at a free spot of the aside area (for the planner process)."""
    planner = arm_planner_for(world, arm)
    x, y, yaw = obs.objects[block]
    top = g.table_z + g.block_size / 2
    seed_q = np.asarray(obs.joints[:7])
    others = obstacles(obs, g.block_size, g.table_z, skip=block)
    least_turn = planner.grasp_yaw(yaw, seed_q)
    held = (g.block_size - arm.pad_gap_closed) / 2
    poses: dict[str, np.ndarray] = {}

    def solve(key: str, p: Sequence[float], near: np.ndarray, finger: float, yaw: float) -> np.ndarray | None:
        q = planner.solve_ik(np.asarray(p, float), top_down(yaw), near, others, finger)
        if q is not None:
            poses[key] = q
        return q

    # the grasp turning the wrist least first, then the other quarter turns (a hand can meet the bin's wall)
    for grasp_yaw in (least_turn + turn * math.pi / 2 for turn in range(4)):
        pre = solve("pre-grasp", (x, y, top + PRE_GRASP), seed_q, arm.finger_open, grasp_yaw)
        if pre is not None and solve("grasp", (x, y, top + 0.005), pre, arm.finger_open, grasp_yaw) is not None:
            break
    else:
        raise JointPathFailure(f"no collision-free arm pose reaches the grasp pose ({x:.3f}, {y:.3f}, {top:.3f})")
    if to_bin:  # over the emptiest part of the bin: dropped onto a pile, a block can tumble out
        for sx, sy in free_spots(g.bin_bounds, obs, block, g.block_size):
            if solve("release", (sx, sy, g.table_z + CARRY_HEIGHT), pre, held, grasp_yaw) is not None:
                return poses
        raise JointPathFailure("no spot over the bin is reachable")
    # the freest reachable spot of the aside area's 2 x 2 (a block's width apart: the fingers fit between two
    # blocks set down side by side; the centre, nearer every corner, last), the cube turned by any quarter turn
    for sx, sy in free_spots(g.aside_bounds, obs, block, g.block_size, centre_last=True):
        for turn in range(4):
            yaw = grasp_yaw + turn * math.pi / 2
            above = solve("above", (sx, sy, top + PRE_GRASP), pre, held, yaw)
            if above is not None and solve("set-down", (sx, sy, top + 0.008), above, held, yaw) is not None:
                return poses
    raise JointPathFailure("no spot of the aside area is free and reachable")


def free_spots(bounds: tuple[float, float, float, float], obs: Observation, block: str,
               margin: float, centre_last: bool = False) -> list[tuple[float, float]]:
    """An area's centre and its 2 x 2 spots ``margin`` in from its sides (the centre first, or last when
    ``centre_last``), the farthest from every block (but ``block``) seen there first."""
    xmin, ymin, xmax, ymax = bounds
    centre = [((xmin + xmax) / 2, (ymin + ymax) / 2)]
    corners = [(float(a), float(b)) for a in (xmin + margin, xmax - margin) for b in (ymin + margin, ymax - margin)]
    spots = corners + centre if centre_last else centre + corners
    taken = [p[:2] for n, p in obs.objects.items() if n != block and xmin <= p[0] <= xmax and ymin <= p[1] <= ymax]
    if not taken:
        return spots
    return sorted(spots, key=lambda s: -min(math.dist(s, t) for t in taken))


def skill_factories(world, geometry: TableGeometry, arm: TableArm = BAXTER):
    """The leaf node name -> skill factory table of ``arm`` (default Baxter) at this table."""
    def pick_place(to_bin: bool):
        def factory(leaf: Invocation, obs: Observation, seed: int) -> Skill:
            return pick_place_skill(world, geometry, seed, leaf.args[0] if leaf.args else "", to_bin, arm)
        return factory

    return {SCAN: lambda leaf, obs, seed: scan_skill(world, geometry, seed, arm),
            BIN: pick_place(True), ASIDE: pick_place(False),
            WAIT: lambda leaf, obs, seed: PhasedSkill(world, geometry, seed, [Phase("hold", seconds=WAIT_S)],
                                                        name=WAIT, arm=arm)}
