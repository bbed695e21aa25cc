"""``groundplan bench turtlebot`` (seeded episodes, a paced rate test) and ``groundplan bench commands``
(real commands end to end)."""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import List, Optional

import numpy as np
import typer
from rich import box
from rich.progress import Progress
from rich.table import Table

from ..console import console, fail
from ..provenance import provenance
from . import Apps
from .demo import load_scenario_or_exit
from .options import (Sweep, episodes_option, epochs_option, json_option, print_interrupted, scenario_option,
                      seed_option, with_sweep)


def _summarise(label: str, reports: list, seeds: list[int]) -> dict:
    """One condition's row over the episodes that ran (seed ``seeds[k]`` gave ``reports[k]``)."""
    ticks = np.concatenate([r.tick_ms for r in reports])
    return {
        "condition": label, "episodes": len(reports), "successes": sum(r.success for r in reports),
        "success_rate": float(np.mean([r.success for r in reports])),
        "sim_s_median": float(np.median([r.sim_s for r in reports])),
        "wall_s_median": float(np.median([r.wall_s for r in reports])),
        "realtime_factor_median": float(np.median([r.realtime_factor for r in reports])),
        "tick_ms_median": float(np.median(ticks)), "tick_ms_p99": float(np.percentile(ticks, 99)),
        "plan_waits_median": float(np.median([r.plan_waits for r in reports])),
        "failed_seeds": [i for i, r in zip(seeds, reports) if not r.success],
    }


@functools.lru_cache(maxsize=None)
def _scenario(name: Optional[str]):
    """The scenario ``name`` names, loaded once per process: the bench's own and each sweep worker's (a scenario
    holds Drake objects that do not pickle, so jobs carry its name)."""
    return load_scenario_or_exit(name)


def turtlebot_episode(job: tuple) -> object:
    """A sweep's unit of work: episode ``seed`` of the scenario ``name`` names, with or without the perturbation."""
    from ..bench.episode import random_starts, run_station_episode
    from ..bench.perturbations import BlockLift

    name, perturb, seed = job
    return run_station_episode(random_starts(_scenario(name), seed), seed=seed,
                               perturbations=[BlockLift()] if perturb else [])


def _write_json(path: Optional[Path], result: dict, origin: dict) -> None:
    """``result`` with its ``origin`` (:func:`groundplan.provenance.provenance`, taken when the run began)."""
    if path is None:
        return
    result["provenance"] = origin
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result, indent=2))
    console.print(f"wrote {path}")


def formula_episode(job: tuple) -> list[dict]:
    """A sweep's unit of work: one seeded start of ``bench formulas`` in the scenario ``name`` names."""
    from ..bench.formulas import formula_benchmark

    name, spec, seed, start_outside = job
    return formula_benchmark(_scenario(name), [spec], [seed], start_outside=start_outside)


def paced_rate_test(scenario, seconds: float, perturb: bool) -> dict:
    """The whole station paced at real-time rate 1.0 for ``seconds``, every command timed; with
    ``perturb`` the scripted person moves the block after the first 3 s of pushing."""
    from ..bench.perturbations import BlockLift
    from ..bench.rate_harness import run_paced, with_command_logger
    from ..systems.station import build_station

    station = build_station(scenario)
    paced, logger = with_command_logger(station.diagram, "command", 1.0 / station.robot.control_rate_hz)
    context = paced.CreateDefaultContext()
    paced.GetInputPort("task").FixValue(context, scenario.task_spec())
    station.set_blocking(context, False)
    lift = BlockLift(armed=perturb)
    report = run_paced(paced, logger, seconds, context=context, realtime_rate=1.0,
                       on_period=lambda root: lift.lift_if_due(station, root))
    moved = lift.acted_at
    memory = station.planner.memory(context)
    return {"sim_seconds": seconds, "commands": report.publications, "jitter_ms": report.jitter_ms(),
            "deadline_misses": report.deadline_misses, "achieved_realtime_rate": report.measured_realtime_factor,
            "perturbed_at": moved[0] if moved else None, "task_done": memory.done, "task_success": memory.success,
            "replans_after_perturbation": sum(1 for t, _ in memory.history if moved and t > moved[0])}


@with_sweep(help="Episodes run at once (processes, or Ray tasks).")
def bench_turtlebot(
    episodes: int = episodes_option(20),
    perturb: str = typer.Option("both", "--perturb", metavar="off|on|both", help="Which conditions to run."),
    rate_seconds: float = typer.Option(60.0, "--rate-seconds", min=0.0, metavar="S",
                                       help="Sim seconds of the paced rate test, with the perturbation (0: skip)."),
    scenario_name: Optional[str] = scenario_option(),
    sweep: Sweep = Sweep(),
    json_path: Optional[Path] = json_option(help="Also write the tables as JSON."),
) -> None:
    """Success rate, sim time, real-time factor and planner tick times over seeded episodes; a paced rate test.

    Episode i starts the robot at a random free pose and the block at a
    random spot of the first room (seed i); success is the task's goal in the
    projected state and in the true poses within the scenario's sim-time
    limit. The real-time factor is sim seconds per wall second with the LIDAR
    (30 Hz) and the fiducial camera on; plans arrive at their modelled sim-time
    latency. The rate test paces the whole diagram to wall clock for
    --rate-seconds, moves the block mid-push, and times every command.
    Episodes run --workers at a time (--backend, --address: any order, the
    same rows); Ctrl-C writes the episodes that finished to --json, marked
    interrupted (exit 1).
    """
    if perturb not in ("off", "on", "both"):
        fail(f"--perturb must be off, on or both, not {perturb!r}", 2)
    origin = provenance({"episodes": list(range(episodes))})
    base = _scenario(scenario_name)
    conditions = {"off": [False], "on": [True], "both": [False, True]}[perturb]
    jobs = [(scenario_name, with_perturbation, i) for with_perturbation in conditions for i in range(episodes)]
    with Progress(console=console, transient=True) as progress:
        tasks = {p: progress.add_task("perturbed" if p else "nominal", total=episodes) for p in conditions}

        def finished(index: int, report) -> None:
            _, with_perturbation, i = jobs[index]
            label = "perturbed" if with_perturbation else "nominal"
            progress.console.print(
                f"  {label} seed {i:>2}: {'success' if report.success else 'FAILURE'} in "
                f"{report.sim_s:5.1f} s sim, {report.wall_s:5.1f} s wall"
                + ("" if report.success else f" ({report.reason})"))
            progress.advance(tasks[with_perturbation])

        done, interrupted = sweep.collect(turtlebot_episode, jobs, finished)
    rows = []
    for with_perturbation in conditions:
        mine = sorted(k for k in done if jobs[k][1] == with_perturbation)
        if mine:
            rows.append(_summarise("perturbed" if with_perturbation else "nominal", [done[k] for k in mine],
                                   [jobs[k][2] for k in mine]))
    table = Table(title=f"bench turtlebot: {base.name}, {episodes} seeded episodes per condition",
                  caption="sim s, wall s, RTF (sim s per wall s) and tick ms are medians over episodes; tick p99 "
                          "over all planner ticks; waits: control ticks held for a pending plan", box=box.SIMPLE_HEAVY)
    for column in ("condition", "success", "sim s", "wall s", "RTF", "tick ms", "tick p99 ms", "waits", "failed seeds"):
        table.add_column(column, justify="left" if column in ("condition", "failed seeds") else "right")
    for row in rows:
        table.add_row(row["condition"], f"{row['successes']}/{row['episodes']} ({100 * row['success_rate']:.0f}%)",
                      f"{row['sim_s_median']:.1f}", f"{row['wall_s_median']:.1f}", f"{row['realtime_factor_median']:.2f}",
                      f"{row['tick_ms_median']:.2f}", f"{row['tick_ms_p99']:.2f}", f"{row['plan_waits_median']:.0f}",
                      ", ".join(map(str, row["failed_seeds"])) or "-")
    console.print(table)
    result = {"scenario": base.name, "conditions": rows, **sweep.envelope(interrupted)}
    if interrupted:
        print_interrupted(len(done), len(jobs), "episodes", " (no rate test)")
        _write_json(json_path, result, origin)
        raise typer.Exit(1)
    if rate_seconds > 0:
        rate = paced_rate_test(base, rate_seconds, perturb=True)
        jitter = rate["jitter_ms"]
        rate_table = Table(title=f"paced rate test: {rate_seconds:.0f} s at real-time rate 1.0, 50 ms commands, "
                                 "block moved mid-push", box=box.SIMPLE_HEAVY,
                           caption="jitter: |wall-clock interval - 50 ms|; a deadline miss: a command later than "
                                   "one period behind its wall-clock schedule")
        for column in ("commands", "jitter ms", "jitter p99 ms", "jitter max ms", "deadline misses", "achieved rate",
                       "block moved at", "task"):
            rate_table.add_column(column, justify="right")
        rate_table.add_row(str(rate["commands"]), f"{jitter['median']:.2f}", f"{jitter['p99']:.2f}",
                           f"{jitter['max']:.2f}", str(rate["deadline_misses"]), f"{rate['achieved_realtime_rate']:.3f}",
                           "-" if rate["perturbed_at"] is None else f"{rate['perturbed_at']:.1f} s",
                           "success" if rate["task_success"] else ("failed" if rate["task_done"] else "running"))
        console.print(rate_table)
        result["rate_test"] = rate
    _write_json(json_path, result, origin)


def command_episode(job: tuple) -> object:
    """A sweep's unit of work: one grounded command of ``bench commands`` run in the scenario ``name`` names."""
    from ..bench.real_commands import run_grounded

    name, command = job
    return run_grounded(_scenario(name), command)


def _percent(share: Optional[float]) -> str:
    return "-" if share is None else f"{100 * share:.0f}%"


@with_sweep(help="Commands' episodes run at once (processes, or Ray tasks).")
def bench_commands(
    episodes: int = episodes_option(20, help="Commands drawn from the corpus, each run as one episode."),
    seed: int = seed_option(0, help="Seed of the draw, the training and the episodes."),
    epochs: int = epochs_option(20, help="Training epochs of the Single-RNN classifier."),
    scenario_name: Optional[str] = scenario_option(),
    sweep: Sweep = Sweep(),
    json_path: Optional[Path] = json_option(),
) -> None:
    """Real corpus commands end to end in Drake: grounding accuracy and execution success, apart and together.

    Draws EPISODES L1/L2 commands of the shipped RSS 2017 corpus whose gold goal
    the scenario can realise, trains the Single-RNN classifier on the rest of
    the corpus, grounds each drawn command and runs its goal in the station.
    The episodes run --workers at a time (--backend, --address; any order,
    the same rows); Ctrl-C writes the commands that finished to --json,
    marked interrupted (exit 1).
    """
    from ..bench.real_commands import ground_commands, summarise

    origin = provenance({"seed": seed})
    scenario = _scenario(scenario_name)
    with Progress(console=console, transient=True) as progress:
        training = progress.add_task("training on the rest of the corpus", total=None)
        try:
            commands = ground_commands(scenario, episodes, seed, epochs)
        except ValueError as err:
            fail(str(err), 2)
        except KeyboardInterrupt:
            commands, done, interrupted = [], {}, True
        else:
            progress.update(training, visible=False)
            running = progress.add_task("running commands", total=episodes)

            def ran(_index: int, run) -> None:
                verdict = "success" if run.succeeded else "FAILURE"
                progress.console.print(f"  {'right' if run.grounded_correctly else 'WRONG'} grounding, {verdict}: "
                                       f"{run.text!r} -> {run.predicted}" + ("" if run.succeeded else f" ({run.reason})"))
                progress.advance(running)

            done, interrupted = sweep.collect(command_episode, [(scenario_name, c) for c in commands], ran)
    summary = summarise([done[k] for k in sorted(done)])
    table = Table(title=f"bench commands: {summary['commands']} real RSS 2017 commands in {scenario.name}, seed {seed}",
                  caption="grounding: the predicted goal binds to the gold goal's propositions; execution: the "
                          "episode ends with the goal true in the projected state and the true poses",
                  box=box.SIMPLE_HEAVY)
    for column in ("grounding accuracy", "execution | correct grounding", "execution | executed", "end to end",
                   "unsure"):
        table.add_column(column, justify="right")
    table.add_row(_percent(summary["grounding_accuracy"]), _percent(summary["execution_success_given_correct"]),
                  _percent(summary["execution_success_of_executed"]), _percent(summary["end_to_end_success"]),
                  str(summary["unsure"]))
    console.print(table)
    if interrupted:
        print_interrupted(len(done), episodes, "commands", "" if commands else " (stopped while training)")
    _write_json(json_path, {"scenario": scenario.name, **summary, **sweep.envelope(interrupted)}, origin)
    if interrupted:
        raise typer.Exit(1)


@with_sweep(help="Episodes run at once (processes, or Ray tasks).")
def bench_formulas(
    formulas: List[str] = typer.Option(["& F B G ! R", "F & C F B"], "--ltl", metavar="FORMULA",
                                       help="A formula over the world's room letters; repeat for several."),
    episodes: int = episodes_option(20, help="Seeded starts per formula."),
    scenario_name: str = scenario_option("cleanup-4room"),
    sweep: Sweep = Sweep(),
    json_path: Optional[Path] = json_option(help="Also write every episode as JSON."),
) -> None:
    """LTL tasks in continuous space: success, satisfaction on the true trajectory, keep-out violations.

    Each episode starts the robot at a seeded random pose outside the red
    room and clear of every room the formula forbids for good; the continuous
    trajectory's region trace is checked against the formula, and the
    robot's footprint against the forbidden rooms' floors. Episodes run
    --workers at a time (--backend, --address); Ctrl-C writes those that
    finished to --json, marked interrupted (exit 1).
    """
    from ..planning.task_spec import TaskSpecError, parse_formula_spec

    origin = provenance({"episodes": list(range(episodes))})
    scenario = _scenario(scenario_name)
    labels = scenario.world_data.labels
    try:
        specs = [parse_formula_spec(f, tuple(labels)) for f in formulas]
    except (TaskSpecError, ValueError) as err:
        fail(f"--ltl: {err}", 2)
    red = tuple(room for letter, room in labels.items() if letter == "R")
    jobs = [(scenario_name, spec, seed, red) for spec in specs for seed in range(episodes)]
    with Progress(console=console, transient=True) as progress:
        tasks = [progress.add_task(str(spec), total=episodes) for spec in specs]
        done, interrupted = sweep.collect(formula_episode, jobs,
                                          lambda index, _rows: progress.advance(tasks[index // episodes]))
    rows = [row for index in sorted(done) for row in done[index]]
    table = Table(title=f"bench formulas: {scenario.name}, {episodes} seeded starts per formula", box=box.SIMPLE_HEAVY,
                  caption="satisfied: the true trajectory's room trace satisfies the formula; violations: episodes "
                          "whose footprint touched a forbidden room; sim and wall s are medians")
    for column in ("formula", "success", "satisfied", "violations", "sim s", "wall s"):
        table.add_column(column, justify="left" if column == "formula" else "right")
    summary = []
    for spec in specs:
        mine = [r for r in rows if r["formula"] == str(spec)]
        if not mine:  # interrupted before any of its episodes finished
            continue
        entry = {"formula": str(spec), "episodes": len(mine), "successes": sum(r["success"] for r in mine),
                 "satisfied": sum(r["satisfied"] for r in mine),
                 "episodes_with_violations": sum(r["violations"] > 0 for r in mine),
                 "sim_s_median": float(np.median([r["sim_s"] for r in mine])),
                 "wall_s_median": float(np.median([r["wall_s"] for r in mine]))}
        summary.append(entry)
        table.add_row(entry["formula"], f"{entry['successes']}/{len(mine)}", f"{entry['satisfied']}/{len(mine)}",
                      str(entry["episodes_with_violations"]), f"{entry['sim_s_median']:.1f}",
                      f"{entry['wall_s_median']:.2f}")
    console.print(table)
    _write_json(json_path, {"scenario": scenario.name, "summary": summary, "episodes": rows,
                            **sweep.envelope(interrupted)}, origin)
    if interrupted:
        print_interrupted(len(done), len(jobs), "episodes")
    if interrupted or any(e["successes"] < e["episodes"] or e["satisfied"] < e["episodes"] for e in summary):
        raise typer.Exit(1)


def register(apps: Apps) -> None:
    apps.bench.command("turtlebot", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan bench turtlebot[/cyan]\n\n"
        "  [cyan]groundplan bench turtlebot --episodes 5 --perturb on --json out/bench/turtlebot.json[/cyan]"))(bench_turtlebot)
    apps.bench.command("commands", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan bench commands[/cyan]\n\n"
        "  [cyan]groundplan bench commands --episodes 40 --seed 1 --workers 2 --json out/bench/commands.json[/cyan]"))(bench_commands)
    apps.bench.command("formulas", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan bench formulas[/cyan]\n\n"
        "  [cyan]groundplan bench formulas --ltl \"F & Y F C\" --episodes 5 --json out/bench/formulas.json[/cyan]"))(bench_formulas)
