"""Reading a parallel command-formula corpus for the seq2seq verbs: its blemishes reported, bad input exit 2."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from rich.markup import escape

from ..console import console, fail as _fail


def print_blemishes(found) -> None:
    """The corpus blemishes loading worked around (:mod:`groundplan.grounding.corpus`): the first few
    with file and line, then the count of each kind."""
    from ..grounding.corpus import blemish_counts

    for warning in found[:5]:
        console.print(f"[yellow]warning[/yellow]: {escape(str(warning))}", soft_wrap=True)
    if found:
        console.print("[yellow]corpus blemishes[/yellow]: " +
                      ", ".join(f"{kind} {n}" for kind, n in blemish_counts(found).items()), soft_wrap=True)


def load_corpus(corpus: Path, propositions: Optional[str] = None):
    """Commands, formulas and the declared propositions (``--propositions`` and ``NAME.props``), or exit 2."""
    from ..grounding.corpus import CorpusError, corpus_warnings
    from ..grounding.seq2seq.evaluation import corpus_propositions, load_ltl_corpus
    from ..grounding.seq2seq.propositions import parse_propositions

    try:
        with corpus_warnings() as found:
            declared = corpus_propositions(corpus, parse_propositions(propositions or ""))
            examples = load_ltl_corpus(corpus, declared)
    except CorpusError as err:
        _fail(str(err), code=2)
    print_blemishes(found)
    if declared:
        console.print(f"declared propositions: {' '.join(declared)}")
    return [e.text for e in examples], [e.label for e in examples], declared
