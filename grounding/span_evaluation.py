"""How well a referring-expression tagger finds the spans of commands marked by hand or by the generator.

Spans files are ``ltl-corpus --out``'s ``NAME.spans.jsonl`` (:func:`.ltl_spans.write_spans`): one JSON line per
command. :func:`tagger_scores` compares a :class:`.span_tagger.SpanTagger`'s spans with them the way lifting
needs them (:mod:`.lifting`): the spans' word boundaries and kinds, their colours, and each command's referents.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Sequence

from .lifting import COLOUR_KINDS
from .ltl_spans import Span
from .span_tagger import SpanRow, SpanTagger, words_of


def read_span_rows(path: str | Path) -> list[SpanRow]:
    """The commands and spans of a ``NAME.spans.jsonl`` file (:func:`.ltl_spans.write_spans`'s format); a bad line
    raises ValueError naming the file and line."""
    rows = []
    for number, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            data = json.loads(line)
            rows.append((str(data["command"]), tuple(Span(int(s["start"]), int(s["end"]), str(s["kind"]),
                                                          str(s["value"])) for s in data["spans"])))
        except (ValueError, KeyError, TypeError) as err:
            raise ValueError(f"{path}:{number}: not a spans line ({type(err).__name__}: {err})") from None
    return rows


def referents(spans: Sequence[Span]) -> tuple[str, ...]:
    """The distinct colours of the colour spans, in order of appearance: what lifting numbers the placeholders by."""
    return tuple(dict.fromkeys(s.value for s in sorted(spans, key=lambda s: s.start) if s.kind in COLOUR_KINDS))


def tagger_scores(tagger: SpanTagger, rows: Sequence[SpanRow]) -> dict:
    """Against gold ``rows``: span precision, recall and F1 (the same first and last word and kind), the share of
    gold colour spans found with the right colour (any overlap), and the share of commands whose referents
    (:func:`referents`) come out exactly right."""
    found = gold = matched = coloured = coloured_right = commands_right = 0
    for text, spans in rows:
        located = words_of(text)
        predicted = tagger.spans(text)

        def key(span: Span) -> tuple:
            inside = [i for i, (s, e, _) in enumerate(located) if span.start < e and s < span.end]
            return (inside[0], inside[-1], span.kind) if inside else (-1, -1, span.kind)

        found, gold = found + len(predicted), gold + len(spans)
        matched += len({key(s) for s in predicted} & {key(s) for s in spans})
        for span in spans:
            if span.kind in COLOUR_KINDS:
                coloured += 1
                coloured_right += any(p.start < span.end and span.start < p.end and p.value == span.value
                                      for p in predicted)
        commands_right += referents(predicted) == referents(spans)
    precision, recall = matched / found if found else 1.0, matched / gold if gold else 1.0
    return {"commands": len(rows), "spans": gold, "precision": precision, "recall": recall,
            "f1": 2 * precision * recall / (precision + recall) if precision + recall else 0.0,
            "colour_value_accuracy": coloured_right / coloured if coloured else 1.0,
            "referents_exact": commands_right / len(rows) if rows else 1.0}
