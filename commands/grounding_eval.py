"""``groundplan eval grounding``: the cross-validated tables of Arumugam et al. (RSS 2017), what is left.

Level selection and reward grounding accuracy per model under k-fold cross
validation, beside the ceiling no model of the command text can pass and
the errors by kind (:mod:`groundplan.grounding.error_analysis`); the
train-on-one-level table; and ``--tune``, which chooses ``minilm-ft``'s
learning rate and epochs on a validation split of one training fold
(:mod:`groundplan.grounding.finetune_selection`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import List, Optional

import typer
from rich import box
from rich.markup import escape
from rich.table import Table

from ..console import console, fail as _fail, format_seconds as _fmt_seconds
from ..provenance import write_json
from . import Apps
from .grounding import CORPUS_HELP, _corpus
from .options import (Sweep, backend_errors, corpus_option, epochs_option, folds_option, json_option,
                      output_file_option, print_interrupted, runs_option, seed_option, set_torch_threads, with_sweep)


def register(apps: Apps) -> None:
    apps.evaluate.command("grounding", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan eval grounding --folds 10 --runs 3 --json out/grounding/eval.json[/cyan]\n\n"
        "  [cyan]groundplan eval grounding --arch single-rnn --runs 1 --tables models[/cyan]\n\n"
        "  [cyan]groundplan eval grounding --backend ray --address 10.0.0.5:6379 --workers 30[/cyan]"))(eval_grounding)


@with_sweep(2, help="Folds trained at once (processes, or Ray tasks).")
def eval_grounding(
    corpus: Optional[Path] = corpus_option(None, help=CORPUS_HELP),
    folds: int = folds_option(10),
    runs: int = runs_option(3, help="Runs with different fold assignments."),
    arch: Optional[List[str]] = typer.Option(None, "--arch", metavar="NAME",
                                             help="Architecture to evaluate; repeat for several (default: the four "
                                                  "published ones and single-rnn+minilm when its package is installed; "
                                                  "minilm-ft, fine-tuned end to end, only when named). NAME*N: N seeds "
                                                  "of NAME, probabilities averaged (quote it in the shell); its "
                                                  "first member gives NAME's row at no cost."),
    tables: str = typer.Option("both", "--tables", "-t", metavar="WHICH",
                               help="models (table 1), levels (train on one level: IBM2 and Single-RNN, "
                                    "one run of folds), or both."),
    epochs: Optional[int] = epochs_option(None, help="Training epochs (default 20)."),
    seed: int = seed_option(0, help="Run r uses folds from SEED + r."),
    sweep: Sweep = Sweep(),
    json_path: Optional[Path] = json_option(
        help="Write the tables here, with every wrong prediction (file:line, text, gold, predicted)."),
    confusion: Path = output_file_option(Path("out/grounding/confusion.json"), "--confusion", metavar="PATH",
                                   help="Per-class confusion counts of every model."),
    tune: Optional[str] = typer.Option(None, "--tune", metavar="RATES",
                                       help="Instead of cross validation, choose minilm-ft's learning rate (these, "
                                            "comma-separated) and epochs on a validation split of one training fold."),
    tune_epochs: int = typer.Option(4, "--tune-epochs", min=1, metavar="N", help="With --tune: most epochs tried."),
    tune_frozen: Optional[int] = typer.Option(None, "--tune-frozen", min=0, max=6, metavar="N",
                                              help="With --tune: keep the embeddings and lowest N transformer "
                                                   "layers frozen (their states computed once; default: "
                                                   "minilm-ft's setting)."),
    tune_bf16: Optional[bool] = typer.Option(None, "--tune-bf16/--tune-fp32",
                                             help="With --tune: train in bfloat16 mixed precision where the CPU has "
                                                  "it natively, or in float32 (default: minilm-ft's setting)."),
) -> None:
    """Cross-validated level selection and reward grounding accuracy (the tables of Arumugam et al. 2017).

    Ctrl-C stops the folds in flight and writes the folds that finished to --json, marked interrupted (exit 1).
    """
    import time

    from ..grounding.embeddings import SentenceEncoder
    from ..grounding.error_analysis import ceiling, error_table, ltl_reading_accuracy
    from ..grounding.evaluation import EvaluationInterrupted, cross_level, cross_validate, label_text, trained_models
    from ..grounding.training import MODEL_NAMES, check_model_name

    if tables not in ("both", "models", "levels"):
        raise typer.BadParameter(f"{tables!r}: choose models, levels or both", param_hint="'--tables'")
    names = list(arch) if arch else [*MODEL_NAMES, *(["single-rnn+minilm"] if SentenceEncoder.available() else [])]
    for name in names:
        try:
            check_model_name(name)
        except ValueError as err:
            raise typer.BadParameter(str(err), param_hint="'--arch'") from None
    path, examples, labels = _corpus(corpus)
    if folds > len(examples):
        _fail(f"--folds {folds}: the corpus {path} has only {len(examples)} commands", code=2)
    if tune is not None:
        _tune(tune, tune_epochs, examples, labels, folds, seed, json_path, tune_frozen, tune_bf16)
        return
    bound = ceiling(examples)
    console.print(f"{len(examples)} commands from {path}, {len(labels)} labels; {folds}-fold CV x {runs} runs, "
                  f"{sweep.workers} workers")
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    scores, cv_wall, level_table, stopped = {}, None, None, None
    if tables != "levels":
        t0 = time.perf_counter()
        try:
            with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                          console=console) as progress, backend_errors():
                task = progress.add_task("folds", total=folds * runs * len(trained_models(names)))
                scores = cross_validate(examples, labels, names, folds, runs, seed, epochs,
                                        on_done=lambda job: progress.advance(task), **sweep.where)
        except EvaluationInterrupted as stop:
            scores, stopped = stop.partial, stop
        cv_wall = time.perf_counter() - t0
        _print_scores(scores, folds, runs, cv_wall, bound)
        _print_errors(scores)
    level_names = [n for n in ("ibm2", "single-rnn") if n in names]
    if tables != "models" and level_names and stopped is None:
        try:
            with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                          console=console) as progress, backend_errors():
                task = progress.add_task("per-level", total=len(labels.levels) * (folds + 1) * len(level_names))
                level_table = cross_level(examples, labels, level_names, folds, seed, epochs,
                                          on_done=lambda job: progress.advance(task), **sweep.where)
        except EvaluationInterrupted as stop:
            level_table, stopped = stop.partial, stop
        _print_levels(level_table, labels.levels, folds)
    if scores:
        confusion.parent.mkdir(parents=True, exist_ok=True)
        counts = {n: [{"gold": label_text(*g), "predicted": label_text(*p), "count": c}
                      for (g, p), c in sorted(s.confusion.items())]
                  for n, s in scores.items()}
        confusion.write_text(json.dumps(counts, indent=1))
        console.print(f"confusion: {confusion}")
    if stopped is not None:
        print_interrupted(stopped.finished, stopped.jobs, "folds", " (the tables above are over those)")
    if json_path is not None:
        data = {"corpus": str(path), "folds": folds, "runs": runs, "seed": seed, **sweep.envelope(stopped is not None),
                "cv_wall_s": cv_wall, "ceiling": bound.to_dict(),
                "models": {n: {**s.to_dict(), "errors": [r.to_dict() for r in error_table(s.confusion)],
                               "ltl_reading": dict(zip(("right", "commands"), ltl_reading_accuracy(s.confusion))),
                               "mistakes": [{"run": run, "where": e.where, "text": e.text,
                                             "gold": label_text(e.level, e.lifted), "predicted": label_text(*p)}
                                            for run, e, p in s.mistakes]}
                           for n, s in scores.items()}}
        if stopped is not None:
            data.update(folds_finished=stopped.finished, folds_total=stopped.jobs)
        if level_table is not None:
            data["train_on_one_level"] = {n: {f"L{i}->L{j}": c.to_dict() for (i, j), c in cells.items()}
                                          for n, cells in level_table.items()}
        write_json(json_path, data, seeds={"seed": seed}, indent=1)
        console.print(f"json: {json_path}")
    if stopped is not None:
        raise typer.Exit(1)


# Trained on the same split as minilm-ft's selection: the frozen-encoder row and the published best.
TUNE_BASELINES = ("single-rnn+minilm", "single-rnn")


def _tune(rates_text: str, max_epochs: int, examples, labels, folds: int, seed: int, json_path,
          frozen: Optional[int] = None, bf16: Optional[bool] = None) -> None:
    """``eval grounding --tune``: minilm-ft's learning rate and epochs from one training fold's validation split."""
    from dataclasses import replace

    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ..grounding.finetune_selection import held_out_scores, select_settings, selection_split
    from ..grounding.finetuned import FineTuneSettings
    from ..grounding.training import display_name

    try:
        rates = [float(r) for r in rates_text.split(",") if r.strip()]
    except ValueError:
        raise typer.BadParameter(f"{rates_text!r} is not a comma-separated list of numbers", param_hint="'--tune'") from None
    if not rates or not all(0.0 < r <= 1.0 for r in rates):  # NaN fails the comparison too
        raise typer.BadParameter(f"{rates_text!r}: learning rates lie in (0, 1]", param_hint="'--tune'")
    train, held = selection_split(examples, folds, seed, 0.1)
    base = FineTuneSettings()
    base = replace(base, frozen_layers=base.frozen_layers if frozen is None else frozen,
                   bf16=base.bf16 if bf16 is None else bf16)
    console.print(f"choosing minilm-ft settings on fold 1's training part: {len(train)} to train, {len(held)} held out; "
                  f"{base.frozen_layers} lowest layers frozen, {'bfloat16 mixed precision' if base.bf16 else 'float32'}")
    set_torch_threads(2)
    table = Table(title="held-out accuracy by learning rate and epochs", title_justify="left", box=box.SIMPLE_HEAD)
    for name in ("learning rate", "epochs", "train loss", "level", "reward"):
        table.add_column(name, justify="right")
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=console) as progress:
        task = progress.add_task("batches", total=len(rates) * max_epochs * -(-len(train) // 32))

        def shown(trial) -> None:
            progress.console.print(f"  lr {trial.learning_rate:g} epoch {trial.epoch}: reward "
                                   f"{100 * trial.reward_accuracy:.2f}%, level {100 * trial.level_accuracy:.2f}%")

        chosen, trials = select_settings(examples, labels, rates, max_epochs, folds, seed, base=base, on_trial=shown,
                                         on_step=lambda: progress.advance(task))
    baselines = held_out_scores(TUNE_BASELINES, train, held, labels, seed)
    for t in trials:
        table.add_row(f"{t.learning_rate:g}", str(t.epoch), f"{t.train_loss:.3f}", f"{100 * t.level_accuracy:.2f}%",
                      f"{100 * t.reward_accuracy:.2f}%")
    table.add_section()
    for name, (reward, level) in baselines.items():
        table.add_row(display_name(name), "", "", f"{100 * level:.2f}%", f"{100 * reward:.2f}%")
    console.print(table)
    console.print(f"chosen: learning rate {chosen.learning_rate:g}, {chosen.epochs} epochs")
    if json_path is not None:
        write_json(json_path, {"selection": [t.to_dict() for t in trials], "chosen": chosen.to_dict(),
                               "same_split": {n: {"reward_accuracy": r, "level_accuracy": lv}
                                              for n, (r, lv) in baselines.items()},
                               "train": len(train), "held_out": len(held), "folds": folds},
                   seeds={"seed": seed}, indent=1)
        console.print(f"json: {json_path}")


def _print_scores(scores, folds: int, runs: int, wall_s: float, bound) -> None:
    from ..grounding.error_analysis import ltl_reading_accuracy
    from ..grounding.training import display_name

    table = Table(title=f"{folds}-fold cross validation, {runs} runs (mean ± std over runs)", title_justify="left",
                  box=box.SIMPLE_HEAD)
    for name, justify in (("model", "left"), ("level selection", "right"), ("reward grounding", "right"),
                          ("LTL reading", "right"), ("training wall", "right"), ("training CPU", "right")):
        table.add_column(name, justify=justify)
    for name, s in scores.items():
        right, total = ltl_reading_accuracy(s.confusion)
        table.add_row(display_name(name), f"{100 * s.level_accuracy:.2f}% ± {100 * s.level_std:.2f}",
                      f"{100 * s.reward_accuracy:.2f}% ± {100 * s.reward_std:.2f}",
                      f"{100 * right / total:.2f}%" if total else "—", _fmt_seconds(s.train_s),
                      _fmt_seconds(s.train_cpu_s))
    table.add_section()
    table.add_row("[italic]ceiling[/italic] (best any model of the text can do)", f"{100 * bound.level_accuracy:.2f}%",
                  f"{100 * bound.accuracy:.2f}%", "", "", "")
    console.print(table)
    console.print(f"ceiling: {bound.ambiguous_texts} texts have several gold labels; {bound.unreachable} of "
                  f"{bound.commands} commands ({100 * (1 - bound.accuracy):.2f}%) cannot be right for any model")
    console.print("LTL reading: on the commands whose gold goal reads as an LTL formula (those of "
                  "datasets/cleanup-rss2017-ltl), the share whose predicted goal reads as the same formula, "
                  "levels aside: what eval seq2seq scores on that corpus")
    console.print(f"cross-validation wall time {_fmt_seconds(wall_s)}")


def _print_errors(scores) -> None:
    """Reward-grounding errors of every model by kind, as shares of the commands it grounded."""
    from ..grounding.error_analysis import KINDS, error_table
    from ..grounding.training import display_name

    table = Table(title="reward-grounding errors by kind (share of all commands, over every run)",
                  title_justify="left", box=box.SIMPLE_HEAD)
    table.add_column("kind")
    rows = {name: {r.kind: r for r in error_table(s.confusion)} for name, s in scores.items()}
    for name in scores:
        table.add_column(display_name(name), justify="right")
    for kind in KINDS:
        cells = []
        for name, s in scores.items():
            n = sum(s.confusion.values())
            cells.append(f"{100 * rows[name][kind].count / n:.2f}%" if n else "—")
        table.add_row(kind, *cells)
    console.print(table)
    best = max(scores, key=lambda name: scores[name].reward_accuracy, default=None)
    if best is not None:
        for kind in KINDS:
            example = rows[best][kind].example
            if example is not None:
                console.print(f"  {kind} ({display_name(best)}), most often: {escape(example[0])} "
                              f"-> {escape(example[1])}", soft_wrap=True)


def _print_levels(level_table, levels, folds: int) -> None:
    from ..grounding.training import display_name

    table = Table(title=f"train on one level (rows), evaluate on another (columns); diagonal: {folds}-fold CV",
                  title_justify="left", box=box.SIMPLE_HEAD)
    table.add_column("model / trained on")
    for lv in levels:
        table.add_column(f"L{lv}", justify="right")
    for name, cells in level_table.items():
        for train_level in levels:
            row = []
            for test_level in levels:
                cell = cells.get((train_level, test_level))
                row.append("—" if cell is None or cell.accuracy is None else f"{100 * cell.accuracy:.2f}% (n={cell.n})")
            table.add_row(f"{display_name(name)} L{train_level}", *row)
    console.print(table)
