"""Perturbations of a station episode: what a person (or a schedule) does to the world while the robot works.

:func:`.episode.run_station_episode` calls every perturbation's
:meth:`EpisodePerturbation.step` once per control period, before the simulator
advances. A perturbation acts on the plant (or gives the robot a new task)
and appends the sim time of each act to ``acted_at``; one that will still
give tasks keeps the episode open (``more_tasks``).

- :class:`BlockLift`: Figure 3.6's person lifts the block out of the prongs
  mid-push and puts it elsewhere, triggered by the running skill's declared
  push (:attr:`groundplan.robots.skills.Skill.pushing_since`).
- :class:`Person`: dissertation 5.3.2's scripted person puts blocks down on
  Baxter's table one at a time.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Callable

import numpy as np

from ..robots.turtlebot import body_pose_2d
from ..systems.station import Station
from ..worlds.scenario import Perturbation as LiftSettings
from ..worlds.table import ASIDE_AREA, BIN_AREA
from ..worlds.table_scene import block_pose, place_block
from .episode_state import Episode

BLOCK_CLEARANCE = 0.45
"""How far from every wall line random blocks are placed (m): the robot must fit behind a block to push it."""
FIRST_PLACE_S = 1.0
MIN_SPACING = 0.07
"""A new block is put down at least this far (m, centre to centre) from every block on the table."""
HAND_CLEARANCE = 0.12
"""A new block is put down at least this far (m, in the table plane) from the robot's hand when the hand is
less than :data:`HAND_LOW` above the table."""
HAND_LOW = 0.30


class EpisodePerturbation(ABC):
    """Something done to the world during an episode; ``acted_at``: the sim times it acted."""

    acted_at: list[float]
    more_tasks = False
    """True while this perturbation will still give the robot a task (the episode waits for it)."""

    @abstractmethod
    def step(self, episode: Episode) -> None:
        """Act, if due, before the next control period."""


def lift_target(station: Station, robot: np.ndarray, block: np.ndarray) -> tuple[float, float]:
    """Where the person puts the block: the scenario's point, or the spot of its room farthest from the robot
    (0.1 m farther from the walls than :data:`BLOCK_CLEARANCE`)."""
    p = station.scenario.perturbation or LiftSettings()
    if p.x is not None and p.y is not None:
        return p.x, p.y
    world = station.world
    room = world.region_of(block[0], block[1])
    if room not in world.layout.rooms:
        room = world.rooms[0].name
    r, c = world.layout.rooms[room], world.cell_size
    margin = BLOCK_CLEARANCE + 0.1
    xs = np.linspace(r.left * c + margin, r.right * c - margin, 9)
    ys = np.linspace(r.bottom * c + margin, r.top * c - margin, 5)
    candidates = np.array([(x, y) for x in xs for y in ys])
    far = np.hypot(candidates[:, 0] - robot[0], candidates[:, 1] - robot[1])
    x, y = candidates[int(np.argmax(far))]
    return float(x), float(y)


class BlockLift(EpisodePerturbation):
    """Figure 3.6's person: once the running skill has pushed its block for the scenario's ``after_push_s``,
    lift it out of the prongs and put it at :func:`lift_target`. Acts once while ``armed`` (re-arm it for
    another lift), and only while a task runs."""

    def __init__(self, armed: bool = True):
        self.armed, self.acted_at = armed, []

    def step(self, episode: Episode) -> None:
        if episode.spec is not None:
            self.lift_if_due(episode.station, episode.context)

    def lift_if_due(self, station: Station, root_context) -> float | None:
        """Lift the block if armed and it has been pushed long enough; returns when it happened, else None."""
        skill = station.executor.memory(root_context).skill
        since = None if skill is None else skill.pushing_since
        after = (station.scenario.perturbation or LiftSettings()).after_push_s
        now = root_context.get_time()
        if not self.armed or since is None or now - since < after:
            return None
        plant = station.plant
        plant_context = plant.GetMyContextFromRoot(root_context)
        base = plant.GetBodyByName(station.robot_model.base_body, station.robot_model.instance)
        block_body = plant.GetBodyByName("block", plant.GetModelInstanceByName(skill.block))
        robot = body_pose_2d(plant.EvalBodyPoseInWorld(plant_context, base))
        block = body_pose_2d(plant.EvalBodyPoseInWorld(plant_context, block_body))
        station.set_block_pose(root_context, skill.block, *lift_target(station, robot, block), 0.0)
        self.armed = False
        self.acted_at.append(now)
        return now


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


class Person(EpisodePerturbation):
    """The scripted person of dissertation 5.3.2: a seeded draw of ``blocks`` of the world's tagged blocks (any
    colours), each put down at a random free spot of the reveal area, the first after :data:`FIRST_PLACE_S`
    and each next one a random gap later (uniform in ``gap_s``; she waits while the area has no room, and
    never puts a block within :data:`HAND_CLEARANCE` of the robot's hand while it is low over the table).
    ``on_place(t, block, colour)`` is told of every block put down."""

    def __init__(self, station: Station, seed: int, blocks: int, gap_s: tuple[float, float],
                 on_place: Callable[[float, str, str], None] | None = None):
        self.rng = np.random.default_rng(seed)
        self.station, self.on_place = station, on_place
        everyone = station.parts.blocks
        self.chosen = [everyone[i] for i in self.rng.permutation(len(everyone))[:blocks]]
        self.colours = {b.name: station.world.tag_colours[b.tag_id] for b in self.chosen}
        gaps = self.rng.uniform(*gap_s, size=len(self.chosen) - 1)
        self.times = FIRST_PLACE_S + np.concatenate([[0.0], np.cumsum(gaps)])
        self.revealed: list[str] = []
        self.acted_at: list[float] = []

    @property
    def done(self) -> bool:
        return len(self.revealed) == len(self.chosen)

    def step(self, episode: Episode) -> None:
        self.put_down_if_due(episode.context)

    def _low_hand(self, plant_context) -> np.ndarray | None:
        """Where the robot's hand is, when it is low over the table."""
        hand = self.station.robot.hand
        if hand is None:
            return None
        plant = self.station.plant
        p = plant.EvalBodyPoseInWorld(plant_context, plant.GetBodyByName(hand)).translation()
        return p if p[2] < self.station.world.table.z + HAND_LOW else None

    def put_down_if_due(self, root_context) -> None:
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
        self.acted_at.append(now)
        if self.on_place is not None:
            self.on_place(now, block.name, self.colours[block.name])
