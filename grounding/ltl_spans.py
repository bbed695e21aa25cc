"""Referring-expression spans of generated commands, kept right while the words are corrupted.

A lifted translator (Lang2LTL, Liu et al. CoRL 2023) first finds the
referring expressions of a command ("the pink room", "the seat", "the red
blocks"), replaces them with placeholders, translates, and fills the
propositions back in. Its tagger learns from the spans the generator
records: a template marks each referring expression with :func:`mark`, the
marked text becomes :class:`Token` words that remember their expression
(:func:`tokens_of`), the noise of :mod:`.ltl_corpus_gen` (filler, typos,
dropped words) edits the token list, and :func:`render` joins the words and
reads each expression's character offsets off the final text. A span whose
words were misspelt covers the misspelt words; a dropped word inside a span
shrinks it.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

SPAN_KINDS = ("room", "object", "colour")
"""``room``: a room named by its colour (value: the colour); ``object``: the chair (value ``chair``);
``colour``: a colour group of blocks ("the red ones", value: the colour)."""

_OPEN, _VALUE, _BODY, _CLOSE = "\x01", "\x04", "\x02", "\x03"  # none of them whitespace to str.split
_MARKER = re.compile(f"({_OPEN}[^{_BODY}]*{_BODY}|{_CLOSE})")
_ATTACHED = frozenset(",.;:!?")


@dataclass(frozen=True)
class Span:
    """Characters ``start:end`` of a command are a referring expression of ``kind`` naming ``value``."""

    start: int
    end: int
    kind: str
    value: str

    def text(self, command: str) -> str:
        return command[self.start:self.end]

    def to_json(self) -> dict:
        return {"start": self.start, "end": self.end, "kind": self.kind, "value": self.value}


@dataclass(frozen=True)
class Token:
    """One word of a command being built, and the index of the referring expression it belongs to."""

    text: str
    referent: int | None = None


def mark(kind: str, value: str, text: str) -> str:
    """``text`` marked as a referring expression, for :func:`tokens_of` to find in a template's output."""
    if kind not in SPAN_KINDS:
        raise ValueError(f"span kind {kind!r} is not one of {', '.join(SPAN_KINDS)}")
    return f"{_OPEN}{kind}{_VALUE}{value}{_BODY}{text}{_CLOSE}"


def tokens_of(marked: str) -> tuple[list[Token], list[tuple[str, str]]]:
    """The words of a marked text and its referents ((kind, value) per marked expression, in order)."""
    tokens: list[Token] = []
    referents: list[tuple[str, str]] = []
    current: int | None = None
    for piece in _MARKER.split(marked):
        if piece.startswith(_OPEN):
            if current is not None:
                raise ValueError(f"nested referring expressions in {marked!r}")
            kind, _, value = piece[1:-1].partition(_VALUE)
            referents.append((kind, value))
            current = len(referents) - 1
        elif piece == _CLOSE:
            current = None
        else:
            tokens.extend(Token(word, current) for word in _words(piece))
    return tokens, referents


def _words(text: str) -> list[str]:
    """Whitespace words, a leading or trailing comma split off as its own word."""
    out = []
    for word in text.split():
        head = word.lstrip(",")
        if head != word:
            out.append(",")
        if head.endswith(",") and head.strip(","):
            out.extend((head.rstrip(","), ","))
        elif head:
            out.append(head)
    return out


def render(tokens: Sequence[Token], referents: Sequence[tuple[str, str]]) -> tuple[str, tuple[Span, ...]]:
    """The command text (punctuation attached to the word before it) and the spans of its referents."""
    parts: list[str] = []
    length = 0
    bounds: dict[int, list[int]] = {}
    for token in tokens:
        attached = token.text in _ATTACHED and parts
        if parts and not attached:
            parts.append(" ")
            length += 1
        start = length
        parts.append(token.text)
        length += len(token.text)
        if token.referent is not None:
            bounds.setdefault(token.referent, [start, length])[1] = length
    spans = tuple(Span(start, end, *referents[r]) for r, (start, end) in sorted(bounds.items(), key=lambda kv: kv[1]))
    return "".join(parts), spans


def spans_overlap(spans: Sequence[Span]) -> bool:
    ordered = sorted(spans, key=lambda s: s.start)
    return any(a.end > b.start for a, b in zip(ordered, ordered[1:]))


def write_spans(rows: Iterable[tuple[str, Sequence[Span]]], path: str | Path) -> Path:
    """One JSON line per command: ``{"command": ..., "spans": [{start, end, kind, value, text}, ...]}``."""
    path = Path(path)
    lines = []
    for command, spans in rows:
        entries = [{**s.to_json(), "text": s.text(command)} for s in spans]
        lines.append(json.dumps({"command": command, "spans": entries}, ensure_ascii=False))
    path.write_text("".join(line + "\n" for line in lines), encoding="utf-8")
    return path
