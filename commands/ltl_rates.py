"""``groundplan ltl-corpus --rates DIR``: the crowd-language rates of a command-formula corpus, as a table.

The figures :mod:`groundplan.grounding.ltl_corpus_gen.crowd_rates` measures (length, typos and their kinds,
politeness, sentences, restated rooms, dropped articles and prepositions, routes, colour words per room, object
words), for a real corpus or a generated one, so the two can be set side by side; the generator's defaults are
the figures of ``datasets/cleanup-rss2017-ltl``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from rich import box
from rich.table import Table

from ..console import console, fail as _fail

_LABELS = (
    ("mean_words", "words per command, mean"), ("median_words", "words per command, median"),
    ("out_of_dictionary", "words outside the dictionary"), ("commands_with_typo", "commands with such a word"),
    ("polite", "commands with politeness or filler"), ("multi_sentence", "commands of two or more sentences"),
    ("comma", "commands with a comma"), ("room_named_twice", "commands naming a room twice or more"),
    ("room_without_article", "room mentions with no article"),
    ("missing_preposition", "motions to a room with no preposition"),
    ("route_only", "commands naming no coloured room and no object"),
    ("object_without_room", "commands naming the object but no coloured room"), ("door", "commands naming a door"),
    ("screen_directions", "down/up/left/right among direction words"),
    ("counted_directions", "direction words with a count beside them"),
    ("directions_per_route", "direction words per route-only command"), ("turns", "commands that turn"),
    ("coloured_object", "object mentions with a colour word"),
)


def _percent(value: float) -> str:
    return f"{100 * value:.2f}%"


def print_rates(corpus: Path, json_path: Optional[Path]) -> None:
    from ..grounding.embeddings import EmbeddingError
    from ..grounding.ltl_corpus_gen import CLEANUP_COLOUR_OF
    from ..grounding.ltl_corpus_gen.crowd_rates import measure_rates, minilm_dictionary
    from ..provenance import write_json
    from .ltl_corpus_loading import load_corpus

    commands, formulas, _ = load_corpus(corpus)
    try:
        dictionary = minilm_dictionary()
    except EmbeddingError as err:
        _fail(str(err), code=2)
    rates = measure_rates(commands, formulas, CLEANUP_COLOUR_OF, dictionary)
    table = Table(title=f"crowd-language rates of {corpus} ({rates.commands} commands)", box=box.SIMPLE_HEAD,
                  title_justify="left")
    table.add_column("what")
    table.add_column("rate", justify="right")
    for field, label in _LABELS:
        value = getattr(rates, field)
        table.add_row(label, f"{value:.1f}" if field.endswith(("words", "per_route")) else _percent(value))
    console.print(table)
    shares = Table(title="shares", box=box.SIMPLE_HEAD, title_justify="left")
    shares.add_column("of")
    shares.add_column("shares")
    shares.add_row("commands by words", "  ".join(f"{k}: {_percent(v)}" for k, v in rates.length_bins))
    shares.add_row("typos by slip", "  ".join(f"{k} {_percent(v)}" for k, v in rates.typo_kinds) or "none")
    for colour, words in rates.colour_words:
        shares.add_row(f"words for the {colour} room", "  ".join(f"{w} {_percent(v)}" for w, v in words))
    shares.add_row("words for the object", "  ".join(f"{w} {_percent(v)}" for w, v in rates.object_words) or "none")
    console.print(shares)
    if json_path is not None:
        write_json(json_path, {"corpus": str(corpus), "dictionary": "MiniLM tokenizer whole words",
                               "rates": rates.to_json()})
        console.print(f"rates: {json_path}")
