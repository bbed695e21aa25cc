"""Planning to symbols on a map: where running a skill from here first enters its symbol's region (dissertation 7.3).

The map is the transition model (as published): a symbol's region is where
its classifier fires on the scan the robot would take there, cast on the
map's walls (:mod:`groundplan.planning.motion.raycast`). From the robot's
pose, the symbol's skill is rolled out on the map with its nominal motion
(its mean twist; turn rates within the demonstrator's noise, under
``straight_deadband``, read as zero) until the footprint would touch a wall
or ``horizon_s`` runs out; the target is the pose of highest classifier
score in the first stretch of the rollout where the region is *entered*
(after the minimum skill duration, and after leaving the region if the
robot starts in it: a skill ends where its symbol begins to hold). The
motion layer then drives there (OMPL + ruckig, :class:`groundplan.robots.turtlebot_skills.Navigate`),
and the next symbol is planned from where the robot stands.
:func:`plan_sequence` chains the targets of a whole sequence on the map
alone (no simulator).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..planning.domains.corridor import CorridorMap
from ..planning.motion.occupancy import Footprint
from .classifiers import symbol_features


@dataclass(frozen=True)
class RolloutConfig:
    dt: float = 0.05
    horizon_s: float = 90.0
    min_skill_s: float = 1.0
    straight_deadband: float = 0.05
    clearance: float = 0.02
    heading_fan_deg: tuple[float, ...] = (0.0, 1.0, -1.0, 2.0, -2.0, 3.0, -3.0)
    position_fan_m: float = 0.05
    duration_factor: float = 1.25


class NoSymbolTarget(ValueError):
    """Running the symbol's skill from here never enters its region on this map."""


def rollout(corridor: CorridorMap, footprint: Footprint, start: Sequence[float], action: Sequence[float],
            config: RolloutConfig, horizon_s: float | None = None) -> np.ndarray:
    """(N, 3) poses of the skill's nominal motion from ``start`` until a wall or the horizon."""
    v, omega = float(action[0]), float(action[1])
    if abs(omega) < config.straight_deadband:
        omega = 0.0
    steps = int(min(config.horizon_s, horizon_s or config.horizon_s) / config.dt)
    if abs(v) < 1e-3:
        v = 0.0
    if v == 0.0 and omega != 0.0:
        steps = min(steps, int(2 * math.pi / abs(omega) / config.dt))
    t = np.arange(1, steps + 1) * config.dt
    yaw = start[2] + omega * t
    if omega == 0.0:
        x, y = start[0] + v * t * math.cos(start[2]), start[1] + v * t * math.sin(start[2])
    else:
        x = start[0] + v / omega * (np.sin(yaw) - math.sin(start[2]))
        y = start[1] - v / omega * (np.cos(yaw) - math.cos(start[2]))
    poses = np.column_stack([x, y, yaw])
    free = corridor.occupancy.free_mask(footprint, poses, config.clearance)
    blocked = np.flatnonzero(~free)
    return poses[:blocked[0]] if len(blocked) else poses


def symbol_target(model, symbol_id: str, corridor: CorridorMap, footprint: Footprint, pose: Sequence[float],
                  config: RolloutConfig = RolloutConfig()) -> tuple[float, float, float]:
    """Where running ``symbol_id``'s skill from ``pose`` first enters its region (x, y, yaw in W).

    A rollout lasts at most ``duration_factor`` times the skill's longest
    demonstrated segment (a quarter turn is not a half turn). It starts at
    the robot's pose and, if that one never enters the region, at headings
    off by up to the demonstrator's heading noise (``heading_fan_deg``: the
    demonstrated skill steers itself along the corridor, its nominal motion
    does not), then from points ``position_fan_m`` around the robot (where it
    stands is known to the planner's reach tolerance)."""
    d = config.position_fan_m
    starts = [(pose[0], pose[1], pose[2] + math.radians(offset)) for offset in config.heading_fan_deg]
    starts += [(pose[0] + dx, pose[1] + dy, pose[2]) for dx in (-d, 0.0, d) for dy in (-d, 0.0, d) if dx or dy]
    for start in starts:
        target = _first_entry(model, symbol_id, corridor, footprint, start, pose, config)
        if target is not None:
            return target
    raise NoSymbolTarget(f"{symbol_id}: running {model.describe_skill(model.symbol(symbol_id).skill)} from "
                         f"({pose[0]:.2f}, {pose[1]:.2f}, {math.degrees(pose[2]):.0f} deg) never enters its region")


def _first_entry(model, symbol_id: str, corridor: CorridorMap, footprint: Footprint, start, pose,
                 config: RolloutConfig) -> tuple[float, float, float] | None:
    symbol = model.symbol(symbol_id)
    skill = model.skills[symbol.skill]
    path = rollout(corridor, footprint, start, skill.mean_action, config,
                   config.duration_factor * skill.max_duration_s)
    if len(path) == 0:
        return None
    scores = symbol.decision(symbol_features(model.scanner.true_ranges(corridor.segments, path), model.config))
    start_scores = symbol.decision(symbol_features(model.scanner.true_ranges(corridor.segments, np.asarray(pose)[None]),
                                                   model.config))
    inside = scores > 0
    first = int(math.ceil(config.min_skill_s / config.dt)) - 1
    was_inside = bool(start_scores[0] > 0)
    for i in range(len(path)):
        if not inside[i]:
            was_inside = False
            continue
        if was_inside or i < first:
            continue
        end = i
        while end < len(path) and inside[end]:
            end += 1
        best = i + int(np.argmax(scores[i:end]))
        return tuple(float(v) for v in path[best])
    return None


def plan_sequence(model, symbols: Sequence[str], corridor: CorridorMap, footprint: Footprint,
                  start: Sequence[float], config: RolloutConfig = RolloutConfig()) -> list[tuple[float, float, float]]:
    """The target of each symbol in turn, each planned from the previous one's (on the map alone)."""
    targets, pose = [], tuple(start)
    for symbol_id in symbols:
        pose = symbol_target(model, symbol_id, corridor, footprint, pose, config)
        targets.append(pose)
    return targets


def symbol_regions(model, corridor: CorridorMap, spacing: float = 0.1, headings: int = 36,
                   clearance: float = 0.2) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Free poses on the map and, per symbol, which of them its classifier fires on (the grounded regions)."""
    poses = corridor.free_poses(spacing, headings, clearance)
    features = symbol_features(model.scanner.true_ranges(corridor.segments, poses), model.config)
    return poses, {s.id: s.fires(features) for s in model.symbols}
