"""How well the wrist camera finds blocks: seeded placements in the reveal area, tags alone vs fused with depth.

How the lead uses it (``bench table``; also ``python -m groundplan.bench.tag_detection``)::

    result = measure_detection_accuracy(world, placements=100, seed=0, X_WC=scan_pose(world))
    console.print(accuracy_table(result))
    result.fused.id_accuracy, result.fused.position_error_mm, result.fused.yaw_error_deg, result.as_json()

The experiment of the dissertation's Baxter (5.3.2), measured: each of
``placements`` scenes puts 1 to 4 tagged blocks (distinct ids drawn from the
world's tag table) at random free spots and yaws in the reveal area, and
with probability ``hidden_tag_rate`` one more block whose tag is hidden
(no tile, or a grey plate over it: only depth and its pixels can find it
and tell its colour; a wrong colour is a failure, an unknown one is not); a
camera fixed at ``X_WC`` (by default :func:`scan_pose`: 0.40 m above the
reveal area's centre, looking straight down) takes one image-mode scan of
:class:`~groundplan.systems.wrist_perception.WristPerception`. Each placed
block is matched to the nearest reported block within half a block in xy;
an unmatched block counts as a wrong id. Position error is the distance of
the reported centre from the true one (3-D), yaw error modulo 90 degrees.
"tags" scores the tags' own pose estimates, "fused" the system's output.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import Box, GeometryInstance, IllustrationProperties, PerceptionProperties, Rgba
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from rich import box
from rich.table import Table

from ..systems.block_clusters import wrap_quarter_turn
from ..worlds.table_scene import (
    TaggedBlock,
    add_tabletop,
    add_tagged_block,
    add_world_blocks,
    block_pose,
    park_block,
    place_block,
)
from ..worlds.table import TabletopWorld, sample_free_spot
from ..systems.wrist_perception import WristPerception

SCAN_HEIGHT = 0.40
"""The scan pose's camera height above the table top (m)."""


def scan_pose(world: TabletopWorld, height: float = SCAN_HEIGHT) -> RigidTransform:
    """X_WC: the camera ``height`` above the reveal area's centre looking straight down (image right along W's +x)."""
    return RigidTransform(RotationMatrix.MakeXRotation(math.pi), [world.reveal.x, world.reveal.y,
                                                                   world.table.z + height])


@dataclass(frozen=True)
class MethodAccuracy:
    """One method's scores over every tagged block placed: ids right, and the errors of the matched blocks."""

    blocks: int
    id_correct: int
    position_errors_mm: tuple[float, ...]
    yaw_errors_deg: tuple[float, ...]

    @property
    def id_accuracy(self) -> float:
        return self.id_correct / max(self.blocks, 1)

    @property
    def position_error_mm(self) -> tuple[float, float]:
        """(median, max) over the matched blocks."""
        return _median_max(self.position_errors_mm)

    @property
    def yaw_error_deg(self) -> tuple[float, float]:
        return _median_max(self.yaw_errors_deg)

    def as_json(self) -> dict:
        (p_med, p_max), (y_med, y_max) = self.position_error_mm, self.yaw_error_deg
        return {"blocks": self.blocks, "id_accuracy": self.id_accuracy, "position_error_mm_median": p_med,
                "position_error_mm_max": p_max, "yaw_error_deg_median": y_med, "yaw_error_deg_max": y_max}


@dataclass(frozen=True)
class DetectionAccuracy:
    """Tags alone and fused, the hidden-tag blocks found (by depth, no tag) and their colours, ms per scan.

    ``scan_ms`` leaves out the first scan, ``first_scan_ms``: VTK builds its
    render pipeline then (a few hundred ms, once per renderer).
    """

    placements: int
    seed: int
    tags: MethodAccuracy
    fused: MethodAccuracy
    hidden_placed: int
    hidden_found: int
    hidden_colour_correct: int
    hidden_colour_wrong: int
    found_without_tag: int
    false_blocks: int
    scan_ms: tuple[float, ...]
    stage_ms: dict[str, float]
    first_scan_ms: float

    def as_json(self) -> dict:
        return {"placements": self.placements, "seed": self.seed, "tags_alone": self.tags.as_json(),
                "fused": self.fused.as_json(), "hidden_tag_blocks": self.hidden_placed,
                "hidden_tag_found": self.hidden_found, "hidden_tag_colour_correct": self.hidden_colour_correct,
                "hidden_tag_colour_wrong": self.hidden_colour_wrong,
                "found_without_tag": self.found_without_tag, "false_blocks": self.false_blocks,
                "scan_ms_median": float(np.median(self.scan_ms)), "scan_ms_max": float(np.max(self.scan_ms)),
                "stage_ms_median": self.stage_ms, "first_scan_ms": self.first_scan_ms}


def _median_max(values) -> tuple[float, float]:
    return (float(np.median(values)), float(np.max(values))) if len(values) else (math.nan, math.nan)


class _Scores:
    def __init__(self):
        self.blocks = self.correct = 0
        self.position: list[float] = []
        self.yaw: list[float] = []

    def add(self, truth_id: int, X_WB: RigidTransform, found) -> None:
        """``found``: (tag_id, p_W, yaw) of the matched report, or None."""
        self.blocks += 1
        if found is None:
            return
        tag_id, p_W, yaw = found
        self.correct += tag_id == truth_id
        self.position.append(1000 * float(np.linalg.norm(p_W - X_WB.translation())))
        R = X_WB.rotation().matrix()
        self.yaw.append(abs(math.degrees(wrap_quarter_turn(yaw - math.atan2(R[1, 0], R[0, 0])))))

    def result(self) -> MethodAccuracy:
        return MethodAccuracy(self.blocks, self.correct, tuple(self.position), tuple(self.yaw))


def _match(reports, p_W: np.ndarray, radius: float):
    """The report nearest ``p_W`` in xy within ``radius``, or None; reports have ``p_W``."""
    best = min(reports, key=lambda r: np.hypot(*(r.p_W[:2] - p_W[:2])), default=None)
    return best if best is not None and np.hypot(*(best.p_W[:2] - p_W[:2])) <= radius else None


def _covered_block(plant, world: TabletopWorld, colour: str) -> TaggedBlock:
    """A block with a grey 2 mm plate over its top, where the tag would be (no colour there; its sides have one)."""
    block = add_tagged_block(plant, f"covered_{colour}", world.block_size, world.rgb(colour), None)
    plate = GeometryInstance(RigidTransform([0.0, 0.0, world.block_size / 2 + 0.001]),
                             Box(world.block_size, world.block_size, 0.002), f"covered_{colour}_plate")
    plate.set_illustration_properties(IllustrationProperties())
    perception = PerceptionProperties()
    perception.AddProperty("phong", "diffuse", Rgba(0.6, 0.6, 0.6, 1.0))
    plate.set_perception_properties(perception)
    plant.RegisterVisualGeometry(plant.get_body(block.body), plate)
    return block


def measure_detection_accuracy(world: TabletopWorld, placements: int = 100, seed: int = 0,
                               X_WC: RigidTransform | None = None, hidden_tag_rate: float = 0.25,
                               on_placement: Callable[[int], None] | None = None) -> DetectionAccuracy:
    """Scan ``placements`` seeded scenes from ``X_WC`` (default :func:`scan_pose`) and score every block."""
    X_WC = scan_pose(world) if X_WC is None else X_WC
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.002, discrete_contact_approximation="sap"),
                                           builder)
    add_tabletop(plant, world)
    tagged = add_world_blocks(plant, world)
    hidden = [add_tagged_block(plant, f"untagged_{colour}", world.block_size, world.rgb(colour), None)
              for colour in world.colours]
    hidden += [_covered_block(plant, world, colour) for colour in world.colours]
    plant.Finalize()
    perception = builder.AddSystem(WristPerception(plant, scene_graph, "world", X_WC, world, seed=seed))
    builder.Connect(scene_graph.get_query_output_port(), perception.GetInputPort("geometry_query"))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    warm_up = perception.scan(scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(context)), 0,
                              0.0)  # VTK builds its pipeline on the first render: timed apart, not scored
    rng = np.random.default_rng(seed)
    tags, fused = _Scores(), _Scores()
    hidden_placed = hidden_found = hidden_colour = hidden_wrong = without_tag = false_blocks = 0
    scan_ms, stages = [], []
    colour_of_hidden = {block.name: block.name.split("_")[1] for block in hidden}
    for index in range(placements):
        for slot, block in enumerate(tagged + hidden):
            park_block(plant, plant_context, block, world, slot)
        chosen = [tagged[i] for i in rng.choice(len(tagged), size=int(rng.integers(1, 5)), replace=False)]
        if rng.random() < hidden_tag_rate:
            chosen.append(hidden[int(rng.integers(len(hidden)))])
        occupied = []
        for block in chosen:
            spot = sample_free_spot(world.reveal, rng, occupied, world.block_size)
            occupied.append(spot)
            place_block(plant, plant_context, block, world, *spot, yaw=float(rng.uniform(-math.pi, math.pi)), drop=0.0)
        query = scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(context))
        result = perception.scan(query, index + 1, 0.0)
        scan_ms.append(sum(result.timing_ms.values()))
        stages.append(result.timing_ms)
        matched = set()
        for block in chosen:
            X_WB = block_pose(plant, plant_context, block)
            found = _match(result.observations, X_WB.translation(), world.block_size / 2)
            if found is not None:
                matched.add(id(found))
            if block.tag_id is None:
                hidden_placed += 1
                if found is not None and found.tag_id is None:
                    hidden_found += 1
                    hidden_colour += found.colour == colour_of_hidden[block.name]
                    hidden_wrong += found.colour not in (None, colour_of_hidden[block.name])
                continue
            sighting = _match(result.tags, X_WB.translation(), world.block_size / 2)
            tags.add(block.tag_id, X_WB, None if sighting is None else (sighting.tag_id, sighting.p_W, sighting.yaw))
            fused.add(block.tag_id, X_WB, None if found is None else (found.tag_id, found.p_W, found.yaw))
            without_tag += found is not None and found.tag_id is None
        false_blocks += sum(id(observation) not in matched for observation in result.observations)
        if on_placement is not None:
            on_placement(index)
    stage_ms = {key: float(np.median([s[key] for s in stages])) for key in stages[0]} if stages else {}
    return DetectionAccuracy(placements, seed, tags.result(), fused.result(), hidden_placed, hidden_found,
                             hidden_colour, hidden_wrong, without_tag, false_blocks, tuple(scan_ms), stage_ms,
                             sum(warm_up.timing_ms.values()))


def accuracy_table(result: DetectionAccuracy) -> Table:
    """The comparison as a rich table: one row per method, then the hidden-tag blocks and the cost of a scan."""
    table = Table(title=f"wrist-camera detection: {result.placements} seeded placements (seed {result.seed})",
                  box=box.SIMPLE_HEAVY)
    for column in ("method", "blocks", "id correct", "position error mm (median / max)",
                   "yaw error deg (median / max)"):
        table.add_column(column, justify="left" if column == "method" else "right")
    for name, method in (("tags alone", result.tags), ("fused with depth", result.fused)):
        (p_med, p_max), (y_med, y_max) = method.position_error_mm, method.yaw_error_deg
        table.add_row(name, str(method.blocks), f"{100 * method.id_accuracy:.1f}%", f"{p_med:.2f} / {p_max:.2f}",
                      f"{y_med:.2f} / {y_max:.2f}")
    stages = ", ".join(f"{key} {value:.1f}" for key, value in result.stage_ms.items())
    table.caption = (f"hidden-tag blocks: {result.hidden_found}/{result.hidden_placed} found by depth, "
                     f"{result.hidden_colour_correct} with the right colour, {result.hidden_colour_wrong} with a "
                     f"wrong one (the rest unknown); tagged blocks reported without a tag: "
                     f"{result.found_without_tag}; reports matching no block: {result.false_blocks}; "
                     f"ms per scan: median {np.median(result.scan_ms):.1f}, max {np.max(result.scan_ms):.1f} "
                     f"({stages}); the first scan (VTK's warm-up, not scored) {result.first_scan_ms:.0f}")
    return table


if __name__ == "__main__":
    import argparse

    from rich.progress import Progress

    from ..console import console
    from ..worlds.kinds import load_world

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="baxter-table")
    parser.add_argument("--placements", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--height", type=float, default=SCAN_HEIGHT)
    args = parser.parse_args()
    tabletop = load_world(args.world)
    with Progress(console=console, transient=True) as progress:
        task = progress.add_task("placements", total=args.placements)
        outcome = measure_detection_accuracy(tabletop, args.placements, args.seed, scan_pose(tabletop, args.height),
                                             on_placement=lambda _: progress.advance(task))
    console.print(accuracy_table(outcome))
