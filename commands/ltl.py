"""``groundplan plan --ltl`` and ``groundplan bench ltl``: temporal tasks, exact and geometric.

``plan --domain cleanup-4room --ltl "F & B F C"`` prints the plan, the trace
and whether the trace satisfies the formula (``--gltl MU`` for GLTL).
``bench ltl`` times planning every pattern of formula (goal, sequence, via,
avoid, patrol, ...) exactly and under GLTL, times the pick-and-place policy,
and reruns the dissertation's "all but red" observation (5.3.2).
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path
from typing import Optional

import typer
from rich import box
from rich.progress import Progress
from rich.table import Table
from rich.text import Text

from ..console import console, err_console
from ..provenance import write_json
from . import Apps
from .options import check_gltl, gltl_option, json_option, runs_option, seed_option


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.1f} ms"


def plan_formula(domain: str, formula: str, gltl_mu: float | None, seed: int) -> None:
    """The ``plan --ltl`` path: plan, print the plan and trace, say whether the trace satisfies the formula."""
    from ..planning.ltl import FormulaError, plan_ltl
    from ..planning.ltl.automaton import LTLfTranslationError
    from ..planning.ltl.gltl import SpecificationTooLarge
    from ..planning.domains.labelled_scenarios import UnknownLabelledScenario, labelled_scenario

    try:
        scenario = labelled_scenario(domain)
    except UnknownLabelledScenario as unknown:
        raise typer.BadParameter(str(unknown), param_hint="'--domain'") from None
    check_gltl(gltl_mu)
    try:
        result = plan_ltl(scenario, formula, semantics="exact" if gltl_mu is None else "gltl",
                          mu=gltl_mu if gltl_mu is not None else 0.99, seed=seed)
    except (FormulaError, LTLfTranslationError, SpecificationTooLarge) as bad:
        shown = formula if len(formula) <= 80 else formula[:77] + "..."
        raise typer.BadParameter(f"{shown!r}: {bad}", param_hint="'--ltl'") from None
    console.print(Text(scenario.name, style="bold"))
    console.print(Text(scenario.description))
    console.print(Text(f"  formula           {result.formula}   (prefix: {formula.strip()})"))
    console.print(Text(f"  semantics         {result.semantics}"))
    console.print(Text(f"  propositions      {', '.join(sorted(scenario.propositions))}"))
    console.print(Text(f"  start             {scenario.describe_state(scenario.initial_state)}"))
    console.print()
    if not result.found:
        console.print(Text(result.message, style="bold red"))
        console.print(Text(f"planning {_ms(result.planning_s)} (environment compiled in {_ms(result.compile_s)})"))
        raise typer.Exit(1)
    console.print(Text(f"plan ({len(result.actions)} steps): " + " ".join(map(str, result.actions)) or "(empty)"))
    console.print(Text("trace:", style="bold"))
    previous = None
    for t, (state, letter) in enumerate(zip(result.trace, result.letters)):
        label = "{" + ", ".join(sorted(letter)) + "}"
        if label != previous:
            console.print(Text(f"  t={t:<4} {label:<28} {scenario.describe_state(state)}"), soft_wrap=True)
        previous = label
    verdict = "[bold green]the trace satisfies the formula[/bold green]" if result.satisfied \
        else "[bold red]the trace does not satisfy the formula[/bold red]"
    console.print(f"{verdict}  ({result.message}; planning {_ms(result.planning_s)}, "
                  f"environment compiled in {_ms(result.compile_s)})", soft_wrap=True)
    if not result.satisfied:
        raise typer.Exit(1)


def _time_formula(scenario, formula: str, semantics: str, mu: float, runs: int, planner: str = "auto"):
    """Median planning wall and CPU time over ``runs`` cold runs (the automaton and progression caches
    cleared), and the last run's result."""
    from ..planning.ltl import plan_ltl
    from ..planning.ltl.automaton import translate
    from ..planning.ltl.progression import geometric_progress, progress

    times, cpu, result = [], [], None
    for _ in range(runs):
        translate.cache_clear()
        geometric_progress.cache_clear()
        progress.cache_clear()
        result = plan_ltl(scenario, formula, semantics=semantics, mu=mu, planner=planner)
        times.append(result.planning_s)
        cpu.append(result.planning_cpu_s)
    return statistics.median(times), statistics.median(cpu), result


def bench_ltl(
    runs: int = runs_option(5, help="Timed runs per formula, exact semantics (median kept)."),
    gltl_runs: int = typer.Option(5, "--gltl-runs", min=1, metavar="N",
                                  help="Timed runs per formula under GLTL (the reference path runs once)."),
    mu: float = gltl_option(0.99, help="GLTL: chance an operator stays active each step."),
    blocks: int = typer.Option(100, "--blocks", min=1, metavar="N", help="Pick-and-place: blocks revealed per run."),
    seed: int = seed_option(0, help="Seed of the pick-and-place runs."),
    json_path: Optional[Path] = json_option(help="Also write the tables here."),
) -> None:
    """Planning time of temporal formulas, exact LTLf against GLTL, and the "all but red" observation.

    Cleanup (four rooms, a chair): median planning ms per formula, target
    <= 100 ms exact and GLTL, GLTL's sparse product beside the reference
    (the generic value iteration on the product domain, timed once, with
    whether both chose the same plan). Pick-and-place: the policy's planning time (target
    <= 1 s) and what each semantics does with red blocks over BLOCKS revealed.
    """
    from ..planning.domains.cleanup_4room import EXAMPLE_FORMULAS
    from ..planning.domains.pick_place_experiment import all_but_red_experiment
    from ..planning.domains.labelled_scenarios import labelled_scenario

    check_gltl(mu)
    cleanup = labelled_scenario("cleanup-4room")
    t0 = time.perf_counter()
    cleanup.compiled()
    compile_s = time.perf_counter() - t0
    rows = []
    with Progress(console=err_console, transient=True) as progress:
        task = progress.add_task("formulas", total=len(EXAMPLE_FORMULAS))
        for pattern, formula in EXAMPLE_FORMULAS:
            exact_s, exact_cpu, exact = _time_formula(cleanup, formula, "exact", mu, runs)
            gltl_s, gltl_cpu, gltl = _time_formula(cleanup, formula, "gltl", mu, gltl_runs)
            reference_s, reference_cpu, reference = _time_formula(cleanup, formula, "gltl", mu, 1, planner="vi")
            rows.append(dict(pattern=pattern, formula=formula, infix=str(exact.formula),
                             exact_ms=exact_s * 1e3, exact_cpu_ms=exact_cpu * 1e3,
                             exact_steps=len(exact.actions) if exact.found else None,
                             exact_satisfied=exact.satisfied, exact_message=exact.message,
                             gltl_ms=gltl_s * 1e3, gltl_cpu_ms=gltl_cpu * 1e3,
                             gltl_steps=len(gltl.actions) if gltl.found else None,
                             gltl_satisfied=gltl.satisfied, gltl_reference_ms=reference_s * 1e3,
                             gltl_reference_cpu_ms=reference_cpu * 1e3,
                             gltl_reference_same_actions=reference.actions == gltl.actions))
            progress.advance(task)
    table = Table(title=f"cleanup-4room: planning time (environment of {len(cleanup.compiled()):,} states "
                        f"compiled once in {_ms(compile_s)})", title_justify="left", box=box.SIMPLE_HEAD)
    for name, justify in (("pattern", "left"), ("formula", "left"), ("exact\nmedian", "right"),
                          ("exact\nsteps", "right"), ("sat", "center"), (f"GLTL mu={mu:g}\nmedian", "right"),
                          ("GLTL\nCPU", "right"), ("GLTL\nsteps", "right"), ("sat ", "center"),
                          ("GLTL reference\n(generic VI)", "right"), ("reference\n/ GLTL", "right"),
                          ("same\nplan", "center")):
        table.add_column(name, justify=justify, no_wrap=True)
    for r in rows:
        exact_steps = "unsat" if r["exact_steps"] is None else str(r["exact_steps"])
        gltl_steps = "unsat" if r["gltl_steps"] is None else str(r["gltl_steps"])
        ratio = r["gltl_reference_ms"] / r["gltl_ms"] if r["gltl_ms"] > 0 else float("nan")
        table.add_row(r["pattern"], r["infix"], f"{r['exact_ms']:.1f} ms", exact_steps, "✓" if r["exact_satisfied"] else "·",
                      f"{r['gltl_ms']:.1f} ms", f"{r['gltl_cpu_ms']:.1f} ms", gltl_steps, "✓" if r["gltl_satisfied"] else "·",
                      f"{r['gltl_reference_ms']:.1f} ms", f"{ratio:.0f}x", "✓" if r["gltl_reference_same_actions"] else "✗")
    console.print(table)
    worst = max(r["exact_ms"] for r in rows)
    mark = "[green]✓[/green]" if worst <= 100 else "[yellow]✗[/yellow]"
    console.print(f"  {mark} slowest exact formula: {worst:.1f} ms median (target <= 100 ms)")
    worst = max(r["gltl_ms"] for r in rows)
    mark = "[green]✓[/green]" if worst <= 100 else "[yellow]✗[/yellow]"
    console.print(f"  {mark} slowest GLTL formula: {worst:.1f} ms median, sparse product (target <= 100 ms; "
                  f"{max(r['gltl_cpu_ms'] for r in rows):.1f} ms of CPU); "
                  f"the reference (value iteration on the product domain) "
                  f"{min(r['gltl_reference_ms'] for r in rows):.1f}-{max(r['gltl_reference_ms'] for r in rows):.1f} ms")
    console.print()

    records = {}
    for semantics in ("exact", "gltl"):
        records[semantics] = all_but_red_experiment(semantics, blocks=blocks, seed=seed, mu=mu)
    table = Table(title=f"pick-and-place, \"all but red\" ({blocks} revealed blocks, seed {seed})",
                  title_justify="left", box=box.SIMPLE_HEAD)
    for name in ("semantics", "policy time", "steps", "red binned", "first red binned", "non-red binned"):
        table.add_column(name, justify="left" if name == "semantics" else "right", no_wrap=True)
    for record in records.values():
        non_red = sum(record.binned[c] for c in record.binned if c != "red")
        non_red_revealed = sum(record.revealed[c] for c in record.revealed if c != "red")
        first = "never" if record.first_red_binned is None else f"after {record.first_red_binned} blocks"
        table.add_row(record.semantics, _ms(record.planning_s), str(record.steps),
                      f"{record.binned['red']} of {record.revealed['red']}", first, f"{non_red} of {non_red_revealed}")
    console.print(table)
    exact, gltl = records["exact"], records["gltl"]
    console.print(Text(f"  GLTL (mu {mu:g}): {gltl.binned['red']} red blocks binned"
                       + ("" if gltl.first_red_binned is None else f", the first after {gltl.first_red_binned} revealed")
                       + f"; exact LTL: {exact.binned['red']} red binned, every non-red block binned: "
                       + ("yes" if exact.non_red_binned_all else "no")))
    mark = "[green]✓[/green]" if exact.planning_s <= 1.0 else "[yellow]✗[/yellow]"
    console.print(f"  {mark} exact pick-and-place policy: {_ms(exact.planning_s)} (target <= 1 s; GLTL {_ms(gltl.planning_s)})")
    if json_path is not None:
        write_json(json_path, {
            "mu": mu, "repeats": runs, "gltl_repeats": gltl_runs, "compile_ms": compile_s * 1e3,
            "cleanup": rows,
            "pick_place": {k: dict(semantics=r.semantics, planning_ms=r.planning_s * 1e3, steps=r.steps,
                                   revealed=r.revealed, binned=r.binned, first_red_binned=r.first_red_binned)
                           for k, r in records.items()},
        }, seeds={"pick_place": seed})
        console.print(f"json: {json_path}")


def register(apps: Apps) -> None:
    apps.bench.command("ltl", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan bench ltl[/cyan]\n\n"
        "  [cyan]groundplan bench ltl --runs 20 --gltl 0.9 --json out/bench/ltl.json[/cyan]"))(bench_ltl)
