"""``groundplan train parser``, ``eval parser``, ``bench parser``, ``parser lexicon``; ``ground`` with a parser.

The weakly supervised CCG semantic parser (Williams et al., ICRA 2018;
dissertation ch. 6), learned from commands with (start, end) state pairs:
the corpus shipped in ``groundplan.datasets`` (``cleanup-icra2018``) by
default. :func:`ground_with_parser` is what ``groundplan ground`` runs for a
parser model file: the k best parses, the goal in ``--state`` and, with
``--plan``, the plan.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Optional

import typer
from rich import box
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from ..console import console, fail
from ..datasets import ICRA2018_CORPUS
from ..provenance import write_json
from . import Apps
from .options import (Sweep, backend_errors, corpus_option, epochs_option, folds_option, json_option, model_option,
                      out_file_option, plot_option, print_interrupted, seed_option, with_sweep)

DEFAULT_MODEL = Path("out/parser/model.pt")
DEFAULT_CURVE_PLOT = Path("out/parser/curve.png")
CORPUS_HELP = "Commands with state pairs, JSON lines (default: the shipped cleanup-icra2018/train.jsonl)."
CORPUS = corpus_option(None, help=CORPUS_HELP, metavar="FILE")
EPOCHS = epochs_option(15, help="Perceptron epochs.")
parser_app = typer.Typer(help="Inspect a trained semantic parser.", no_args_is_help=True)


def _examples(corpus: Optional[Path]):
    from ..grounding.parser.corpus import CorpusError, load_corpus

    try:
        return load_corpus(corpus or ICRA2018_CORPUS)
    except CorpusError as err:
        fail(str(err), 2)


def _settings(epochs: int, seed: int):
    from ..grounding.parser.model import ParserSettings

    return ParserSettings(epochs=epochs, seed=seed)


def _load(model: Path):
    from ..grounding.model_file import ModelFileError, read_model_file
    from ..grounding.parser.model_file import parser_from_payload

    try:
        return parser_from_payload(read_model_file(model), model)
    except ModelFileError as err:
        fail(str(err), 2)


def _bar() -> Progress:
    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                    console=console, transient=True)


def register(apps: Apps) -> None:
    apps.train.command("parser", epilog=(
        "[bold]Examples[/bold]\n\n  [cyan]groundplan train parser --out out/parser/model.pt[/cyan]\n\n"
        "  [cyan]groundplan train parser --corpus my.jsonl --epochs 5 --out out/parser/small.pt[/cyan]"))(train_parser)
    apps.evaluate.command("parser", epilog=(
        "[bold]Examples[/bold]\n\n  [cyan]groundplan eval parser --folds 5 --pairs 3 --json out/parser/cv.json[/cyan]\n\n"
        "  [cyan]groundplan eval parser --model out/parser/model.pt --corpus held-out.jsonl[/cyan]\n\n"
        "  [cyan]groundplan eval parser --folds 5 --curve 0.25,0.5,0.75,1 --workers 2 --json out/parser/curve.json"
        "[/cyan]"))(eval_parser)
    apps.bench.command("parser", epilog=(
        "[bold]Examples[/bold]\n\n  [cyan]groundplan bench parser --json out/bench/parser.json[/cyan]\n\n"
        "  [cyan]groundplan bench parser --horizons 1,10 --cap 60 --workers 2[/cyan]"))(bench_parser)
    parser_app.command("lexicon", epilog=(
        "[bold]Examples[/bold]\n\n  [cyan]groundplan parser lexicon --model out/parser/model.pt[/cyan]"))(lexicon)
    apps.root.add_typer(parser_app, name="parser")


def train_parser(
    corpus: Optional[Path] = CORPUS,
    out: Path = out_file_option(DEFAULT_MODEL),
    epochs: int = EPOCHS,
    pairs: int = typer.Option(3, "--pairs", min=1, max=3, metavar="N", help="State pairs per command to learn from."),
    seed: int = seed_option(0, help="Seed of the order commands are visited in."),
) -> None:
    """Learn a CCG parser from commands and state pairs alone (GENLEX and the validation-driven perceptron)."""
    from ..grounding.parser.learning import train
    from ..grounding.parser.model_file import save_parser

    examples = [e.with_pairs(pairs) for e in _examples(corpus)]
    with _bar() as bar:
        task = bar.add_task("training", total=epochs * len(examples))
        model, log = train(examples, _settings(epochs, seed), progress=lambda done, total: bar.update(task, completed=done))
    for row in log.epochs:
        console.print(f"epoch {row['epoch']:2d}: {row['lexemes_added']} lexemes added, {row['updates']} updates, "
                      f"top parse valid on {row['top_parse_valid']}/{len(examples)}, lexicon {row['lexicon']}")
    path = save_parser(model, out, corpus=str(corpus or f"groundplan.datasets/{ICRA2018_CORPUS.parent.name}"))
    console.print(f"trained on {len(examples)} commands in {log.wall_s:.1f} s; {len(model.lexicon)} lexemes; "
                  f"saved {path}")


def _fold_table(folds: list[dict]) -> Table:
    table = Table(box=box.SIMPLE_HEAD, title="per fold", title_justify="left")
    for name in ("fold", "train", "test", "precision", "recall", "F1", "train time", "lexicon"):
        table.add_column(name, justify="right")
    for f in folds:
        table.add_row(str(f["fold"]), str(f["train"]), str(f["test"]), f"{f['precision']:.3f}", f"{f['recall']:.3f}",
                      f"{f['f1']:.3f}", f"{f['train_s']:.1f} s", str(f["lexicon"]))
    return table


@with_sweep(help="With --folds: folds trained at once (processes, or Ray tasks).")
def eval_parser(
    corpus: Optional[Path] = CORPUS,
    model: Optional[Path] = model_option(help="Score this parser model file on the corpus."),
    folds: Optional[int] = folds_option(None, help="Cross-validate instead: K folds grouped by set of state pairs."),
    pairs: int = typer.Option(3, "--pairs", min=1, max=3, metavar="N",
                              help="State pairs per command to train on (testing always uses all)."),
    epochs: int = epochs_option(15, help="Perceptron epochs (with --folds)."),
    seed: int = seed_option(0, help="Seed of the folds and of training."),
    sweep: Sweep = Sweep(),
    curve: Optional[str] = typer.Option(None, "--curve", metavar="SHARES", help=(
        "With --folds: a learning curve, the folds again with each fold's training pair sets cut to each of these "
        "comma-separated shares in (0, 1]; a table, a plot, a log fit and json key 'curve'.")),
    plot: Optional[Path] = plot_option(None, help=(
        "With --curve: where to save the plot of F1 and recall against training commands "
        f"(default {DEFAULT_CURVE_PLOT}).")),
    json_path: Optional[Path] = json_option(
        help="Write the scores here, with each command's outcome and top parse ('outcomes')."),
) -> None:
    """Precision, recall and F1 (a command is right when its top parse validates on all its pairs).

    Ctrl-C during --folds stops the folds in flight; those that finished are reported and written to --json,
    marked interrupted (exit 1). With --curve, the shares whose folds all finished are kept.
    """
    from ..grounding.parser.corpus import CorpusError
    from ..grounding.parser.evaluation import cross_validate, score

    shares = None if curve is None else _shares(curve)
    if plot is not None and curve is None:
        fail("--plot needs --curve SHARES (it saves the learning curve)", 2)
    if curve is not None and folds is None:
        fail("--curve needs --folds K: each point of the curve is a K-fold cross-validation", 2)
    if (model is None) == (folds is None):
        fail("give exactly one of --model FILE and --folds K", 2)
    examples = _examples(corpus)
    if shares is not None:
        _eval_curve(examples, shares, folds, _settings(epochs, seed), pairs, seed, sweep,
                    plot or DEFAULT_CURVE_PLOT, json_path, str(corpus or ICRA2018_CORPUS))
        return
    start = time.perf_counter()
    interrupted = False
    if model is not None:
        overall, fold_rows = score(_load(model), examples), []
    else:
        try:
            with backend_errors():
                result = cross_validate(examples, folds, _settings(epochs, seed), pairs, seed,
                                        progress=lambda msg: console.print(escape(msg)), **sweep.where)
        except CorpusError as err:
            fail(str(err), 2)
        overall, fold_rows, interrupted = result.overall, result.folds, result.interrupted
        console.print(_fold_table(fold_rows))
        if interrupted:
            print_interrupted(len(fold_rows), folds, "folds", " (the scores below are over those)")
    wall = time.perf_counter() - start
    s = overall.to_dict()
    reachable = _print_ceiling(examples)
    console.print(f"[bold]precision {s['precision']:.3f}  recall {s['recall']:.3f}  F1 {s['f1']:.3f}[/bold]  "
                  f"({s['correct']} of {s['total']} commands right, {s['parsed']} parsed; pairs = {pairs}); "
                  f"failures: {s['failures']}; median parse {1e3 * (s['parse_median_s'] or 0):.1f} ms; "
                  f"wall {wall:.1f} s")
    if json_path is not None:
        payload = {"precision": s["precision"], "recall": s["recall"], "f1": s["f1"], "folds": fold_rows,
                   "wall_s": wall, "failures": s["failures"], "ceiling": reachable, "pairs": pairs, "epochs": epochs,
                   "commands": s["total"], "parse_median_s": s["parse_median_s"],
                   "corpus": str(corpus or ICRA2018_CORPUS), "model": str(model) if model else None,
                   **sweep.envelope(interrupted), "outcomes": overall.outcomes}
        write_json(json_path, payload, seeds={"seed": seed})
        console.print(f"json: {json_path}")
    if interrupted:
        raise typer.Exit(1)


def _print_ceiling(examples) -> int:
    """Print and return how many commands some goal of the ontology validates on at all (the recall bound)."""
    from ..grounding.parser.ceiling import ceiling

    reachable = ceiling(examples)
    console.print(f"ceiling: {reachable} of {len(examples)} commands have a goal in the ontology's search space "
                  f"that validates on all their pairs (recall at most {reachable / len(examples):.3f})")
    return reachable


def _shares(text: str) -> list[float]:
    """The ``--curve`` shares, ascending and without repeats; exit 2 naming the first token that is not one."""
    values = set()
    for token in text.split(","):
        try:
            value = float(token)
        except ValueError:
            value = math.nan
        if not 0.0 < value <= 1.0:
            fail(f"--curve {text!r}: {token.strip()!r} is not a share in (0, 1] (give e.g. 0.25,0.5,0.75,1)", 2)
        values.add(value)
    return sorted(values)


def _curve_table(points) -> Table:
    table = Table(box=box.SIMPLE_HEAD, title="learning curve (the same folds; training pair sets cut to each share)",
                  title_justify="left")
    for name in ("share", "train commands", "precision", "recall", "F1", "no parse", "top invalid", "valid below"):
        table.add_column(name, justify="right")
    for p in points:
        failures = p.overall.failures
        table.add_row(f"{p.share:g}", f"{p.train_commands_mean:.1f}", f"{p.overall.precision:.3f}",
                      f"{p.overall.recall:.3f}", f"{p.overall.f1:.3f}", str(failures["no_parse"]),
                      str(failures["top_invalid"]), str(failures["valid_below_invalid"]))
    return table


def _eval_curve(examples, shares: list[float], folds: int, settings, pairs: int, seed: int, sweep: Sweep,
                plot: Path, json_path: Optional[Path], corpus: str) -> None:
    """``eval parser --curve``: cross-validation at each share, the table, the log fit, the plot and the json."""
    from ..grounding.parser.corpus import CorpusError
    from ..grounding.parser.learning_curve import PUBLISHED_COMMANDS, learning_curve, log_fit, plot_curve

    try:
        with backend_errors():
            result = learning_curve(examples, folds, shares, settings, pairs, seed,
                                    progress=lambda msg: console.print(escape(msg)), **sweep.where)
    except CorpusError as err:
        fail(str(err), 2)
    points = result.points
    console.print(_curve_table(points))
    if result.interrupted:
        print_interrupted(len(points), len(shares), "shares", " all their folds (the rows above)")
    fit = log_fit(points)
    if fit is None:
        console.print("no fit: it needs points at two or more training sizes")
    else:
        console.print(f"least-squares fit over these {fit.points} points: F1 = {fit.slope:.4f} ln(commands) "
                      f"{fit.intercept:+.4f}; extrapolating this fit to {PUBLISHED_COMMANDS:,} training commands "
                      f"gives F1 {fit.at(PUBLISHED_COMMANDS):.3f} (an extrapolation of the fit, not a measurement)")
    reachable = _print_ceiling(examples)
    console.print(f"wall {result.wall_s:.1f} s")
    if points:
        console.print(f"plot: {plot_curve(points, fit, plot)}")
    if json_path is not None:
        payload = {"curve": [p.to_dict() for p in points], "curve_fit": fit.to_dict() if fit else None,
                   "shares": shares, "k": folds, "wall_s": result.wall_s, "ceiling": reachable, "pairs": pairs,
                   "epochs": settings.epochs, "commands": len(examples), "corpus": corpus,
                   "plot": str(plot) if points else None, **sweep.envelope(result.interrupted)}
        write_json(json_path, payload, seeds={"seed": seed})
        console.print(f"json: {json_path}")
    if result.interrupted:
        raise typer.Exit(1)


@with_sweep(help="Learner runs at once (processes, or Ray tasks); each run's time is its own, but runs at once "
                 "share the machine's cores.")
def bench_parser(
    corpus: Optional[Path] = CORPUS,
    train_size: int = typer.Option(50, "--train", min=1, metavar="N", help="Training commands."),
    test_size: int = typer.Option(20, "--test", min=1, metavar="N", help="Test commands."),
    horizons: str = typer.Option("1,10,20", "--horizons", metavar="H,H,..", help="Planning horizons of the baseline."),
    cap: float = typer.Option(180.0, "--cap", min=1.0, metavar="S", help="Wall-time cap per learner run, seconds."),
    epochs: int = EPOCHS,
    seed: int = seed_option(0, help="Seed of the split and of training."),
    sweep: Sweep = Sweep(),
    json_path: Optional[Path] = json_option(help="Write the rows here."),
) -> None:
    """Validation on the forms vs planning-based validation (horizons 1, 10, 20) on one 50/20 split.

    The forms learner and each horizon are independent runs, --workers at a time (--backend, --address; the
    same rows in the same order, wall times aside). Ctrl-C writes the runs that finished to --json, marked
    interrupted (exit 1).
    """
    from ..grounding.parser.bench import FORMS, run_bench

    try:
        hs = tuple(int(h) for h in horizons.split(","))
    except ValueError:
        fail(f"--horizons {horizons!r}: give whole numbers separated by commas (1,10,20)", 2)
    if any(h < 1 for h in hs):
        fail(f"--horizons {horizons!r}: a horizon is at least 1", 2)
    examples = _examples(corpus)
    if train_size + test_size > len(examples):
        fail(f"--train {train_size} + --test {test_size} exceed the corpus's {len(examples)} commands", 2)
    with backend_errors():
        result = run_bench(examples, train_size, test_size, hs, cap, _settings(epochs, seed), seed,
                           progress=lambda msg: console.print(escape(msg)), **sweep.where)
    rows = result.rows
    forms = next((r for r in rows if r.learner == FORMS), None)
    table = Table(box=box.SIMPLE_HEAD, title=f"learning from {train_size} commands, F1 on {test_size} "
                  f"(cap {cap:.0f} s per run; ≥: cut by the cap)", title_justify="left")
    for name in ("validation", "time to learn", "vs forms", "precision", "recall", "F1"):
        table.add_column(name, justify="left" if name == "validation" else "right")
    for r in rows:
        mark = "≥ " if r.capped else ""
        name = "on the forms" if r.horizon is None else f"planning, h = {r.horizon}"
        ratio = "-" if forms is None else f"{mark}{r.learn_s / forms.learn_s:.1f}x"
        table.add_row(name, f"{mark}{r.learn_s:.1f} s", ratio, f"{r.precision:.3f}", f"{r.recall:.3f}", f"{r.f1:.3f}")
    console.print(table)
    if result.interrupted:
        print_interrupted(len(rows), 1 + len(hs), "runs", " (the rows above)")
    if json_path is not None:
        write_json(json_path, {"rows": [r.to_dict() for r in rows], "train": train_size, "test": test_size,
                               "cap_s": cap, "epochs": epochs, **sweep.envelope(result.interrupted)},
                   seeds={"seed": seed})
        console.print(f"json: {json_path}")
    if result.interrupted:
        raise typer.Exit(1)


def lexicon(model: Path = model_option(..., help="A parser model file.")) -> None:
    """Every learned lexeme with its weight, and the templates' and other features' weights."""
    parser = _load(model)
    table = Table(box=box.SIMPLE_HEAD, title=f"{len(parser.lexicon)} lexemes", title_justify="left")
    for name, justify in (("words", "left"), ("constants", "left"), ("weight", "right")):
        table.add_column(name, justify=justify)
    for lx in parser.lexicon.lexemes():
        w = parser.weights.get(f"lexeme|{' '.join(lx.words)}|{','.join(lx.constants)}", 0.0)
        table.add_row(escape(" ".join(lx.words)), ", ".join(lx.constants) or "—", f"{w:+.2f}")
    console.print(table)
    other = Table(box=box.SIMPLE_HEAD, title="templates, skipping and co-occurrence features", title_justify="left")
    other.add_column("feature")
    other.add_column("weight", justify="right")
    for name in sorted(f for f in parser.weights if not f.startswith(("lexeme|", "lex|", "skip|"))):
        other.add_row(escape(name), f"{parser.weights[name]:+.2f}")
    console.print(other)


def ground_with_parser(grounder, text: str, state: Optional[Path], plan: bool, show) -> None:
    """``groundplan ground`` for a parser: k best parses (printed by ``show``, the verb's grounding printer), the
    goal resolved in ``--state``, and the A* plan."""
    from ..grounding.parser.corpus import CorpusError, state_line
    from ..grounding.parser.grounder import NoParseError
    from ..planning.domains.cleanup_json import layout_from_state
    from ..planning.logical_planning import LogicalGoalError, amdp_propositions, plan_on_grid, resolved_goal

    world = None
    if state is not None:
        try:
            lines = [ln for ln in state.read_text(encoding="utf-8").splitlines() if ln.strip()]
        except OSError as err:
            fail(f"--state {state}: {err.strerror}", 2)
        except UnicodeDecodeError as err:
            fail(f"--state {state}: not UTF-8 text (byte {err.start})", 2)
        if len(lines) != 1:
            fail(f"--state {state}: one state on one line expected, found {len(lines)} lines", 2)
        try:
            world = state_line(json.loads(lines[0]), f"{state} line 1")
        except json.JSONDecodeError as err:
            fail(f"{state} line 1: not JSON ({err.msg} at column {err.colno})", 2)
        except CorpusError as err:
            fail(str(err), 2)
    elif plan:
        fail("--plan with a parser needs --state STATE.json (the world to plan in)", 2)
    try:
        grounding = grounder.ground(text, world)
    except NoParseError as err:
        console.print(f"[bold red]no parse[/bold red] of {escape(repr(text))}")
        for words, category, form in err.partial:
            console.print(f"  partial: {escape(repr(words))}  {escape(category)} : {escape(form)}")
        raise typer.Exit(1)
    show(grounding)
    if plan:
        try:
            goal = resolved_goal(grounding.spec.form, world)
            result = plan_on_grid(layout_from_state(world), world, grounding.spec.form)
        except (LogicalGoalError, ValueError) as err:
            fail(f"nothing to plan: {err}", 1)
        props = amdp_propositions(goal, world)
        if props is not None:
            console.print("AMDP goal: " + " & ".join(f"{p.function.name} {' '.join(p.arguments)}" for p in props))
        console.print(f"[bold]plan[/bold] (A* on the grid, {result.backups} expansions): "
                      + (" ".join(result.actions) or "(already holds)"))
        verdict = "[green]goal reached[/green]" if result.success else f"[red]failed[/red]: {escape(result.reason)}"
        console.print(f"{verdict} in {len(result.actions)} steps")
        if not result.success:
            raise typer.Exit(1)
