"""Demonstration folders: the recorder's output loads back; malformed files are refused, naming the file."""

import numpy as np
import pytest

from groundplan.planning.domains.corridor import BEHAVIOURS
from groundplan.symbols.demos import DemoError, load_demos, save_demo
from groundplan.symbols.recorder import Route, record_demo

from .conftest import CROSS, ROUTES


def record(folder, behaviours=BEHAVIOURS, seed=0):
    rng = np.random.default_rng(seed)
    for k, behaviour in enumerate(behaviours):
        straight, turn = ROUTES[behaviour]
        save_demo(record_demo(CROSS, Route((0.0, 0.0, 0.0), straight, turn), behaviour, f"do {behaviour}",
                              f"demo_{k:03d}", rng), folder)


def test_recorded_streams_have_their_own_rates_and_labels(tmp_path):
    record(tmp_path)
    demos = load_demos(tmp_path)
    assert [d.label.behaviour for d in demos] == list(BEHAVIOURS)
    for d in demos:
        assert d.observations.shape[1] == 270
        assert d.action_rate_hz == pytest.approx(20.0, rel=0.01)
        assert d.observation_rate_hz == pytest.approx(30.0, rel=0.01)
        assert d.label.phase_ends[-1] <= d.t_actions[-1] + 0.1
    end = demos[2]
    assert end.label.phase_places == ("straight@dead_end",)
    assert end.observations[-1][135] < 0.7  # the dead end's wall straight ahead
    assert demos[3].label.phase_places == ("straight@crossing", "left@crossing")
    assert np.isinf(demos[0].observations).any()  # misses report inf, as the Drake LIDAR does


def test_missing_instruction_sidecar_is_named(tmp_path):
    record(tmp_path, BEHAVIOURS[:2])
    (tmp_path / "demo_001.txt").unlink()
    with pytest.raises(DemoError, match=r"demo_001\.npz.*demo_001\.txt is missing"):
        load_demos(tmp_path)


def test_missing_array_and_mismatched_time_stamps_are_named(tmp_path):
    record(tmp_path, BEHAVIOURS[:1])
    np.savez(tmp_path / "bad.npz", observations=np.zeros((5, 270)), t_observations=np.arange(5.0),
             actions=np.zeros((4, 2)))
    (tmp_path / "bad.txt").write_text("turn\n")
    with pytest.raises(DemoError, match=r"bad\.npz: missing array t_actions"):
        load_demos(tmp_path)
    np.savez(tmp_path / "bad.npz", observations=np.zeros((5, 270)), t_observations=np.arange(4.0),
             actions=np.zeros((4, 2)), t_actions=np.arange(4.0))
    with pytest.raises(DemoError, match=r"bad\.npz: t_observations has shape \(4,\), but observations has 5 rows"):
        load_demos(tmp_path)


def test_a_rate_unlike_the_folders_is_named(tmp_path):
    record(tmp_path, BEHAVIOURS[:3])
    n = 40
    np.savez(tmp_path / "slow.npz", observations=np.zeros((n, 270)), t_observations=np.arange(n) / 10.0,
             actions=np.zeros((n, 2)), t_actions=np.arange(n) / 20.0)
    (tmp_path / "slow.txt").write_text("turn left\n")
    with pytest.raises(DemoError, match=r"slow\.npz: observation rate 10\.0 Hz, the folder's is 30\.0 Hz"):
        load_demos(tmp_path)


def test_wrong_scan_width_and_bad_label_are_named(tmp_path):
    record(tmp_path, BEHAVIOURS[:2])
    np.savez(tmp_path / "narrow.npz", observations=np.zeros((40, 90)), t_observations=0.01 + np.arange(40) / 30.0,
             actions=np.zeros((27, 2)), t_actions=np.arange(27) / 20.0)
    (tmp_path / "narrow.txt").write_text("turn left\n")
    with pytest.raises(DemoError, match=r"narrow\.npz: observations are 90 wide"):
        load_demos(tmp_path)
    (tmp_path / "narrow.npz").unlink()
    (tmp_path / "demo_000.label.json").write_text('{"behaviour": "dance", "phase_ends": [], "phase_places": []}')
    with pytest.raises(DemoError, match=r"demo_000\.label\.json: behaviour 'dance'"):
        load_demos(tmp_path)


def test_empty_or_missing_folder(tmp_path):
    with pytest.raises(DemoError, match="no demonstrations"):
        load_demos(tmp_path)
    with pytest.raises(DemoError, match="no such folder"):
        load_demos(tmp_path / "nowhere")
