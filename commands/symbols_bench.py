"""``groundplan bench symbols``: the symbol pipeline end to end (``eval symbols`` is :mod:`.symbols_eval`).

Records the published-size set (26 demonstrations) and a larger one (150),
trains a model on each, and reports segmentation F1 (and the ``ruptures``
change-point baseline's), ARI and symbol count,
translation accuracy (5 runs x 5-fold, as published, and on test phrasings
never seen in training), success on the three unseen maps (3 maps x 5
behaviours x 6 phrasings: planned on the map for both models, run in the
Drake station for the larger one), the wall time of every stage, and plots
(the segments of a demonstration, the symbol regions on each map).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

import numpy as np
import typer
from rich import box
from rich.table import Table

from ..console import console, fail
from ..provenance import write_json
from . import Apps
from .options import (Sweep, folds_option, json_option, out_dir_option, robot_option, runs_option, seed_option,
                      with_sweep)
from .symbol_maps import MapsInterrupted, evaluate_on_maps
from .symbols import (ENCODER_OPTION, TRAINING_WORLDS, UNSEEN_WORLDS, corridor_scenarios, describe_training,
                      encoder_or_exit, progress_bar, record_set, robot_or_exit, start_of, write_commands,
                      read_commands)


def region_share(model, scenarios) -> float:
    """Mean share of a map's free poses where a symbol's classifier fires, over symbols and maps."""
    from ..symbols.planning import symbol_regions

    shares = []
    for scenario in scenarios:
        poses, fires = symbol_regions(model, scenario.world_data.corridor_map, spacing=0.2, headings=18)
        shares += [float(mask.mean()) for mask in fires.values()]
    return float(np.mean(shares))


def compare_kernels(folder: Path, pairs, scenarios, seed: int, profile, encoder: str = "gru") -> dict:
    """The published sigmoid kernel against the RBF default on the same demonstrations: how much of each unseen
    map the symbols cover, and success planned on the map."""
    from ..symbols.demos import load_demos
    from ..symbols.pipeline import train_symbol_model

    demos = load_demos(folder)
    out = {}
    for kernel in ("rbf", "sigmoid"):
        config = profile.pipeline_config(seed, kernel=kernel, encoder=encoder)
        with console.status(f"training with the {kernel} kernel"):
            model, _ = train_symbol_model(demos, config, profile.scanner)
        console.rule(f"one-class SVM kernel {kernel}")
        result = evaluate_on_maps(model, pairs, scenarios, 0, seed, profile.name)
        out[kernel] = {"map_success_rate": result["map_success_rate"], "region_share": region_share(model, scenarios)}
        console.print(f"{kernel}: symbols fire on {out[kernel]['region_share']:.1%} of a map's free poses on average")
    return out


DEFAULT_OUT = Path("out/symbols")
MAX_SET = 5000
"""The most demonstrations bench symbols records for one set (the published sets are 26 and 150)."""


@with_sweep(help="Drake runs at once (processes, or Ray tasks).")
def bench_symbols(
    out: Path = out_dir_option(DEFAULT_OUT, help="Folder for demos, models, plots."),
    robot: str = robot_option("turtlebot", help="turtlebot, or movo (its own behaviours, 75 demonstrations, ICP "
                                                "localisation, a 45 Hz paced test)."),
    sizes: Optional[str] = typer.Option(None, "--sizes", metavar="N1,N2",
                                        help="Demonstration set sizes (turtlebot: 26,150; movo: 75)."),
    folds: int = folds_option(5, help="Cross-validation folds of the translator."),
    runs: int = runs_option(5, help="Runs of the translator's cross-validation, with different fold assignments."),
    drake: Optional[int] = typer.Option(None, "--drake", min=0, metavar="N",
                                        help="Drake station runs for the largest set (default all 90; 0: map only)."),
    rate_seconds: float = typer.Option(60.0, "--rate-seconds", min=0.0, metavar="S",
                                       help="Sim seconds of the paced rate test (movo; 0: skip)."),
    encoder: str = ENCODER_OPTION,
    seed: int = seed_option(0),
    sweep: Sweep = Sweep(),
    json_path: Optional[Path] = json_option(),
) -> None:
    """Segmentation F1, ARI and symbol count, translation accuracy, unseen-map success and stage times, with plots.

    With --robot movo: the Movo's five behaviours (75 demonstrations by
    default), its Drake runs localised by ICP (localisation_error_m_median),
    and a paced rate test of its diagram (twist 45 Hz, LIDAR 15 Hz;
    --rate-seconds, jitter and rate_test.deadline_misses in the JSON).
    --encoder minilm-ft (or minilm) gives every translator it trains, the
    cross-validation folds' too, that encoder (minilm-ft: about a minute per
    fold on 150 demonstrations).
    The Drake runs go --workers at a time (--backend, --address); Ctrl-C
    writes the sets that finished (and the Drake runs so far) to --json,
    marked interrupted (exit 1).
    """
    import shutil

    import torch

    from ..symbols.demos import load_demos
    from ..symbols.evaluation import cross_validate_translation
    from ..symbols.model import save_symbol_model
    from ..symbols.pipeline import NoSymbolsLearned, train_symbol_model
    from ..symbols.planning import symbol_regions
    from ..symbols.plots import plot_regions, plot_segments
    from ..symbols.segmentation import ruptures_f1

    profile = robot_or_exit(robot)
    encoder = encoder_or_exit(encoder)
    default_sizes = ",".join(str(n) for n in sorted({profile.demonstrations, profile.default_demonstrations}))
    try:
        counts = [int(n) for n in (default_sizes if sizes is None else sizes).split(",")]
    except ValueError:
        fail(f"--sizes {sizes!r}: give comma-separated whole numbers", 2)
    if not all(folds <= n <= MAX_SET for n in counts):
        fail(f"--sizes {sizes!r}: a set holds at least --folds {folds} and at most {MAX_SET} demonstrations", 2)
    torch.set_num_threads(1)
    training, unseen = corridor_scenarios(TRAINING_WORLDS, robot), corridor_scenarios(UNSEEN_WORLDS, robot)
    if out == DEFAULT_OUT:
        out = out / robot
    commands_file = write_commands(out / "commands.tsv", 6, seed, profile.behaviours)
    pairs = read_commands(commands_file)
    config = profile.pipeline_config(seed, encoder=encoder)
    results = {}
    try:
        for n in counts:
            folder = out / f"demos{n}"
            shutil.rmtree(folder, ignore_errors=True)
            t0 = time.perf_counter()
            record_set(training, 0, folder, seed, count=n, robot=robot)
            record_s = time.perf_counter() - t0
            demos = load_demos(folder)
            t0 = time.perf_counter()
            with console.status(f"training on {n} demonstrations") as status:
                try:
                    model, report = train_symbol_model(demos, config, profile.scanner, on_stage=status.update)
                except NoSymbolsLearned as err:
                    fail(f"{n} demonstrations: {err}", 1)
            train_s = time.perf_counter() - t0
            save_symbol_model(model, out / f"model{n}.pt", str(folder))
            console.rule(f"{n} demonstrations")
            entry = describe_training(demos, model, report, profile.published.get("symbols"))
            entry.update({"record_s": record_s, "pipeline_s": train_s, "ruptures_f1": ruptures_f1(demos)})
            console.print("change-point baseline (ruptures, binary segmentation, L2): boundary F1 "
                          f"{entry['ruptures_f1']:.3f}")
            t0 = time.perf_counter()
            with progress_bar(f"translation {runs} x {folds}-fold", runs * folds) as advance:
                cv = cross_validate_translation([d.instruction for d in demos], report.sequences, folds, runs,
                                                config.training, seed, advance, encoder)
            entry.update({"cross_validation_accuracy": cv.mean, "cross_validation_std": cv.std,
                          "cross_validation_s": time.perf_counter() - t0})
            console.print(f"translation {runs} x {folds}-fold: {cv.mean:.1%} +- {cv.std:.1%} (published "
                          f"{profile.published.get('translation', '-')})")
            largest = n == max(counts)
            entry["unseen_maps"] = evaluate_on_maps(model, pairs, unseen, drake if largest else 0, seed, robot,
                                                    sweep)
            plot_segments(demos[3], report.segmentation.of_demo(3), out / f"segments{n}.png")
            for scenario in unseen:
                poses, fires = symbol_regions(model, scenario.world_data.corridor_map)
                plot_regions(scenario.world_data.corridor_map, poses, fires, out / f"regions{n}_{scenario.name}.png",
                             start_of(scenario))
            results[str(n)] = entry
    except KeyboardInterrupt as stop:
        if isinstance(stop, MapsInterrupted):
            results[str(n)] = {**entry, "unseen_maps": stop.result}
        console.print(f"[yellow]interrupted[/yellow] in the set of {n} demonstrations; {len(results)} of "
                      f"{len(counts)} sets kept")
        if json_path is not None:
            write_json(json_path, {"robot": robot, "encoder": encoder, "sizes": results, **sweep.envelope(True)}, {"seed": seed})
            console.print(f"wrote {json_path}")
        raise typer.Exit(1) from None
    kernels = compare_kernels(out / f"demos{max(counts)}", pairs, unseen, seed, profile, encoder)
    table = Table("demos", "F1", "ARI", "symbols", "CV acc", "unseen-phrasing acc", "map success", "Drake success",
                  "pipeline (s)", box=box.SIMPLE_HEAD, title="bench symbols")
    for n, e in results.items():
        u = e["unseen_maps"]
        table.add_row(n, f"{e['segmentation_f1']:.3f}", f"{e['adjusted_rand_index']:.3f}", str(e["symbol_count"]),
                      f"{e['cross_validation_accuracy']:.1%}", f"{u['translation_accuracy']:.1%}",
                      f"{u['map_success_rate']:.1%}",
                      f"{u['drake_success_rate']:.1%}" if "drake_success_rate" in u else "-", f"{e['pipeline_s']:.0f}")
    console.print(table)
    console.print(f"plots in {out}/ (segments*.png, regions*_corridor-unseen-*.png)")
    payload = {"robot": robot, "encoder": encoder, "sizes": results, "kernels": kernels, **sweep.envelope(False)}
    if rate_seconds > 0:
        payload["rate_test"] = symbol_rate_test(unseen[0], model, pairs, rate_seconds, seed)
    if json_path is not None:
        write_json(json_path, payload, {"seed": seed})
        console.print(f"wrote {json_path}")


def symbol_rate_test(scenario, model, pairs, seconds: float, seed: int) -> dict:
    """The robot's whole station paced at real-time rate 1.0 for ``seconds`` while it follows instructions (the
    scenario's behaviours' commands in turn): every command timed at the robot's control rate."""
    from ..planning.deferred import plan_worker
    from ..bench.rate_harness import run_paced, with_command_logger
    from ..systems.station import build_station

    station = build_station(scenario, seed=seed)
    plan_worker().submit_to_process(abs, 0).result(timeout=60)  # the planner process runs before the loop starts
    rate_hz = station.robot.control_rate_hz
    paced, logger = with_command_logger(station.diagram, "command", 1.0 / rate_hz)
    context = paced.CreateDefaultContext()
    specs = [model.ground(command).spec for command, _ in pairs]
    specs = [s for s in specs if s.symbols]
    queue = list(specs)
    given = [queue.pop(0), 0.0]
    paced.GetInputPort("task").FixValue(context, given[0])
    station.set_blocking(context, False)
    done = []

    def next_task(root) -> None:
        """Once the planner has taken the last task (half a second on) and ended it, give it the next."""
        memory = station.planner.memory(root)
        settled = memory.spec == given[0] and root.get_time() > given[1] + 0.5
        if settled and (memory.done or memory.error) and queue:
            done.append(memory.success)
            given[:] = [queue.pop(0), root.get_time()]
            paced.GetInputPort("task").FixValue(root, given[0])

    report = run_paced(paced, logger, seconds, context=context, realtime_rate=1.0, on_period=next_task)
    jitter = report.jitter_ms()
    lidar = station.diagram.GetSubsystemByName("lidar_ranges")
    result = {"sim_seconds": seconds, "control_rate_hz": rate_hz, "lidar_rate_hz": lidar.spec.rate_hz,
              "commands": report.publications, "jitter_ms": jitter, "deadline_misses": report.deadline_misses,
              "achieved_realtime_rate": report.measured_realtime_factor, "tasks_finished": len(done),
              "tasks_succeeded": int(sum(done))}
    table = Table("commands", "jitter ms", "jitter p99 ms", "jitter max ms", "deadline misses", "achieved rate",
                  "tasks done", box=box.SIMPLE_HEAVY,
                  title=f"paced rate test: {seconds:.0f} s at real-time rate 1.0, twist {rate_hz:.0f} Hz, LIDAR "
                        f"{lidar.spec.rate_hz:.0f} Hz", caption="jitter: |wall-clock interval - period|; a deadline "
                        "miss: a command later than one period behind its wall-clock schedule")
    table.add_row(str(report.publications), f"{jitter['median']:.2f}", f"{jitter['p99']:.2f}", f"{jitter['max']:.2f}",
                  str(report.deadline_misses), f"{report.measured_realtime_factor:.3f}", f"{int(sum(done))}/{len(done)}")
    console.print(table)
    return result


def register(apps: Apps) -> None:
    apps.bench.command("symbols", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan bench symbols --json out/symbols/bench.json[/cyan]\n\n"
        "  [cyan]groundplan bench symbols --sizes 26 --drake 0[/cyan]\n\n"
        "  [cyan]groundplan bench symbols --robot movo --json out/bench/symbols-movo.json[/cyan]"))(bench_symbols)
