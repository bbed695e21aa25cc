"""An episode at Baxter's table: a person puts blocks down one at a time while a standing instruction runs.

A configuration of :func:`.episode.run_station_episode`: the scripted person
(:class:`.perturbations.Person`) as its perturbation and
:class:`.checks.BlocksBinned` as its check. The station runs the instruction
throughout; the episode ends once the last block has been put down and every
block is off the table (in the bin or the aside area), when the executor
gives up on a skill, or at ``max_sim_s``.

What is counted comes from the plant (the blocks' true poses), not from the
robot's perception: blocks binned by colour, and when the first red block
entered the bin (the number of blocks revealed by then: the GLTL failure);
and from the executor's typed skill events: grasp attempts (grasping skills
that finished, and grasps that closed on nothing) and successes (grasping
skills that finished: the block went where it was meant to).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

from ..planning.task_spec import TaskSpec
from ..robots.skills import SkillEvent, SkillEventKind
from ..systems.station import Station
from ..worlds.table import BIN_AREA
from .checks import BlocksBinned
from .episode import run_station_episode
from .perturbations import EpisodePerturbation, Person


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
    reason: str = ""
    failures: list[str] = field(default_factory=list)
    events: list[SkillEvent] = field(default_factory=list)

    def binned(self, colour: str | None = None, exclude: str | None = None) -> int:
        return sum(1 for b in self.revealed if self.final_area.get(b) == BIN_AREA
                   and (colour is None or self.colours[b] == colour) and self.colours[b] != exclude)

    def count(self, colour: str | None = None, exclude: str | None = None) -> int:
        return sum(1 for b in self.revealed if (colour is None or self.colours[b] == colour)
                   and self.colours[b] != exclude)

    @property
    def realtime_factor(self) -> float:
        return self.sim_s / self.wall_s if self.wall_s > 0 else math.inf


def grasp_counts(events: list[SkillEvent]) -> tuple[int, int]:
    """(attempts, successes) of grasping: a grasping skill that finished held its block; one whose grasp
    closed on nothing missed it."""
    held = sum(1 for e in events if e.kind is SkillEventKind.FINISHED and e.grasps)
    missed = sum(1 for e in events if e.kind is SkillEventKind.GRASP_EMPTY)
    return held + missed, held


def run_table_episode(station: Station, spec: TaskSpec, seed: int = 0, blocks: int = 8,
                      gap_s: tuple[float, float] = (6.0, 16.0), max_sim_s: float | None = None,
                      pace: bool = False, record_html: str | None = None, on_place=None,
                      on_stack=None, perturbations: Sequence[EpisodePerturbation] = ()) -> TableEpisode:
    """Run ``spec`` at the table while ``blocks`` blocks are put down (seeded); see the module docstring.
    ``on_place(t, block, colour)`` is told of every block put down, ``on_stack(t, stack)`` of every change of
    the planner's task stack; ``perturbations`` act beside the person."""
    person = Person(station, seed, blocks, gap_s, on_place)
    binned = BlocksBinned(person)
    report = run_station_episode(station, [spec], seed=seed, checks=[binned], perturbations=[person, *perturbations],
                                 max_sim_s=max_sim_s, pace=pace, record_html=record_html, record_trajectory=False,
                                 on_stack=on_stack, on_end=lambda context: binned.measure(station, context))
    attempts, successes = grasp_counts(report.events)
    return TableEpisode(revealed=person.revealed, colours=person.colours, final_area=binned.areas,
                        first_red_binned_after=binned.first_red_binned_after, grasp_attempts=attempts,
                        grasp_successes=successes, sim_s=report.sim_s, wall_s=report.wall_s,
                        finished=report.success, reason=report.reason, failures=report.failures,
                        events=report.events)
