"""The issue-17 probe classes as tests: bad input gets one clear line and exit 2, a failed task exit 1.

Each class of the 254-input probe (seeds, output paths, exit codes of
failed tasks, deep formulas, corpora; scenario and world files are
``tests/worlds/test_bad_files.py``) is run through the
real CLI (``typer.testing.CliRunner``); a test fails on a Python traceback,
on the wrong exit code, on a message that does not name the bad key or
token, and (through pytest's own timeout of the subprocess cases) on a hang.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from groundplan.cli import app

GRID = f"{Path(__file__).resolve().parent / 'planning' / 'test_benchmark.py'}:grid_scenario"
runner = CliRunner()


def invoke(*args: str):
    result = runner.invoke(app, list(args), env={"COLUMNS": "200", "NO_COLOR": "1"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.output
    return result


# --------------------------------------------------------------------------- seeds and paths

@pytest.mark.parametrize("args", [
    ["plan", "-d", GRID], ["watch", "-d", GRID], ["plan", "-d", "cleanup-4room", "--ltl", "F B"],
    ["bench", "planning", "-d", GRID, "-n", "2"], ["demo", "--headless"], ["bench", "ltl"],
    ["train", "grounding"], ["eval", "grounding"], ["ltl-corpus", "--out", "x"],
])
@pytest.mark.parametrize("seed", ["-1", "4294967296", "three"])
def test_bad_seeds_are_usage_errors(args, seed):
    result = invoke(*args, "--seed", seed)
    assert result.exit_code == 2, result.output
    assert "--seed" in result.output


@pytest.mark.parametrize("args", [["bench", "planning", "-d", GRID, "-n", "2"], ["bench", "ltl"],
                                  ["bench", "turtlebot"], ["bench", "commands"], ["bench", "formulas"],
                                  ["bench", "table"], ["bench", "soak"],
                                  ["eval", "grounding"], ["train", "grounding", "--out"]])
def test_output_paths_are_checked_before_work_starts(tmp_path, args):
    flag = [] if args[-1] == "--out" else ["--json"]
    result = invoke(*args, *flag, str(tmp_path))  # a folder where a file is written
    assert result.exit_code == 2 and "is a folder" in result.output, result.output
    blocker = tmp_path / "file"
    blocker.write_text("")
    result = invoke(*args, *flag, str(blocker / "under" / "out.json"))  # under a file
    assert result.exit_code == 2 and "is a file" in result.output, result.output


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc, a file system nobody can write")
@pytest.mark.parametrize("args", [["bench", "formulas", "--json"], ["eval", "parser", "--folds", "2", "--curve", "1",
                                                                   "--plot"], ["watch", "-d", GRID, "--plot"]])
def test_an_output_path_on_a_read_only_file_system_is_refused_even_for_root(args):
    # os.access says root may write anywhere; the check makes a temporary file to be sure.
    result = invoke(*args, "/proc/groundplan-test/out.json")
    assert result.exit_code == 2 and "cannot write in /proc" in result.output, result.output


def test_an_output_folder_that_is_a_file_is_refused(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    result = invoke("bench", "planning", "-d", GRID, "--out", str(blocker))
    assert result.exit_code == 2 and "is a file, not a folder" in result.output


# --------------------------------------------------------------------------- exit codes of failed tasks

def test_plan_and_watch_exit_1_when_the_goal_is_not_reached(tmp_path):
    assert invoke("plan", "-d", GRID).exit_code == 0
    failed = invoke("plan", "-d", GRID, "--budget", "1")
    assert failed.exit_code == 1 and "failed" in failed.output
    assert invoke("watch", "-d", GRID, "--budget", "1", "--plot", str(tmp_path / "t.png")).exit_code == 1


@pytest.mark.parametrize("extra", [[], ["--gltl", "0.99"]])
@pytest.mark.parametrize("formula", ["& F R G ! R", "& G ! B F B", "& B ! B"])
def test_unsatisfiable_formulas_exit_1(formula, extra):
    result = invoke("plan", "-d", "cleanup-4room", "--ltl", formula, *extra)
    assert result.exit_code == 1 and "unsatisfiable" in result.output, result.output


def test_a_satisfied_formula_exits_0():
    assert invoke("plan", "-d", "cleanup-4room", "--ltl", "F B", "--gltl", "0.99").exit_code == 0


# --------------------------------------------------------------------------- formulas

@pytest.mark.parametrize("formula", [
    "F " * 10_000 + "B",                      # 10,000 nested unary operators, prefix
    "(" * 250 + "B" + ")" * 250,              # 250 nested parentheses, infix
    "& " * 5_000 + "B " * 5_001,              # a 10,001-token conjunction chain
    " U ".join(["B"] * 3_000),                # right-nested until, infix
    "F " * 127 + "B",                         # within the depth limit, but GLTL's product of it is too large
])
def test_deep_formulas_are_refused_or_planned_never_a_recursion_error(formula):
    result = invoke("plan", "-d", "cleanup-4room", "--ltl", formula, "--gltl", "0.99")
    assert result.exit_code == 2, result.output
    assert "depth limit" in result.output or "MAX_OUTCOMES" in result.output
    assert len(result.output) < 2_000  # the formula is not echoed whole


def test_a_long_shallow_formula_plans():
    # 10,239 tokens, depth 12: a balanced conjunction of eventualities plans exactly
    leaves = ["F B", "F C", "F R", "F Y"] * 1024
    while len(leaves) > 1:
        leaves = [f"& {a} {b}" for a, b in zip(leaves[::2], leaves[1::2])]
    result = invoke("plan", "-d", "cleanup-4room", "--ltl", leaves[0])
    assert result.exit_code == 0 and "satisfies the formula" in result.output, result.output


@pytest.mark.parametrize("formula, words", [("F &", "first operand"), ("B C", "'C'"), ("F Q", "unknown proposition 'Q'"),
                                            ("", "empty"), ("F(B", "')'"), ("🤖", "'🤖'")])
def test_malformed_formulas_name_the_token(formula, words):
    result = invoke("plan", "-d", "cleanup-4room", "--ltl", formula)
    assert result.exit_code == 2 and words in result.output, result.output


# --------------------------------------------------------------------------- corpora

def test_empty_corpus_and_too_many_folds_are_clear_errors(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "L0.en").write_text("")
    (empty / "L0.ml").write_text("")
    result = invoke("eval", "grounding", "--corpus", str(empty))
    assert result.exit_code == 2 and "no commands" in result.output, result.output
    small = tmp_path / "small"
    small.mkdir()
    (small / "L0.en").write_text("go north\ngo south\n")
    (small / "L0.ml").write_text("goNorth\ngoSouth\n")
    result = invoke("eval", "grounding", "--corpus", str(small), "--folds", "5", "--arch", "ibm2")
    assert result.exit_code == 2 and "only 2 commands" in result.output, result.output


# --------------------------------------------------------------------------- the installed command

def test_the_console_script_exits_2_without_a_traceback():
    """The entry point itself (not the test runner) on a bad seed: a usage error, not a traceback."""
    done = subprocess.run([sys.executable, "-m", "groundplan.cli", "plan", "-d", "taxi", "--seed", "-1"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "Traceback" not in done.stderr


def test_ctrl_c_ends_bench_planning_keeping_the_finished_cells(tmp_path):
    import json
    import os
    import signal
    import time

    out = tmp_path / "partial.json"
    process = subprocess.Popen([sys.executable, "-m", "groundplan.cli", "bench", "planning", "-d", GRID, "-w", "1",
                                "-n", "3000", "--json", str(out), "--no-progress", "--out", str(tmp_path)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                               # a shell's background job inherits SIGINT ignored (POSIX); Ctrl-C is what is tested
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(5)
    os.killpg(process.pid, signal.SIGINT)
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 1, stderr
    assert "interrupted" in stdout and "Traceback" not in stderr
    data = json.loads(out.read_text())
    assert data["meta"]["interrupted"] is True
    assert all(r["trials"] == 3000 for r in data["records"])  # only finished cells are kept


# --------------------------------------------------------------------------- the verbs that came after the probe

ICRA = Path(__file__).resolve().parents[1] / "datasets" / "cleanup-icra2018" / "train.jsonl"


@pytest.fixture(scope="module")
def parser_files(tmp_path_factory):
    """A parser trained one epoch on 12 commands, a reward classifier (IBM2) and bad model files beside them."""
    folder = tmp_path_factory.mktemp("models")
    corpus = folder / "tiny.jsonl"
    corpus.write_text("\n".join(ICRA.read_text().splitlines()[:12]) + "\n")
    assert invoke("train", "parser", "--corpus", str(corpus), "--epochs", "1", "--out", str(folder / "parser.pt")).exit_code == 0
    grounding = folder / "grounding"
    grounding.mkdir()
    (grounding / "L0.en").write_text("go north\ngo to the blue room\ngo south\ngo to the red room\n")
    (grounding / "L0.ml").write_text("goNorth\nagentInRoom agent0 room1\ngoSouth\nagentInRoom agent0 room2\n")
    assert invoke("train", "grounding", "--arch", "ibm2", "--corpus", str(grounding), "--epochs", "1",
                  "--out", str(folder / "classifier.pt")).exit_code == 0
    (folder / "garbage.pt").write_bytes(bytes(range(256)) * 16)
    (folder / "empty.pt").write_bytes(b"")
    (folder / "a-folder.pt").mkdir()
    state = json.loads(ICRA.read_text().splitlines()[0])["demos"][0]["pre"]
    return folder, corpus, state


@pytest.mark.parametrize("name, words", [("garbage.pt", "not a torch file of plain tensors"), ("empty.pt", "EOFError"),
                                         ("a-folder.pt", "is a folder"), ("classifier.pt", "not a ccg-parser"),
                                         ("missing.pt", "does not exist")])
def test_parser_lexicon_refuses_files_that_are_not_a_parser(parser_files, name, words):
    result = invoke("parser", "lexicon", "--model", str(parser_files[0] / name))
    assert result.exit_code == 2 and words in result.output and "weights_only" not in result.output, result.output


def test_a_parser_file_is_not_a_translator_or_a_symbol_model(parser_files, tmp_path):
    folder = parser_files[0]
    (tmp_path / "c.tsv").write_text("turn left\tturn_left\n")
    result = invoke("eval", "symbols", "--model", str(folder / "parser.pt"), "--commands", str(tmp_path / "c.tsv"))
    assert result.exit_code == 2 and "holds a 'ccg-parser' model, not a symbols model" in result.output, result.output
    (tmp_path / "L.en").write_text("go to the blue room\n")
    (tmp_path / "L.ml").write_text("F B\n")
    result = invoke("eval", "seq2seq", "--model", str(folder / "parser.pt"), "--corpus", str(tmp_path / "L"))
    assert result.exit_code == 2 and "not a seq2seq-ltl translator" in result.output, result.output


def _state_cases(state: dict) -> dict[str, tuple[bytes, str]]:
    wrong_key = {"objekts": state["objects"]}
    wrong_type = json.loads(json.dumps(state))
    wrong_type["objects"]["agent0"]["x"] = "two"
    no_agent = {"objects": {k: v for k, v in state["objects"].items() if v["class"] != "agent"}}
    line = json.dumps(state)
    return {
        "wrong key": (json.dumps(wrong_key).encode(), "line 1: key 'objects'"),
        "wrong type": (json.dumps(wrong_type).encode(), "object 'agent0' (agent), key 'x': 'two' is not an integer"),
        "no agent": (json.dumps(no_agent).encode(), "a state has one agent"),
        "truncated": (line[:150].encode(), "line 1: not JSON"),
        "two lines": (f"{line}\n{line}\n".encode(), "found 2 lines"),
        "empty": (b"", "found 0 lines"),
        "not UTF-8": (b"\xff\xfe garbage", "not UTF-8 text"),
    }


@pytest.mark.parametrize("case", ["wrong key", "wrong type", "no agent", "truncated", "two lines", "empty", "not UTF-8"])
def test_a_bad_state_file_is_named_with_its_line_and_key(parser_files, tmp_path, case):
    folder, _, state = parser_files
    content, words = _state_cases(state)[case]
    path = tmp_path / "state.json"
    path.write_bytes(content)
    result = invoke("ground", "--model", str(folder / "parser.pt"), "--state", str(path), "--plan", "go to the blue room")
    assert result.exit_code == 2 and words in result.output, result.output


def test_demo_refuses_a_state_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "state.json"
    path.write_bytes(b"\xff\xfe garbage")
    result = invoke("demo", "--headless", "--scenario", str(path), "--goal", "agentInRoom agent0 room0")
    assert result.exit_code == 2 and "not UTF-8 text" in result.output, result.output


def test_a_command_with_no_parse_is_a_failed_task(parser_files, tmp_path):
    folder, _, state = parser_files
    path = tmp_path / "state.json"
    path.write_text(json.dumps(state) + "\n")
    for text in ("", "xyzzy plugh", "🤖"):
        result = invoke("ground", "--model", str(folder / "parser.pt"), "--state", str(path), "--plan", text)
        assert result.exit_code == 1 and "no parse" in result.output, result.output


def test_demo_refuses_a_grounder_that_cannot_name_anything_in_the_world(parser_files, tmp_path):
    """A parser (rooms and objects) in a corridor world, which has neither: refused before anything is built."""
    result = invoke("demo", "--headless", "--robot", "movo", "--grounder", "parser", "--model",
                    str(parser_files[0] / "parser.pt"), "--command", "go to the largest room", "--out", str(tmp_path))
    assert result.exit_code == 2 and "use --grounder symbols" in result.output, result.output


@pytest.mark.parametrize("line, words", [(b"{not json", "line 2: not JSON"), (b"\xff\xfe{}", "line 2: not UTF-8 text"),
                                         (b'{"command": "", "demos": []}', "line 2, key 'command'"),
                                         (b"[1, 2]", "line 2: a line is an object")])
def test_a_bad_parser_corpus_line_is_named(parser_files, tmp_path, line, words):
    first = ICRA.read_text().splitlines()[0].encode()
    corpus = tmp_path / "bad.jsonl"
    corpus.write_bytes(first + b"\n" + line + b"\n")
    result = invoke("train", "parser", "--corpus", str(corpus), "--out", str(tmp_path / "p.pt"))
    assert result.exit_code == 2 and words in result.output, result.output


@pytest.mark.parametrize("args", [["train", "parser", "--pairs", "0"], ["train", "parser", "--pairs", "4"],
                                  ["eval", "parser", "--folds", "1"], ["eval", "parser", "--pairs", "4"],
                                  ["bench", "parser", "--train", "0"], ["bench", "parser", "--horizons", "0"],
                                  ["bench", "parser", "--horizons", ""]])
def test_parser_verbs_refuse_out_of_range_numbers(args):
    result = invoke(*args)
    assert result.exit_code == 2, result.output


def test_more_folds_than_state_pair_sets_is_refused(parser_files):
    result = invoke("eval", "parser", "--folds", "100", "--corpus", str(parser_files[1]))
    assert result.exit_code == 2 and "100 folds need 100 distinct sets of state pairs" in result.output


def _write_demos(folder: Path, count: int = 3, scan_hz: float = 30.0, twist_hz: float = 20.0) -> Path:
    """``count`` well-formed demonstrations of ``turn_left``: 270-wide scans and 2-wide twists at the given rates."""
    import numpy as np

    folder.mkdir(parents=True, exist_ok=True)
    for i in range(count):
        t_obs, t_act = np.arange(60) / scan_hz, np.arange(40) / twist_hz
        np.savez(folder / f"demo_{i:04d}.npz", observations=np.ones((60, 270), np.float32), t_observations=t_obs,
                 actions=np.zeros((40, 2), np.float32), t_actions=t_act)
        (folder / f"demo_{i:04d}.txt").write_text("turn left at the corner\n")
        (folder / f"demo_{i:04d}.label.json").write_text(json.dumps({"behaviour": "turn_left", "phase_ends": [],
                                                                     "phase_places": []}))
    return folder


def test_a_demonstration_folder_missing_a_trajectory_or_with_bad_text_is_refused_by_file(tmp_path):
    demos = _write_demos(tmp_path / "missing")
    (demos / "demo_0001.npz").unlink()
    result = invoke("record-demos", "--check", str(demos))
    assert result.exit_code == 2 and "demo_0001.label.json" in result.output and "is missing" in result.output
    demos = _write_demos(tmp_path / "bytes")
    (demos / "demo_0002.txt").write_bytes(b"turn \xff left")
    result = invoke("record-demos", "--check", str(demos))
    assert result.exit_code == 2 and "demo_0002.txt: not UTF-8 text" in result.output, result.output
    assert invoke("record-demos", "--check", str(_write_demos(tmp_path / "good"))).exit_code == 0


def test_train_symbols_refuses_another_robots_demonstrations_and_an_impossible_skill_length(tmp_path):
    demos = _write_demos(tmp_path / "turtlebot")
    result = invoke("train", "symbols", "--demos", str(demos), "--robot", "movo", "--out", str(tmp_path / "m.pt"))
    assert result.exit_code == 2 and "these fit --robot turtlebot" in result.output, result.output
    result = invoke("train", "symbols", "--demos", str(demos), "--min-skill-s", "1e9", "--out", str(tmp_path / "m.pt"))
    assert result.exit_code == 2 and "--min-skill-s" in result.output, result.output


def test_train_symbols_on_too_few_demonstrations_fails_cleanly(tmp_path):
    result = invoke("train", "symbols", "--demos", str(_write_demos(tmp_path / "few", count=2)), "--epochs", "1",
                    "--out", str(tmp_path / "m.pt"))
    assert result.exit_code == 1 and "no demonstration ends in a learned symbol" in result.output, result.output


@pytest.mark.parametrize("args, words", [
    (["bench", "symbols", "--sizes", "0"], "at least --folds 5"),
    (["bench", "symbols", "--sizes", "-5"], "at least --folds 5"),
    (["bench", "symbols", "--sizes", ""], "comma-separated whole numbers"),
    (["bench", "symbols", "--sizes", "3"], "at least --folds 5"),
    (["bench", "symbols", "--sizes", "100000000"], "at most 5000"),
    (["bench", "table", "--conditions", ""], "name at least one"),
    (["bench", "table", "--rate-seconds", "1e12"], "--rate-seconds"),
    (["bench", "table", "--tag-placements", "100000000"], "--tag-placements"),
    (["bench", "table", "--gltl", "1.5"], "MU must be in (0, 1)"),
    (["bench", "table", "--robot", "movo"], "its scenario corridor-unseen-1 has no table"),
    (["bench", "table", "--robot", "r2d2"], "no robot 'r2d2'"),
    (["bench", "soak", "--scenario", "baxter-table"], "bench soak gives goals among a Cleanup World"),
    (["bench", "soak", "--scenario", "corridor-unseen-1"], "bench soak gives goals among a Cleanup World"),
])
def test_benchmarks_refuse_inputs_that_cannot_run_or_never_end(tmp_path, args, words):
    where = {"symbols": ["--out", str(tmp_path)], "soak": ["--plot", str(tmp_path / "memory.png")]}
    result = invoke(*args, *where.get(args[1], []))
    assert result.exit_code == 2 and words in result.output, result.output


@pytest.mark.parametrize("rates", ["nan", "1e9", "0", "-1", "abc", ""])
def test_eval_grounding_tune_refuses_impossible_learning_rates(tmp_path, rates):
    corpus = tmp_path / "c"
    corpus.mkdir()
    (corpus / "L0.en").write_text("go north\ngo south\ngo east\ngo west\n" * 3)
    (corpus / "L0.ml").write_text("goNorth\ngoSouth\ngoEast\ngoWest\n" * 3)
    result = invoke("eval", "grounding", "--corpus", str(corpus), "--folds", "2", "--tune", rates)
    assert result.exit_code == 2 and "--tune" in result.output, result.output


@pytest.mark.parametrize("content, words", [(bytes(range(256)), "not UTF-8 text"), (b"the 0.1 0.2\nroom 0.3\n", "components")])
def test_a_bad_glove_file_is_refused_before_training(tmp_path, content, words):
    (tmp_path / "L.en").write_text("go to the blue room\ngo to the red room\n")
    (tmp_path / "L.ml").write_text("F B\nF R\n")
    vectors = tmp_path / "vectors.txt"
    vectors.write_bytes(content)
    for verb in (["train", "seq2seq", "--out", str(tmp_path / "s.pt")], ["eval", "seq2seq", "--folds", "2"]):
        result = invoke(*verb, "--corpus", str(tmp_path / "L"), "--encoder", f"glove:{vectors}", "--epochs", "1")
        assert result.exit_code == 2 and words in result.output, result.output


@pytest.mark.parametrize("args, flag", [(["--arch", "pretrained", "--attention", "bahdanau"], "--attention"),
                                        (["--arch", "pretrained", "--encoder", "minilm"], "--encoder"),
                                        (["--frozen-layers", "2"], "--frozen-layers"),
                                        (["--arch", "pretrained", "--frozen-layers", "7"], "--frozen-layers"),
                                        (["--arch", "t5"], "--arch")])
def test_the_pretrained_translator_refuses_the_gru_flags_before_training(tmp_path, args, flag):
    (tmp_path / "L.en").write_text("go to the blue room\ngo to the red room\n")
    (tmp_path / "L.ml").write_text("F B\nF R\n")
    for verb in (["train", "seq2seq", "--out", str(tmp_path / "s.pt")], ["eval", "seq2seq", "--folds", "2"]):
        result = invoke(*verb, "--corpus", str(tmp_path / "L"), *args, "--epochs", "1")
        assert result.exit_code == 2 and flag in result.output, result.output
        assert not (tmp_path / "s.pt").exists()


@pytest.mark.slow
def test_a_symbol_model_of_another_robot_is_refused_by_eval_and_demo(tmp_path):
    """Symbols learned from the Turtlebot's scans (25 recorded demonstrations) are not the Movo's."""
    from groundplan.commands.symbols import TRAINING_WORLDS, corridor_scenarios, record_set

    demos = tmp_path / "demos"
    record_set(corridor_scenarios(TRAINING_WORLDS), 5, demos, seed=0)
    model = tmp_path / "turtlebot.pt"
    assert invoke("train", "symbols", "--demos", str(demos), "--epochs", "5", "--out", str(model)).exit_code == 0
    (tmp_path / "c.tsv").write_text("turn left\tturn_left\n")
    result = invoke("eval", "symbols", "--model", str(model), "--commands", str(tmp_path / "c.tsv"), "--robot", "movo",
                    "--drake", "0")
    assert result.exit_code == 2 and "--robot turtlebot" in result.output, result.output
    result = invoke("demo", "--headless", "--robot", "movo", "--grounder", "symbols", "--model", str(model),
                    "--command", "turn left", "--out", str(tmp_path))
    assert result.exit_code == 2 and "another robot's scans" in result.output, result.output
