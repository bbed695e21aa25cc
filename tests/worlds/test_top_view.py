"""The episode picture of every planar world kind: its floors and walls, the robot's path over them."""

import numpy as np
import pytest
from PIL import Image

from groundplan.bench.episode import EpisodeReport
from groundplan.robots import load_scenario
from groundplan.worlds.top_view import draw_episode


@pytest.mark.parametrize("name,robot", [("cleanup-3room", "turtlebot"), ("corridor-unseen-1", "movo")])
def test_the_top_view_draws_each_planar_world_kind(tmp_path, name, robot):
    scenario = load_scenario(name, robot=robot)
    xmin, ymin, xmax, ymax = scenario.world_data.bounds
    t = np.linspace(0.0, 1.0, 20)
    path = np.column_stack([t, xmin + 0.3 + t, ymin + 0.3 + 0 * t, 0 * t, np.full(20, np.nan), np.full(20, np.nan)])
    report = EpisodeReport(True, True, 1.0, 1.0, "goal reached", np.zeros(1), [], [], trajectory=path)
    draw_episode(scenario, report, tmp_path / "top.png")
    image = np.asarray(Image.open(tmp_path / "top.png").convert("RGB"), dtype=float)
    assert image.shape[0] > 300 and image.shape[1] > 300
    walls = np.all(np.abs(image - 0.35 * 255) < 12, axis=-1).mean()
    assert walls > 0.005, "the walls are drawn"
