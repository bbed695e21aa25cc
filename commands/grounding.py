"""``groundplan train grounding``, ``train default-models``, ``ground`` and ``bench response``.

Commands at three levels of abstraction are grounded to AMDP goals
(Arumugam et al., RSS 2017; dissertation ch. 4): train a classifier on the
crowd-sourced Cleanup corpus shipped in ``groundplan.datasets``, ground a
command with it or with an LTL translator (ch. 5) and plan for it, and time
command-to-policy for three planners (the cross-validated tables are
:mod:`.grounding_eval`).

:func:`cli_grounder` reads the one ``--grounder KIND`` / ``--model FILE``
vocabulary (:func:`.options.grounder_option`, :func:`.options.model_option`)
of every verb that grounds a command: a file's kind is read from the file;
without one, the kind's default model is trained once and cached
(:mod:`groundplan.grounding.default_models`). A classifier's architecture is
``--arch NAME``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import List, Optional

import typer
from rich import box
from rich.markup import escape
from rich.table import Table

from ..console import console, fail as _fail, format_seconds as _fmt_seconds
from ..datasets import RSS2017_CORPUS
from ..provenance import write_json
from . import Apps
from .lifted import READING_DOMAIN, read_in_domain
from .options import (Sweep, backend_errors, corpus_option, epochs_option, glove_option, grounder_option, json_option,
                      model_option, out_file_option, plot_option, runs_option, seed_option, set_torch_threads,
                      threads_option, with_sweep)

CORPUS_ENV = "GROUNDPLAN_CLEANUP_CORPUS"
# The RSS 2017 corpus shipped in the package (datasets/README.md), unless the env var says otherwise.
DEFAULT_CORPUS = Path(os.environ.get(CORPUS_ENV, RSS2017_CORPUS))
DEFAULT_MODEL = Path("out/grounding/model.pt")
CORPUS_HELP = f"Corpus directory (L0.en/L0.ml, ...). Default: the shipped cleanup-rss2017 (or ${CORPUS_ENV})."
ARCH_HELP = ("ibm2, multi-nn, multi-rnn, single-rnn; add +minilm for the frozen sentence encoder; minilm-ft fine-tunes "
             "MiniLM end to end (slow); NAME*N trains N seeds whose probabilities are averaged.")


def cli_grounder(kind: Optional[str], model: Optional[Path], threshold: float = 0.5,
                 expected_labels=None, recipe=None):
    """The grounder ``--grounder`` / ``--model`` name (``recipe``: which default of the kind), or a one-line
    error with exit code 2."""
    from ..grounding.default_models import GrounderError, grounder_for
    from ..grounding.model_file import ModelFileError
    from ..symbols.grounder import ALL_READERS

    try:
        return grounder_for(kind, model, progress=True, threshold=threshold, expected_labels=expected_labels,
                            recipe=recipe, readers=ALL_READERS)
    except (GrounderError, ModelFileError) as err:
        _fail(str(err), code=2)


def _corpus(corpus: Optional[Path]):
    """The validated corpus examples (lifted) and its label space, or a clear error."""
    from ..grounding.corpus import CorpusError, corpus_warnings
    from ..grounding.dataset import load_multilevel_corpus
    from ..planning.domains.cleanup_binding import BindingError
    from .ltl_corpus_loading import print_blemishes

    path = corpus or DEFAULT_CORPUS
    if corpus is None and not path.exists():
        _fail(f"no corpus at the default {path}: pass --corpus DIR (or set ${CORPUS_ENV})", code=2)
    try:
        with corpus_warnings() as found:
            loaded = load_multilevel_corpus(path)
    except (CorpusError, BindingError) as err:
        _fail(str(err), code=2)
    print_blemishes(found)
    if not loaded.examples:
        _fail(f"{path}: the corpus has no commands", code=2)
    return path, list(loaded.examples), loaded.labels


def register(apps: Apps) -> None:
    apps.train.command("grounding", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan train grounding --out out/grounding/single-rnn.pt[/cyan]\n\n"
        "  [cyan]groundplan train grounding --arch single-rnn+minilm --epochs 20 --out out/grounding/minilm.pt[/cyan]"))(
        train_grounding)
    apps.train.command("default-models", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan train default-models[/cyan]\n\n"
        "  [cyan]groundplan train default-models --grounder seq2seq --retrain[/cyan]"))(train_default_models)
    apps.root.command("ground", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan ground \"take the chair to the blue room\"[/cyan]\n\n"
        "  [cyan]groundplan ground --grounder seq2seq --plan \"go to the blue room but avoid the red room\"[/cyan]\n\n"
        "  [cyan]groundplan ground --model out/grounding/single-rnn.pt --plan \"go to the green room\"[/cyan]\n\n"
        "  [cyan]groundplan ground --model out/parser/model.pt --state state.json --plan \"move to the largest room\"[/cyan]"))(ground)
    apps.bench.command("response", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan bench response --json out/bench/response.json[/cyan]\n\n"
        "  [cyan]groundplan bench response --model out/grounding/single-rnn.pt --runs 3[/cyan]"))(bench_response)


def train_grounding(
    corpus: Optional[Path] = corpus_option(None, help=CORPUS_HELP),
    arch: str = typer.Option("single-rnn", "--arch", metavar="NAME", help=ARCH_HELP),
    out: Path = out_file_option(DEFAULT_MODEL),
    epochs: Optional[int] = epochs_option(None, help="Training epochs (default 20)."),
    seed: int = seed_option(0, help="Seed for initialisation, dropout and batches."),
    glove: Optional[Path] = glove_option(help="GloVe-format text vectors to start an RNN's word embeddings from."),
    threads: int = threads_option(),
) -> None:
    """Train a reward-function classifier on the whole corpus and save it (vocabulary, labels, settings, weights)."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ..grounding.classifiers import Hyperparameters
    from ..grounding.finetuned import FineTuneSettings
    from ..grounding.model_file import save_classifier
    from ..grounding.training import check_model_name, display_name, split_members, train_classifier

    try:
        check_model_name(arch)
    except ValueError as err:
        raise typer.BadParameter(str(err), param_hint="'--arch'") from None
    single, members = split_members(arch)
    path, examples, labels = _corpus(corpus)
    vectors = None
    if glove is not None:
        from ..grounding.embeddings import EmbeddingError, load_glove
        from ..grounding.vocabulary import tokenize

        if not single.endswith("rnn"):
            raise typer.BadParameter(f"--glove initialises an RNN's word embeddings; {single} has none",
                                     param_hint="'--glove'")
        try:
            vectors = load_glove(glove, vocabulary={w for e in examples for w in tokenize(e.text)})
        except EmbeddingError as err:
            _fail(str(err), code=2)
        console.print(f"word vectors: {len(vectors.words)} corpus words found in {glove} ({vectors.dim} dimensions)")
    set_torch_threads(threads)
    default_epochs = FineTuneSettings().epochs if single == "minilm-ft" else Hyperparameters().epochs
    total = 1 if single == "ibm2" else (epochs or default_epochs) * members
    console.print(f"training [bold]{display_name(arch)}[/bold] on {len(examples)} commands, {len(labels)} labels")
    with Progress(TextColumn("epoch"), BarColumn(), MofNCompleteColumn(), TextColumn("loss {task.fields[loss]}"),
                  TimeElapsedColumn(), console=console, transient=False) as progress:
        task = progress.add_task("train", total=total, loss="—")
        trained = train_classifier(arch, examples, labels, seed=seed, epochs=epochs, word_vectors=vectors,
                                   word_vectors_name=glove.name if glove else "", on_epoch=lambda e, loss: progress.update(task, advance=1, loss=f"{loss:.3f}"))
        progress.update(task, completed=total)
    save_classifier(trained, out, corpus=str(path))
    console.print(f"model: {out}")


def train_default_models(
    grounder: Optional[List[str]] = grounder_option(help="Build only this kind's default (repeat for several). "
                                                         "Default: every kind with a default (classifier, seq2seq, "
                                                         "parser)."),
    retrain: bool = typer.Option(False, "--retrain", help="Train again even when the cache holds the model."),
) -> None:
    """Train the default grounders into the cache (models/ under $GROUNDPLAN_CACHE or ~/.cache/groundplan), so that
    `ground`, `demo` and CI never train on first use."""
    import time

    from ..grounding.default_models import DEFAULT_RECIPES, GrounderError, default_model_path, ensure_default_model

    kinds = list(grounder) if grounder else list(DEFAULT_RECIPES)
    for kind in kinds:
        if kind not in DEFAULT_RECIPES:
            raise typer.BadParameter(f"{kind!r} has no default model; choose from {', '.join(DEFAULT_RECIPES)}",
                                     param_hint="'--grounder'")
    for kind in kinds:
        cached = default_model_path(kind).is_file() and not retrain
        start = time.perf_counter()
        try:
            path = ensure_default_model(kind, progress=True, retrain=retrain)
        except GrounderError as err:
            _fail(str(err))
        took = "already cached" if cached else f"trained in {_fmt_seconds(time.perf_counter() - start)}"
        console.print(f"{kind}: {escape(str(path))} ({took})", soft_wrap=True)


def ground(
    text: str = typer.Argument(..., metavar="TEXT", help="The command, in quotes."),
    grounder: Optional[str] = grounder_option(),
    model: Optional[Path] = model_option(),
    plan: bool = typer.Option(False, "--plan", metavar="", help="Also plan for the task: a goal with the AMDP in the "
                                                                 "corpus's Cleanup layout, a formula in its LTL scenario."),
    threshold: float = typer.Option(0.5, "--threshold", min=0.0, max=1.0, metavar="P",
                                    help="Below this probability the grounding is flagged unsure."),
    corpus: Optional[Path] = corpus_option(None, help="Check a classifier file was trained for this corpus's labels."),
    state: Optional[Path] = typer.Option(None, "--state", metavar="STATE.json",
                                         help="Parser: one Cleanup state in the ICRA 2018 schema to resolve the goal "
                                              "and plan in."),
    domain: Optional[str] = READING_DOMAIN,
) -> None:
    """Ground a command to a task spec: level, lifted and grounded goal (classifier), formula (seq2seq) or the k
    best parses and logical goal (parser), and its probability; with --plan, the plan."""
    from ..grounding.grounders import PARSER, SEQ2SEQ, SYMBOLS

    expected = _corpus(corpus)[2].labels if corpus is not None else None
    chosen = cli_grounder(grounder, model, threshold, expected)
    if domain is not None:
        from dataclasses import replace

        chosen = replace(chosen, translator=read_in_domain(getattr(chosen, "translator", None), domain,
                                                           model or f"the {chosen.kind} grounder"))
    set_torch_threads(1)
    if chosen.kind == PARSER:
        from .parser import ground_with_parser

        ground_with_parser(chosen, text, state, plan, print_grounding)
        return
    if state is not None:
        _fail("--state is for a parser model (--model FILE of kind ccg-parser)", code=2)
    result = chosen.ground(text)
    print_grounding(result)
    if plan and result.unsure:
        _fail(f"the {chosen.kind} grounder is unsure of {text!r} ({result.unsure_reason}): nothing planned; "
              "say it another way", code=1)
    if plan and chosen.kind == SYMBOLS:
        _fail("--plan: symbols are planned on a corridor map; run the sequence with groundplan demo --scenario "
              "corridor-unseen-1 --grounder symbols --model MODEL --command TEXT", code=2)
    if plan and chosen.kind == SEQ2SEQ:
        from .seq2seq import print_ltl_plan

        print_ltl_plan(result)
    elif plan:
        if result.grounded is None:
            _fail("nothing to plan: the goal could not be bound to this world")
        from ..grounding.goal_planning import plan_episode

        episode = plan_episode(result.level, result.grounded)
        console.print(f"[bold]plan[/bold] (AMDP rooted at L{result.level}, first action after "
                      f"{_fmt_seconds(episode.response_s)}):")
        for line in episode.lines:
            console.print(escape(line))
        verdict = "[green]goal reached[/green]" if episode.success else f"[red]failed[/red]: {escape(episode.reason)}"
        console.print(f"{verdict} in {episode.steps} steps")
        if not episode.success:
            raise typer.Exit(1)


def print_grounding(grounding) -> None:
    """A grounding's rows (:meth:`groundplan.grounding.result.Grounding.rows`), the unsure verdict on the last."""
    table = Table(box=box.SIMPLE_HEAD, show_header=False)
    table.add_column(style="bold")
    table.add_column()
    rows = grounding.rows()
    for label, value in rows[:-1]:
        table.add_row(label, escape(value))
    label, value = rows[-1]
    reason = grounding.unsure_reason
    table.add_row(label, escape(value) + (f"  [yellow]unsure[/yellow] ({escape(reason)})" if reason else ""))
    console.print(table)


@with_sweep(help="Goals timed at once (processes, or Ray tasks); each timing is one thread's CPU time, but "
                 "workers share the machine's caches.")
def bench_response(
    corpus: Optional[Path] = corpus_option(None, help=CORPUS_HELP),
    model: Optional[Path] = model_option(help="A classifier file: time only the commands it grounds correctly, and "
                                              "add its inference time (default: every command, with its gold goal)."),
    runs: int = runs_option(3, help="Timed runs per goal and planner (median kept)."),
    seed: int = seed_option(0, help="Seed of the BRTDP planners."),
    sweep: Sweep = Sweep(),
    plot: Path = plot_option(Path("out/bench/response_ratios.png"), help="Where to save the plot of the ratios."),
    json_path: Optional[Path] = json_option(help="Write every timing and the tests here."),
) -> None:
    """Command to policy ready to execute: BASE (flat BRTDP), AMDP and NH, on the corpus layout and one doubled.

    Reports the ratio distributions AMDP/BASE, NH/BASE and AMDP/NH with
    Wilcoxon signed-rank tests, and plots them like Figure 4.6 of the dissertation.

    Ctrl-C stops the timings in flight; the commands whose planners all finished are reported and written
    to --json, marked interrupted (exit 1).
    """
    from ..grounding.model_file import ModelFileError, load_classifier
    from ..grounding.response_time import plot_ratios, run_response_benchmark

    path, examples, labels = _corpus(corpus)
    classifier = None
    if model is not None:
        try:
            classifier = load_classifier(model, expected_labels=labels.labels)
        except ModelFileError as err:
            _fail(str(err))
    set_torch_threads(1)
    with backend_errors():
        report = run_response_benchmark(examples, classifier, repeats=runs, seed=seed,
                                        progress=lambda msg: console.print(escape(msg)), **sweep.where)
    if report.interrupted:
        console.print(f"[yellow]interrupted[/yellow]: {report.timings} of {report.timings_total} goals timed; "
                      "the commands whose three planners finished are below", soft_wrap=True)
    table = Table(title="command to policy ready to execute (CPU time of one thread; wall time on this machine)",
                  title_justify="left", box=box.SIMPLE_HEAD)
    for name, justify in (("layout", "left"), ("commands", "right"), ("planner", "left"), ("median", "right"),
                          ("90th pct", "right"), ("≤ 100 ms", "right"), ("wall median", "right"),
                          ("cap reached", "right")):
        table.add_column(name, justify=justify)
    for layout in report.layouts:
        for planner, stats in layout.summary.items():
            table.add_row(layout.name, str(layout.commands), planner, _fmt_seconds(stats["median_s"]),
                          _fmt_seconds(stats["p90_s"]), f"{100 * stats['within_100ms']:.0f}%",
                          _fmt_seconds(stats["wall_median_s"]), f"{100 * stats['censored']:.0f}%")
    console.print(table)
    ratios = Table(title="ratios per command (Wilcoxon signed-rank test on the paired times)", title_justify="left",
                   box=box.SIMPLE_HEAD)
    for name, justify in (("layout", "left"), ("ratio", "left"), ("median", "right"), ("25-75%", "right"),
                          ("≤ 1/8", "right"), ("p-value", "right")):
        ratios.add_column(name, justify=justify)
    for layout in report.layouts:
        for name, r in layout.ratios.items():
            ratios.add_row(layout.name, name, f"{r['median']:.3f}", f"{r['q25']:.3f}-{r['q75']:.3f}",
                           f"{100 * r['at_most_one_eighth']:.0f}%",
                           "< 1e-300" if r["wilcoxon_p"] == 0.0 else f"{r['wilcoxon_p']:.2g}")
    console.print(ratios)
    if report.inference is not None:
        console.print(f"grounding inference per command: median {_fmt_seconds(report.inference['median_s'])}, "
                      f"90th pct {_fmt_seconds(report.inference['p90_s'])}")
    if report.layouts:
        console.print(f"plot: {plot_ratios(report, plot)}")
    if json_path is not None:
        write_json(json_path, {**report.to_dict(), **sweep.envelope(report.interrupted)}, seeds={"seed": seed},
                   indent=1)
        console.print(f"json: {json_path}")
    if report.interrupted:
        raise typer.Exit(1)
