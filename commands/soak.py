"""``groundplan bench soak``: the Turtlebot diagram for hours of sim time, random goals and pushes, memory watched."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Optional

import typer
from rich import box
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.markup import escape
from rich.table import Table

from ..console import console, err_console, fail
from ..provenance import write_json
from . import Apps
from .demo import load_scenario_or_exit
from .options import json_option, plot_option, scenario_option, seed_option

GROWTH_TARGET_MB = 50.0


def bench_soak(
    sim_hours: float = typer.Option(1.0, "--sim-hours", min=0.001, max=24.0, metavar="H", help="Sim time to run."),
    goal_every_min: float = typer.Option(3.0, "--goal-every-min", min=0.1, max=60.0, metavar="M",
                                         help="A new random goal every M minutes of sim time."),
    push_chance: float = typer.Option(0.5, "--push-chance", min=0.0, max=1.0, metavar="P",
                                      help="Chance that a goal's block is lifted out of the prongs mid-push."),
    scenario_name: str = scenario_option("cleanup-3room"),
    seed: int = seed_option(0, help="Seed of the goals, the pushes and the sensors' noise."),
    plot: Path = plot_option(Path("out/bench/soak-memory.png"), help="Where to save the plot of resident memory."),
    json_path: Optional[Path] = json_option(help="Write every goal and memory sample here."),
) -> None:
    """Drive one station for SIM_HOURS of sim time with a random goal every few minutes and random pushes.

    Reports successes, failures with their reasons, and resident memory over
    the run (a plot); the target is growth under 50 MB over the hour. Failed
    goals are data: the run exits 0 unless it could not run; Ctrl-C stops it
    and keeps the goals so far in --json.
    """
    from ..bench.soak import SoakReport, resident_mb, run_soak

    scenario = load_scenario_or_exit(scenario_name)
    if scenario.world_data.kind != "cleanup":
        fail(f"--scenario {scenario_name}: bench soak gives goals among a Cleanup World's rooms and blocks; this is "
             f"a {scenario.world_data.kind} world", 2)
    sim_s = sim_hours * 3600.0
    report = SoakReport()
    columns = (TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed:.0f}/{task.total:.0f} sim s"),
               TimeElapsedColumn())
    with Progress(*columns, console=err_console, transient=True) as progress:
        task = progress.add_task("soak", total=sim_s)

        def on_goal(goal, rss: float) -> None:
            report.goals.append(goal)
            report.memory.append((goal.ended_s, 0.0, rss))
            progress.update(task, completed=goal.ended_s,
                            description=f"{len(report.goals)} goals, {rss:.0f} MB")

        try:
            done = run_soak(scenario, sim_s, goal_every_min * 60.0, push_chance, seed, on_goal=on_goal)
        except KeyboardInterrupt:
            console.print(f"[yellow]interrupted[/yellow] after {len(report.goals)} goals")
            _write(json_path, report, resident_mb(), interrupted=True, seed=seed)
            raise typer.Exit(1) from None
    _print(done)
    plot.parent.mkdir(parents=True, exist_ok=True)
    _plot(done, plot)
    console.print(f"plot: {plot}")
    _write(json_path, done, None, interrupted=False, seed=seed)


def _print(report) -> None:
    table = Table(title=f"soak: {report.sim_s / 3600:.2f} h of sim time in {report.wall_s / 60:.1f} min wall",
                  title_justify="left", box=box.SIMPLE_HEAD)
    for name in ("goals", "successes", "failures", "with a push", "resident at start", "after first goal", "at end",
                 "growth"):
        table.add_column(name, justify="right")
    failures = [g for g in report.goals if not g.success]
    mem = report.memory
    table.add_row(str(len(report.goals)), str(len(report.goals) - len(failures)), str(len(failures)),
                  str(sum(g.pushed for g in report.goals)), f"{mem[0][2]:.0f} MB", f"{mem[min(1, len(mem) - 1)][2]:.0f} MB",
                  f"{mem[-1][2]:.0f} MB", f"{report.growth_mb:+.1f} MB")
    console.print(table)
    for reason, count in Counter(g.reason for g in failures).most_common():
        console.print(f"  failed {count}x: {escape(reason)}", soft_wrap=True)
    mark = "[green]✓[/green]" if report.growth_mb < GROWTH_TARGET_MB else "[yellow]✗[/yellow]"
    console.print(f"  {mark} memory growth {report.growth_mb:+.1f} MB after the first goal (target < "
                  f"{GROWTH_TARGET_MB:g} MB)")


def _plot(report, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = [m[0] / 60 for m in report.memory]
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, [m[2] for m in report.memory], marker=".")
    for goal in report.goals:
        if not goal.success:
            ax.axvline(goal.ended_s / 60, color="tab:red", alpha=0.3, lw=1)
    ax.set_xlabel("sim time (min)")
    ax.set_ylabel("resident memory (MB)")
    ax.set_title("bench soak: resident memory (red: a goal failed)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _write(path: Optional[Path], report, rss_now: float | None, interrupted: bool, seed: int) -> None:
    if path is None:
        return
    write_json(path, {
        "sim_s": report.sim_s, "wall_s": report.wall_s, "interrupted": interrupted,
        "growth_mb": report.growth_mb, "resident_mb_at_interrupt": rss_now,
        "goals": [vars(g) for g in report.goals],
        "memory": [{"sim_s": s, "wall_s": w, "resident_mb": m} for s, w, m in report.memory],
    }, seeds={"seed": seed})
    console.print(f"json: {path}")


def register(apps: Apps) -> None:
    apps.bench.command("soak", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan bench soak --sim-hours 1 --json out/bench/soak.json[/cyan]\n\n"
        "  [cyan]groundplan bench soak --sim-hours 0.1 --goal-every-min 1[/cyan]"))(bench_soak)
