"""``groundplan record-demos`` and ``train symbols`` (dissertation ch. 7: symbols from demonstrations).

The robot learns symbols (where its skills end) from demonstrations of
LIDAR scans and twist commands paired with instructions, learns to
translate an instruction into a sequence of them, and follows new
instructions in corridor maps it has never seen (:mod:`groundplan.symbols`).
``groundplan ground --model MODEL "..."`` prints an instruction's symbols;
``groundplan demo --scenario corridor-unseen-1 --grounder symbols --model MODEL --command "..."``
runs one in Meshcat; ``groundplan eval symbols`` lives in :mod:`.symbols_eval`, ``bench symbols`` in
:mod:`.symbols_bench`.
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from pathlib import Path
from typing import Optional

import numpy as np
import typer
from rich import box
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from ..console import console, fail
from ..provenance import write_json
from . import Apps
from .options import (epochs_option, glove_option, json_option, out_dir_option, out_file_option, output_file_option,
                      robot_option, seed_option)

TRAINING_WORLDS = ",".join(f"corridor-train-{i}" for i in range(1, 6))
UNSEEN_WORLDS = ",".join(f"corridor-unseen-{i}" for i in range(1, 4))


@contextmanager
def progress_bar(title: str, total: int):
    """A rich progress bar; yields the function that advances it by one."""
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=console) as progress:
        task = progress.add_task(title, total=total)
        yield lambda: progress.advance(task)


def corridor_scenarios(names: str, robot: Optional[str] = None):
    """The corridor scenarios named (comma-separated), with ``robot`` swapped in; a bad name or a non-corridor
    world exits 2."""
    from ..robots import load_scenario
    from ..worlds.schema import ScenarioError

    out = []
    for name in [n.strip() for n in names.split(",") if n.strip()]:
        try:
            scenario = load_scenario(name, robot=robot)
        except ScenarioError as err:
            fail(str(err), 2)
        if scenario.world_data.kind != "corridor" or not scenario.behaviours:
            fail(f"--worlds: {name} is not a corridor scenario with behaviours (its world has no corridors)", 2)
        out.append(scenario)
    if not out:
        fail("--worlds: name at least one corridor scenario", 2)
    return out


def start_of(scenario) -> tuple[float, float, float]:
    return (scenario.start.x, scenario.start.y, math.radians(scenario.start.yaw_deg))


def record_set(scenarios, per_behaviour: int, out: Path, seed: int, count: Optional[int] = None,
               part: str = "train", progress=None, robot: str = "turtlebot") -> int:
    """Record ``robot``'s demonstrations round-robin over its behaviours and the worlds into ``out``; returns
    how many."""
    from ..symbols.demos import save_demo
    from ..symbols.language import InstructionGenerator
    from ..symbols.recorder import Route, record_demo
    profile = robot_or_exit(robot)
    behaviours = profile.behaviours
    rng = np.random.default_rng(seed)
    generator = InstructionGenerator(seed=seed)
    total = count if count is not None else per_behaviour * len(behaviours)
    for k in range(total):
        behaviour = behaviours[k % len(behaviours)]
        scenario = scenarios[(k // len(behaviours)) % len(scenarios)]
        if behaviour not in scenario.behaviours:
            fail(f"{scenario.source}: behaviours: the {robot}'s {behaviour!r} is not written down", 2)
        goal = scenario.behaviours[behaviour]
        demo = record_demo(scenario.world_data.corridor_map, Route(start_of(scenario), goal.straight_m, goal.turn_deg),
                           behaviour, generator.draw(behaviour, part, rng), f"demo_{k:04d}", rng,
                           profile.scanner, profile.expert)
        save_demo(demo, out)
        if progress is not None:
            progress()
    return total


def default_symbol_model(robot: str, encoder: Optional[str] = None) -> Path:
    """``robot``'s default symbol model file (its translator on ``encoder``, by default the default models'),
    recorded and trained once (a progress line) and cached."""
    from ..symbols.default_model import DEFAULT_ENCODER, default_model_path, ensure_default_symbol_model

    profile = robot_or_exit(robot)
    encoder = encoder or DEFAULT_ENCODER
    if not default_model_path(robot, encoder).exists():
        took = "under a minute" if encoder != "minilm-ft" else "under two minutes"
        console.print(f"training the {robot}'s default symbol model ({encoder} encoder) once "
                      f"({profile.default_demonstrations} recorded demonstrations; {took}) ...")
    scenarios = corridor_scenarios(TRAINING_WORLDS, robot)
    with console.status("training") as status:
        return ensure_default_symbol_model(
            profile, lambda folder, count: record_set(scenarios, 0, folder, 0, count=count, robot=robot),
            status.update, encoder=encoder)


def load_demos_or_exit(folder: Path, profile=None):
    """The demonstrations in ``folder``; with a robot ``profile``, also refused (exit 2) unless they are its
    scanner's width and rate and its demonstrator's twist rate (another robot's demonstrations train nonsense)."""
    from ..symbols.demos import RATE_TOLERANCE, DemoError, load_demos

    try:
        demos = load_demos(folder)
    except DemoError as err:
        fail(str(err), 2)
    if profile is not None:
        width = demos[0].observations.shape[1]
        scan_hz = float(np.median([d.observation_rate_hz for d in demos]))
        twist_hz = float(np.median([d.action_rate_hz for d in demos]))

        def fits(robot) -> bool:
            scanner, twist = robot.scanner, robot.expert.control_hz
            return (width == scanner.rays and abs(scan_hz - scanner.rate_hz) <= RATE_TOLERANCE * scanner.rate_hz
                    and abs(twist_hz - twist) <= RATE_TOLERANCE * twist)

        if not fits(profile):
            other = [r.name for r in symbol_robots().values() if fits(r)]
            fail(f"{folder}: scans {width} wide at {scan_hz:.1f} Hz and twists at {twist_hz:.1f} Hz, but the {profile.name}'s "
                 f"scanner gives {profile.scanner.rays} at {profile.scanner.rate_hz:.1f} Hz and its twists come at "
                 f"{profile.expert.control_hz:.1f} Hz" + (f" (these fit --robot {other[0]})" if other else ""), 2)
    return demos


def record_demos(
    robot: str = robot_option("turtlebot", help="The demonstrating robot (turtlebot, movo)."),
    worlds: str = typer.Option(TRAINING_WORLDS, "--worlds", metavar="W1,W2", help="Corridor scenarios to record in."),
    per_behaviour: int = typer.Option(6, "--per-behaviour", min=1, metavar="N", help="Demonstrations per behaviour."),
    size: Optional[int] = typer.Option(None, "--size", min=1, metavar="N",
                                       help="Total demonstrations instead (round-robin over behaviours: 26 is the "
                                            "published set)."),
    out: Optional[Path] = out_dir_option(None, help="Folder to write the demonstrations to."),
    check: Optional[Path] = typer.Option(None, "--check", metavar="DIR",
                                         help="Only validate a folder of demonstrations (yours or recorded) and summarise it."),
    commands_out: Optional[Path] = output_file_option(None, "--commands-out", metavar="FILE",
                                                help="Also write test-phrasing commands (command<TAB>behaviour) for eval symbols."),
    commands_per_behaviour: int = typer.Option(6, "--commands-per-behaviour", min=1, metavar="N"),
    seed: int = seed_option(0),
) -> None:
    """Record demonstrations: a scripted, noisy expert drives the robot's five behaviours while LIDAR and twist are logged.

    Writes NAME.npz (observations, t_observations, actions, t_actions), NAME.txt
    (the instruction) and NAME.label.json (behaviour and phase ends, for scoring
    only). The expert is a kinematic base with the robot's limits and rates
    (turtlebot: a unicycle, twist 20 Hz, LIDAR 30 Hz; movo: holonomic, twist
    45 Hz with (v_x, omega) logged, front LIDAR 15 Hz; its behaviours
    intersection_left intersection_right inplace_left inplace_right
    intersection, 15 each over the 5 training worlds' starts for the published
    75), scanned by the same numpy LIDAR model and wall segments the Drake
    world is built from. With --check, validate a folder instead (exit 2 naming the bad file).
    """
    if check is not None:
        demos = load_demos_or_exit(check)
        behaviours = sorted({d.label.behaviour for d in demos if d.label is not None})
        console.print(f"{check}: {len(demos)} demonstrations, observations {demos[0].observations.shape[1]} wide at "
                      f"{np.median([d.observation_rate_hz for d in demos]):.1f} Hz, actions "
                      f"{demos[0].actions.shape[1]} wide at {np.median([d.action_rate_hz for d in demos]):.1f} Hz; "
                      f"labelled behaviours: {', '.join(behaviours) or 'none'}")
        return
    profile = robot_or_exit(robot)
    if out is None:
        fail("--out DIR is required (or --check DIR to validate a folder)", 2)
    if out.exists() and any(out.glob("*.npz")):
        fail(f"--out {out} already holds demonstrations; choose an empty folder", 2)
    scenarios = corridor_scenarios(worlds, robot)
    total = size if size is not None else per_behaviour * len(profile.behaviours)
    with progress_bar(f"recording the {robot}'s demonstrations", total) as advance:
        record_set(scenarios, per_behaviour, out, seed, size, progress=advance, robot=robot)
    console.print(f"wrote {total} demonstrations to {out} ({', '.join(s.name for s in scenarios)})")
    if commands_out is not None:
        write_commands(commands_out, commands_per_behaviour, seed, profile.behaviours)
        console.print(f"wrote test-phrasing commands to {commands_out}")


ENCODER_OPTION = typer.Option("gru", "--encoder", metavar="KIND",
                              help="The translator's encoder: gru (published: learned word embeddings), minilm (the "
                                   "GRU on frozen all-MiniLM-L6-v2 word vectors) or minilm-ft (MiniLM over word "
                                   "pieces, fine-tuned with the translator).")


def encoder_or_exit(name: str) -> str:
    """``name`` if it is one of the symbol translator's encoders; otherwise exit 2 naming them."""
    from ..symbols.translator import ENCODERS

    if name not in ENCODERS:
        fail(f"--encoder: no translator encoder {name!r} (known: {', '.join(ENCODERS)})", 2)
    return name


def symbol_robots() -> dict:
    """The symbol pipeline's description (:mod:`groundplan.symbols.robots`) of every robot that learns symbols,
    read from its robot module's profile."""
    from ..robots import ROBOTS, robot_module
    from ..symbols.robots import demo_robot

    modules = {name: robot_module(name) for name in ROBOTS}
    return {name: demo_robot(name, m.symbol_profile) for name, m in modules.items() if m.symbol_profile is not None}


def robot_or_exit(name: str):
    """The symbol pipeline's description of robot ``name``; unknown, or a robot that learns no symbols: exit 2."""
    robots = symbol_robots()
    if name not in robots:
        fail(f"--robot: no symbol-learning robot {name!r} (known: {', '.join(robots)})", 2)
    return robots[name]


def write_commands(path: Path, per_behaviour: int, seed: int, behaviours: Optional[tuple] = None) -> Path:
    """``command<TAB>behaviour`` lines of test phrasings (never used for training demonstrations), for
    ``behaviours`` (default: the Turtlebot's five)."""
    from ..planning.domains.corridor import BEHAVIOURS
    from ..symbols.language import InstructionGenerator

    rng = np.random.default_rng(seed + 1)
    generator = InstructionGenerator(seed=seed)
    lines = [f"{c}\t{b}" for b in behaviours or BEHAVIOURS
             for c in generator.draw_distinct(b, "test", per_behaviour, rng)]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def read_commands(path: Path) -> list[tuple[str, str]]:
    """``command<TAB>behaviour`` lines; a bad line exits 2 naming the file and line."""
    from ..planning.domains.corridor import ALL_BEHAVIOURS

    if not path.is_file():
        fail(f"--commands {path}: no such file", 2)
    out = []
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        fail(f"--commands {path}: not UTF-8 text (byte {err.start})", 2)
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        parts = line.split("\t")
        if len(parts) != 2 or not parts[0].strip():
            fail(f"{path}:{number}: expected 'command<TAB>behaviour', got {line!r}", 2)
        if parts[1].strip() not in ALL_BEHAVIOURS:
            fail(f"{path}:{number}: behaviour {parts[1].strip()!r} is none of {', '.join(ALL_BEHAVIOURS)}", 2)
        out.append((parts[0].strip(), parts[1].strip()))
    if not out:
        fail(f"{path}: no commands", 2)
    return out


def train_symbols(
    demos: Path = typer.Option(..., "--demos", metavar="DIR", help="Folder of demonstrations (record-demos)."),
    out: Path = out_file_option(...),
    robot: str = robot_option("turtlebot", help="Whose demonstrations (turtlebot, movo): its scanner, features and "
                                                "defaults."),
    kernel: str = typer.Option("rbf", "--kernel", metavar="KIND", help="One-class SVM kernel: rbf, or sigmoid (published)."),
    eps: Optional[float] = typer.Option(None, "--eps", min=0.0, metavar="E",
                                        help="DBSCAN eps on the end scans' features (turtlebot: 4, metres, 270-D; movo: 200, cm, forward 90 degrees; published 88)."),
    min_skill_s: Optional[float] = typer.Option(None, "--min-skill-s", min=0.0, metavar="S",
                                                help="Minimum skill length (turtlebot 1.0, movo 0.5)."),
    encoder: str = ENCODER_OPTION,
    epochs: Optional[int] = epochs_option(None, help="Translator training epochs (gru, minilm: 40; minilm-ft: 20)."),
    glove: Optional[Path] = glove_option(help="Frozen GloVe vectors for the translator (the gru encoder)."),
    seed: int = seed_option(0),
    json_path: Optional[Path] = json_option(help="Write the report as JSON."),
) -> None:
    """Learn skills, symbols and the translator from demonstrations (unsupervised; labels only score)."""
    import torch

    from ..grounding.embeddings import EmbeddingError
    from ..symbols.model import save_symbol_model
    from ..symbols.pipeline import NoSymbolsLearned, train_symbol_model

    if kernel not in ("rbf", "sigmoid"):
        fail(f"--kernel must be rbf or sigmoid, not {kernel!r}", 2)
    profile = robot_or_exit(robot)
    encoder = encoder_or_exit(encoder)
    if glove is not None and encoder != "gru":
        fail(f"--glove gives the gru encoder its word vectors; it cannot go with --encoder {encoder}", 2)
    torch.set_num_threads(1)
    loaded = load_demos_or_exit(demos, profile)
    longest = max(float(d.t_actions[-1] - d.t_actions[0]) for d in loaded)
    if min_skill_s is not None and min_skill_s >= longest:
        fail(f"--min-skill-s {min_skill_s:g}: no skill can be that long (the longest demonstration is {longest:.1f} s)", 2)
    embeddings = None
    if glove is not None:
        from ..grounding.seq2seq.pretrained import glove_embeddings

        if not glove.is_file():
            fail(f"--glove {glove}: no such file", 2)
        embeddings = glove_embeddings(glove, seed)  # read when the translator's vocabulary is known
    config = profile.pipeline_config(seed, kernel=kernel, eps=eps, min_skill_s=min_skill_s, epochs=epochs,
                                     encoder=encoder)
    with console.status("training") as status:
        try:
            model, report = train_symbol_model(loaded, config, profile.scanner, embeddings=embeddings,
                                               on_stage=status.update)
        except EmbeddingError as err:
            fail(f"--glove: {err}", 2)
        except NoSymbolsLearned as err:
            fail(f"{demos}: {err}", 1)
    save_symbol_model(model, out, str(demos))
    summary = describe_training(loaded, model, report)
    console.print(f"saved {out}")
    if json_path is not None:
        write_json(json_path, summary, {"seed": seed})


def describe_training(demos, model, report, published_symbols: Optional[int] = 4) -> dict:
    """Print the skills, symbols, merge log and scores of a training run; returns them as a dict."""
    from ..symbols.pipeline import report_f1

    table = Table("skill", "segments", "mean v (m/s)", "mean omega (rad/s)", "mean length (s)", box=box.SIMPLE_HEAD,
                  title="skills (sticky HDP-AR-HMM)")
    for s in model.skills:
        table.add_row(str(s.id), str(s.count), f"{s.mean_action[0]:.3f}", f"{s.mean_action[1]:+.3f}", f"{s.mean_duration_s:.1f}")
    console.print(table)
    table = Table("symbol", "skill", "end scans", "support vectors", "own inliers", box=box.SIMPLE_HEAD,
                  title="symbols (DBSCAN + one-class SVM)")
    for s in model.symbols:
        table.add_row(s.id, str(s.skill), str(len(s.members)), str(len(s.support_vectors)), f"{s.fires(s.members).mean():.0%}")
    console.print(table)
    for record in report.merges:
        console.print(f"  merge rule: {record.first} / {record.second}: {record.first_in_second:.0%} and "
                      f"{record.second_in_first:.0%} inliers -> {'merged' if record.merged else 'kept apart'}")
    f1, ari = report_f1(demos, report), report.adjusted_rand()
    console.print(f"segmentation boundary F1 (within 3 steps) {f1:.3f}; symbols {report.symbol_count} "
                  f"(published: {published_symbols}); ARI against the true end places {ari:.3f}; translator "
                  f"encoder {model.translator.encoder}; "
                  + ", ".join(f"{k} {v:.1f} s" for k, v in report.seconds.items()))
    for behaviour, sequence in sorted(model.references.items()):
        console.print(f"  {behaviour}: {' -> '.join(sequence)}")
    return {"demonstrations": len(demos), "segmentation_f1": f1, "adjusted_rand_index": ari,
            "symbol_count": report.symbol_count, "skills": len(model.skills), "seconds": report.seconds,
            "references": {b: list(s) for b, s in model.references.items()},
            "merges": [vars(m) for m in report.merges], "eps": model.config.eps, "kernel": model.config.kernel,
            "encoder": model.translator.encoder}


def register(apps: Apps) -> None:
    apps.root.command("record-demos", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan record-demos --robot turtlebot --per-behaviour 30 --out out/symbols/demos150[/cyan]\n\n"
        "  [cyan]groundplan record-demos --robot movo --per-behaviour 15 --out out/symbols/movo75[/cyan]\n\n"
        "  [cyan]groundplan record-demos --check my_demos/[/cyan]"))(record_demos)
    apps.train.command("symbols", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan train symbols --demos out/symbols/demos150 --out out/symbols/model150.pt[/cyan]\n\n"
        "  [cyan]groundplan train symbols --robot movo --demos out/symbols/movo75 --out out/symbols/movo75.pt[/cyan]"))(train_symbols)
