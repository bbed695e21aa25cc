"""Generating command-formula pairs from weighted patterns, with the crowd's noise and the spans kept.

A pattern is ``(name, colours it needs, relative frequency, builder)``; a
builder takes a :class:`.phrasing.Phrasing`, the colours drawn for it and the
domain's propositions, and returns the command's words (referring
expressions marked) and its prefix formula. :func:`generate` draws patterns
by frequency, adds politeness, applies :func:`.noise.corrupt` and renders the
command with its spans (:mod:`..ltl_spans`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np

from ..ltl_spans import Span, render, tokens_of
from .crowd_rates import CrowdRates
from .noise import corrupt
from .phrasing import Phrasing

Builder = Callable[[Phrasing, Sequence[str], Mapping], tuple[str, str]]
Pattern = tuple[str, int, float, Builder]


@dataclass(frozen=True)
class CommandPair:
    """A command, its prefix formula, the pattern that produced it and its referring expressions' spans."""

    command: str
    formula: str
    pattern: str
    spans: tuple[Span, ...] = ()


def generate(patterns: Sequence[Pattern], colours: Sequence[str], props: Mapping, count: int, seed: int,
             rates: CrowdRates, object_colours: Sequence[str] = ()) -> list[CommandPair]:
    """``count`` pairs drawn from ``patterns`` by frequency, each over a seeded choice of ``colours``."""
    if count < 0:
        raise ValueError(f"count must be non-negative, got {count}")
    rng = np.random.default_rng(seed)
    say = Phrasing(rng, rates, tuple(object_colours))
    weights = np.array([w for _, _, w, _ in patterns], dtype=float)
    pairs = []
    for _ in range(count):
        name, needed, _, build = patterns[int(rng.choice(len(patterns), p=weights / weights.sum()))]
        chosen = [colours[i] for i in rng.permutation(len(colours))[:needed]]
        core, formula = build(say, chosen, props)
        words, referents = tokens_of(say.polite(core))
        command, spans = render(corrupt(rng, words, rates), referents)
        pairs.append(CommandPair(command, formula, name, spans))
    return pairs
