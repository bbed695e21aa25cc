"""A weighted CKY chart parser for CCG with a beam, word skipping and the parser's features.

The linear model of Zettlemoyer and Collins (2005) and Artzi and Zettlemoyer
(2013): a derivation's score is ``w . phi`` with ``phi`` counting

- its lexical entries (``lex|words|constants|template``), their lexemes
  (``lexeme|words|constants``) and templates (``template|name``): the
  factored lexicon's features (Kwiatkowski et al. 2011);
- skipped words (``skip`` and ``skip|word``): crowd-sourced commands carry
  words no entry should explain ("please", "yourself");
- bare-noun type shifts ``N => NP : the f`` (``shift|N->NP``: "move to blue room");
- verbless goals over the whole command (``shift|NP->S|in``, ``shift|NP->S|near``,
  ``shift|PP->S``): ``NP => S : (in agent x)`` or ``(near agent x)`` and
  ``PP => S : (f agent)``, so a command whose verb the lexicon does not know
  ("relocate to the blue room", "robot into green room") still parses;
- co-occurring constant pairs of its logical form (``co|near|chair``),
  scored on the complete parse, so "go to" learns to mean ``near`` before a
  chair and ``in`` before a room.

Each span keeps its ``beam`` best (category, semantics) items (duplicates
merged, the best derivation kept), combined by the CCG rules of
:mod:`.categories`. Parses are the items of category ``S`` over the whole
command, best first; when there is none, the best items over the longest
spans are the closest partial parses.
"""

from __future__ import annotations

import itertools
import re
from collections import Counter
from dataclasses import dataclass
from typing import Mapping

from ...planning.logical_eval import coherent
from ...planning.logical_form import Term, beta_reduce, canonical, constants
from .categories import BACKWARD, COMBINATORS, FORWARD, N, NP, PP, S, Category
from .lexicon import Entry, Lexeme, entries_of

SKIP, SHIFT = "skip", "shift|N->NP"
ROOT_SHIFTS = ("shift|NP->S|in", "shift|NP->S|near", "shift|PP->S")
_WORD = re.compile(r"[a-z0-9]+")


def tokenize(text: str) -> tuple[str, ...]:
    """Lower-case words (letters and digits); punctuation separates them."""
    return tuple(_WORD.findall(text.lower()))


def entry_features(entry: Entry) -> tuple[str, ...]:
    lx = entry.lexeme
    words, consts = " ".join(lx.words), ",".join(lx.constants)
    return (f"lex|{words}|{consts}|{entry.template}", f"lexeme|{words}|{consts}", f"template|{entry.template}")


def skip_features(word: str) -> tuple[str, ...]:
    return (SKIP, f"skip|{word}")


_NOT_PREDICATES = frozenset(("and", "the", "agent"))


def root_features(semantics: Term) -> tuple[str, ...]:
    names = sorted(set(constants(semantics)) - _NOT_PREDICATES)
    return tuple(f"co|{a}|{b}" for a, b in itertools.combinations(names, 2))


class Item:
    """A chart item: a category with semantics (an interned term id) over a span, its best score and how it
    was derived (``("lex", entry)``, ``("skip", word, child)``, ``("shift", child, feature)`` or
    ``(rule, left, right)``)."""

    __slots__ = ("category", "sem", "score", "back", "sign")

    def __init__(self, sign: int, score: float, back: tuple):
        self.category, self.sem = _SIGNS[sign]
        self.sign, self.score, self.back = sign, score, back

    @property
    def semantics(self) -> Term:
        return _TERMS[self.sem]

    def features(self) -> Counter:
        """The feature counts of this item's derivation."""
        counts: Counter = Counter()
        stack = [self]
        while stack:
            item = stack.pop()
            kind = item.back[0]
            if kind == "lex":
                counts.update(entry_features(item.back[1]))
            elif kind == "skip":
                counts.update(skip_features(item.back[1]))
                stack.append(item.back[2])
            elif kind == "shift":
                counts[item.back[2]] += 1
                stack.append(item.back[1])
            else:
                stack.extend(item.back[1:])
        return counts

    def entries(self) -> list[Entry]:
        """The lexical entries of this item's derivation, left to right."""
        if self.back[0] == "lex":
            return [self.back[1]]
        if self.back[0] == "skip":
            return self.back[2].entries()
        if self.back[0] == "shift":
            return self.back[1].entries()
        return self.back[1].entries() + self.back[2].entries()


_THE, _AGENT, _IN, _NEAR = ("c", "the"), ("c", "agent"), ("c", "in"), ("c", "near")
_IDS: dict[Term, int] = {}
_TERMS: list[Term] = []
_SIGN_IDS: dict[tuple, int] = {}
_SIGNS: list[tuple[Category, int]] = []
_COMBINED: dict[tuple, int | None] = {}
_SHIFTED: dict[int, int] = {}
"""Interned terms (a term's id is its index; hashing a nested tuple once, not at every chart lookup), signs
(a category with a term id), the results of combinations already made (keyed by rule and the signs
combined; None where the rule does not apply or the result breaks a sortal constraint) and of bare-noun
shifts; emptied by a new parse once more than :data:`TABLE_LIMIT` terms are held (items of earlier parses
then lose their terms)."""
TABLE_LIMIT = 400_000


def intern(term: Term) -> int:
    found = _IDS.get(term)
    if found is None:
        found = _IDS[term] = len(_TERMS)
        _TERMS.append(term)
    return found


def _sign(category: Category, term: Term) -> int:
    key = (category, intern(term))
    found = _SIGN_IDS.get(key)
    if found is None:
        found = _SIGN_IDS[key] = len(_SIGNS)
        _SIGNS.append(key)
    return found


def _combined(rule: str, lt: Item, rt: Item) -> int | None:
    key = (rule, lt.sign, rt.sign)
    if key in _COMBINED:
        return _COMBINED[key]
    out = COMBINATORS[rule](lt.category, _TERMS[lt.sem], rt.category, _TERMS[rt.sem])
    _COMBINED[key] = sign = None if out is None or not coherent(out[1]) else _sign(*out)
    return sign


@dataclass
class Parse:
    """A complete derivation: its logical form, total score (with the root features) and chart item."""

    semantics: Term
    score: float
    item: Item

    def features(self) -> Counter:
        counts = self.item.features()
        counts.update(root_features(self.semantics))
        return counts


@dataclass
class ChartResult:
    words: tuple[str, ...]
    parses: list[Parse]
    partial: list[tuple[tuple[int, int], Item]]
    """When there is no parse: the best items over the longest spans that have any, best first."""
    cells: dict[tuple[int, int], list[Item]]


def _weigh(weights: Mapping[str, float], features) -> float:
    return sum(weights.get(f, 0.0) for f in features)


def parse(words: tuple[str, ...], lexemes: Mapping[tuple[int, int], list[Lexeme]], weights: Mapping[str, float],
          beam: int, extra: Mapping[tuple[int, int], list[Lexeme]] | None = None,
          base: ChartResult | None = None) -> ChartResult:
    """CKY over ``words`` with the lexemes of each span (and ``extra`` candidates, GENLEX's), beam ``beam``.

    A skipped word attaches to the constituent on its right (at the end of
    the command, on its left), so each skip pattern has one derivation.
    ``base`` is a parse of the same words with the same lexemes, weights and
    beam but no ``extra``: its cells over spans that hold no ``extra`` span
    are reused as they are."""
    n = len(words)
    if base is None and len(_TERMS) > TABLE_LIMIT:
        for table in (_IDS, _TERMS, _SIGN_IDS, _SIGNS, _COMBINED, _SHIFTED):
            table.clear()
    cells: dict[tuple[int, int], list[Item]] = {}
    indexes: dict[tuple[int, int], tuple] = {}
    extra = extra or {}
    for length in range(1, n + 1):
        for i in range(0, n - length + 1):
            j = i + length
            if base is not None and not any(i <= a and b <= j for a, b in extra):
                if (i, j) in base.cells:
                    cells[(i, j)] = base.cells[(i, j)]
                continue
            found: dict[int, tuple] = {}

            def offer(sign, score, back):
                old = found.get(sign)
                if old is None or score > old[0]:
                    found[sign] = (score, back)

            for source in (lexemes, extra):
                for lexeme in source.get((i, j), ()):
                    for entry in entries_of(lexeme):
                        offer(_sign(entry.category, entry.semantics), _weigh(weights, entry_features(entry)),
                              ("lex", entry))
            if length > 1:
                skips = [((i + 1, j), words[i])] + ([((i, j - 1), words[j - 1])] if j == n else [])
                for child_span, word in skips:
                    penalty = _weigh(weights, skip_features(word))
                    for child in cells.get(child_span, ()):
                        offer(child.sign, child.score + penalty, ("skip", word, child))
                for k in range(i + 1, j):
                    left = cells.get((i, k))
                    if left and (k, j) in cells:
                        _combine(left, _index(cells, indexes, (k, j)), offer)
            if found:
                _shift_nouns(found, offer, weights.get(SHIFT, 0.0))
                ranked = sorted(found.items(), key=lambda kv: -kv[1][0])[:beam]
                cells[(i, j)] = [Item(sign, score, back) for sign, (score, back) in ranked]
    parses = []
    for item in cells.get((0, n), ()):
        if item.category == S:
            semantics = item.semantics
            parses.append(Parse(semantics, item.score + _weigh(weights, root_features(semantics)), item))
        elif item.category in (NP, PP):
            for shifted in _root_shifts(item, weights):
                semantics = shifted.semantics
                parses.append(Parse(semantics, shifted.score + _weigh(weights, root_features(semantics)), shifted))
    parses.sort(key=lambda p: -p.score)
    partial = []
    if not parses:
        for length in range(n, 0, -1):
            spans = [(s, cells[s]) for s in cells if s[1] - s[0] == length]
            if spans:
                partial = sorted(((s, it) for s, items in spans for it in items[:3]), key=lambda p: -p[1].score)[:5]
                break
    return ChartResult(words, parses, partial, cells)


def _root_shifts(item: Item, weights: Mapping[str, float]) -> list[Item]:
    """The goals of a verbless command: ``NP => S`` as being in or near it, ``PP => S`` as the agent in it."""
    x = _TERMS[item.sem]
    if item.category == PP:
        shifts = ((ROOT_SHIFTS[2], ("a", x, _AGENT)),)
    else:
        shifts = ((ROOT_SHIFTS[0], ("a", ("a", _IN, _AGENT), x)), (ROOT_SHIFTS[1], ("a", ("a", _NEAR, _AGENT), x)))
    out = []
    for feature, term in shifts:
        term = canonical(beta_reduce(term))
        if coherent(term):
            out.append(Item(_sign(S, term), item.score + weights.get(feature, 0.0), ("shift", item, feature)))
    return out


def _shift_nouns(found: dict, offer, weight: float) -> None:
    """The bare-noun type shift ``N => NP : the f`` ("move to blue room"), feature ``shift|N->NP``."""
    for sign, (score, back) in [kv for kv in found.items() if _SIGNS[kv[0]][0] == N]:
        shifted = _SHIFTED.get(sign)
        if shifted is None:
            shifted = _SHIFTED[sign] = _sign(NP, ("a", _THE, _TERMS[_SIGNS[sign][1]]))
        offer(shifted, score + weight, ("shift", Item(sign, score, back), SHIFT))


def _index(cells: dict, indexes: dict, span: tuple[int, int]) -> tuple[dict, dict, dict]:
    """A cell's items by category, backward functors by argument and forward functors by result (made once
    per cell and parse: a cell is the right side of every split that ends at it)."""
    found = indexes.get(span)
    if found is None:
        by_cat: dict = {}
        back_by_arg: dict = {}
        fwd_by_res: dict = {}
        for r in cells[span]:
            by_cat.setdefault(r.category, []).append(r)
            cat = r.category
            if isinstance(cat, tuple):
                if cat[1] == BACKWARD:
                    back_by_arg.setdefault(cat[2], []).append(r)
                else:
                    fwd_by_res.setdefault(cat[0], []).append(r)
        found = indexes[span] = (by_cat, back_by_arg, fwd_by_res)
    return found


def _combine(left: list[Item], right: tuple[dict, dict, dict], offer) -> None:
    """Every rule over an item of ``left`` and an adjacent item of ``right`` (its :func:`_index`); composition
    only into a goal (``S/PP  PP/NP => S/NP``: composing modifiers only repeats what application derives)."""
    right_by_cat, right_back_by_arg, right_fwd_by_res = right
    for lt in left:
        cat = lt.category
        pairs = [("<", r) for r in right_back_by_arg.get(cat, ())]
        if isinstance(cat, tuple):
            if cat[1] == FORWARD:
                pairs += [(">", r) for r in right_by_cat.get(cat[2], ())]
                if cat[0] == S:
                    pairs += [(">B", r) for r in right_fwd_by_res.get(cat[2], ())]
            elif cat[0] == S:
                pairs += [("<B", r) for r in right_back_by_arg.get(cat[0], ())]
        for rule, rt in pairs:
            key = (rule, lt.sign, rt.sign)
            sign = _COMBINED[key] if key in _COMBINED else _combined(rule, lt, rt)
            if sign is not None:
                offer(sign, lt.score + rt.score, (rule, lt, rt))
