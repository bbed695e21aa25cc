"""LTL in continuous space, checked on the ground truth: the robot's trajectory, not the planner's grid.

The formula tasks of Gopalan et al. (RSS 2018; dissertation ch. 5) run on a
simulated robot in a continuous Cleanup World. Two checks of an episode's
trajectory (poses x, y, yaw in W), independent of the planner:

- :func:`trace_satisfies`: the sequence of regions the robot's *centre*
  visits (consecutive repeats merged), as a finite trace of proposition sets
  (``world.labels``), satisfies the formula by formula progression
  (:func:`groundplan.planning.ltl.progression.satisfies`), not by the
  automaton that planned it.
- :func:`trajectory_violations`: the poses at which the robot's *footprint*
  (its circles and rectangles, exactly) overlaps the floor of a room it must
  keep out of, the room's interior polygon between its wall faces.

:func:`formula_benchmark` runs seeded episodes per formula with
:func:`groundplan.bench.episode.run_station_episode` and reports both, with
success and sim and wall time.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ..planning.ltl.automaton import translate
from ..planning.ltl.formula import Formula
from ..planning.ltl.progression import satisfies
from ..planning.motion.occupancy import Footprint
from ..planning.task_spec import FormulaSpec, parse_formula_spec
from ..robots.turtlebot import TURTLEBOT_FOOTPRINT
from .episode import random_starts, run_station_episode
from ..planning.spec_planners.region_formula import RegionProduct
from ..worlds.scenario import Scenario


def room_floor(world, room: str) -> tuple[float, float, float, float]:
    """(xmin, ymin, xmax, ymax) of ``room``'s interior polygon: between its wall faces, in W."""
    r, c, h = world.layout.rooms[room], world.cell_size, world.wall_thickness / 2
    return r.left * c + h, r.bottom * c + h, r.right * c - h, r.top * c - h


def _overlaps(footprint: Footprint, poses: np.ndarray, box: tuple[float, float, float, float]) -> np.ndarray:
    """Per pose, whether any part of ``footprint`` overlaps the open box (circles and rectangles, exactly)."""
    x0, y0, x1, y1 = box
    centre, half = np.array([(x0 + x1) / 2, (y0 + y1) / 2]), np.array([(x1 - x0) / 2, (y1 - y0) / 2])
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])

    def to_world(px: float, py: float) -> np.ndarray:
        return np.column_stack([poses[:, 0] + c * px - s * py, poses[:, 1] + s * px + c * py])

    hit = np.zeros(len(poses), dtype=bool)
    for px, py, radius in footprint.circles:
        gap = np.maximum(np.abs(to_world(px, py) - centre) - half, 0.0)
        hit |= np.hypot(gap[:, 0], gap[:, 1]) < radius
    for rect in footprint.rectangles:
        offset = to_world(rect.cx, rect.cy) - centre
        yaw = poses[:, 2] + rect.yaw
        u, v = np.column_stack([np.cos(yaw), np.sin(yaw)]), np.column_stack([-np.sin(yaw), np.cos(yaw)])
        separated = np.zeros(len(poses), dtype=bool)
        for k in range(2):  # the box's axes x and y
            extent = rect.half_length * np.abs(u[:, k]) + rect.half_width * np.abs(v[:, k])
            separated |= np.abs(offset[:, k]) >= half[k] + extent
        for axis, own in ((u, rect.half_length), (v, rect.half_width)):  # the rectangle's own axes
            box_extent = half[0] * np.abs(axis[:, 0]) + half[1] * np.abs(axis[:, 1])
            separated |= np.abs(np.sum(offset * axis, axis=1)) >= own + box_extent
        hit |= ~separated
    return hit


def trajectory_violations(world, trajectory, rooms: Sequence[str],
                          footprint: Footprint = TURTLEBOT_FOOTPRINT) -> list[tuple[int, str]]:
    """(pose index, room) wherever the footprint at a pose of ``trajectory`` ((N, 3) x, y, yaw in W)
    overlaps the floor of one of ``rooms``; empty when the trajectory kept out of them."""
    poses = np.asarray(trajectory, dtype=float).reshape(-1, 3)
    found = [(int(i), room) for room in rooms for i in np.flatnonzero(_overlaps(footprint, poses, room_floor(world, room)))]
    return sorted(found)


def region_trace(world, trajectory) -> list[str]:
    """The regions (rooms and doorways) the robot's centre passes through, in order, repeats merged
    (poses inside a wall are skipped)."""
    trace: list[str] = []
    for x, y, _ in np.asarray(trajectory, dtype=float).reshape(-1, 3):
        region = world.region_of(x, y)
        if region is not None and (not trace or trace[-1] != region):
            trace.append(region)
    return trace


def trace_satisfies(world, formula: Formula, trajectory) -> bool:
    """Whether the region trace of ``trajectory`` ((N, 3) poses), read as the propositions of
    ``world.labels`` true in each region, satisfies the LTLf ``formula`` (by progression)."""
    trace = region_trace(world, trajectory)
    if not trace:
        raise ValueError("the trajectory never lies in a room or doorway")
    return satisfies([{p for p, room in world.labels.items() if room == region} for region in trace], formula)


def globally_forbidden(world, formula: Formula) -> tuple[str, ...]:
    """The rooms whose entry makes ``formula`` fail from every live automaton state that reading regions'
    letters reaches (``G ! R``: the red room): those a trajectory must never touch."""
    product = RegionProduct(world, translate(formula))
    dfa = product.dfa
    reached, frontier = {dfa.initial}, [dfa.initial]
    while frontier:
        q = frontier.pop()
        for region in product.adjacent:
            nxt = product.step(q, region)
            if dfa.live[nxt] and nxt not in reached:
                reached.add(nxt)
                frontier.append(nxt)
    live = [set(product.forbidden(q)) for q in reached if dfa.live[q]]
    return tuple(sorted(set.intersection(*live))) if live else ()


START_RESEED = 10_007
"""Seed stride when a drawn start must be drawn again (seed, seed + 10007, ...)."""


def formula_start(scenario: Scenario, seed: int, keep_out: Sequence[str], outside: Sequence[str] = ()) -> Scenario:
    """``scenario`` from the seeded start of ``random_starts`` with the robot's centre outside the rooms
    ``keep_out`` and ``outside``, drawn again (seed + 10007 k) while its footprint touches one of ``keep_out``."""
    rooms = tuple(dict.fromkeys((*keep_out, *outside)))
    for k in range(100):
        drawn = random_starts(scenario, seed + START_RESEED * k, robot_outside=rooms)
        s = drawn.start
        if not trajectory_violations(drawn.world_data, [(s.x, s.y, s.yaw)], keep_out):
            return drawn
    raise RuntimeError(f"no start clear of {', '.join(keep_out)} for seed {seed}")


def formula_benchmark(scenario: Scenario, formulas: Sequence[str | FormulaSpec], seeds: Sequence[int],
                      start_outside: Sequence[str] = ()) -> list[dict]:
    """One headless, sim-time-deterministic episode per formula and seed; a row per episode.

    Each start has the robot's centre outside ``start_outside`` (``demo
    --ltl`` starts outside the red room) and the whole robot outside every
    room the formula forbids for good (:func:`globally_forbidden`); see
    :func:`formula_start`.
    A row has ``formula``, ``seed``, ``start`` (x, y, yaw in degrees),
    ``success`` (the planner's verdict), ``satisfied`` (:func:`trace_satisfies`
    on the true trajectory), ``keep_out`` and ``violations`` (poses whose
    footprint touched one of them), ``regions`` (the centre's region trace),
    ``reason``, ``sim_s`` and ``wall_s``.
    """
    world, rows = scenario.world_data, []
    for item in formulas:
        spec = item if isinstance(item, FormulaSpec) else parse_formula_spec(item, tuple(world.labels))
        keep_out = globally_forbidden(world, spec.formula)
        for seed in seeds:
            start = formula_start(scenario, seed, keep_out, start_outside)
            report = run_station_episode(start, seed=seed, specs=[spec])
            s = start.start
            poses = np.vstack([[s.x, s.y, s.yaw], report.trajectory[:, 1:4]])
            rows.append({
                "formula": str(spec), "seed": seed, "start": [s.x, s.y, math.degrees(s.yaw)],
                "success": bool(report.success), "satisfied": trace_satisfies(world, spec.formula, poses),
                "keep_out": list(keep_out), "violations": len({i for i, _ in trajectory_violations(world, poses, keep_out)}),
                "regions": region_trace(world, poses), "reason": report.reason,
                "sim_s": float(report.sim_s), "wall_s": float(report.wall_s),
            })
    return rows
