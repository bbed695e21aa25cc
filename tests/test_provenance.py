"""Provenance: every ``--json`` says which commit, machine, packages, command and seeds produced it."""

from __future__ import annotations

import json
import subprocess
from datetime import datetime
from pathlib import Path

import numpy
import pytest
from typer.testing import CliRunner

import groundplan
from groundplan.cli import app
from groundplan.provenance import PACKAGES, git_state, provenance, write_json

ROOT = Path(groundplan.__file__).resolve().parent
GRID = f"{Path(__file__).resolve().parent / 'planning' / 'test_benchmark.py'}:grid_scenario"
KEYS = {"git", "machine", "python", "packages", "command_line", "utc", "seeds"}


def _git(*args: str) -> str | None:
    done = subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True)
    return done.stdout.strip() if done.returncode == 0 else None


def test_record_has_every_fact():
    record = provenance({"seed": 7})
    assert set(record) == KEYS
    assert record["seeds"] == {"seed": 7}
    machine = record["machine"]
    assert machine["cores"] >= 1 and machine["cpu_count"] >= machine["cores"]
    assert machine["memory_bytes"] is None or machine["memory_bytes"] > 2**20
    assert set(record["packages"]) == set(PACKAGES)
    assert record["packages"]["numpy"] == numpy.__version__
    assert record["packages"]["groundplan"] == groundplan.__version__
    assert datetime.fromisoformat(record["utc"]).utcoffset().total_seconds() == 0
    json.dumps(record)  # plain JSON, no objects


def test_git_state_is_none_outside_a_checkout(tmp_path):
    assert git_state(tmp_path) is None


def test_git_state_names_the_checked_out_commit():
    if _git("rev-parse", "--show-toplevel") is None:
        pytest.skip("not a git checkout")
    state = git_state()
    assert state["commit"] == _git("rev-parse", "HEAD")
    assert state["dirty"] == bool(_git("status", "--porcelain", "--untracked-files=no"))


def test_write_json_refuses_to_overwrite_a_provenance_key(tmp_path):
    with pytest.raises(ValueError, match="provenance"):
        write_json(tmp_path / "x.json", {"provenance": "mine"})


def test_bench_planning_json_records_its_provenance(tmp_path):
    out = tmp_path / "bench.json"
    result = CliRunner().invoke(app, ["bench", "planning", "--domain", GRID, "--method", "vi", "--budget", "100000",
                                      "--episodes", "1", "--workers", "1", "--seed", "5", "--no-progress",
                                      "--json", str(out), "--out", str(tmp_path / "plots")])
    assert result.exit_code == 0, result.output
    record = json.loads(out.read_text())["provenance"]
    assert set(record) == KEYS
    assert record["seeds"] == {"seed": 5}
    head = _git("rev-parse", "HEAD") if _git("rev-parse", "--show-toplevel") else None
    assert (record["git"] or {}).get("commit") == head
    assert record["machine"]["cpu_model"]
