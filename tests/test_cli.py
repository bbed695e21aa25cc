"""The ``groundplan`` command line: help for every verb, clean errors, and real runs on a tiny scenario.

The runs use the noisy gridworld of tests/planning/test_benchmark.py through
the ``path/to/file.py:function`` domain syntax, so they need none of the
real domains and take well under a second.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from groundplan.cli import app

GRID = f"{Path(__file__).resolve().parent / 'planning' / 'test_benchmark.py'}:grid_scenario"

runner = CliRunner()


def invoke(*args: str):
    return runner.invoke(app, list(args), env={"COLUMNS": "200", "NO_COLOR": "1"})


@pytest.mark.parametrize("verb", [[], ["watch"], ["plan"], ["bench"], ["bench", "planning"]])
def test_help_for_every_verb(verb):
    result = invoke(*verb, "--help")
    assert result.exit_code == 0, result.output
    assert "Usage: groundplan" in result.output
    assert "Examples" in result.output or "Example:" in result.output


def test_no_arguments_shows_the_verbs():
    result = invoke()
    for verb in ("demo", "watch", "plan", "bench"):
        assert verb in result.output


@pytest.mark.parametrize("verb", [["watch"], ["plan"], ["bench", "planning", "--episodes", "1"]])
def test_unknown_domain_is_a_one_line_error(verb):
    result = invoke(*verb, "--domain", "no-such-domain")
    assert result.exit_code == 2
    assert "no-such-domain" in result.output and "cleanup-3rm" in result.output
    assert "Traceback" not in result.output


def test_unknown_method_names_it():
    result = invoke("plan", "--domain", GRID, "--method", "telepathy")
    assert result.exit_code == 2
    assert "telepathy" in result.output and "brtdp" in result.output
    result = invoke("bench", "planning", "--domain", GRID, "--method", "telepathy", "--workers", "1")
    assert result.exit_code == 2 and "telepathy" in result.output


def test_bad_budget_is_an_error():
    result = invoke("plan", "--domain", GRID, "--budget", "lots")
    assert result.exit_code == 2 and "lots" in result.output


@pytest.mark.parametrize("text", ["vi", "vi=", "=3", "vi=0", "vi=three"])
def test_bad_episodes_of_names_the_option(text):
    result = invoke("bench", "planning", "--domain", GRID, "--episodes-of", text, "--no-progress")
    assert result.exit_code == 2 and "--episodes-of" in result.output and "METHOD=N" in result.output


def test_episodes_of_a_method_not_run_is_an_error():
    result = invoke("bench", "planning", "--domain", GRID, "--method", "vi", "--episodes-of", "brtpd=3", "--no-progress")
    assert result.exit_code == 2 and "--episodes-of" in result.output and "brtpd" in result.output


def test_watch_prints_the_task_stack_and_saves_a_picture(tmp_path):
    picture = tmp_path / "demo" / "trajectory.png"
    result = invoke("watch", "--domain", GRID, "--seed", "1", "--plot", str(picture))
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert "▸ L1 reach()" in lines
    assert any(line.startswith("  ▸ L0 go(") for line in lines)
    assert "goal reached" in result.output
    assert picture.stat().st_size > 0 and str(picture) in result.output


def test_plan_prints_the_scenario_trace_and_result(tmp_path):
    picture = tmp_path / "plan.png"
    result = invoke("plan", "--domain", GRID, "--method", "vi", "--budget", "10,000", "--plot", str(picture))
    assert result.exit_code == 0, result.output
    assert "states" in result.output and "25" in result.output and "optimal steps" in result.output
    assert "east" in result.output and "goal reached" in result.output
    assert picture.stat().st_size > 0


def test_bench_planning_prints_table_summary_and_writes_files(tmp_path):
    out = tmp_path / "bench.json"
    result = invoke("bench", "planning", "--domain", GRID, "--method", "amdp", "--method", "vi",
                    "--budget", "1", "--budget", "100000", "--episodes", "3", "--episodes-of", "vi=2",
                    "--workers", "1", "--no-progress", "--json", str(out), "--out", str(tmp_path / "plots"))
    assert result.exit_code == 0, result.output
    assert "completion" in result.output and "budget to 99% completion" in result.output
    assert "vi/amdp" in result.output
    data = json.loads(out.read_text())
    assert [(r["method"], r["budget"]) for r in data["records"]] == [
        ("amdp", 1), ("amdp", 100000), ("vi", 1), ("vi", 100000)]
    assert [r["trials"] for r in data["records"]] == [3, 3, 2, 2]
    assert data["meta"]["method_trials"] == {"vi": 2}
    assert data["summary"]["ratios"][0]["method"] == "vi"
    assert sorted(p.name for p in (tmp_path / "plots").iterdir()) == ["grid-completion.png", "grid-steps.png"]


# --------------------------------------------------------------------------- one vocabulary across verbs

def _verbs(command=None, path=()):
    """(path, command) of every verb under ``command`` (default: the whole CLI)."""
    import typer

    command = command or typer.main.get_command(app)
    if hasattr(command, "commands"):
        for name, sub in command.commands.items():
            yield from _verbs(sub, (*path, name))
    else:
        yield path, command


def _options(command) -> list:
    return [p for p in command.params if p.param_type_name == "option"]


def test_each_short_flag_means_one_long_option_everywhere_as_documented():
    import re

    from groundplan.commands import options

    meaning: dict[str, set] = {}
    for path, command in _verbs():
        for option in _options(command):
            longs = [o for o in option.opts if o.startswith("--")]
            for short in (o for o in option.opts if not o.startswith("--")):
                meaning.setdefault(short, set()).add((longs[0], " ".join(path)))
    ambiguous = {s: sorted(m) for s, m in meaning.items() if len({long for long, _ in m}) > 1}
    assert not ambiguous, ambiguous
    documented = dict(re.findall(r"^(-\w)\s+(--[\w-]+)", options.__doc__, re.MULTILINE))
    used = {short: next(iter(m))[0] for short, m in meaning.items()}
    assert used == {s: long for s, long in documented.items() if s != "-h"}


def test_model_is_always_a_file_and_sweeps_take_all_three_options():
    for path, command in _verbs():
        names = {o.opts[0]: o for o in _options(command)}
        if "--model" in names:
            assert names["--model"].metavar == "FILE", path
        sweep = {"--workers", "--backend", "--address"} & set(names)
        assert sweep in (set(), {"--workers", "--backend", "--address"}), path


def test_every_old_spelling_is_gone_and_refused_with_its_new_name():
    from groundplan.commands.renamed import RENAMED_OPTIONS, RENAMED_VERBS

    verbs = dict(_verbs())
    for path, renamed in RENAMED_OPTIONS.items():
        flags = {flag for option in _options(verbs[path]) for flag in option.opts}
        for old, new in renamed.items():
            assert old not in flags and new in flags, (path, old, new)
            result = invoke(*path, old, "1")
            assert result.exit_code == 2 and f"{old} was renamed {new}" in result.output, result.output
    for path, new in RENAMED_VERBS.items():
        assert path not in verbs and tuple(new.split()[:2]) in verbs
        result = invoke(*path, "--help")
        assert result.exit_code == 2 and new in result.output, result.output


def test_bench_table_takes_a_robot_and_the_gltl_option():
    result = invoke("bench", "table", "--help")
    assert result.exit_code == 0 and "--robot" in result.output and "--gltl" in result.output


def test_help_loads_no_heavy_library():
    """``groundplan --help`` and every verb's ``--help`` answer without importing torch, Drake, Spot or sklearn: each
    verb imports what it needs when it runs."""
    import subprocess
    import sys

    probe = ("import sys\nimport click, typer\nfrom typer.testing import CliRunner\nfrom groundplan.cli import app\n"
             "def paths(command, prefix=()):\n"
             "    yield list(prefix)\n"
             "    for name, sub in getattr(command, 'commands', {}).items():\n"
             "        yield from paths(sub, prefix + (name,))\n"
             "runner, verbs = CliRunner(), list(paths(typer.main.get_command(app)))\n"
             "for args in verbs:\n"
             "    assert runner.invoke(app, args + ['--help']).exit_code == 0, args\n"
             "heavy = sorted({m.split('.')[0] for m in sys.modules} & {'torch', 'pydrake', 'spot', 'sklearn'})\n"
             "print(len(verbs), ','.join(heavy))\n")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    count, _, heavy = done.stdout.strip().partition(" ")
    assert int(count) > 30 and heavy == "", f"--help of {count} verbs imported {heavy}"
