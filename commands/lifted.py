"""The options and steps ``train seq2seq`` and ``eval seq2seq`` share for lifted translation (Lang2LTL).

``--lifted`` trains the referring-expression tagger
(:class:`groundplan.grounding.span_tagger.SpanTagger`) on generated spans
(the commands ``ltl-corpus`` makes for the domain the corpus's formulas use,
or ``--tagger-corpus`` files), prints how well it finds them in held-out
generated commands and in the hand-marked commands shipped in
``datasets/``, and wraps the translator in
:class:`groundplan.grounding.seq2seq.lifted.LiftedTranslator`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional, Sequence

import typer
from rich import box
from rich.markup import escape
from rich.table import Table

from ..console import console, fail

TAGGER_SIZE = 2000
"""Generated commands the tagger trains on by default (and a quarter of that held out to score it)."""

LIFTED_OPTION = typer.Option(False, "--lifted/--unlifted",
                             help="Lifted translation: referring expressions tagged and replaced by placeholders "
                                  "before training and translating, propositions filled back in after.")
TAGGER_CORPUS = typer.Option(None, "--tagger-corpus", metavar="PATH",
                             help="With --lifted: train the tagger on this NAME.spans.jsonl file or the ones in this "
                                  "folder (ltl-corpus --out) instead of generated commands of the corpus's domain.")
TAGGER_VECTORS = typer.Option(True, "--tagger-vectors/--tagger-letters",
                              help="With --lifted: the tagger also reads each word's frozen MiniLM vector (the "
                                   "default: more referents right on hand-marked real commands, README), or only "
                                   "its letters and neighbours (faster).")
READING_DOMAIN = typer.Option(None, "--domain", metavar="NAME",
                              help="With a lifted --model: fill its placeholders with this domain's propositions "
                                   "(cleanup-4room or pick-place; default: the domain it was trained on).")


def hand_marked() -> dict[str, Path]:
    """The hand-marked span files shipped in ``datasets/``, by name."""
    from ..datasets import DATASETS

    return {"real Cleanup (hand-marked)": DATASETS / "referring-expressions" / "rss2017-sample.spans.jsonl",
            "pick-and-place (hand-written)": DATASETS / "pick-place-commands" / "commands.spans.jsonl",
            "pick-and-place events (hand-written)": DATASETS / "pick-place-commands" / "events" /
                                                    "binning-events.spans.jsonl"}


def build_tagger(formulas: Sequence[str], tagger_corpus: Optional[Path], vectors: bool, seed: int,
                 domain: Optional[str] = None):
    """The tagger ``--lifted`` trains (exit 2 when the corpus names no colour proposition or a spans file is bad),
    with its scores printed; returns (tagger, domain, scores)."""
    from ..grounding.lifting import domain_of
    from ..grounding.ltl_corpus_gen import GENERATORS
    from ..grounding.span_evaluation import read_span_rows, tagger_scores
    from ..grounding.span_tagger import SpanTagger, TaggerConfig

    try:
        domain = domain or domain_of(formulas)
    except ValueError as err:
        fail(f"--lifted: {err}", code=2)
    held_out = [(p.command, p.spans) for p in GENERATORS[domain](TAGGER_SIZE // 4, seed=seed + 1)]
    if tagger_corpus is None:
        rows, source = [(p.command, p.spans) for p in GENERATORS[domain](TAGGER_SIZE, seed=seed)], \
            f"{TAGGER_SIZE} generated {domain} commands (seed {seed})"
    else:
        files = sorted(tagger_corpus.glob("*.spans.jsonl")) if tagger_corpus.is_dir() else [tagger_corpus]
        if not files or not all(f.is_file() for f in files):
            fail(f"--tagger-corpus {tagger_corpus}: no NAME.spans.jsonl file there", code=2)
        try:
            rows = [row for f in files for row in read_span_rows(f)]
        except ValueError as err:
            fail(f"--tagger-corpus: {err}", code=2)
        source = f"{len(rows)} commands of {tagger_corpus}"
    try:
        tagger = SpanTagger.fit(rows, TaggerConfig(word_vectors=vectors), seed=seed)
    except ValueError as err:
        fail(f"--tagger-corpus {tagger_corpus}: {err}", code=2)
    sets = {f"held-out generated {domain}": held_out}
    sets.update({name: read_span_rows(path) for name, path in hand_marked().items()})
    scores = {name: tagger_scores(tagger, rows) for name, rows in sets.items()}
    table = Table(title=f"referring-expression tagger, trained on {source}", title_justify="left",
                  box=box.SIMPLE_HEAD)
    for name in ("set", "commands", "span F1", "colour right", "referents exact"):
        table.add_column(name, justify="left" if not table.columns else "right")
    for name, s in scores.items():
        table.add_row(escape(name), str(s["commands"]), f"{100 * s['f1']:.1f}%",
                      f"{100 * s['colour_value_accuracy']:.1f}%", f"{100 * s['referents_exact']:.1f}%")
    console.print(table)
    return tagger, domain, scores


def print_shapes(rows: Sequence[dict]) -> None:
    """Exact match by formula shape (colours lifted): which shapes a model reads."""
    table = Table(title="exact match by formula shape", title_justify="left", box=box.SIMPLE_HEAD)
    for name, justify in (("shape", "left"), ("commands", "right"), ("exact match", "right")):
        table.add_column(name, justify=justify)
    for row in rows:
        table.add_row(escape(row["shape"]), str(row["commands"]), f"{100 * row['accuracy']:.1f}%")
    console.print(table)


def read_in_domain(translator, domain: str, path: Path | str):
    """``--domain``: a lifted translator filling in ``domain``'s propositions (a usage error for any other)."""
    from ..grounding.seq2seq.lifted import LiftedTranslator

    if not isinstance(translator, LiftedTranslator):
        raise typer.BadParameter(f"{path} is not lifted (train seq2seq --lifted): its propositions are fixed",
                                 param_hint="'--domain'")
    try:
        return translator.reading(domain)
    except ValueError as err:
        raise typer.BadParameter(str(err), param_hint="'--domain'") from None
