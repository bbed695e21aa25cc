"""Headless chromium shows the Turtlebot station in Meshcat: the live page and the HTML replay.

The camera looks straight down on the map, so the screenshot's layout is the
map's (image right = +x, image up = +y): the red room along the bottom, the
green room top-left, the blue room top-right, the yellow block in the red
room. The checks are on pixels: colour counts near each wall colour and the
block's, and where those colours sit in the image.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from browser_check import colour_mask, find_chromium, load_rgb, screenshot

pytestmark = pytest.mark.skipif(find_chromium() is None,
                                reason="chromium is not installed (scripts/setup.sh installs it with apt-get)")

SIZE = (1024, 768)
UI_ROWS = 50  # Meshcat's stats panel (top left) and "Open Controls" (top right) sit in the top rows
TOL = 0.2  # max abs difference per channel: Meshcat's lights shade the flat colours by up to ~0.2

BLUE = (0.2, 0.35, 0.9)
RED = (0.85, 0.2, 0.2)
GREEN = (0.2, 0.7, 0.3)
YELLOW = (0.95, 0.8, 0.1)

# Seen at 1024 x 768 (the top UI rows cut): blue ~23.7k, red ~60k, green ~21k, yellow ~200 pixels
# (the block's top carries a white tag, so only its rim and sides are yellow).
MIN_PIXELS = {"blue": 5000, "red": 10000, "green": 5000, "yellow": 60}
COLOURS = {"blue": BLUE, "red": RED, "green": GREEN, "yellow": YELLOW}


@pytest.fixture(scope="module")
def station_meshcat():
    from pydrake.geometry import Meshcat, MeshcatParams

    from groundplan.robots import load_scenario
    from groundplan.systems.station import build_station

    meshcat = Meshcat(MeshcatParams(host="127.0.0.1"))
    scenario = load_scenario()
    station = build_station(scenario, meshcat=meshcat)
    context = station.create_context()
    xmin, ymin, xmax, ymax = scenario.world_data.bounds
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
    # Straight down from 0.8 x the map's width (Meshcat's 75-degree camera then frames the map);
    # the 1 cm offset in y fixes the view's "up" to +y.
    meshcat.SetCameraPose([cx, cy - 0.01, 0.8 * (xmax - xmin)], [cx, cy, 0.0])
    station.diagram.ForcedPublish(context)
    yield station, context, meshcat
    meshcat.Delete()


def drawn(rgb: np.ndarray) -> bool:
    """The page shows the scene as :func:`check_scene` expects it (below the UI rows): every colour, each where the
    top-down camera puts it (so a frame drawn before the camera pose arrived is not taken)."""
    try:
        check_scene(rgb[UI_ROWS:], "")
    except AssertionError:
        return False
    return True


def shoot(target, out_png):
    """Screenshot ``target`` once the whole scene is drawn (on a busy machine the page receives the scene's
    objects over seconds), or as it stands after 60 s."""
    return load_rgb(screenshot(target, out_png, size=SIZE, wait_ms=1000, timeout_s=60, until=drawn))[UI_ROWS:]


def check_scene(rgb: np.ndarray, what: str) -> dict[str, int]:
    height, width, _ = rgb.shape
    assert rgb.std(axis=(0, 1)).min() > 0.05, f"{what}: the screenshot is (nearly) uniform"
    counts, centroids = {}, {}
    for name, colour in COLOURS.items():
        mask = colour_mask(rgb, colour, TOL)
        counts[name] = int(mask.sum())
        if counts[name]:
            rows, cols = np.nonzero(mask)
            centroids[name] = (cols.mean() / width, rows.mean() / height)  # (0, 0) top left, (1, 1) bottom right
    for name, minimum in MIN_PIXELS.items():
        assert counts[name] >= minimum, f"{what}: {counts[name]} {name} pixels, expected >= {minimum}: {counts}"
    # The rooms' layout in the top-down view.
    bx, by = centroids["blue"]
    gx, gy = centroids["green"]
    rx, ry = centroids["red"]
    yx, yy = centroids["yellow"]
    assert bx > 0.5 and by < 0.5, f"{what}: the blue room is not top right: {centroids}"
    assert gx < 0.5 and gy < 0.5, f"{what}: the green room is not top left: {centroids}"
    assert ry > 0.5, f"{what}: the red room is not along the bottom: {centroids}"
    assert yy > 0.5, f"{what}: the yellow block is not in the red room: {centroids}"
    return counts


def test_live_meshcat_page_shows_the_scene(station_meshcat, tmp_path):
    _, _, meshcat = station_meshcat
    start = time.perf_counter()
    rgb = shoot(meshcat.web_url(), tmp_path / "live.png")
    counts = check_scene(rgb, f"live page {meshcat.web_url()}")
    print(f"live page: {counts} in {time.perf_counter() - start:.1f} s")


def test_html_replay_shows_the_scene(station_meshcat, tmp_path):
    from pydrake.systems.analysis import Simulator

    station, context, meshcat = station_meshcat
    simulator = Simulator(station.diagram, context)
    station.visualizer.StartRecording()
    simulator.AdvanceTo(0.5)
    station.visualizer.StopRecording()
    station.visualizer.PublishRecording()
    html = tmp_path / "replay.html"
    html.write_text(meshcat.StaticHtml())
    assert html.stat().st_size > 10_000
    start = time.perf_counter()
    rgb = shoot(html, tmp_path / "replay.png")
    counts = check_scene(rgb, f"replay {html}")
    print(f"replay: {counts} in {time.perf_counter() - start:.1f} s")


def test_a_screenshot_waits_for_its_test_and_keeps_the_last_shot(tmp_path):
    """``until`` is tried on shot after shot while it fails; when it never passes, the last shot is kept."""
    page = tmp_path / "late.html"
    # The page turns blue 1.5 s after it has loaded: chromium's own --screenshot would shoot it white.
    page.write_text("<html><body style='margin:0;background:#fff'><script>"
                    "setTimeout(() => document.body.style.background = '#3359e6', 1500)</script></body></html>")
    shots = []

    def blue(rgb):
        shots.append(rgb)
        return colour_mask(rgb, BLUE, TOL).mean() > 0.9

    rgb = load_rgb(screenshot(page, tmp_path / "late.png", size=(320, 240), wait_ms=100, timeout_s=30, until=blue))
    assert colour_mask(rgb, BLUE, TOL).mean() > 0.9 and len(shots) > 1
    assert colour_mask(shots[0], (1.0, 1.0, 1.0), 0.05).mean() > 0.9  # the first shot, before the change
    out = screenshot(page, tmp_path / "never.png", size=(320, 240), wait_ms=100, timeout_s=2, until=lambda rgb: False)
    assert out.is_file() and load_rgb(out).shape == (240, 320, 3)
