"""The demonstration recorder: a scripted, closed-loop, noisy expert drives the five behaviours (dissertation 7.4).

The expert drives a kinematic base integrated in numpy with the robot's
limits and rates (:mod:`.robots`): the Turtlebot is a unicycle (it cannot
slide sideways; 0.2 m/s, 0.8 rad/s, 0.5 m/s^2, a twist (v, omega) at 20 Hz,
its 270-degree LIDAR at 30 Hz); the Movo is holonomic (it centres itself by
sliding sideways; twist at 45 Hz, of which (v_x, omega) is logged, its front
LIDAR at 15 Hz). Scans come from :class:`~groundplan.planning.motion.raycast.ScanModel`
(the same scan model and the same wall segments the Drake world is built
from), phase-shifted by 0.01 s as on the station. A
behaviour is a route: ``straight_m`` along the corridor, centring itself on
it (feedback on the lateral and heading errors), then a turn of
``turn_deg`` on the spot at full turn rate until the heading is reached
(feedback on the heading). Noise everywhere: the
start pose, where it stops, how far it turns, the commands and their
execution (wheel slip). Each demonstration is written in the design's
format (:mod:`.demos`): the twist and scan streams with their own time
stamps, the instruction, and a label sidecar (behaviour, when each phase
ended and where) for scoring only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..planning.domains.corridor import CorridorMap
from ..planning.motion.raycast import ScanModel
from ..planning.motion.se2 import wrap_angle
from .demos import Demonstration, DemoLabel

PHASE_PLACES = {"corridor_end": "dead_end", "intersection_left": "crossing", "intersection_right": "crossing",
                "turn_left": "crossing", "turn_right": "crossing", "inplace_left": "crossing",
                "inplace_right": "crossing", "intersection": "crossing"}
"""Where each behaviour's straight phase ends (label only): at the dead end or at the crossing; its turns are
made where corridors cross (the start's side openings or the crossing)."""


@dataclass(frozen=True)
class ExpertConfig:
    control_hz: float = 20.0
    sensor_phase_s: float = 0.01
    v_max: float = 0.2
    omega_max: float = 0.8
    a_max: float = 0.5
    k_lateral: float = 0.6
    k_heading: float = 1.0
    start_xy_std: float = 0.04
    start_yaw_std_deg: float = 3.0
    stop_std: float = 0.06
    turn_std_deg: float = 3.0
    v_noise: float = 0.015
    omega_noise: float = 0.08
    slip: float = 0.03
    substeps: int = 6
    holonomic: bool = False
    """A holonomic base (the Movo): it centres itself on the corridor by sliding sideways (``k_lateral`` on
    v_y) instead of steering, and the demonstration logs (v_x, omega) only, as published."""


@dataclass(frozen=True)
class Route:
    """A behaviour's route from a start pose (x, y, yaw in W): ``straight_m`` ahead, then ``turn_deg`` (left +)."""

    start: tuple[float, float, float]
    straight_m: float
    turn_deg: float


def _commands(route: Route, config: ExpertConfig, rng: np.random.Generator):
    """Run the expert: command times and twists, the integrated poses (fine time steps), phase ends and kinds."""
    x0, y0, yaw0 = route.start
    pose = np.array([x0 + rng.normal(0, config.start_xy_std), y0 + rng.normal(0, config.start_xy_std),
                     yaw0 + math.radians(rng.normal(0, config.start_yaw_std_deg))])
    dt = 1.0 / config.control_hz
    ux, uy = math.cos(yaw0), math.sin(yaw0)
    phases = []
    if route.straight_m > 0:
        phases.append(("straight", route.straight_m + rng.normal(0, config.stop_std)))
    if route.turn_deg != 0:
        phases.append(("turn", yaw0 + math.radians(route.turn_deg + rng.normal(0, config.turn_std_deg))))
    t, v_prev = 0.0, 0.0
    times, commands, fine_t, fine_poses, ends = [], [], [0.0], [pose.copy()], []
    for kind, target in phases:
        for _ in range(int(120 * config.control_hz)):
            if kind == "straight":
                s = (pose[0] - x0) * ux + (pose[1] - y0) * uy
                lateral = -(pose[0] - x0) * uy + (pose[1] - y0) * ux
                remaining = target - s
                if remaining <= 0.005:
                    break
                v = min(config.v_max, math.sqrt(2 * config.a_max * remaining), v_prev + config.a_max * dt)
                omega = -config.k_heading * wrap_angle(pose[2] - yaw0)
                if config.holonomic:
                    v_side = -config.k_lateral * lateral
                else:
                    v_side, omega = 0.0, omega - config.k_lateral * lateral
            else:
                error = wrap_angle(target - pose[2])
                if abs(error) < 0.02:
                    break
                v, v_side = 0.0, 0.0
                omega = math.copysign(min(config.omega_max, abs(error) * config.control_hz), error)
            v_prev = v
            command = (v + rng.normal(0, config.v_noise), float(np.clip(omega, -config.omega_max, config.omega_max))
                       + rng.normal(0, config.omega_noise))
            times.append(t)
            commands.append(command)
            actual_v, actual_w = (c * (1 + rng.normal(0, config.slip)) for c in command)
            actual_side = v_side * (1 + rng.normal(0, config.slip)) if v_side else 0.0
            h = dt / config.substeps
            for _ in range(config.substeps):
                c, s = math.cos(pose[2]), math.sin(pose[2])
                pose = pose + h * np.array([actual_v * c - actual_side * s, actual_v * s + actual_side * c, actual_w])
                t += h
                fine_t.append(t)
                fine_poses.append(pose.copy())
        ends.append(t)
    return np.array(times), np.array(commands), np.array(fine_t), np.array(fine_poses), ends, [k for k, _ in phases]


def record_demo(corridor: CorridorMap, route: Route, behaviour: str, instruction: str, name: str,
                rng: np.random.Generator, scanner: ScanModel = ScanModel(),
                config: ExpertConfig = ExpertConfig()) -> Demonstration:
    """One demonstration of ``behaviour`` along ``route`` in ``corridor``, scanned and labelled."""
    times, commands, fine_t, fine_poses, ends, kinds = _commands(route, config, rng)
    if len(times) < 2:
        raise ValueError(f"{name}: the route of {behaviour} is empty (nothing to drive)")
    t_obs = np.arange(config.sensor_phase_s, fine_t[-1], 1.0 / scanner.rate_hz)
    poses = np.column_stack([np.interp(t_obs, fine_t, fine_poses[:, k]) for k in range(3)])
    ranges = scanner.scan(corridor.segments, poses, rng)
    places = []
    for kind in kinds:
        if kind == "straight":
            places.append(f"straight@{PHASE_PLACES[behaviour]}")
        else:
            side = "left" if route.turn_deg > 0 else "right"
            places.append(f"{side}@crossing")
    label = DemoLabel(behaviour, corridor.name, tuple(float(e) for e in ends), tuple(places))
    return Demonstration(name, ranges, t_obs, commands, times, instruction, label)
