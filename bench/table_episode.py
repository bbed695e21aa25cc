"""An episode at Baxter's table: a person puts blocks down one at a time while a standing instruction runs.

The scripted person of dissertation 5.3.2: a seeded draw of ``blocks`` of the
world's tagged blocks (any colours), each put down at a random free spot of
the reveal area, the first after :data:`FIRST_PLACE_S` and each next one a
random gap later (uniform in ``gap_s``; she waits while the area has no room,
and never puts a block within :data:`HAND_CLEARANCE` of the robot's hand while
it is low over the table). The station runs the instruction
throughout; the episode ends once the last block has been put down and every
block is off the table (in the bin or the aside area), or at ``max_sim_s``.

What is counted comes from the plant (the blocks' true poses), not from the
robot's perception: blocks binned by colour, and when the first red block
entered the bin (the number of blocks revealed by then: the GLTL failure);
grasp attempts (bin or aside skills that closed the gripper) and successes
(those that brought their block where it was meant to go).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.analysis import Simulator

from ..planning.task_spec import TaskSpec
from ..systems.station import Station
from ..worlds.table import ASIDE_AREA, BIN_AREA
from ..worlds.table_scene import block_pose, place_block

FIRST_PLACE_S = 1.0
MIN_SPACING = 0.07
"""A new block is put down at least this far (m, centre to centre) from every block on the table."""
HAND_CLEARANCE = 0.12
"""A new block is put down at least this far (m, in the table plane) from the robot's hand when the hand is
less than :data:`HAND_LOW` above the table."""
HAND_LOW = 0.30


@dataclass
class TableEpisode:
    """What happened at the table."""

    revealed: list[str] = field(default_factory=list)
    colours: dict[str, str] = field(default_factory=dict)
    final_area: dict[str, str | None] = field(default_factory=dict)
    first_red_binned_after: int | None = None
    grasp_attempts: int = 0
    grasp_successes: int = 0
    sim_s: float = 0.0
    wall_s: float = 0.0
    finished: bool = False
    failures: list[str] = field(default_factory=list)
    skill_log: list[tuple[float, str, str]] = field(default_factory=list)

    def binned(self, colour: str | None = None, exclude: str | None = None) -> int:
        return sum(1 for b in self.revealed if self.final_area.get(b) == BIN_AREA
                   and (colour is None or self.colours[b] == colour) and self.colours[b] != exclude)

    def count(self, colour: str | None = None, exclude: str | None = None) -> int:
        return sum(1 for b in self.revealed if (colour is None or self.colours[b] == colour)
                   and self.colours[b] != exclude)

    @property
    def realtime_factor(self) -> float:
        return self.sim_s / self.wall_s if self.wall_s > 0 else math.inf


def _free_spot(world, rng: np.random.Generator, taken: list[np.ndarray],
               hand: np.ndarray | None = None) -> tuple[float, float] | None:
    """A random spot of the reveal area clear of ``taken`` (and of ``hand``, a point in the table plane);
    None when the person finds none (she waits)."""
    xmin, ymin, xmax, ymax = world.reveal.bounds
    m = 0.75 * world.block_size
    for _ in range(200):
        x, y = rng.uniform(xmin + m, xmax - m), rng.uniform(ymin + m, ymax - m)
        if all(math.hypot(x - p[0], y - p[1]) >= MIN_SPACING for p in taken) and (
                hand is None or math.hypot(x - hand[0], y - hand[1]) >= HAND_CLEARANCE):
            return float(x), float(y)
    return None


class Person:
    """The scripted person: puts ``blocks`` (a seeded draw of the world's) down at seeded times and spots."""

    def __init__(self, station: Station, seed: int, blocks: int, gap_s: tuple[float, float], on_place=None):
        self.rng = np.random.default_rng(seed)
        self.station, self.on_place = station, on_place
        everyone = station.parts.blocks
        self.chosen = [everyone[i] for i in self.rng.permutation(len(everyone))[:blocks]]
        gaps = self.rng.uniform(*gap_s, size=len(self.chosen) - 1)
        self.times = FIRST_PLACE_S + np.concatenate([[0.0], np.cumsum(gaps)])
        self.revealed: list[str] = []

    @property
    def done(self) -> bool:
        return len(self.revealed) == len(self.chosen)

    def _low_hand(self, plant_context) -> np.ndarray | None:
        """Where the robot's hand is, when it is low over the table."""
        hand = self.station.robot.hand
        if hand is None:
            return None
        plant = self.station.plant
        p = plant.EvalBodyPoseInWorld(plant_context, plant.GetBodyByName(hand)).translation()
        return p if p[2] < self.station.world.table.z + HAND_LOW else None

    def step(self, root_context) -> None:
        """Put the next block down if it is due and the reveal area has room."""
        now = root_context.get_time()
        if self.done or now < self.times[len(self.revealed)]:
            return
        plant, world = self.station.plant, self.station.world
        plant_context = plant.GetMyMutableContextFromRoot(root_context)
        block = self.chosen[len(self.revealed)]
        taken = [block_pose(plant, plant_context, b).translation() for b in self.chosen[:len(self.revealed)]]
        spot = _free_spot(world, self.rng, [p for p in taken if world.region_of(p[0], p[1]) not in
                                            (BIN_AREA, ASIDE_AREA)], self._low_hand(plant_context))
        if spot is None:
            return
        place_block(plant, plant_context, block, world, *spot, float(self.rng.uniform(-math.pi / 4, math.pi / 4)))
        self.revealed.append(block.name)
        if self.on_place is not None:
            self.on_place(now, block.name, world.tag_colours[block.tag_id])


def run_table_episode(station: Station, spec: TaskSpec, seed: int = 0, blocks: int = 8,
                      gap_s: tuple[float, float] = (6.0, 16.0), max_sim_s: float | None = None,
                      realtime: bool = False, record_html: str | None = None, on_place=None,
                      on_stack=None) -> TableEpisode:
    """Run ``spec`` at the table while ``blocks`` blocks are put down (seeded); see the module docstring.
    ``on_place(t, block, colour)`` is told of every block put down, ``on_stack(t, stack)`` of every change of
    the planner's task stack."""
    world, plant = station.world, station.plant
    person = Person(station, seed, blocks, gap_s, on_place)
    context = station.create_context(spec, blocking=not realtime)
    simulator = Simulator(station.diagram, context)
    simulator.set_target_realtime_rate(1.0 if realtime else 0.0)
    if station.visualizer is not None and record_html:
        station.visualizer.StartRecording()
    simulator.Initialize()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    episode = TableEpisode(revealed=person.revealed,
                           colours={b.name: world.tag_colours[b.tag_id] for b in person.chosen})
    limit = max_sim_s if max_sim_s is not None else station.scenario.max_sim_s
    period = 1.0 / station.robot.control_rate_hz
    wall0, shown = time.perf_counter(), 0
    while context.get_time() < limit:
        person.step(context)
        simulator.AdvanceTo(context.get_time() + period)
        history = station.planner.memory(context).history
        if on_stack is not None and shown < len(history):
            for entry in list(history)[shown:]:
                on_stack(*entry)
            shown = len(history)
        areas = {b: _area(station, plant_context, b) for b in episode.revealed}
        if episode.first_red_binned_after is None and any(
                areas[b] == BIN_AREA and episode.colours[b] == "red" for b in areas):
            episode.first_red_binned_after = len(episode.revealed)
        if person.done and all(a in (BIN_AREA, ASIDE_AREA) for a in areas.values()):
            skill = station.executor.memory(context).skill
            if skill is None or getattr(skill, "block", None) is None:
                episode.finished = True
                break
    episode.wall_s = time.perf_counter() - wall0
    episode.sim_s = context.get_time()
    episode.final_area = {b: _area(station, plant_context, b) for b in episode.revealed}
    executor = station.executor.memory(context)
    episode.failures, episode.skill_log = list(executor.failures), list(executor.log)
    manipulations = [(leaf, status) for _, leaf, status in episode.skill_log
                     if leaf.startswith(("bin(", "aside(")) and status in ("done", "failed")]
    missed = sum(1 for f in episode.failures if "closed on nothing" in f)
    episode.grasp_successes = sum(1 for _, status in manipulations if status == "done")
    episode.grasp_attempts = episode.grasp_successes + missed
    if station.visualizer is not None and record_html:
        station.visualizer.StopRecording()
        station.visualizer.PublishRecording()
        with open(record_html, "w") as stream:
            stream.write(station.meshcat.StaticHtml())
    return episode


def _area(station: Station, plant_context, name: str) -> str | None:
    block = next(b for b in station.parts.blocks if b.name == name)
    p = block_pose(station.plant, plant_context, block).translation()
    if p[2] < station.world.table.z - 0.05:
        return None  # fell off the table
    return station.world.region_of(p[0], p[1])
