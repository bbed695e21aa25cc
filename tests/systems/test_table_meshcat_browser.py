"""Headless chromium shows Baxter's table in the HTML replay of a short run: the table's wood and a red and
a blue block put down on it, seen from above.

Slow (``pytest -m slow``): Baxter's meshes make a 60 MB replay that software WebGL takes 30-60 s to draw on
this 2-core machine; the Turtlebot's browser test in the default run covers the Meshcat plumbing.
"""

from __future__ import annotations

import numpy as np
import pytest

from browser_check import colour_mask, find_chromium, load_rgb, screenshot

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(find_chromium() is None,
                                 reason="chromium is not installed (scripts/setup.sh installs it with apt-get)")]

SIZE = (1024, 768)
UI_ROWS = 50
TOL = 0.2
# Colours as Meshcat's lights shade them (seen: the wood 0.75-0.9 red, 0.63-0.83 green, 0.48-0.74 blue);
# the blocks' tops carry white tags, so only their rims show their colour from above.
COLOURS = {"table": (0.78, 0.67, 0.52), "red": (0.85, 0.15, 0.15), "blue": (0.15, 0.3, 0.85)}
TOLERANCES = {"table": 0.08, "red": TOL, "blue": TOL}  # the grey floor and robot are within 0.2 of the wood
MIN_PIXELS = {"table": 20000, "red": 15, "blue": 15}


@pytest.fixture(scope="module")
def table_meshcat():
    from pydrake.geometry import Meshcat, MeshcatParams

    from groundplan.robots import load_scenario
    from groundplan.systems.station import build_station
    from groundplan.worlds.table_scene import place_block

    meshcat = Meshcat(MeshcatParams(host="127.0.0.1"))
    scenario = load_scenario("baxter-table")
    station = build_station(scenario, meshcat=meshcat)
    context = station.create_context()
    plant_context = station.plant.GetMyMutableContextFromRoot(context)
    world = scenario.world_data
    red = next(b for b in station.parts.blocks if world.tag_colours[b.tag_id] == "red")
    blue = next(b for b in station.parts.blocks if world.tag_colours[b.tag_id] == "blue")
    place_block(station.plant, plant_context, red, world, world.reveal.x, world.reveal.y - 0.06, 0.3)
    place_block(station.plant, plant_context, blue, world, world.reveal.x, world.reveal.y + 0.06, -0.2)
    t = world.table
    meshcat.SetCameraPose([t.x + 0.01, t.y, t.z + 1.3], [t.x, t.y, t.z])
    station.diagram.ForcedPublish(context)
    yield station, context, meshcat
    meshcat.Delete()


def on_table(rgb):
    """Pixels of each colour; the blocks' counted inside the table's bounding box (Baxter is red too)."""
    table = colour_mask(rgb, COLOURS["table"], TOLERANCES["table"])
    counts = {"table": int(table.sum())}
    rows, cols = np.nonzero(table)
    box = (slice(rows.min(), rows.max() + 1), slice(cols.min(), cols.max() + 1)) if len(rows) else (slice(0), slice(0))
    for name in ("red", "blue"):
        counts[name] = int(colour_mask(rgb[box], COLOURS[name], TOLERANCES[name]).sum())
    return counts


def drawn(rgb: np.ndarray) -> bool:
    """The table and both blocks are on the screen (below the UI rows)."""
    counts = on_table(rgb[UI_ROWS:])
    return all(counts[name] >= n for name, n in MIN_PIXELS.items())


def shoot(target, out_png):
    """Screenshot ``target`` once the table and blocks are drawn (the replay's meshes take seconds to load),
    or as it stands after 120 s."""
    rgb = load_rgb(screenshot(target, out_png, size=SIZE, wait_ms=2000, timeout_s=120, until=drawn))[UI_ROWS:]
    return rgb, on_table(rgb)


def test_replay_of_a_short_run_shows_the_table_and_the_blocks(table_meshcat, tmp_path):
    from pydrake.systems.analysis import Simulator

    station, context, meshcat = table_meshcat
    simulator = Simulator(station.diagram, context)
    station.visualizer.StartRecording()
    simulator.AdvanceTo(0.3)
    station.visualizer.StopRecording()
    station.visualizer.PublishRecording()
    html = tmp_path / "replay.html"
    html.write_text(meshcat.StaticHtml())
    assert html.stat().st_size > 10_000
    rgb, counts = shoot(html, tmp_path / "replay.png")
    for name, minimum in MIN_PIXELS.items():
        assert counts[name] >= minimum, f"replay: {counts[name]} {name} pixels, expected >= {minimum}: {counts}"
    assert np.isfinite(rgb).all()
