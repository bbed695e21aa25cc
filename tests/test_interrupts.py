"""Ctrl-C ends a sweep cleanly: the jobs that finished are printed and written to --json marked interrupted,
exit code 1, no traceback (bench planning's probe is in tests/test_bad_input.py).

Each verb runs as its own process group, interrupted once it has shown that work is under way, as a
terminal's Ctrl-C does (SIGINT to the whole group, pool workers and planner processes included).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import groundplan

CORPUS = Path(groundplan.__file__).resolve().parent / "datasets" / "cleanup-rss2017"


def interrupt(args: list[str], marker: str, tmp_path: Path, after_s: float, timeout_s: float = 240.0):
    """Run ``groundplan ARGS``, send SIGINT to its group ``after_s`` after ``marker`` appears on its stdout;
    (exit code, stdout, stderr)."""
    out = tmp_path / "stdout.txt"
    with out.open("w") as sink:
        process = subprocess.Popen([sys.executable, "-m", "groundplan.cli", *args], stdout=sink,
                                   stderr=subprocess.PIPE, text=True, start_new_session=True,
                                   env={**os.environ, "COLUMNS": "200", "NO_COLOR": "1"},
                                   # a shell's background job inherits SIGINT ignored (POSIX); Ctrl-C is tested
                                   preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        try:
            deadline = time.monotonic() + timeout_s
            while marker not in out.read_text():
                assert process.poll() is None, f"ended before it was interrupted: {out.read_text()}"
                assert time.monotonic() < deadline, f"no {marker!r} after {timeout_s:.0f} s"
                time.sleep(0.2)
            time.sleep(after_s)
            os.killpg(process.pid, signal.SIGINT)
            _, stderr = process.communicate(timeout=120)
        finally:
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGKILL)
    return process.returncode, out.read_text(), stderr


def test_ctrl_c_ends_eval_grounding_keeping_the_folds_that_finished(tmp_path):
    small = tmp_path / "corpus"
    small.mkdir()
    for level in ("L0", "L1", "L2"):
        for ext in ("en", "ml"):
            lines = (CORPUS / f"{level}.{ext}").read_text().splitlines()[:60]
            (small / f"{level}.{ext}").write_text("\n".join(lines) + "\n")
    out = tmp_path / "partial.json"
    code, stdout, stderr = interrupt(["eval", "grounding", "--corpus", str(small), "--arch", "ibm2", "--folds", "5",
                                      "--runs", "400", "-w", "1", "--tables", "models", "--json", str(out),
                                      "--confusion", str(tmp_path / "confusion.json")],
                                     "commands from", tmp_path, after_s=3.0)
    assert code == 1, stderr
    assert "interrupted" in stdout and "Traceback" not in stderr, stderr
    data = json.loads(out.read_text())
    assert data["interrupted"] is True and 0 < data["folds_finished"] < data["folds_total"] == 2000
    runs = data["models"]["ibm2"]["reward_accuracy_runs"]
    assert runs and all(0.0 <= a <= 1.0 for a in runs)


def test_ctrl_c_ends_bench_turtlebot_keeping_the_episodes_that_finished(tmp_path):
    out = tmp_path / "partial.json"
    code, stdout, stderr = interrupt(["bench", "turtlebot", "-n", "4", "--perturb", "off", "--rate-seconds", "0",
                                      "-w", "1", "--json", str(out)], "nominal seed", tmp_path, after_s=0.5)
    assert code == 1, stderr
    assert "interrupted" in stdout and "Traceback" not in stderr, stderr
    data = json.loads(out.read_text())
    assert data["interrupted"] is True and "rate_test" not in data
    (row,) = data["conditions"]
    assert 1 <= row["episodes"] < 4 and row["condition"] == "nominal"


def test_ctrl_c_ends_bench_parser_keeping_the_runs_that_finished(tmp_path):
    out = tmp_path / "partial.json"
    code, stdout, stderr = interrupt(["bench", "parser", "--horizons", "20", "--cap", "60", "-w", "2",
                                      "--json", str(out)], "forms: learned", tmp_path, after_s=0.5)
    assert code == 1, stderr
    assert "interrupted" in stdout and "Traceback" not in stderr, stderr
    data = json.loads(out.read_text())
    assert data["interrupted"] is True and data["workers"] == 2
    assert [row["learner"] for row in data["rows"]] == ["forms"]


@pytest.mark.slow
def test_ctrl_c_ends_bench_commands_keeping_the_commands_that_finished(tmp_path):
    out = tmp_path / "partial.json"
    code, stdout, stderr = interrupt(["bench", "commands", "--episodes", "3", "--epochs", "8", "-w", "1",
                                      "--json", str(out)], "grounding,", tmp_path, after_s=0.5, timeout_s=600.0)
    assert code == 1, stderr
    assert "interrupted" in stdout and "Traceback" not in stderr, stderr
    data = json.loads(out.read_text())
    assert data["interrupted"] is True and 1 <= data["commands"] == len(data["runs"]) < 3


def test_ctrl_c_ends_eval_seq2seq_unseen_keeping_the_runs_that_finished(tmp_path):
    from groundplan.grounding.ltl_corpus_gen import write_corpus

    pairs = [(f"go to the {a} room then the {b} room", f"F & {pa} F {pb}")
             for a, pa in (("red", "R"), ("blue", "B"), ("green", "C")) for b, pb in (("red", "R"), ("blue", "B"))]
    write_corpus(pairs, tmp_path / "corpus", "pairs")
    out = tmp_path / "partial.json"
    code, stdout, stderr = interrupt(["eval", "seq2seq-unseen", "--corpus", str(tmp_path / "corpus"), "-a", "none",
                                      "--runs", "400", "--epochs", "3", "--plot", str(tmp_path / "unseen.png"),
                                      "-w", "1", "--json", str(out)], "run 1:", tmp_path, after_s=0.5)
    assert code == 1, stderr
    assert "interrupted" in stdout and "Traceback" not in stderr, stderr
    data = json.loads(out.read_text())
    assert data["interrupted"] is True and 1 <= data["trials_finished"] < data["trials_total"] == 1600
    finished = [a for point in data["curves"]["none"] for a in point["accuracies"]]
    assert len(finished) == data["trials_finished"]


def test_ctrl_c_ends_bench_response_keeping_the_commands_whose_planners_finished(tmp_path):
    out = tmp_path / "partial.json"
    code, stdout, stderr = interrupt(["bench", "response", "--runs", "1", "-w", "2", "--plot", str(tmp_path / "ratios.png"),
                                      "--json", str(out)], "corpus: ", tmp_path, after_s=1.0)
    assert code == 1, stderr
    assert "interrupted" in stdout and "Traceback" not in stderr, stderr
    data = json.loads(out.read_text())
    assert data["interrupted"] is True and data["workers"] == 2
    assert 1 <= data["timings"] < data["timings_total"]
    assert all(0 < layout["commands"] < data["settings"]["commands"] for layout in data["layouts"])
