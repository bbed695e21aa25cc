"""``groundplan eval symbols``: symbol models on commands in unseen corridor maps, side by side (dissertation 7.4).

Each model (a ``--model`` file, or the robot's default model with each
``--encoder``, trained once and cached: :func:`.symbols.default_symbol_model`)
translates every ``command<TAB>behaviour`` line and follows it on each map
(:func:`.symbol_maps.evaluate_on_maps`: planned on the map, and in the Drake
station for the first ``--drake`` pairs). With two models or more, one table
sets their translation accuracy (overall and per behaviour) and success side
by side; every command some model translates to another symbol sequence than
most of its behaviour's demonstrations reached is listed with each model's
reading.
"""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer
from rich import box
from rich.markup import escape
from rich.table import Table

from ..console import console, fail
from ..provenance import write_json
from . import Apps
from .options import Sweep, json_option, robot_option, seed_option, with_sweep
from .symbol_maps import MapsInterrupted, evaluate_on_maps
from .symbols import (UNSEEN_WORLDS, corridor_scenarios, default_symbol_model, encoder_or_exit, read_commands,
                      robot_or_exit, symbol_robots)


def chosen_models(model_paths: List[Path], encoders: Optional[str], robot: str) -> list[tuple[str, Path]]:
    """(label, file) of every model to evaluate: the files given (labelled by their names, or their paths when two
    share a name), then the robot's default model per encoder named (the default models' encoder when neither is
    given)."""
    from ..symbols.default_model import DEFAULT_ENCODER

    names = [e.strip() for e in encoders.split(",") if e.strip()] if encoders is not None else []
    if encoders is not None and not names:
        fail("--encoder: name at least one encoder (gru, minilm, minilm-ft)", 2)
    if not model_paths and not names:
        names = [DEFAULT_ENCODER]
    for name in names:
        encoder_or_exit(name)
    if len(set(names)) < len(names):
        fail(f"--encoder {encoders}: an encoder is named twice", 2)
    short = len({p.name for p in model_paths}) == len(model_paths)
    chosen = [(path.name if short else str(path), path) for path in model_paths]
    return chosen + [(f"default {name}", default_symbol_model(robot, name)) for name in names]


def load_for_robot(path: Path, robot: str):
    """The symbol model in ``path``; a bad file, or one learned from another robot's scans, exits 2."""
    from ..grounding.model_file import ModelFileError
    from ..symbols.model import load_symbol_model

    try:
        model = load_symbol_model(path)
    except ModelFileError as err:
        fail(str(err), 2)
    if model.scanner != robot_or_exit(robot).scanner:
        own = [name for name, r in symbol_robots().items() if r.scanner == model.scanner]
        fail(f"{path}: its symbols were learned from another robot's scans than the {robot}'s"
             + (f" (the {own[0]}'s: --robot {own[0]})" if own else ""), 2)
    return model


def translation_misses(entries: list[dict], pairs) -> list[dict]:
    """Every command some model reads as another sequence than its behaviour's reference, with every model's
    reading and reference (symbol ids are a model's own)."""
    out = []
    for k, (command, behaviour) in enumerate(pairs):
        readings = {e["label"]: e["readings"][k] for e in entries}
        expected = {e["label"]: e["references"].get(behaviour, []) for e in entries}
        right = {label: readings[label] == expected[label] for label in readings}
        if not all(right.values()):
            out.append({"command": command, "behaviour": behaviour, "readings": readings, "expected": expected,
                        "right": right})
    return out


def print_comparison(entries: list[dict], misses: list[dict]) -> None:
    """Translation and success of every model in one table, then the commands some model misses."""
    labels = [e["label"] for e in entries]
    table = Table("", *(f"{escape(e['label'])}\n{e['encoder']}" for e in entries), box=box.SIMPLE_HEAD,
                  title="symbol models side by side")
    percent = lambda v: "-" if v is None else f"{v:.1%}"  # noqa: E731
    table.add_row("translation", *(percent(e["translation_accuracy"]) for e in entries))
    for behaviour in entries[0]["translation_per_behaviour"]:
        table.add_row(f"  {behaviour}", *(percent(e["translation_per_behaviour"].get(behaviour)) for e in entries))
    table.add_row(f"map success ({entries[0]['runs']} runs)", *(percent(e["map_success_rate"]) for e in entries))
    if any("drake_success_rate" in e for e in entries):
        table.add_row("Drake success", *(f"{percent(e.get('drake_success_rate'))} ({e.get('drake_runs', 0)} runs)"
                                         for e in entries))
    console.print(table)
    if not misses:
        console.print("every model reads every command as its behaviour's reference sequence")
        return
    table = Table("command", "behaviour", *(escape(label) for label in labels), box=box.SIMPLE_HEAD,
                  title=f"commands some model mistranslates ({len(misses)})")
    for miss in misses:
        cells = ["ok" if miss["right"][label] else
                 f"{' '.join(miss['readings'][label]) or '(none)'} (not {' '.join(miss['expected'][label])})"
                 for label in labels]
        table.add_row(escape(miss["command"]), miss["behaviour"], *cells)
    console.print(table)


@with_sweep(help="Drake runs at once (processes, or Ray tasks).")
def eval_symbols(
    model_paths: Optional[List[Path]] = typer.Option(None, "--model", "-m", metavar="FILE",
                                                     help="A symbols model file (train symbols); repeat to compare."),
    encoders: Optional[str] = typer.Option(None, "--encoder", metavar="E1,E2",
                                           help="The robot's default symbol model with each translator encoder "
                                                "(gru, minilm, minilm-ft), trained once and cached. Without --model "
                                                "or --encoder: the default model (minilm-ft)."),
    commands: Path = typer.Option(..., "--commands", metavar="FILE", help="Lines command<TAB>behaviour."),
    worlds: str = typer.Option(UNSEEN_WORLDS, "--worlds", metavar="W1,W2,W3", help="Corridor scenarios to run in."),
    robot: str = robot_option("turtlebot", help="The robot the models were trained on (turtlebot, movo)."),
    drake: Optional[int] = typer.Option(None, "--drake", min=0, metavar="N",
                                        help="Run only the first N (world, command) pairs in the Drake station (default all; 0: map only)."),
    seed: int = seed_option(0),
    sweep: Sweep = Sweep(),
    json_path: Optional[Path] = json_option(),
) -> None:
    """Each command in each world from its start; success when the behaviour's ground truth holds at the end.

    Every run is planned on the map (symbol regions by the ray caster) and,
    for the first --drake pairs (all by default), executed by the real Drake
    station: the robot (the Turtlebot with its LIDAR and overhead camera, or
    the Movo localising itself by ICP on its LIDAR), the symbol planner and
    OMPL + ruckig navigation. Several models (--model repeated, --encoder
    E1,E2) are set side by side, with the commands any of them mistranslates.
    Exit 1 if a model has no run succeed; Ctrl-C writes the runs that finished
    to --json, marked interrupted (exit 1).
    """
    import torch

    torch.set_num_threads(1)
    robot_or_exit(robot)
    pairs = read_commands(commands)
    scenarios = corridor_scenarios(worlds, robot)
    models = [(label, path, load_for_robot(path, robot)) for label, path in chosen_models(model_paths or [], encoders, robot)]
    entries, interrupted = [], False
    for label, path, model in models:
        if len(models) > 1:
            console.rule(f"{escape(label)} ({model.translator.encoder} encoder)")
        try:
            result = evaluate_on_maps(model, pairs, scenarios, drake, seed, robot, sweep)
        except MapsInterrupted as stop:
            result, interrupted = stop.result, True
        entries.append({"label": label, "model": str(path), "encoder": model.translator.encoder,
                        "readings": [list(r) for r in model.translator.translate([c for c, _ in pairs])],
                        "references": {b: list(s) for b, s in model.references.items()}, **result})
        if interrupted:
            break
    misses = translation_misses(entries, pairs)
    if len(entries) > 1 or misses:
        print_comparison(entries, misses)
    payload = {"robot": robot, "commands": str(commands), "models": entries, "misses": misses,
               **sweep.envelope(interrupted)}
    if json_path is not None:
        write_json(json_path, payload, {"seed": seed})
        console.print(f"wrote {json_path}")
    if interrupted:
        console.print(f"[yellow]interrupted[/yellow] during {escape(entries[-1]['label'])}: "
                      f"{entries[-1].get('drake_runs', 0)} Drake runs finished")
    if interrupted or any(e["success_rate"] == 0 for e in entries):
        raise typer.Exit(1)


def register(apps: Apps) -> None:
    apps.evaluate.command("symbols", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan eval symbols --robot turtlebot --encoder gru,minilm-ft --commands "
        "datasets/corridor-commands/turtlebot.tsv --drake 0 --json out/symbols/eval.json[/cyan]\n\n"
        "  [cyan]groundplan eval symbols --model out/symbols/model150.pt --commands out/symbols/commands.tsv "
        "--worlds corridor-unseen-1,corridor-unseen-2,corridor-unseen-3[/cyan]"))(eval_symbols)
