"""``groundplan watch``, ``plan`` and ``bench planning``: the symbolic planners in the grid domains.

``watch`` follows the online AMDP solver through one episode, subtask by
subtask; ``plan`` runs any method of any scenario once and prints the action
trace (``--ltl`` hands over to :mod:`.ltl`); ``bench planning`` reproduces
the ICAPS 2017 completion curves (completion, steps, backups and wall time
against the backup budget).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, List, Optional

import typer
from rich import box
from rich.table import Table
from rich.text import Text

from ..console import console, fail, format_seconds
from ..planning.benchmark import format_budget
from . import Apps
from .options import (Sweep, backend_errors, episodes_option, gltl_option, json_option, out_dir_option, plot_option,
                      print_interrupted, seed_option, with_sweep)

if TYPE_CHECKING:
    from ..planning.benchmark import Record
    from ..planning.benchmark_summary import Summary
    from ..planning.scenario import PlanningScenario


def _domain_names() -> str:
    from ..planning.domains import SCENARIOS

    return ", ".join(SCENARIOS)


DOMAIN_HELP = f"Scenario: {_domain_names()}; or your own as module:function or file.py:function."
BUDGET_HELP = "Total Bellman backups the planner may spend (default: unlimited)."


def register(apps: Apps) -> None:
    apps.root.command("watch", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan watch[/cyan]\n\n"
        "  [cyan]groundplan watch --domain taxi --seed 3 --budget 5000 --plot out/taxi.png[/cyan]"))(watch)
    apps.root.command("plan", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan plan --domain taxi[/cyan]\n\n"
        "  [cyan]groundplan plan -d cleanup-3rm --method brtdp -b 100000 --plot out/plan.png[/cyan]\n\n"
        "  [cyan]groundplan plan -d cleanup-4room --ltl \"F & B F C\"[/cyan]\n\n"
        "  [cyan]groundplan plan -d cleanup-4room --ltl \"& F B G ! R\" --gltl 0.99[/cyan]"))(plan)
    apps.bench.command("planning", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan bench planning[/cyan]                      every domain, its defaults\n\n"
        "  [cyan]groundplan bench planning -d taxi --method amdp --method brtdp -b 100 -b 1000 -b 10000 "
        "--episodes 20 --json out/bench/taxi.json[/cyan]\n\n"
        "  [cyan]groundplan bench planning -d taxi --backend ray --workers 2[/cyan]      a private Ray head\n\n"
        "  [cyan]groundplan bench planning --backend ray --address 10.0.0.5:6379 --workers 32[/cyan]"))(bench_planning)


# --------------------------------------------------------------------------- option parsing and printing

def _load(domain: str) -> "PlanningScenario":
    """The scenario ``domain`` names, or a one-line error (exit code 2 for an unknown name)."""
    from ..planning.domains import UnknownDomain, load_planning_scenario

    try:
        return load_planning_scenario(domain)
    except UnknownDomain as unknown:
        raise typer.BadParameter(str(unknown), param_hint="'--domain'") from None
    except ImportError as missing:
        fail(f"domain {domain!r} could not be loaded: {missing}")


def _check_method(scen: "PlanningScenario", method: str) -> None:
    if method not in scen.methods:
        raise typer.BadParameter(
            f"domain {scen.name!r} has no method {method!r}; choose one of: {', '.join(scen.methods)}",
            param_hint="'--method'")


def _parse_budget(text: str) -> int | None:
    if text.strip().lower() in ("none", "unlimited", "inf"):
        return None
    try:
        value = int(text.replace(",", ""))
    except ValueError:
        raise typer.BadParameter(f"{text!r} is not a number of backups (or 'unlimited')",
                                 param_hint="'--budget'") from None
    if value < 0:
        raise typer.BadParameter(f"a budget cannot be negative, got {value}", param_hint="'--budget'")
    return value


def _parse_method_episodes(text: str) -> tuple[str, int]:
    method, sep, count = text.partition("=")
    if not sep or not method or not count.strip().isdigit() or int(count) < 1:
        raise typer.BadParameter(f"{text!r} is not METHOD=N with N a positive whole number (e.g. brtdp=10)",
                                 param_hint="'--episodes-of'")
    return method.strip(), int(count)


def _print_scenario(scen: "PlanningScenario", seed: int) -> None:
    import numpy as np

    console.print(Text(scen.name, style="bold"))
    if scen.description:
        console.print(Text(scen.description))
    start = scen.start(np.random.default_rng(seed))
    optimal = scen.optimal_steps if scen.optimal_steps is not None else "unknown"
    for label, value in (("states", f"{scen.state_count:,}"), ("optimal steps", optimal),
                         ("step limit", f"{scen.max_steps:,}"), ("methods", ", ".join(scen.methods)),
                         (f"start (seed {seed})", scen.describe_state(start))):
        console.print(Text(f"  {label:<17} {value}"))


def _print_result(result, budget: int | None) -> None:
    verdict = "[bold green]goal reached[/bold green]" if result.success else f"[bold red]failed[/bold red]: {result.reason}"
    console.print(f"{verdict}  steps {result.steps}  backups {result.backups:,} (budget {format_budget(budget)})  "
                  f"wall {format_seconds(result.wall_s)}", soft_wrap=True)


def _draw(scen: "PlanningScenario", trajectory: list, path: Path) -> None:
    if scen.draw is None:
        console.print(f"(the {scen.name} scenario cannot draw itself: no picture saved)")
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    scen.draw(trajectory, str(path))
    console.print(f"trajectory picture: {path}")


class _StackPrinter:
    """Prints each subtask as the AMDP solver pushes it (indented by depth) and the primitive steps between."""

    PER_LINE = 10

    def __init__(self) -> None:
        self.depth = 0
        self.pending: list[tuple[int, Any]] = []
        self.watching = False

    def attach(self, actor: Any) -> None:
        if hasattr(actor, "on_push"):
            actor.on_push = self.push
            self.watching = True

    def push(self, stack: list) -> None:
        self.flush()
        self.depth = len(stack)
        console.print(Text("  " * (len(stack) - 1) + f"▸ {stack[-1]}", style="cyan"))

    def step(self, t: int, state: Any, action: Any) -> None:
        self.pending.append((t, action))

    def flush(self) -> None:
        for i in range(0, len(self.pending), self.PER_LINE):
            chunk = self.pending[i:i + self.PER_LINE]
            first, last = chunk[0][0], chunk[-1][0]
            when = f"t={first}" if first == last else f"t={first}-{last}"
            console.print(Text("  " * self.depth + f"  {when}: " + " ".join(str(a) for _, a in chunk)))
        self.pending.clear()


# --------------------------------------------------------------------------- watch and plan

def watch(
    domain: str = typer.Option("cleanup-3rm", "--domain", "-d", metavar="NAME", help=DOMAIN_HELP),
    seed: int = seed_option(0, help="Seed for the start state and the action noise."),
    budget: Optional[str] = typer.Option(None, "--budget", "-b", help=BUDGET_HELP, metavar="N"),
    plot: Path = plot_option(Path("out/watch/trajectory.png"), help="Where to save the picture of the trajectory."),
) -> None:
    """Watch the AMDP planner solve one episode, subtask by subtask.

    Prints every subtask the online AMDP solver pushes (indented by its depth
    in the hierarchy), the primitive actions taken under it, the result, and
    saves a picture of the trajectory to PLOT.
    """
    limit = _parse_budget(budget) if budget is not None else None
    scen = _load(domain)
    _check_method(scen, "amdp")
    _print_scenario(scen, seed)
    console.print()
    printer = _StackPrinter()
    result = scen.run("amdp", limit, seed, prepare=printer.attach, on_step=printer.step)
    printer.flush()
    if not printer.watching:
        console.print("(this scenario's amdp actor exposes no task stack)")
    console.print()
    _print_result(result, limit)
    _draw(scen, result.trajectory, plot)
    if not result.success:
        raise typer.Exit(1)


def plan(
    domain: str = typer.Option(..., "--domain", "-d", metavar="NAME", help=DOMAIN_HELP),
    method: str = typer.Option("amdp", "--method", metavar="METHOD", help="Planner: amdp, or a flat one (brtdp, vi, ...)."),
    budget: Optional[str] = typer.Option(None, "--budget", "-b", help=BUDGET_HELP, metavar="N"),
    seed: int = seed_option(0, help="Seed for the start state and the action noise."),
    plot: Optional[Path] = plot_option(None, help="Save a picture of the trajectory here."),
    ltl: Optional[str] = typer.Option(None, "--ltl", metavar="FORMULA",
                                      help="Plan this LTL formula (prefix 'F & B F C' or infix 'F(B & F C)') "
                                           "instead of the scenario's goal: exact finite-trace semantics."),
    gltl: Optional[float] = gltl_option(None, help="With --ltl: geometric LTL, each operator staying active with "
                                                   "chance MU."),
) -> None:
    """Describe a scenario, plan one episode in it and print the action trace."""
    if ltl is not None or gltl is not None:
        from .ltl import plan_formula

        if ltl is None:
            raise typer.BadParameter("--gltl needs a formula: give it with --ltl", param_hint="'--gltl'")
        plan_formula(domain, ltl, gltl, seed)
        return
    limit = _parse_budget(budget) if budget is not None else None
    scen = _load(domain)
    _check_method(scen, method)
    _print_scenario(scen, seed)
    console.print()
    console.print(f"planning with [bold]{method}[/bold], budget {format_budget(limit)} ...")
    result = scen.run(method, limit, seed)
    per_line = 10
    for i in range(0, len(result.actions), per_line):
        chunk = result.actions[i:i + per_line]
        console.print(Text(f"  {i:>4}  " + " ".join(map(str, chunk))))
    _print_result(result, limit)
    if plot is not None:
        _draw(scen, result.trajectory, plot)
    if not result.success:
        raise typer.Exit(1)


# --------------------------------------------------------------------------- bench planning

@with_sweep(2, help="Episodes run at once (processes, or Ray tasks).")
def bench_planning(
    domain: Optional[List[str]] = typer.Option(None, "--domain", "-d", metavar="NAME",
                                               help=DOMAIN_HELP + " Repeat for several (default: all)."),
    method: Optional[List[str]] = typer.Option(None, "--method", metavar="METHOD",
                                               help="Method to compare; repeat for several (default: each "
                                                    "scenario's benchmark methods)."),
    budget: Optional[List[str]] = typer.Option(None, "--budget", "-b", metavar="N",
                                               help="Backup budget; repeat for several (default: each "
                                                    "scenario's budgets)."),
    episodes: int = episodes_option(100, help="Seeded episodes per method and budget."),
    episodes_of: Optional[List[str]] = typer.Option(None, "--episodes-of", metavar="METHOD=N",
                                                    help="Episodes per budget for one method, e.g. brtdp=10 "
                                                         "(default: --episodes, capped where a scenario caps a slow "
                                                         "flat baseline); repeat for several."),
    sweep: Sweep = Sweep(),
    seed: int = seed_option(0, help="Episode i uses seed SEED + i, for every method and budget."),
    json_path: Optional[Path] = json_option(help="Also write every record and the summary here."),
    out: Path = out_dir_option(Path("out/bench"), help="Folder for the completion and steps curves."),
    show_progress: bool = typer.Option(True, "--progress/--no-progress", metavar="", help="Show a progress bar."),
) -> None:
    """Completion rate, steps, backups and wall time against the backup budget (ICAPS 2017).

    Every method runs EPISODES episodes at each budget from the same start
    states. Prints a table, the smallest budget reaching 99% completion per
    method with its median wall time, and each flat method's wall time over
    AMDP's at the same completion; saves the curves to OUT.
    """
    from ..planning.benchmark import BenchmarkInterrupted, UnknownMethod, run_planning_benchmark
    from ..planning.benchmark_summary import summarise, write_json
    from ..planning.domains import SCENARIOS, UnknownDomain

    domains = list(domain) if domain else list(SCENARIOS)
    budgets = [_parse_budget(b) for b in budget] if budget else None
    method_trials = dict(_parse_method_episodes(text) for text in episodes_of or ())
    try:
        with backend_errors():
            records = run_planning_benchmark(domains, methods=list(method) if method else None, budgets=budgets,
                                             trials=episodes, seed=seed, progress=show_progress,
                                             method_trials=method_trials, **sweep.where)
    except UnknownDomain as unknown:
        raise typer.BadParameter(str(unknown), param_hint="'--domain'") from None
    except UnknownMethod as unknown:
        raise typer.BadParameter(str(unknown), param_hint=f"'{unknown.option}'") from None
    except ImportError as missing:
        fail(f"a domain could not be loaded: {missing}")
    except BenchmarkInterrupted as stop:
        print_interrupted(len(stop.records), stop.cells, "cells (domain, method, budget)")
        if json_path is not None:
            write_json(json_path, stop.records, None, trials=episodes, method_trials=method_trials, seed=seed,
                       domains=domains, **sweep.envelope(True))
            console.print(f"json (the finished cells): {json_path}")
        raise typer.Exit(1) from None
    summary = summarise(records)
    _print_records(records)
    _print_summary(summary)

    from ..planning.benchmark_plots import plot_records

    paths = plot_records(records, out)
    console.print(f"plots: {', '.join(map(str, paths))}", soft_wrap=True)
    if json_path is not None:
        write_json(json_path, records, summary, trials=episodes, method_trials=method_trials, seed=seed,
                   domains=domains, **sweep.envelope(False))
        console.print(f"json: {json_path}")


def _print_records(records: list["Record"]) -> None:
    table = Table(title="planning benchmark", title_justify="left", box=box.SIMPLE_HEAD)
    for name, justify in (("domain", "left"), ("method", "left"), ("budget", "right"), ("trials", "right"),
                          ("completion", "right"),
                          ("mean\nsteps", "right"), ("mean\nbackups", "right"), ("median\nwall", "right")):
        table.add_column(name, justify=justify, no_wrap=True)
    for r in records:
        table.add_row(r.domain, r.method, format_budget(r.budget), str(r.trials), f"{100 * r.completion:.0f}%",
                      "—" if r.mean_steps is None else f"{r.mean_steps:.1f}", f"{r.backups:,.0f}",
                      format_seconds(r.wall_s_median))
    console.print(table)
    reasons: dict[tuple[str, str, str], list] = {}
    for r in records:
        for reason, count in r.failures.items():
            reasons.setdefault((r.domain, r.method, reason), []).append((r.budget, count))
    if reasons:
        console.print(Text("why the other trials failed:", style="bold"))
    for (domain, method, reason), where in reasons.items():
        budgets = ", ".join(format_budget(b) for b, _ in where)
        count = sum(c for _, c in where)
        console.print(Text(f"  {domain} {method}: {reason}  ({count} trials, budget {budgets})"), soft_wrap=True)
    if reasons:
        console.print()


def _print_summary(summary: "Summary") -> None:
    pct = f"{100 * summary.target:.0f}%"
    table = Table(title=f"budget to {pct} completion", title_justify="left", box=box.SIMPLE_HEAD)
    for name in ("domain", "method", "budget", "median wall there"):
        table.add_column(name, justify="left" if name in ("domain", "method") else "right")
    for m in summary.methods:
        where = format_budget(m.budget) if m.reached else f"not reached (best {100 * m.best_completion:.0f}%)"
        table.add_row(m.domain, m.method, where, format_seconds(m.wall_s_median))
    console.print(table)
    if not summary.ratios:
        if not any(m.method == summary.baseline for m in summary.methods):
            console.print(f"(no {summary.baseline} runs to compare wall times with)")
        elif all(m.method == summary.baseline for m in summary.methods):
            console.print(f"(no wall-time ratios: no other method ran beside {summary.baseline})")
        else:
            console.print(f"(no wall-time ratios: {summary.baseline} completed no trial)")
        return
    console.print(Text(f"wall time against {summary.baseline} at the same completion rate "
                       f"(the ICAPS 2017 claim: a flat planner needs at least {summary.claim_factor:g}x):",
                       style="bold"))
    for r in summary.ratios:
        level = f"{100 * r.level:.0f}%" + ("" if r.at_target else f" ({summary.baseline}'s best; {pct} not reached)")
        ratio = "n/a" if r.ratio is None else ("≥ " if r.lower_bound else "") + f"{r.ratio:.1f}x"
        mark = "[green]✓[/green]" if r.meets_claim else "[yellow]✗[/yellow]"
        mine = (f"{r.method} never reached it: {100 * r.completion:.0f}% in {format_seconds(r.wall_s_median)} "
                f"at its largest budget, {format_budget(r.budget)} backups" if r.lower_bound else
                f"{r.method} {format_seconds(r.wall_s_median)} at {format_budget(r.budget)} backups")
        console.print(f"  {mark} {r.domain}: {r.method}/{r.baseline} = {ratio} at {level} completion "
                      f"({mine}; {r.baseline} {format_seconds(r.baseline_wall_s_median)} at "
                      f"{format_budget(r.baseline_budget)})", soft_wrap=True)
