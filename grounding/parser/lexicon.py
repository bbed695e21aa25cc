"""A factored CCG lexicon: lexemes x templates (Kwiatkowski et al., EMNLP 2011), the seed, and GENLEX.

A *lexeme* is a word sequence with a tuple of ontology constants
(``("purple",), ("blue",)``); a *template* is a category with semantics
whose slots ``#0``, ``#1`` take constants of given kinds (``N/N : lambda f.
lambda x. (and (f x) (#0 x))`` takes one unary predicate). Every lexeme
pairs with every template whose slots its constants fit, so a word learned
as an adjective also works as a noun: the factoring is what lets 407
commands cover phrasings they never showed together.

GENLEX (Zettlemoyer and Collins 2005, in the template form of Artzi and
Zettlemoyer 2013): the candidate lexemes of a command are its word n-grams
(``n <= MAX_NGRAM``) with every constant tuple of every template's slot
kinds; the learner (:mod:`.learning`) keeps those that lead to valid parses.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass
from typing import Iterable

from ...planning.logical_eval import RELATIONS, SUPERLATIVES, UNARY, signature
from ...planning.logical_form import LogicError, Term, canonical, parse_term, type_of
from .categories import Category, category_text, parse_category, semantic_type

MAX_NGRAM = 2
SLOT_KINDS = {"unary": UNARY, "relation": RELATIONS, "superlative": SUPERLATIVES}
_KIND_OF = {c: kind for kind, names in SLOT_KINDS.items() for c in names}


@dataclass(frozen=True)
class Template:
    """A category and semantics with typed slots; ``slots`` are the kinds of constants it takes."""

    name: str
    category: Category
    semantics: str
    slots: tuple[str, ...]

    def instantiate(self, constants: tuple[str, ...]) -> Term:
        return _instantiate(self.semantics, constants)


@functools.lru_cache(maxsize=None)
def _instantiate(semantics: str, constants: tuple[str, ...]) -> Term:
    text = semantics
    for i, c in enumerate(constants):
        text = text.replace(f"#{i}", c)
    return canonical(parse_term(text))


def _t(name: str, category: str, semantics: str, *slots: str) -> Template:
    return Template(name, parse_category(category), semantics, slots)


TEMPLATES = (
    _t("noun", "N", "#0", "unary"),
    _t("adjective", "N/N", "(lambda $0 <e,t> (lambda $1 e (and ($0 $1) (#0 $1))))", "unary"),
    _t("determiner", "NP/N", "(lambda $0 <e,t> (the $0))"),
    _t("superlative", "NP/N", "(lambda $0 <e,t> (#0 $0))", "superlative"),
    _t("preposition", "PP/NP", "(lambda $0 e (lambda $1 e (#0 $1 $0)))", "relation"),
    _t("verb", "S/PP", "(lambda $0 <e,t> ($0 agent))"),
    _t("verb_np", "S/NP", "(lambda $0 e (#0 agent $0))", "relation"),
    _t("transitive", "(S/PP)/NP", "(lambda $0 e (lambda $1 <e,t> ($1 $0)))"),
    _t("postmodifier", "(N\\N)/NP", "(lambda $0 e (lambda $1 <e,t> (lambda $2 e (and ($1 $2) (#0 $2 $0)))))",
       "relation"),
    _t("postmodifier_inverse", "(N\\N)/NP",
       "(lambda $0 e (lambda $1 <e,t> (lambda $2 e (and ($1 $2) (#0 $0 $2)))))", "relation"),
    _t("conjunction", "(S\\S)/S", "(lambda $0 t (lambda $1 t (and $1 $0)))"),
)
"""The templates of Cleanup commands: nouns and adjectives over the unary predicates, ``the`` and the
superlatives, a relation as a preposition ("next to"), as a verb phrase ("go to") or as a modifier of a noun
("the room with the chair" = ``in`` with its arguments swapped), a verb over a prepositional phrase, a
transitive verb ("move the chair to ..."), and ``and`` between goals."""


@dataclass(frozen=True, order=True)
class Lexeme:
    words: tuple[str, ...]
    constants: tuple[str, ...]

    def __str__(self) -> str:
        return f"{' '.join(self.words)} := [{', '.join(self.constants)}]"


@dataclass(frozen=True)
class Entry:
    """One lexical entry: a lexeme in a template, with its category and semantics."""

    lexeme: Lexeme
    template: str
    category: Category
    semantics: Term


def fits(lexeme: Lexeme, template: Template) -> bool:
    return (len(lexeme.constants) == len(template.slots)
            and all(_KIND_OF.get(c) == k for c, k in zip(lexeme.constants, template.slots)))


@functools.lru_cache(maxsize=None)
def entries_of(lexeme: Lexeme) -> tuple[Entry, ...]:
    """Every entry the lexeme makes with the templates its constants fit."""
    return tuple(Entry(lexeme, t.name, t.category, t.instantiate(lexeme.constants))
                 for t in TEMPLATES if fits(lexeme, t))


def _seed() -> tuple[Lexeme, ...]:
    words = {"room": "room", "rooms": "room", "door": "door", "doorway": "door", "block": "block",
             "chair": "chair", "basket": "basket", "box": "box", "red": "red", "green": "green", "blue": "blue",
             "yellow": "yellow", "large": "large", "small": "small"}
    out = [Lexeme((w,), (c,)) for w, c in words.items()]
    out += [Lexeme(("the",), ()), Lexeme(("the", "largest"), ("argmax",)), Lexeme(("the", "smallest"), ("argmin",))]
    out += [Lexeme(("go", "to"), ("in",)), Lexeme(("move", "to"), ("in",)),
            Lexeme(("go", "to"), ("near",)), Lexeme(("move", "to"), ("near",))]
    prepositions = {("to",): "in", ("in",): "in", ("into",): "in", ("next", "to"): "near", ("near",): "near",
                    ("left", "of"): "left_of", ("right", "of"): "right_of"}
    out += [Lexeme(w, (c,)) for w, c in prepositions.items()]
    out += [Lexeme((w,), ()) for w in ("go", "move", "and")]
    return tuple(out)


SEED = _seed()
"""The seed lexicon: Williams et al.'s nouns, colour adjectives, "the", "the largest", "the smallest", and
"go to" / "move to" as being in or near what follows; with 407 commands instead of their 1,619, also the
spatial prepositions ("to", "into", "next to", "left of", ...) and "go", "move", "and" (each a lexeme
without constants: its templates, verb or conjunction, are told apart by the weights)."""


def check_templates() -> None:
    """Every template's semantics has its category's type for some fitting constants (:class:`LogicError`)."""
    for t in TEMPLATES:
        constants = tuple(SLOT_KINDS[k][0] for k in t.slots)
        got = type_of(t.instantiate(constants), signature)
        if got != semantic_type(t.category):
            raise LogicError(f"template {t.name} ({category_text(t.category)}) has semantics of type {got}")


def candidate_lexemes(words: tuple[str, ...], max_ngram: int = MAX_NGRAM) -> dict[tuple[int, int], list[Lexeme]]:
    """GENLEX's candidates per span ``(i, j)``: the n-gram with every constant tuple some template takes."""
    tuples = [()] + [(c,) for kind in ("unary", "relation", "superlative") for c in SLOT_KINDS[kind]]
    return {(i, j): [Lexeme(words[i:j], cs) for cs in tuples]
            for i in range(len(words)) for j in range(i + 1, min(len(words), i + max_ngram) + 1)}


class Lexicon:
    """The learned lexemes, indexed by their words."""

    def __init__(self, lexemes: Iterable[Lexeme] = ()):
        self.by_words: dict[tuple[str, ...], set[Lexeme]] = {}
        for lexeme in lexemes:
            self.add(lexeme)

    def add(self, lexeme: Lexeme) -> bool:
        """Add a lexeme; False if it was there already."""
        known = self.by_words.setdefault(lexeme.words, set())
        if lexeme in known:
            return False
        known.add(lexeme)
        return True

    def __len__(self) -> int:
        return sum(len(v) for v in self.by_words.values())

    def lexemes(self) -> list[Lexeme]:
        return sorted(itertools.chain.from_iterable(self.by_words.values()))

    def spans(self, words: tuple[str, ...]) -> dict[tuple[int, int], list[Lexeme]]:
        """The known lexemes of every n-gram of ``words``."""
        longest = max((len(w) for w in self.by_words), default=1)
        out = {}
        for i in range(len(words)):
            for j in range(i + 1, min(len(words), i + longest) + 1):
                found = self.by_words.get(words[i:j])
                if found:
                    out[(i, j)] = sorted(found)
        return out

