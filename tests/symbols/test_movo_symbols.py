"""The symbol pipeline on the Movo: its demonstrator, its forward-crop features, the same pipeline learning its
five behaviours, and (slow) one instruction followed in Drake with ICP localisation."""

import dataclasses
import math

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.commands.symbols import TRAINING_WORLDS, corridor_scenarios, record_set, start_of
from groundplan.planning.motion.raycast import ScanModel
from groundplan.symbols.classifiers import symbol_features
from groundplan.symbols.demos import load_demos
from groundplan.symbols.hmm import StickyHmmConfig
from groundplan.symbols.pipeline import train_symbol_model
from groundplan.symbols.recorder import Route, record_demo
from groundplan.robots.movo_module import MOVO_BEHAVIOURS, MovoModule
from groundplan.symbols.robots import demo_robot

MOVO = demo_robot("movo", MovoModule.symbol_profile)


@pytest.fixture(scope="module")
def movo_demos(tmp_path_factory):
    folder = tmp_path_factory.mktemp("movo_demos")
    record_set(corridor_scenarios(TRAINING_WORLDS, "movo"), 5, folder, seed=0, robot="movo")
    return load_demos(folder)


@pytest.fixture(scope="module")
def movo_model(movo_demos):
    torch.set_num_threads(1)
    config = dataclasses.replace(MOVO.pipeline_config(0), hmm=StickyHmmConfig(sweeps=40))
    return train_symbol_model(movo_demos, config, MOVO.scanner)[0]


def test_the_movo_demonstrator_logs_v_omega_at_45_hz_and_scans_at_15_hz(movo_demos):
    assert sorted({d.label.behaviour for d in movo_demos}) == sorted(MOVO_BEHAVIOURS)
    assert len(movo_demos) == 25
    for d in movo_demos:
        assert d.actions.shape[1] == 2 and d.observations.shape[1] == 270
        assert d.action_rate_hz == pytest.approx(45.0, rel=0.01)
        assert d.observation_rate_hz == pytest.approx(15.0, rel=0.01)


@pytest.mark.parametrize("world", ["corridor-train-1", "corridor-train-4", "corridor-unseen-2"])
def test_every_movo_behaviour_written_down_is_reached_by_its_route(world):
    (scenario,) = corridor_scenarios(world, "movo")
    for behaviour in MOVO_BEHAVIOURS:
        goal = scenario.behaviours[behaviour]
        rng = np.random.default_rng(1)
        demo = record_demo(scenario.world_data.corridor_map, Route(start_of(scenario), goal.straight_m, goal.turn_deg),
                           behaviour, "x", "d", rng, MOVO.scanner, MOVO.expert)
        # integrate the logged (v, omega) is not the pose (the base also slid sideways); the scan at the end is:
        # compare it with the scan the scanner casts from the behaviour region's centre at its heading
        cx, cy = goal.region().centre
        expected = MOVO.scanner.true_ranges(scenario.world_data.corridor_map.segments,
                                            np.array([[cx, cy, math.radians(goal.yaw_deg)]]))
        crop = symbol_features(demo.observations[-1:], MOVO.symbols) - symbol_features(expected, MOVO.symbols)
        assert np.median(np.abs(crop)) < 40.0, (world, behaviour)  # cm: it ended where the behaviour ends


def test_features_are_the_forward_crop_in_centimetres():
    scans = np.linspace(0.5, 3.0, 270)[None]
    scans[0, 135] = np.inf
    features = symbol_features(scans, MOVO.symbols)
    assert features.shape == (1, 90)
    np.testing.assert_allclose(features[0], np.minimum(np.where(np.isinf(scans[0, 90:180]), 2.0, scans[0, 90:180]), 2.0) * 100)


def test_the_scan_model_casts_from_its_forward_offset():
    segments = np.array([[3.0, -2.0, 3.0, 2.0]])
    ahead = ScanModel(rays=3, fov_deg=90, offset_x=0.22).true_ranges(segments, np.array([[0.0, 0.0, 0.0]]))
    plain = ScanModel(rays=3, fov_deg=90).true_ranges(segments, np.array([[0.22, 0.0, 0.0]]))
    np.testing.assert_allclose(ahead, plain)
    assert ahead[0, 1] == pytest.approx(2.78)


def test_the_same_pipeline_learns_the_movos_five_behaviours(movo_model):
    model = movo_model
    refs = model.references
    assert set(refs) == set(MOVO_BEHAVIOURS)
    assert all(refs[b] for b in MOVO_BEHAVIOURS), refs
    # in-place turns are one turn symbol; the intersection turns are the straight symbol then that turn's
    assert refs["intersection_left"] == refs["intersection"] + refs["inplace_left"]
    assert refs["intersection_right"] == refs["intersection"] + refs["inplace_right"]
    assert refs["inplace_left"] != refs["inplace_right"]
    assert model.scanner.offset_x == pytest.approx(0.22) and model.config.crop_deg == 90


def test_an_unknown_robot_exits_2(tmp_path):
    result = CliRunner().invoke(app, ["record-demos", "--robot", "r2d2", "--out", str(tmp_path / "d")])
    assert result.exit_code == 2 and "r2d2" in result.output and "known: turtlebot, movo" in result.output
    result = CliRunner().invoke(app, ["record-demos", "--robot", "baxter", "--out", str(tmp_path / "d")])
    assert result.exit_code == 2 and "no symbol-learning robot 'baxter'" in result.output



def test_the_movo_turns_in_place_in_drake_planning_from_its_icp_estimate(movo_model):
    from groundplan.commands.symbol_maps import drake_run

    (scenario,) = corridor_scenarios("corridor-unseen-3", "movo")
    spec = movo_model.ground("turn to your left").spec
    assert spec.symbols == movo_model.references["inplace_left"]
    errors = []
    end, report = drake_run(scenario, spec, seed=0, localisation_errors=errors)
    assert report.success, report.reason
    assert scenario.behaviours["inplace_left"].region().holds(*end)
    assert len(errors) > 10 and np.median(errors) < 0.03


@pytest.mark.slow
def test_the_movo_demo_follows_its_default_instruction_and_writes_a_replay(tmp_path, monkeypatch):
    monkeypatch.setenv("GROUNDPLAN_CACHE", str(tmp_path / "cache"))
    result = CliRunner().invoke(app, ["demo", "--robot", "movo", "--scenario", "corridor-unseen-1", "--command",
                                      "go straight and then turn right", "--fast", "--out", str(tmp_path / "demo")],
                                env={"COLUMNS": "200", "NO_COLOR": "1"})
    assert result.exit_code == 0, result.output
    assert "success" in result.output and (tmp_path / "demo" / "replay.html").stat().st_size > 100_000


@pytest.mark.slow
def test_bench_symbols_on_the_movo_reports_localisation_and_the_paced_45_hz_test(tmp_path):
    import json

    out = tmp_path / "bench.json"
    result = CliRunner().invoke(app, ["bench", "symbols", "--robot", "movo", "--sizes", "25", "--folds", "2", "--runs",
                                      "1", "--drake", "2", "--rate-seconds", "5", "--out", str(tmp_path / "b"),
                                      "--json", str(out)], env={"COLUMNS": "200", "NO_COLOR": "1"})
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    unseen = data["sizes"]["25"]["unseen_maps"]
    assert data["robot"] == "movo" and unseen["drake_runs"] == 2
    assert unseen["localisation_error_m_median"] < 0.05
    rate = data["rate_test"]
    assert rate["control_rate_hz"] == 45.0 and rate["lidar_rate_hz"] == 15.0
    assert rate["commands"] == pytest.approx(5 * 45, abs=2) and "deadline_misses" in rate
