"""``groundplan eval seq2seq`` and ``eval seq2seq-unseen``: how well the LTL translator grounds (dissertation ch. 5).

Cross-validated exact match (Gopalan et al., RSS 2018) with early stopping
on each training fold, equivalence up to operand order beside it, the
ceiling of the corpus (texts paired with two formulas), the error report
and the epochs used; settings (a vote of seeds, colour-expanded training)
scored on a held-out share of one training fold (``--validate``); a trained
translator scored on a corpus it never saw (``--model``, zero-shot); and
accuracy on formulas never seen in training.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import List, Optional

import typer
from rich import box
from rich.table import Table

from ..console import console, fail as _fail, format_seconds as _fmt_seconds
from ..provenance import write_json
from . import Apps
from .options import (Sweep, backend_errors, folds_option, json_option, model_option, plot_option, print_interrupted,
                      runs_option, seed_option, set_torch_threads, with_sweep)
from .lifted import LIFTED_OPTION, READING_DOMAIN, TAGGER_CORPUS, TAGGER_VECTORS, build_tagger
from .seq2seq import (ARCH_OPTION, ATTENTION_HELP, FROZEN_LAYERS, BATCH, CEILING, CORPUS, ENCODER_OPTION, GLOVE, GRU_MIN_EPOCHS,
                      PATIENCE, PROPOSITIONS, THREADS, LR_DECAY, MIN_EPOCHS, PATIENCE_GROWTH, VALIDATION,
                      _check_attention, _training, architecture, stopping_text)
from .ltl_corpus_loading import load_corpus
from .seq2seq_model_eval import eval_model, print_errors


def register(apps: Apps) -> None:
    apps.evaluate.command("seq2seq", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan eval seq2seq --corpus data/ltl/cleanup --folds 5 --runs 3 --attention bahdanau "
        "--json out/seq2seq/cleanup.json[/cyan]"))(eval_seq2seq)
    apps.evaluate.command("seq2seq-unseen", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan eval seq2seq-unseen --corpus data/ltl/cleanup -a none -a agnostic --runs 10[/cyan]"))(
        eval_seq2seq_unseen)


@with_sweep(help="Folds trained at once (processes, or Ray tasks).")
def eval_seq2seq(
    corpus: Path = CORPUS,
    folds: int = folds_option(5),
    runs: int = runs_option(3, help="Runs with different fold assignments."),
    arch: str = ARCH_OPTION, frozen_layers: Optional[int] = FROZEN_LAYERS,
    attention: Optional[str] = typer.Option(None, "--attention", "-a", metavar="KIND",
                                            help=ATTENTION_HELP + " Default: none."),
    decoding: str = typer.Option("constrained", "--decoding", metavar="HOW",
                                 help="Decoding --json reports first: constrained or greedy (both are measured)."),
    epochs: int = CEILING, patience: int = PATIENCE, validation: float = VALIDATION, batch_size: int = BATCH,
    min_epochs: Optional[int] = MIN_EPOCHS, patience_growth: float = PATIENCE_GROWTH, lr_decay: float = LR_DECAY,
    seed: int = seed_option(0, help="Run r uses folds from SEED + r."),
    encoder: str = ENCODER_OPTION, glove: Optional[Path] = GLOVE, threads: int = THREADS,
    propositions: Optional[str] = PROPOSITIONS,
    model: Optional[Path] = model_option(help="Score this trained translator on the whole corpus instead of "
                                              "cross-validating (zero-shot: a corpus it never saw)."),
    members: int = typer.Option(1, "--members", min=1, metavar="N",
                                help="Translators per fold, seeds voting on the formula (an ensemble)."),
    expand: int = typer.Option(1, "--expand", min=1, metavar="K",
                               help="Train on up to K colour variants of each training pair (1: none)."),
    train_corpus: Optional[Path] = typer.Option(None, "--train-corpus", metavar="DIR",
                                                help="Train on this corpus (e.g. ltl-corpus's synthetic commands) and "
                                                     "--annotate K commands of --corpus, and test on the rest of "
                                                     "--corpus (synthetic to real), --runs draws of the K."),
    annotate: int = typer.Option(0, "--annotate", min=0, metavar="K",
                                 help="With --train-corpus: real commands drawn from --seed into the training set."),
    subsample: Optional[int] = typer.Option(None, "--subsample", min=2, metavar="N",
                                            help="Cross-validate on N commands of the corpus drawn from --seed "
                                                 "(a small corpus cut from a larger one)."),
    validate: Optional[float] = typer.Option(None, "--validate", metavar="SHARE",
                                             help="Instead of cross-validating, train once on fold 1's training "
                                                  "part less SHARE of it and score that held-out share (to "
                                                  "choose settings without any test fold)."),
    lifted: bool = LIFTED_OPTION, tagger_corpus: Optional[Path] = TAGGER_CORPUS, tagger_vectors: bool = TAGGER_VECTORS,
    domain: Optional[str] = READING_DOMAIN,
    sweep: Sweep = Sweep(),
    json_path: Optional[Path] = json_option(help="Write accuracies and the error report here."),
) -> None:
    """Cross-validated exact-match accuracy (mean ± std over folds x runs), equivalence-aware accuracy, the
    corpus's ceiling, invalid outputs and an error report; with --model, one trained translator's accuracy
    on the whole corpus; with --validate, a held-out share of one training fold.

    Ctrl-C stops the folds in flight; those that finished are reported and written to --json, marked
    interrupted (exit 1)."""
    import numpy as np

    from ..grounding.error_analysis import unreachable
    from ..grounding.seq2seq.errors import error_report
    from ..grounding.seq2seq.evaluation import DECODINGS, CrossValidationInterrupted, cross_validate
    from ..grounding.seq2seq.evaluation import validate as validate_once
    from ..grounding.seq2seq.transfer import synthetic_to_real

    chosen = architecture(arch, attention, "none", encoder, glove, seed, frozen_layers)
    attention = chosen.attention
    if validate is not None and not 0.0 < validate < 1.0:
        raise typer.BadParameter(f"{validate} is not a share in (0, 1)", param_hint="'--validate'")
    if decoding not in DECODINGS:
        raise typer.BadParameter(f"{decoding!r} is not one of {', '.join(DECODINGS)}", param_hint="'--decoding'")
    commands, formulas, declared = load_corpus(corpus, propositions)
    if model is not None:
        eval_model(model, corpus, commands, formulas, decoding, json_path, domain)
        return
    if domain is not None:
        raise typer.BadParameter("--domain chooses the propositions a lifted --model fills in", param_hint="'--domain'")
    lines = list(range(len(commands)))
    if subsample is not None:
        if subsample > len(commands):
            raise typer.BadParameter(f"{subsample} commands asked for, but {corpus} has {len(commands)}",
                                     param_hint="'--subsample'")
        rows = np.sort(np.random.default_rng([seed, subsample]).choice(len(commands), subsample, replace=False))
        commands, formulas, lines = [commands[i] for i in rows], [formulas[i] for i in rows], [int(i) for i in rows]
        console.print(f"a seeded subsample of {subsample} commands (seed {seed})")
    if annotate and train_corpus is None:
        raise typer.BadParameter("give --train-corpus DIR to train on beside the K commands", param_hint="'--annotate'")
    if train_corpus is not None and annotate >= len(commands):
        raise typer.BadParameter(f"{annotate} of {len(commands)} commands leaves none to test",
                                 param_hint="'--annotate'")
    if folds > len(commands):
        raise typer.BadParameter(f"{folds} folds but only {len(commands)} commands", param_hint="'--folds'")
    options = dict(chosen.options)
    tagger_report = None
    if lifted:
        options["tagger"], _, tagger_report = build_tagger(formulas, tagger_corpus, tagger_vectors, seed)
    set_torch_threads(threads)
    training = chosen.training(epochs, batch_size, seed, patience, validation, min_epochs, patience_growth, lr_decay)
    stopping = stopping_text(training)
    total, ambiguous, lost = unreachable(commands, formulas)
    ceiling = 1.0 - lost / total
    what = (f"{validate:g} of fold 1's training part held out" if validate is not None
            else f"trained on {train_corpus} and {annotate} of these, tested on the rest, {_runs_text(runs)}"
            if train_corpus is not None else f"{folds}-fold CV x {_runs_text(runs)}")
    voting = f", {members} seeds voting" if members > 1 else ""
    expanding = f", up to {expand} colour variants a training pair" if expand > 1 else ""
    console.print(f"{len(commands)} commands, {len(set(formulas))} distinct formulas from {corpus}; "
                  f"{what}, {'lifted, ' if lifted else ''}{chosen.label}, encoder {options.get('encoder', encoder)}, "
                  f"{stopping}{voting}{expanding}", soft_wrap=True)
    console.print(f"ceiling: {100 * ceiling:.2f}% ({ambiguous} texts with two or more gold formulas; {lost} "
                  "commands no text-only model can get right)", soft_wrap=True)
    start = time.perf_counter()

    def progress(fold, result) -> None:
        console.print(f"  run {fold.run + 1} fold {fold.fold + 1}: constrained "
                      f"{100 * fold.accuracy(result.references, 'constrained'):.2f}%, greedy "
                      f"{100 * fold.accuracy(result.references, 'greedy'):.2f}% "
                      f"(epoch {fold.epochs_used} kept; trained in {_fmt_seconds(fold.train_seconds)}, "
                      f"CPU {_fmt_seconds(fold.train_cpu_seconds)})")

    stopped = None
    if train_corpus is not None:
        synthetic, synthetic_formulas, _ = load_corpus(train_corpus, ",".join(declared) or None)
        result = synthetic_to_real(synthetic, synthetic_formulas, commands, formulas, annotate, runs, attention,
                                   training, seed, on_fold=progress, declared=declared, **options)
    elif validate is not None:
        result = validate_once(commands, formulas, folds, validate, attention, training, seed, members, expand,
                               declared=declared, **options)
        progress(result.folds[0], result)
    else:
        try:
            with backend_errors():
                result = cross_validate(commands, formulas, folds, runs, attention, training, seed, on_fold=progress,
                                        members=members, expand=expand, declared=declared, threads=threads,
                                        **sweep.where, **options)
        except CrossValidationInterrupted as stop:
            result, stopped = stop.partial, stop
            print_interrupted(len(result.folds), stop.jobs, "folds")
            if not result.folds:
                if json_path is not None:
                    write_json(json_path, {"corpus": str(corpus), "folds": folds, "runs": runs, **sweep.envelope(True),
                                           "folds_finished": 0, "folds_total": stop.jobs}, seeds={"seed": seed})
                raise typer.Exit(1) from None
    wall = time.perf_counter() - start
    table = Table(title=f"{what} ({chosen.label})", title_justify="left", box=box.SIMPLE_HEAD)
    for name, justify in (("decoding", "left"), ("exact match", "right"), ("std", "right"),
                          ("equivalent", "right"), ("of ceiling", "right"), ("invalid", "right")):
        table.add_column(name, justify=justify)
    summaries = {d: result.summary(d) for d in DECODINGS}
    for d, s in summaries.items():
        table.add_row(d, f"{100 * s['accuracy_mean']:.2f}%", f"{100 * s['accuracy_std']:.2f}",
                      f"{100 * s['equivalent_mean']:.2f}%", f"{100 * s['accuracy_mean'] / ceiling:.1f}%",
                      f"{100 * s['invalid_rate']:.2f}%")
    console.print(table)
    train_times = [f.train_seconds for f in result.folds]
    cpu_times = [f.train_cpu_seconds for f in result.folds]
    used = [f.epochs_used for f in result.folds]
    console.print(f"training per fold: median {_fmt_seconds(float(np.median(train_times)))} wall, "
                  f"{_fmt_seconds(float(np.median(cpu_times)))} CPU; max {_fmt_seconds(max(train_times))} wall; "
                  f"total {_fmt_seconds(wall)}; epochs used: median {float(np.median(used)):g}, "
                  f"range {min(used)}-{max(used)}", soft_wrap=True)
    reports = {}
    for d in DECODINGS:
        indices, predictions = zip(*result.predictions(d))
        reports[d] = error_report([commands[i] for i in indices], [formulas[i] for i in indices], predictions,
                                  declared=declared)
    print_errors(reports[decoding], decoding)
    if json_path is not None:
        data = {"corpus": str(corpus), "folds": folds, "runs": runs, "arch": arch, "attention": attention, "epochs": epochs,
                "train_corpus": None if train_corpus is None else str(train_corpus), "annotate": annotate,
                "members": members, "expand": expand, "validate": validate,
                "ceiling": {"accuracy": ceiling, "ambiguous_texts": ambiguous, "unreachable": lost},
                "patience": patience, "validation": validation, "encoder": encoder, "epochs_used": used,
                "seed": seed, "commands": len(commands), "distinct_formulas": len(set(formulas)), "decoding": decoding,
                "declared_propositions": list(declared),
                **summaries[decoding],
                "decodings": summaries, "train_seconds": train_times, "train_cpu_seconds": cpu_times, "wall_s": wall,
                "errors": {d: r.to_dict() for d, r in reports.items()},
                "subsample": subsample, "training": training.to_dict(), "lifted": lifted, "tagger": tagger_report,
                "predictions": [{"run": f.run, "fold": f.fold, "line": lines[i] + 1, "prediction": p}
                                for f in result.folds for i, p in zip(f.test_indices, f.predictions[decoding])],
                **sweep.envelope(stopped is not None)}
        if stopped is not None:
            data.update(folds_finished=len(result.folds), folds_total=stopped.jobs)
        write_json(json_path, data, seeds={"seed": seed}, indent=1)
        console.print(f"json: {json_path}")
    if stopped is not None:
        raise typer.Exit(1)


def _runs_text(runs: int) -> str:
    return f"{runs} run" if runs == 1 else f"{runs} runs"


@with_sweep(help="Runs trained at once (processes, or Ray tasks).")
def eval_seq2seq_unseen(
    corpus: Path = CORPUS,
    attention: Optional[List[str]] = typer.Option(None, "--attention", "-a", metavar="KIND",
                                                  help=ATTENTION_HELP + " Repeat for several (default: all three)."),
    fractions: str = typer.Option("0.2,0.4,0.6,0.8", "--fractions", metavar="LIST",
                                  help="Comma-separated fractions of the distinct formulas kept for training."),
    runs: int = runs_option(10, help="Random splits per fraction, each trained and scored once."),
    epochs: int = CEILING, patience: int = PATIENCE, validation: float = VALIDATION, batch_size: int = BATCH,
    min_epochs: Optional[int] = MIN_EPOCHS, patience_growth: float = PATIENCE_GROWTH, lr_decay: float = LR_DECAY,
    seed: int = seed_option(0, help="Seed of the splits and the training."),
    threads: int = THREADS, propositions: Optional[str] = PROPOSITIONS,
    sweep: Sweep = Sweep(),
    plot: Path = plot_option(Path("out/seq2seq/unseen.png")),
    json_path: Optional[Path] = json_option(help="Write every run's accuracy here."),
) -> None:
    """Accuracy on formulas never seen in training, against the fraction of formulas trained on (95% CI), and
    the epochs early stopping kept (on a held-out share of each run's training pairs, as eval seq2seq).

    Ctrl-C stops the runs in flight; those that finished are reported and written to --json, marked
    interrupted (exit 1)."""
    import numpy as np

    from ..grounding.seq2seq.model import ATTENTIONS
    from ..grounding.seq2seq.unseen import plot_unseen, unseen_formula_experiment

    kinds = list(dict.fromkeys(attention)) if attention else list(ATTENTIONS)
    for kind in kinds:
        _check_attention(kind)
    try:
        values = [float(f) for f in fractions.split(",") if f.strip()]
    except ValueError:
        raise typer.BadParameter(f"{fractions!r} is not a comma-separated list of numbers", param_hint="'--fractions'") from None
    if not values or any(not 0.0 < v < 1.0 for v in values):
        raise typer.BadParameter(f"fractions must lie strictly between 0 and 1, got {fractions!r}",
                                 param_hint="'--fractions'")
    commands, formulas, declared = load_corpus(corpus, propositions)
    if len(set(formulas)) < 2:
        _fail(f"{corpus} has {len(set(formulas))} distinct formula: the experiment needs at least two")
    set_torch_threads(threads)
    training = _training(epochs, batch_size, seed, patience, validation,
                         GRU_MIN_EPOCHS if min_epochs is None else min_epochs, patience_growth, lr_decay)
    stopping = stopping_text(training)
    console.print(f"{len(commands)} commands, {len(set(formulas))} distinct formulas from {corpus}; "
                  f"{', '.join(kinds)} attention, {runs} runs a fraction, {stopping}", soft_wrap=True)

    def progress(kind: str, fraction: float, trial: int, result) -> None:
        console.print(f"  {kind} fraction {fraction:g} run {trial + 1}: "
                      f"{100 * result.accuracy(formulas, 'constrained'):.1f}% (epoch {result.epochs_used} kept)")

    with backend_errors():
        experiment = unseen_formula_experiment(
            commands, formulas, values, runs, kinds, training,
            seed, on_trial=progress, threads=threads, declared=declared, **sweep.where)
    curves = experiment.curves
    if experiment.interrupted:
        print_interrupted(experiment.trials_finished, experiment.trials_total, "runs")
    table = Table(title=f"exact match on unseen formulas ({runs} runs, mean ± 95% CI; epochs kept, median)",
                  title_justify="left", box=box.SIMPLE_HEAD)
    table.add_column("fraction seen", justify="right")
    for kind in kinds:
        table.add_column(kind, justify="right")
        table.add_column("epochs", justify="right")
    for fraction in values:
        cells = []
        for kind in kinds:
            point = next((p for p in curves[kind] if p.fraction == fraction), None)
            cells += (["-", "-"] if point is None else
                      [f"{100 * point.mean:.1f}% ± {100 * point.ci95:.1f}"
                       + ("" if len(point.accuracies) == runs else f" (n={len(point.accuracies)})"),
                       f"{float(np.median(point.epochs_used)):g}"])
        table.add_row(f"{fraction:g}", *cells)
    console.print(table)
    drawn = {kind: points for kind, points in curves.items() if points}
    if drawn:
        console.print(f"plot: {plot_unseen(drawn, plot)}")
    if json_path is not None:
        data = {"corpus": str(corpus), "trials": runs, "fractions": values, "epochs": epochs, "patience": patience,
                "validation": validation, "batch_size": batch_size, "seed": seed,
                "curves": {k: [p.to_dict() for p in v] for k, v in curves.items()},
                **sweep.envelope(experiment.interrupted),
                "trials_finished": experiment.trials_finished, "trials_total": experiment.trials_total}
        write_json(json_path, data, seeds={"seed": seed}, indent=1)
        console.print(f"json: {json_path}")
    if experiment.interrupted:
        raise typer.Exit(1)
