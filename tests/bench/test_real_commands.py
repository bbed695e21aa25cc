"""bench commands: which corpus commands the Turtlebot scenario can realise, a seeded, held-out draw, and the
episodes' sweep (rows in draw order, what finished before Ctrl-C written)."""

import json

import pytest
from typer.testing import CliRunner

from groundplan import sweep as sweep_module
from groundplan.cli import app
from groundplan.planning.task_spec import GoalSpec, parse_reward_function
from groundplan.bench import real_commands as command_bench
from groundplan.bench.real_commands import CommandRun, GroundedCommand, draw_commands, realisable, summarise
from groundplan.robots import load_scenario

SCENARIO = load_scenario()


def test_realisable_goals_bind_here_and_do_not_hold_at_the_start():
    assert realisable(SCENARIO, "blockInRegion blockIsChair roomIsBlue")
    assert realisable(SCENARIO, "agentInRegion roomIsGreen")
    assert not realisable(SCENARIO, "agentInRegion roomIsBlue"), "the robot starts in the blue room"
    assert not realisable(SCENARIO, "blockInRegion blockIsBasket roomIsBlue"), "this world has no basket"


def test_the_draw_is_seeded_and_held_out_of_training():
    drawn, rest = draw_commands(SCENARIO, 20, seed=3)
    again, _ = draw_commands(SCENARIO, 20, seed=3)
    assert drawn == again and len({text for text, _, _ in drawn}) == 20
    assert {level for _, level, _ in drawn} <= {1, 2}
    assert not {text for text, _, _ in drawn} & {e.text for e in rest}


def test_summary_separates_grounding_from_execution():
    def run(correct, succeeded):
        return CommandRun("t", 2, "g", "p", 0.9, False, correct, True, succeeded, 1.0, "")
    summary = summarise([run(True, True), run(True, False), run(False, True), run(False, False)])
    assert summary["grounding_accuracy"] == 0.5
    assert summary["execution_success_given_correct"] == 0.5
    assert summary["end_to_end_success"] == 0.25


def test_a_summary_of_no_runs_has_no_rates():
    summary = summarise([])
    assert summary["commands"] == 0 and summary["runs"] == []
    assert summary["grounding_accuracy"] is None and summary["end_to_end_success"] is None


# --------------------------------------------------------------------------- the CLI's sweep of episodes

def _unexecuted(texts):
    """Grounded commands the station never runs (unsure), so their jobs need neither a model nor Drake."""
    spec = GoalSpec(parse_reward_function("agentInRegion roomIsGreen", grounded=False))
    return [GroundedCommand(text, 1, "agentInRegion roomIsGreen", spec, 0.2, True, i % 2 == 0, False, "below 0.5", i)
            for i, text in enumerate(texts)]


def _bench_commands(monkeypatch, tmp_path, sweep, *args):
    texts = [f"command {i}" for i in range(4)]
    monkeypatch.setattr(command_bench, "ground_commands", lambda scenario, count, seed, epochs: _unexecuted(texts))
    monkeypatch.setattr(sweep_module, "collect_sweep", sweep)
    out = tmp_path / "commands.json"
    result = CliRunner().invoke(app, ["bench", "commands", "--episodes", "4", *args, "--json", str(out)],
                                env={"COLUMNS": "200", "NO_COLOR": "1"})
    assert "Traceback" not in result.output
    return result, texts, json.loads(out.read_text())


def test_rows_keep_the_draw_order_whatever_order_the_episodes_finish_in(monkeypatch, tmp_path):
    def backwards(function, jobs, workers, backend, address, on_result):
        done = {}
        for index in reversed(range(len(jobs))):
            done[index] = function(jobs[index])
            on_result(index, done[index])
        return done, False

    result, texts, data = _bench_commands(monkeypatch, tmp_path, backwards, "--workers", "2")
    assert result.exit_code == 0, result.output
    assert [run["text"] for run in data["runs"]] == texts
    assert data["workers"] == 2 and data["interrupted"] is False and data["grounding_accuracy"] == 0.5


def test_an_interrupted_sweep_writes_the_commands_that_finished_and_exits_1(monkeypatch, tmp_path):
    def stopped_after_one(function, jobs, workers, backend, address, on_result):
        return {2: function(jobs[2])}, True

    result, texts, data = _bench_commands(monkeypatch, tmp_path, stopped_after_one)
    assert result.exit_code == 1, result.output
    assert "interrupted" in result.output and "1 of 4 commands" in result.output
    assert data["interrupted"] is True and [run["text"] for run in data["runs"]] == [texts[2]]


@pytest.mark.slow
def test_one_and_two_workers_give_the_same_rows(tmp_path):
    outputs = []
    for workers in ("1", "2"):
        out = tmp_path / f"commands{workers}.json"
        result = CliRunner().invoke(app, ["bench", "commands", "--episodes", "3", "--epochs", "8", "--workers", workers,
                                          "--json", str(out)], env={"COLUMNS": "200", "NO_COLOR": "1"})
        assert result.exit_code == 0, result.output
        data = json.loads(out.read_text())
        assert data.pop("workers") == int(workers)
        data.pop("provenance")
        outputs.append(data)
    assert outputs[0] == outputs[1]
    assert any(run["executed"] for run in outputs[0]["runs"]), "no episode ran: the comparison says nothing"
