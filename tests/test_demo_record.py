"""``demo --headless`` keeps its record: the HTML replay and the plot, as a live run writes; ``--no-replay`` skips it."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.worlds.scenario import SCENARIOS


@pytest.fixture(scope="module")
def short_scenario(tmp_path_factory):
    path = tmp_path_factory.mktemp("scenario") / "short.yaml"
    path.write_text((SCENARIOS / "cleanup-3room.yaml").read_text().replace("max_sim_s: 300", "max_sim_s: 1.5")
                    .replace("world: cleanup-3room", f"world: {SCENARIOS.parent / 'worlds' / 'cleanup-3room.yaml'}"))
    return path


@pytest.mark.parametrize("flags, replay", [([], True), (["--no-replay"], False)])
def test_headless_demo_writes_the_plot_and_the_replay_unless_told_not_to(tmp_path, short_scenario, flags, replay):
    out = tmp_path / "demo"
    result = CliRunner().invoke(app, ["demo", "--headless", "--scenario", str(short_scenario), "--out", str(out),
                                      *flags])
    assert result.exit_code == 1, result.output  # 1.5 s of sim time is too short to finish: the task failed
    assert (out / "trajectory.png").stat().st_size > 1000
    assert (out / "replay.html").exists() == replay
    if replay:
        html = (out / "replay.html").read_text()
        assert "<html" in html.lower() and "meshcat" in html.lower()
    assert "Meshcat:" not in result.output  # no live view was offered


def test_a_skill_that_gives_up_fails_the_demo_with_its_reason(tmp_path):
    """A block pushed into a corner leaves no pose behind it: the push gives up after its tries, exit 1."""
    world = (SCENARIOS.parent / "worlds" / "cleanup-3room.yaml").read_text().replace("x: 1.03, y: 0.69", "x: 0.12, y: 0.12")
    (tmp_path / "w.yaml").write_text(world)
    scenario = tmp_path / "s.yaml"
    scenario.write_text((SCENARIOS / "cleanup-3room.yaml").read_text().replace("world: cleanup-3room", "world: w.yaml"))
    result = CliRunner().invoke(app, ["demo", "--scenario", str(scenario), "--headless", "--no-replay",
                                      "--out", str(tmp_path / "out")], env={"COLUMNS": "200", "NO_COLOR": "1"})
    assert result.exit_code == 1, result.output
    assert "no free pose behind the block (failed 10 times in a row: gave up)" in result.output
