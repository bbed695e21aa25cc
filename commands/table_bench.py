"""``groundplan bench table``: standing instructions at a robot's table, tag detection, a paced test of its arm loop.

``--robot NAME`` picks the robot (Baxter by default) and so its table
scenario, the one ``groundplan demo --robot NAME`` runs (its robot module's
demo defaults, :class:`groundplan.robots.base.DemoDefaults`).
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Optional

import numpy as np
import typer
from rich import box
from rich.progress import Progress
from rich.table import Table

from ..console import console, fail
from ..provenance import provenance
from . import Apps
from .demo import load_scenario_or_exit, robot_module_or_exit
from .options import (Sweep, check_gltl, episodes_option, gltl_option, json_option, print_interrupted, robot_option,
                      with_sweep)
from .robot_bench import _write_json

CONDITIONS = ("all", "all_but_red", "gltl_all_but_red")
"""``all``: ``G F & S A``; ``all_but_red``: the domain's all-but-red formula, exact; ``gltl_all_but_red``: the
same under GLTL (the published failure)."""


SIM_S_PER_BLOCK = 40.0
"""An episode's sim-time limit per block put down (episodes take 11-13 s per block when nothing goes wrong)."""


def condition_spec(condition: str, mu: float):
    from ..planning.domains import pick_place
    from ..planning.task_spec import parse_formula_spec

    props = tuple(pick_place.propositions())
    if condition == "all":
        return parse_formula_spec("G F & S A", props)
    if condition == "all_but_red":
        return parse_formula_spec(pick_place.ALL_BUT_RED, props)
    return parse_formula_spec(pick_place.ALL_BUT_RED, props, "gltl", mu)


def summarise(condition: str, episodes: list) -> dict:
    revealed = sum(e.count() for e in episodes)
    nonred = sum(e.count(exclude="red") for e in episodes)
    attempts = sum(e.grasp_attempts for e in episodes)
    return {
        "condition": condition, "episodes": len(episodes), "finished": sum(e.finished for e in episodes),
        "revealed": revealed, "red_revealed": sum(e.count("red") for e in episodes),
        "red_binned": sum(e.binned("red") for e in episodes),
        "nonred_binned_rate": sum(e.binned(exclude="red") for e in episodes) / nonred if nonred else None,
        "all_binned_rate": sum(e.binned() for e in episodes) / revealed if revealed else None,
        "grasp_attempts": attempts,
        "grasp_success_rate": sum(e.grasp_successes for e in episodes) / attempts if attempts else None,
        "first_red_binned_after": [e.first_red_binned_after for e in episodes],
        "sim_s_median": float(np.median([e.sim_s for e in episodes])),
        "realtime_factor_median": float(np.median([e.realtime_factor for e in episodes])),
        "episode_wall_s_median": float(np.median([e.wall_s for e in episodes])),
    }


@functools.lru_cache(maxsize=None)
def _table_scenario(name: str):
    """The table scenario ``name`` names, loaded once per process (the bench's own and each sweep worker's: a
    scenario holds Drake objects that do not pickle, so jobs carry its name)."""
    return load_scenario_or_exit(name)


def robot_table_scenario(robot: str) -> str:
    """The name of ``robot``'s table scenario (its demo scenario); an unknown robot, or one whose scenario has no
    table, exits 2."""
    name = robot_module_or_exit(robot).demo.scenario
    if _table_scenario(name).world_data.kind != "table":
        fail(f"--robot {robot}: its scenario {name} has no table", 2)
    return name


def table_episode(job: tuple[str, str, float, int, int]):
    """A sweep's unit of work: episode ``seed`` of ``condition`` (``blocks`` put down) in the table scenario
    named."""
    from ..systems.station import build_station
    from ..bench.table_episode import run_table_episode

    scenario, condition, mu, seed, blocks = job
    return run_table_episode(build_station(_table_scenario(scenario), seed=seed), condition_spec(condition, mu),
                             seed=seed, blocks=blocks, max_sim_s=SIM_S_PER_BLOCK * blocks + 30.0)


def paced_table_test(scenario, seconds: float, seed: int = 0) -> dict:
    """The table's station paced at real-time rate 1.0 for ``seconds`` under "all but red", blocks put down
    by the scripted person, every arm command timed at the robot's control rate."""
    from ..bench.rate_harness import run_paced, with_command_logger
    from ..systems.station import build_station
    from ..bench.perturbations import Person

    station = build_station(scenario, seed=seed)
    paced, logger = with_command_logger(station.diagram, "command", 1.0 / station.robot.control_rate_hz)
    context = paced.CreateDefaultContext()
    station.parts.init_context(station.plant, station.plant.GetMyMutableContextFromRoot(context))
    paced.GetInputPort("task").FixValue(context, condition_spec("all_but_red", 0.99))
    station.set_blocking(context, False)
    person = Person(station, seed, blocks=8, gap_s=(6.0, 12.0))
    _warm_up(station, context)
    report = run_paced(paced, logger, seconds, context=context, realtime_rate=1.0, on_period=person.put_down_if_due)
    return {"sim_seconds": seconds, "commands": report.publications, "jitter_ms": report.jitter_ms(),
            "deadline_misses": report.deadline_misses, "achieved_realtime_rate": report.measured_realtime_factor,
            "blocks_put_down": len(person.revealed)}


def _warm_up(station, context) -> None:
    """What a real robot does before its control loop starts: the planner process running, the renderer's
    pipeline built (its first render costs a few hundred ms, once)."""
    from ..planning.deferred import plan_worker

    plan_worker().submit_to_process(sorted, [2, 1]).result()
    camera = station.detector
    camera.render(station.scene_graph.get_query_output_port().Eval(
        station.scene_graph.GetMyContextFromRoot(context)))


@with_sweep(help="Episodes run at once (processes, or Ray tasks).")
def bench_table(
    robot: str = robot_option("baxter", help="The robot at the table; its table scenario is the one `groundplan "
                                             "demo --robot NAME` runs."),
    episodes: int = episodes_option(20),
    blocks: int = typer.Option(8, "--blocks", min=1, max=16, metavar="N",
                               help="Blocks the person puts down per episode."),
    conditions: str = typer.Option(",".join(CONDITIONS), "--conditions", metavar="LIST",
                                   help=f"Comma-separated, of {', '.join(CONDITIONS)}."),
    mu: float = gltl_option(0.99, help="GLTL's chance that an operator stays active each step, for "
                                       "gltl_all_but_red."),
    placements: int = typer.Option(100, "--tag-placements", min=0, max=100_000, metavar="N",
                                   help="Seeded scenes for the tag test (0: skip)."),
    rate_seconds: float = typer.Option(60.0, "--rate-seconds", min=0.0, max=86_400.0, metavar="S",
                                       help="Paced test length at the robot's control rate (0: skip)."),
    quick: bool = typer.Option(False, "--quick", help="Smoke mode: one 2-block all-but-red episode, 10 tag "
                                                       "scenes, a 5 s paced test."),
    sweep: Sweep = Sweep(),
    json_path: Optional[Path] = json_option(),
) -> None:
    """The robot bins blocks a person puts down, under "all blocks", "all but red" and GLTL "all but red".

    Each episode (seed i) draws BLOCKS of the 16 tagged blocks and puts them
    down one at a time at random spots and times; it ends when the last one
    is off the table. Counts come from the blocks' true poses. The tag test
    scans seeded scenes from the scan pose; the paced test runs the station
    at wall-clock rate, the arm commanded at the robot's rate. Episodes run
    --workers at a time (--backend, --address); Ctrl-C writes the episodes
    that finished to --json, marked interrupted (exit 1).
    """
    from ..bench.tag_detection import measure_detection_accuracy

    chosen = [c.strip() for c in conditions.split(",") if c.strip()]
    unknown = [c for c in chosen if c not in CONDITIONS]
    if unknown:
        fail(f"--conditions: {', '.join(unknown)} unknown (choose from {', '.join(CONDITIONS)})", 2)
    if not chosen:
        fail(f"--conditions {conditions!r}: name at least one of {', '.join(CONDITIONS)}", 2)
    check_gltl(mu)
    name = robot_table_scenario(robot)
    if quick:
        episodes, blocks, chosen, placements, rate_seconds = 1, 2, ["all_but_red"], 10, 5.0
    origin = provenance({"episodes": list(range(episodes))})
    scenario = _table_scenario(name)
    result = {"scenario": scenario.name, "robot": robot, "blocks_per_episode": blocks, **sweep.envelope(False)}
    jobs = [(name, condition, mu, seed, blocks) for condition in chosen for seed in range(episodes)]
    with Progress(console=console, transient=True) as progress:
        tasks = {condition: progress.add_task(condition, total=episodes) for condition in chosen}

        def finished(index: int, episode) -> None:
            _, condition, _, seed, _ = jobs[index]
            binned = {c: episode.binned(c) for c in ("red", "green", "blue", "yellow")}
            progress.console.print(
                f"  {condition} seed {seed:>2}: {'finished' if episode.finished else 'TIME OUT'} in "
                f"{episode.sim_s:5.1f} s sim, {episode.wall_s:5.1f} s wall (RTF {episode.realtime_factor:.2f}); "
                f"binned {binned} of "
                f"{ {c: episode.count(c) for c in binned} }")
            progress.advance(tasks[condition])

        done, result["interrupted"] = sweep.collect(table_episode, jobs, finished)
        rows = []
        for condition in chosen:
            mine = sorted(k for k in done if jobs[k][1] == condition)
            if mine:
                rows.append({**summarise(condition, [done[k] for k in mine]), "seeds": [jobs[k][3] for k in mine]})
        if result["interrupted"]:
            _print_conditions(rows, scenario.robot, blocks)
            result["conditions"] = rows
            print_interrupted(len(done), len(jobs), "episodes", " (no tag or paced test)")
            _write_json(json_path, result, origin)
            raise typer.Exit(1)
        if placements:
            tags = progress.add_task("tag detection", total=placements)
            accuracy = measure_detection_accuracy(scenario.world_data, placements, seed=0,
                                                  on_placement=lambda _: progress.advance(tags))
            fused = accuracy.fused  # what the robot uses: tags fused with the depth clusters
            result["tags"] = {"id_accuracy": fused.id_accuracy, "position_error_mm_median": fused.position_error_mm[0],
                              "yaw_error_deg_median": fused.yaw_error_deg[0], "tags_alone": accuracy.tags.as_json(),
                              "detail": accuracy.as_json()}
    _print_conditions(rows, scenario.robot, blocks)
    result["conditions"] = rows
    if "tags" in result:
        t = result["tags"]
        alone = t["tags_alone"]
        console.print(f"tags ({placements} scenes), fused with depth: id accuracy {100 * t['id_accuracy']:.1f}%, "
                      f"position error median {t['position_error_mm_median']:.2f} mm, yaw error median "
                      f"{t['yaw_error_deg_median']:.2f} deg; tags alone: id {100 * alone['id_accuracy']:.1f}%, "
                      f"{alone['position_error_mm_median']:.2f} mm, {alone['yaw_error_deg_median']:.2f} deg")
    if rate_seconds > 0:
        rate = paced_table_test(scenario, rate_seconds)
        jitter = rate["jitter_ms"]
        console.print(f"paced test: {rate['commands']} arm commands in {rate_seconds:.0f} s at real-time rate 1.0, "
                      f"jitter median {jitter['median']:.2f} / p99 {jitter['p99']:.2f} ms, "
                      f"{rate['deadline_misses']} deadline misses, achieved rate {rate['achieved_realtime_rate']:.3f}")
        result["rate_test"] = rate
    _write_json(json_path, result, origin)


def _print_conditions(rows: list[dict], robot: str, blocks: int) -> None:
    table = Table(title=f"bench table: the {robot}, {blocks} blocks put down per episode", box=box.SIMPLE_HEAVY,
                  caption="from the blocks' true poses; grasps: lifts that reached their place / grasp attempts; "
                          "first red binned after: blocks revealed by then (- : never); sim s, wall s (an "
                          "episode's) and RTF are medians")
    for column in ("condition", "finished", "red binned", "non-red binned", "all binned", "grasps",
                   "first red binned after", "sim s", "wall s", "RTF"):
        table.add_column(column, justify="left" if column == "condition" else "right")

    def pct(value):
        return "-" if value is None else f"{100 * value:.0f}%"

    for row in rows:
        firsts = [f for f in row["first_red_binned_after"] if f is not None]
        table.add_row(row["condition"], f"{row['finished']}/{row['episodes']}",
                      f"{row['red_binned']}/{row['red_revealed']}", pct(row["nonred_binned_rate"]),
                      pct(row["all_binned_rate"]), pct(row["grasp_success_rate"]),
                      ", ".join(map(str, firsts)) or "-", f"{row['sim_s_median']:.0f}",
                      f"{row['episode_wall_s_median']:.0f}", f"{row['realtime_factor_median']:.2f}")
    console.print(table)


def register(apps: Apps) -> None:
    apps.bench.command("table", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan bench table --quick[/cyan]\n\n"
        "  [cyan]groundplan bench table --robot baxter --episodes 20 --workers 2 --json out/bench/table.json[/cyan]"))(
        bench_table)
