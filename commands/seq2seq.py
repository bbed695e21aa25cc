"""``groundplan train seq2seq`` and ``ltl-corpus`` (dissertation ch. 5), and the options they share with
:mod:`.seq2seq_eval`.

Commands are translated into prefix LTL formulas by a GRU encoder-decoder
(Gopalan et al., RSS 2018): generate a synthetic corpus, derive the real one
from the RSS 2017 commands (or bring a parallel corpus as it comes), and
train on it.
``groundplan ground --model F`` (or ``--grounder seq2seq``, the default model) grounds with them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional

import typer
from rich.markup import escape

from ..console import console, fail as _fail, format_seconds as _fmt_seconds
from . import Apps
from .lifted import LIFTED_OPTION, TAGGER_CORPUS, TAGGER_VECTORS, build_tagger
from .ltl_corpus_loading import load_corpus, print_blemishes
from .options import (batch_size_option, corpus_option, epochs_option, glove_option, json_option, out_dir_option,
                      out_file_option, patience_option, seed_option, set_torch_threads, threads_option,
                      validation_option)

ATTENTION_HELP = "Decoder attention: none, bahdanau, or agnostic (the dissertation's encoder-agnostic attention)."
CORPUS_HELP = "Parallel corpus: a directory (X.en/X.ml or X_src.txt/X_tar.txt) or one pair's prefix; labels are prefix formulas."


def register(apps: Apps) -> None:
    apps.train.command("seq2seq", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan ltl-corpus --domain cleanup-4room --out data/ltl/cleanup[/cyan]\n\n"
        "  [cyan]groundplan train seq2seq --corpus data/ltl/cleanup --attention agnostic --out out/seq2seq/cleanup.pt[/cyan]"))(
        train_seq2seq)
    apps.root.command("ltl-corpus", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan ltl-corpus --domain pick-place --size 1000 --out data/ltl/pick-place[/cyan]\n\n"
        "  [cyan]groundplan ltl-corpus --expand data/ltl/cleanup --colour red=R --colour blue=B "
        "--out data/ltl/cleanup-expanded[/cyan]\n\n"
        "  [cyan]groundplan ltl-corpus --rates datasets/cleanup-rss2017-ltl --json out/rss2017-rates.json[/cyan]"))(
        ltl_corpus)


def _check_attention(attention: str) -> None:
    from ..grounding.seq2seq.model import ATTENTIONS

    if attention not in ATTENTIONS:
        raise typer.BadParameter(f"{attention!r} is not one of {', '.join(ATTENTIONS)}", param_hint="'--attention'")


def _training(epochs: int, batch_size: int, seed: int, patience: int = 0, validation: float = 0.1,
              min_epochs: int = 0, patience_growth: float = 0.0, lr_decay: float = 1.0, mixed_precision: bool = False):
    from ..grounding.seq2seq.training import TrainingConfig

    return TrainingConfig(epochs=epochs, batch_size=batch_size, seed=seed, patience=patience, validation=validation,
                          min_epochs=min_epochs, patience_growth=patience_growth, lr_decay=lr_decay,
                          mixed_precision=mixed_precision)


ARCHS = ("gru", "pretrained")
ARCH_HELP = ("gru: the published GRU encoder-decoder (with --attention and --encoder); pretrained: MiniLM "
             "fine-tuned under a Transformer decoder with copy attention.")
# The pretrained translator's settings, chosen on an inner split (README, eval seq2seq --validate).
PRETRAINED_FROZEN_LAYERS = 4
PRETRAINED_MIN_EPOCHS = 10
GRU_MIN_EPOCHS = 30


@dataclass(frozen=True)
class Architecture:
    """What ``--arch`` (with ``--attention``/``--encoder`` for the GRU) hands to training: the attention,
    :meth:`LtlTranslator.fit`'s architecture keywords, the name shown, and the stopping rule's minimum."""

    attention: str
    options: dict
    label: str
    min_epochs: int

    @property
    def pretrained(self) -> bool:
        return self.options.get("decoder") == "transformer"

    def training(self, epochs: int, batch_size: int, seed: int, patience: int, validation: float,
                 min_epochs: Optional[int], patience_growth: float, lr_decay: float):
        """The training settings: ``min_epochs`` None is the architecture's; bf16 for the pretrained one."""
        return _training(epochs, batch_size, seed, patience, validation,
                         self.min_epochs if min_epochs is None else min_epochs, patience_growth, lr_decay,
                         mixed_precision=self.pretrained)


def architecture(arch: str, attention: Optional[str], default_attention: str, encoder: str,
                 glove: Optional[Path], seed: int, frozen_layers: Optional[int] = None) -> Architecture:
    """``--arch`` with the GRU's ``--attention`` and ``--encoder`` and the pretrained one's ``--frozen-layers``
    checked against it (usage errors name the flag)."""
    if arch not in ARCHS:
        raise typer.BadParameter(f"{arch!r} is not one of {', '.join(ARCHS)}", param_hint="'--arch'")
    if arch == "pretrained":
        from ..grounding.seq2seq.model import COPY

        for flag, given in (("--attention", attention is not None), ("--encoder", encoder != "none"),
                            ("--glove", glove is not None)):
            if given:
                raise typer.BadParameter(f"{flag} is the GRU translator's; --arch pretrained is MiniLM under a "
                                         "Transformer decoder with copy attention", param_hint=f"'{flag}'")
        frozen = PRETRAINED_FROZEN_LAYERS if frozen_layers is None else frozen_layers
        return Architecture(COPY, {"encoder": "minilm-ft", "decoder": "transformer", "frozen_layers": frozen},
                            "pretrained" + (f", {frozen} layers frozen" if frozen else ""), PRETRAINED_MIN_EPOCHS)
    if frozen_layers is not None:
        raise typer.BadParameter("--frozen-layers is --arch pretrained's", param_hint="'--frozen-layers'")
    attention = attention or default_attention
    _check_attention(attention)
    return Architecture(attention, _encoder_options(encoder, glove, seed), f"{attention} attention", GRU_MIN_EPOCHS)


def stopping_text(training) -> str:
    """The stopping rule of ``training`` in words, for the verbs' first line."""
    if not training.patience:
        return f"{training.epochs} epochs"
    rule = [f"patience {training.patience}"]
    if training.patience_growth:
        rule.append(f"growing to {training.patience_growth:g} x the best epoch")
    if training.min_epochs and training.min_epochs < training.epochs:
        rule.append(f"at least {training.min_epochs} epochs")
    if training.lr_decay < 1.0:
        rule.append(f"learning rate x {training.lr_decay:g} on a plateau")
    return f"early stopping ({', '.join(rule)}, at most {training.epochs} epochs)"


ENCODERS = ("none", "glove:FILE", "minilm", "minilm-ft")


def _encoder_options(encoder: str, glove: Optional[Path], seed: int) -> dict:
    """``LtlTranslator.fit`` options for ``--encoder`` (``--glove FILE`` is ``--encoder glove:FILE``)."""
    from ..grounding.embeddings import EmbeddingError, load_glove
    from ..grounding.seq2seq.pretrained import glove_embeddings, sentence_encoder_embeddings

    if glove is not None:
        if encoder not in ("none", f"glove:{glove}"):
            raise typer.BadParameter(f"--glove is --encoder glove:FILE; it cannot go with --encoder {encoder}",
                                     param_hint="'--glove'")
        encoder = f"glove:{glove}"
    if encoder.startswith("glove:"):
        path = Path(encoder[len("glove:"):])
        if not path.is_file():
            raise typer.BadParameter(f"{path} does not exist", param_hint="'--encoder'")
        try:
            load_glove(path, ())  # every line's shape and encoding checked before training reads it
        except EmbeddingError as err:
            raise typer.BadParameter(str(err), param_hint="'--encoder'") from None
        return {"embeddings": glove_embeddings(path, seed)}
    if encoder == "minilm":
        return {"embeddings": sentence_encoder_embeddings()}
    if encoder == "minilm-ft":
        return {"encoder": "minilm-ft"}
    if encoder != "none":
        raise typer.BadParameter(f"{encoder!r}: choose one of {', '.join(ENCODERS)}", param_hint="'--encoder'")
    return {}


CEILING = epochs_option(100, help="Most training epochs (with --patience 0: exactly this many).")
PATIENCE = patience_option()
VALIDATION = validation_option()
# The small-corpus stopping rule's defaults, chosen on an inner split (fold 1's training part, a fifth held out)
# of a seeded 857-command cut of datasets/cleanup-rss2017-ltl, where today's rule stopped the no-attention
# model at epoch 6 on the plateau (35.0% held out; 78.8% with the rule); 5-fold on cuts of 345 and 857
# commands it is as good or better for all three variants (README, eval seq2seq).
MIN_EPOCHS = typer.Option(None, "--min-epochs", min=0, metavar="N",
                          help=f"Never stop early before epoch N (default {GRU_MIN_EPOCHS}; "
                               f"{PRETRAINED_MIN_EPOCHS} for --arch pretrained).")
ARCH_OPTION = typer.Option("gru", "--arch", metavar="NAME", help=ARCH_HELP)
FROZEN_LAYERS = typer.Option(None, "--frozen-layers", min=0, max=6, metavar="N",
                             help=f"With --arch pretrained: MiniLM's embeddings and lowest N of its 6 layers keep "
                                  f"their pretrained weights (default {PRETRAINED_FROZEN_LAYERS}; 0 fine-tunes all).")
PATIENCE_GROWTH = typer.Option(0.5, "--patience-growth", min=0.0, metavar="G",
                               help="Patience grows to G x the best epoch so far when that is more than --patience.")
LR_DECAY = typer.Option(1.0, "--lr-decay", min=0.01, max=1.0, metavar="F",
                        help="Multiply the learning rates by F after each half patience without gain (1: never).")
ENCODER_OPTION = typer.Option("none", "--encoder", metavar="KIND",
                              help="Source encoder input: none (learned embeddings), glove:FILE (frozen GloVe-format "
                                   "vectors), minilm (frozen all-MiniLM-L6-v2 word vectors) or minilm-ft (MiniLM's "
                                   "token states, fine-tuned with the translator).")
BATCH = batch_size_option()
THREADS = threads_option()
GLOVE = glove_option(help="Same as --encoder glove:FILE.")
CORPUS = corpus_option(..., help=CORPUS_HELP)
PROPOSITIONS = typer.Option(None, "--propositions", "-p", metavar="A,B",
                            help="Proposition names that win over operator letters (X, U, F, G: rooms in some "
                                 "corpora); also read from NAME.props beside NAME.ml, one a line.")


def train_seq2seq(
    corpus: Path = CORPUS,
    arch: str = ARCH_OPTION, frozen_layers: Optional[int] = FROZEN_LAYERS,
    attention: Optional[str] = typer.Option(None, "--attention", "-a", metavar="KIND",
                                            help=ATTENTION_HELP + " Default: agnostic."),
    out: Path = out_file_option(Path("out/seq2seq/model.pt")),
    epochs: int = CEILING, patience: int = PATIENCE, validation: float = VALIDATION, batch_size: int = BATCH,
    min_epochs: Optional[int] = MIN_EPOCHS, patience_growth: float = PATIENCE_GROWTH, lr_decay: float = LR_DECAY,
    seed: int = seed_option(0, help="Seed for initialisation, dropout, batches and teacher forcing."),
    encoder: str = ENCODER_OPTION, glove: Optional[Path] = GLOVE, threads: int = THREADS,
    propositions: Optional[str] = PROPOSITIONS,
    lifted: bool = LIFTED_OPTION, tagger_corpus: Optional[Path] = TAGGER_CORPUS, tagger_vectors: bool = TAGGER_VECTORS,
) -> None:
    """Train the GRU encoder-decoder on a whole corpus and save it (vocabularies, settings, weights); with --lifted,
    on the corpus with its referring expressions lifted, the tagger kept in the model file."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ..grounding.seq2seq.lifted import LiftedTranslator
    from ..grounding.seq2seq.translator import LtlTranslator, save_translator

    chosen = architecture(arch, attention, "agnostic", encoder, glove, seed, frozen_layers)
    commands, formulas, declared = load_corpus(corpus, propositions)
    tagger = build_tagger(formulas, tagger_corpus, tagger_vectors, seed)[0] if lifted else None
    set_torch_threads(threads)
    training = chosen.training(epochs, batch_size, seed, patience, validation, min_epochs, patience_growth, lr_decay)
    stopping = stopping_text(training)
    console.print(f"training {'lifted ' if lifted else ''}seq2seq ({chosen.label}) on {len(commands)} commands, "
                  f"{len(set(formulas))} distinct formulas; {stopping}")
    start, cpu_start = time.perf_counter(), time.process_time()
    with Progress(TextColumn("epoch"), BarColumn(), MofNCompleteColumn(), TextColumn("loss {task.fields[loss]}"),
                  TimeElapsedColumn(), console=console) as progress:
        task = progress.add_task("train", total=epochs, loss="—")

        def fit(texts, labels):
            return LtlTranslator.fit(texts, labels, attention=chosen.attention, training=training, declared=declared,
                                     on_epoch=lambda r: progress.update(task, advance=1, loss=f"{r.loss:.4f}"),
                                     **chosen.options)

        translator = fit(commands, formulas) if tagger is None else LiftedTranslator.fit(commands, formulas, tagger, fit)
        progress.update(task, completed=epochs)
    console.print(f"trained in {_fmt_seconds(time.perf_counter() - start)} wall, "
                  f"{_fmt_seconds(time.process_time() - cpu_start)} CPU; weights of epoch {translator.epochs_used} kept")
    save_translator(translator, out, corpus=str(corpus))
    console.print(f"propositions: {' '.join(translator.propositions)}" +
                  (f" (lifted; filled in {translator.domain})" if tagger is not None else ""))
    console.print(f"model: {out}")


def ltl_corpus(
    out: Optional[Path] = out_dir_option(None, help="Folder for NAME.en / NAME.ml (and, for a generated corpus, "
                                                    "NAME.spans.jsonl: its referring expressions' character spans)."),
    domain: Optional[str] = typer.Option(None, "--domain", "-d", metavar="NAME",
                                         help="Generate a synthetic corpus: cleanup-4room, cleanup-rss2017 (the "
                                              "RSS 2017 world, its goals at that corpus's shares) or pick-place."),
    rates: Optional[Path] = typer.Option(None, "--rates", metavar="DIR",
                                         help="Measure the crowd-language rates of this corpus instead (length, "
                                              "typos, politeness, colour words...), the generator's defaults."),
    json_path: Optional[Path] = json_option(help="With --rates: write the rates here."),
    expand: Optional[Path] = typer.Option(None, "--expand", metavar="DIR", help="Colour-expand this corpus instead."),
    derive: Optional[Path] = typer.Option(None, "--derive", metavar="DIR",
                                          help="Derive the real LTL corpus of a multi-level RSS 2017 corpus instead: "
                                               "its commands whose goals read as LTL (agent/chair in a room, both)."),
    colour: Optional[List[str]] = typer.Option(None, "--colour", metavar="WORD=PROP[,PROP]",
                                               help="With --expand: a colour word and its propositions; repeat per "
                                                    "colour (default: the --domain's colours)."),
    size: int = typer.Option(3000, "--size", min=1, metavar="N", help="Commands to generate."),
    seed: int = seed_option(0, help="Seed of the generator."),
    expanded: bool = typer.Option(False, "--expanded/--original", help="Also colour-expand the generated corpus."),
    per_pair: Optional[int] = typer.Option(None, "--per-pair", min=1, metavar="K",
                                           help="Keep at most K colour variants per command."),
    name: str = typer.Option("corpus", "--name", metavar="NAME", help="File name stem."),
) -> None:
    """Write a synthetic command-formula corpus, the colour-substitution expansion of any corpus, or the LTL
    corpus derived from the real RSS 2017 commands; or measure a corpus's crowd-language rates."""
    from ..grounding.ltl_corpus_gen import COLOUR_PROPOSITIONS, GENERATORS, expand_colours, write_corpus
    from ..grounding.ltl_spans import write_spans

    if rates is not None:
        from .ltl_rates import print_rates

        print_rates(rates, json_path)
        return
    if out is None:
        raise typer.BadParameter("give --out DIR for the corpus files", param_hint="'--out'")
    if derive is not None:
        _derive_corpus(derive, out, name)
        return
    if domain is None and expand is None:
        raise typer.BadParameter("give --domain to generate, or --expand DIR to expand a corpus", param_hint="'--domain'")
    if domain is not None and domain not in GENERATORS:
        raise typer.BadParameter(f"{domain!r} is not one of {', '.join(GENERATORS)}", param_hint="'--domain'")
    colours = COLOUR_PROPOSITIONS.get(domain or "", {})
    if colour:
        colours = {}
        for item in colour:
            word, _, props = item.partition("=")
            if not word or not props:
                raise typer.BadParameter(f"{item!r} is not WORD=PROP[,PROP...]", param_hint="'--colour'")
            colours[word.strip().lower()] = tuple(p.strip() for p in props.split(","))
    if expand is not None:
        if not colours:
            raise typer.BadParameter("--expand needs --colour WORD=PROP (or --domain for its colours)",
                                     param_hint="'--colour'")
        pairs = list(zip(*load_corpus(expand)[:2]))
        generated = []
    else:
        generated = GENERATORS[domain](size, seed=seed)
        pairs = [(p.command, p.formula) for p in generated]
    if expand is not None or expanded:
        try:
            pairs = expand_colours(pairs, colours, per_pair, seed)
        except ValueError as err:
            raise typer.BadParameter(str(err), param_hint="'--colour'") from None
    text_path, label_path = write_corpus(pairs, out, name)
    console.print(f"{len(pairs)} commands, {len(set(f for _, f in pairs))} distinct formulas: {text_path}, {label_path}")
    if generated and not expanded:  # colour expansion rewrites the words, so the spans hold only unexpanded
        spans_path = write_spans([(p.command, p.spans) for p in generated], out / f"{name}.spans.jsonl")
        console.print(f"{sum(len(p.spans) for p in generated)} referring-expression spans: {spans_path}")


def _derive_corpus(corpus: Path, out: Path, name: str) -> None:
    from collections import Counter

    from ..grounding.corpus import CorpusError, corpus_warnings
    from ..grounding.dataset import load_multilevel_corpus
    from ..planning.domains.cleanup_binding import BindingError
    from ..grounding.ltl_corpus_gen import write_corpus
    from ..grounding.ltl_from_goals import derive_ltl_pairs

    try:
        with corpus_warnings() as found:
            examples = load_multilevel_corpus(corpus).examples
    except (CorpusError, BindingError) as err:
        _fail(str(err), code=2)
    print_blemishes(found)
    pairs = derive_ltl_pairs(examples)
    if not pairs:
        _fail(f"no command of {corpus} has a goal with an LTL reading (agent or chair in a room)", code=2)
    text_path, label_path = write_corpus([(p.text, p.formula) for p in pairs], out, name)
    console.print(f"{len(pairs)} of {len(examples)} commands have an LTL reading: {text_path}, {label_path}")
    for formula, n in Counter(p.formula for p in pairs).most_common():
        console.print(f"  {n:>5}  {formula}")


def print_ltl_plan(grounding) -> None:
    """``groundplan ground --plan`` for a formula grounding: plan it in its LTL scenario and show the trace;
    exit 1 when the trace does not satisfy the formula (unsatisfiable, or no plan found)."""
    from ..grounding.seq2seq.end_to_end import NoScenarioForFormula, plan_formula

    try:
        scenario, outcome = plan_formula(grounding.spec)
    except NoScenarioForFormula as err:
        _fail(str(err))
    console.print(f"scenario {scenario.name}: {escape(outcome.message)}")
    for i in range(0, len(outcome.actions), 10):
        console.print(f"  {i:>4}  " + " ".join(map(str, outcome.actions[i:i + 10])))
    for first, last, letter in _runs(outcome.letters):
        when = f"t={first}" if first == last else f"t={first}-{last}"
        console.print(f"  {when:>9}  {{{', '.join(sorted(letter))}}}")
    verdict = "[green]satisfies[/green]" if outcome.satisfied else "[red]does not satisfy[/red]"
    console.print(f"the trace {verdict} {escape(str(grounding.spec))}")
    if not outcome.satisfied:
        raise typer.Exit(1)


def _runs(letters: list) -> list[tuple[int, int, frozenset]]:
    """Consecutive steps with the same true propositions, as (first step, last step, propositions)."""
    runs: list[tuple[int, int, frozenset]] = []
    for step, letter in enumerate(letters):
        if runs and runs[-1][2] == letter:
            runs[-1] = (runs[-1][0], step, letter)
        else:
            runs.append((step, step, letter))
    return runs
