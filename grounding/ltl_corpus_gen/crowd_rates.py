"""How often crowd language does what templates do not: the rates the LTL generator's noise is set from.

Pan et al. (ICRA 2023, "Data-efficient learning of natural language to LTL
translators") train on generated commands and test on crowd commands; the
generator transfers when it says things the way the crowd does.
:func:`measure_rates` counts, on any corpus of commands and formulas, the
phenomena the generator imitates: length, words outside a dictionary (the
typos, and what kind of slip each is), politeness and filler, sentences and
commas, rooms named twice (restated goals), rooms named without an article,
commands that give only a route (no coloured room, no object), compass or
screen directions, the colour words used for each room (a word's room read
from the formulas of the commands that name only it) and the words for the
object. ``groundplan ltl-corpus --rates DIR`` prints them;
:data:`.measured.RSS2017_RATES` holds the figures for the real RSS 2017
commands, which the generator's defaults use.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Mapping, Sequence

CANDIDATE_COLOURS = ("red", "pink", "crimson", "maroon", "scarlet", "rose", "magenta", "salmon", "peach", "orange",
                     "green", "lime", "olive", "emerald", "mint", "teal", "blue", "purple", "navy", "violet",
                     "indigo", "lavender", "lilac", "aqua", "cyan", "turquoise", "yellow", "gold", "golden", "brown",
                     "grey", "gray", "white", "black", "beige", "tan")
"""English colour names looked for; which of them name which room is read from the data."""
CANDIDATE_OBJECTS = ("chair", "seat", "stool", "object", "block", "box", "thing", "item", "toy", "backpack", "bag",
                     "dog", "puppy", "doll", "duck", "bear", "cube", "ball", "furniture")
POLITE = ("please", "could you", "can you", "would you", "i want you to", "i need you to", "i would like you to",
          "you should", "robot", "okay", "ok", "thanks", "thank you", "kindly", "now")
SCREEN_DIRECTIONS, COMPASS_DIRECTIONS = ("down", "up", "left", "right"), ("south", "north", "west", "east")
COUNTS = frozenset(("one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "once", "twice"))
LENGTH_BINS = ((1, 5), (6, 10), (11, 15), (16, 20), (21, 30), (31, None))
TYPO_KINDS = ("swap", "drop", "double", "insert", "substitute", "join", "other")
_WORD = re.compile(r"[a-z0-9']+")
_ARTICLES = frozenset(("the", "a", "this", "that"))
_MOTIONS = r"\b(?:go|move|head|walk|come|return|run|proceed) "
_TO_ROOM = rf"(?:the )?(?:{'|'.join(CANDIDATE_COLOURS)}) room"
_PREPOSITIONS = r"(?:to|into|towards|toward|in|back to|through|thru) "


@dataclass(frozen=True)
class CrowdRates:
    """Shares (0..1) of commands, words or mentions, as each field says."""

    commands: int
    mean_words: float
    median_words: float
    length_bins: tuple[tuple[str, float], ...]        # share of commands by words per command
    out_of_dictionary: float                            # share of words
    commands_with_typo: float                           # share of commands with a word outside the dictionary
    typo_kinds: tuple[tuple[str, float], ...]           # share of those words, by the slip that explains them
    polite: float                                       # commands with a politeness or filler phrase
    multi_sentence: float                               # commands with a full stop or semicolon inside
    comma: float                                        # commands with a comma
    room_named_twice: float                             # commands naming one coloured room twice or more
    room_without_article: float                         # "<colour> room" mentions with no article before
    missing_preposition: float                          # "go [the] <colour> room" among motions to a room
    route_only: float                                   # commands naming no coloured room and no object
    object_without_room: float                          # commands naming the object but no coloured room
    door: float                                         # commands naming a door
    screen_directions: float                            # down/up/left/right among all direction words
    counted_directions: float                           # direction words with a count within two words
    directions_per_route: float                         # direction words per route-only command (a mean)
    turns: float                                        # commands that turn ("turn left")
    colour_words: tuple[tuple[str, tuple[tuple[str, float], ...]], ...]  # room colour -> its words' shares
    object_words: tuple[tuple[str, float], ...]         # share of object mentions by noun
    coloured_object: float                              # object mentions with a colour word before

    def to_json(self) -> dict:
        return asdict(self)


def _share(count: int | float, total: int | float) -> float:
    return round(count / total, 4) if total else 0.0


def _shares(counter: Counter) -> tuple[tuple[str, float], ...]:
    total = sum(counter.values())
    return tuple((k, _share(v, total)) for k, v in counter.most_common())


def edit_kind(word: str, known: str) -> str | None:
    """The one slip that turns ``known`` into ``word`` (a key of :data:`TYPO_KINDS`), or None."""
    if len(word) == len(known):
        diff = [i for i, (a, b) in enumerate(zip(word, known)) if a != b]
        if len(diff) == 1:
            return "substitute"
        if len(diff) == 2 and diff[1] == diff[0] + 1 and word[diff[0]] == known[diff[1]] and word[diff[1]] == known[diff[0]]:
            return "swap"
        return None
    if len(word) == len(known) - 1:
        return "drop" if any(known[:i] + known[i + 1:] == word for i in range(len(known))) else None
    if len(word) == len(known) + 1:
        for i in range(len(word)):
            if word[:i] + word[i + 1:] == known:
                doubled = (i > 0 and word[i - 1] == word[i]) or (i + 1 < len(word) and word[i + 1] == word[i])
                return "double" if doubled else "insert"
    return None


def _typo_kind(word: str, dictionary: frozenset[str], known: Sequence[str]) -> str:
    if any(word[:i] in dictionary and word[i:] in dictionary for i in range(2, len(word) - 1)):
        return "join"
    for candidate in known:
        kind = edit_kind(word, candidate)
        if kind is not None:
            return kind
    return "other"


def _colour_words(texts: Sequence[list[str]], formulas: Sequence[str],
                  colour_of_proposition: Mapping[str, str]) -> tuple[tuple[str, tuple[tuple[str, float], ...]], ...]:
    """Each room colour's words and their shares of "<word> room" mentions; a word's colour is the one the formulas
    name in most of the commands where it is the only colour word before "room" (at least 3 such, 60%)."""
    evidence: dict[str, Counter] = {}
    mentions: Counter = Counter()
    for words, formula in zip(texts, formulas):
        named = [w for w, nxt in zip(words, words[1:]) if w in CANDIDATE_COLOURS and nxt in ("room", "rooms")]
        mentions.update(named)
        colours = {colour_of_proposition[t] for t in formula.split() if t in colour_of_proposition}
        if len(set(named)) == 1 and len(colours) == 1:
            evidence.setdefault(named[0], Counter())[colours.pop()] += 1
    by_colour: dict[str, Counter] = {}
    for word, seen in evidence.items():
        colour, n = seen.most_common(1)[0]
        if n >= 3 and n >= 0.6 * sum(seen.values()):
            by_colour.setdefault(colour, Counter())[word] = mentions[word]
    return tuple((c, _shares(by_colour[c])) for c in sorted(by_colour))


def minilm_dictionary() -> frozenset[str]:
    """The whole words of the shipped MiniLM tokenizer's vocabulary (about 23,700), the spelt-right words."""
    from ..embeddings import minilm_package

    vocab = Path(minilm_package("measuring typo rates").__file__).parent / "model" / "vocab.txt"
    return frozenset(w for w in vocab.read_text(encoding="utf-8").split("\n")
                     if w and not w.startswith(("##", "[")) and w.isascii())


def measure_rates(commands: Sequence[str], formulas: Sequence[str], colour_of_proposition: Mapping[str, str],
                  dictionary: frozenset[str]) -> CrowdRates:
    """The rates of :class:`CrowdRates` on a corpus; ``colour_of_proposition`` maps a formula's propositions to
    the colour they name (``R``/``chair_in_red`` -> ``red``), ``dictionary`` holds the words counted as spelt right."""
    if len(commands) != len(formulas) or not commands:
        raise ValueError(f"need as many formulas as commands, and some: {len(commands)} / {len(formulas)}")
    texts = [_WORD.findall(c.lower()) for c in commands]
    lengths = sorted(len(t) for t in texts)
    n = len(texts)
    bins = tuple((f"{lo}+" if hi is None else f"{lo}-{hi}", _share(sum(lo <= k <= (hi or k) for k in lengths), n))
                 for lo, hi in LENGTH_BINS)
    counts = Counter(w for t in texts for w in t)
    known = sorted((w for w, k in counts.items() if k >= 3 and w in dictionary and len(w) >= 3), key=lambda w: -counts[w])
    def misspelt(word: str) -> bool:  # numbers and clitics ("robot 's") are not typos
        return word not in dictionary and not word.isdigit() and not word.startswith("'")

    unknown = [w for t in texts for w in t if misspelt(w)]
    padded = [f" {' '.join(t)} " for t in texts]
    rooms = [[w for w, nxt in zip(t, t[1:]) if w in CANDIDATE_COLOURS and nxt == "room"] for t in texts]
    bare = sum(1 for t in texts for i in range(1, len(t) - 1) if t[i] in CANDIDATE_COLOURS and t[i + 1] == "room"
               and t[i - 1] not in _ARTICLES)
    objects = [(t[i - 1] if i else "", w) for t in texts for i, w in enumerate(t) if w in CANDIDATE_OBJECTS]
    bare_motions = sum(len(re.findall(_MOTIONS + _TO_ROOM, s)) for s in padded)
    motions = bare_motions + sum(len(re.findall(_MOTIONS + _PREPOSITIONS + _TO_ROOM, s)) for s in padded)
    directions = frozenset(SCREEN_DIRECTIONS + COMPASS_DIRECTIONS)
    routes = [t for r, t in zip(rooms, texts) if not r and not any(w in CANDIDATE_OBJECTS for w in t)]
    told = [(t, i) for t in routes for i, w in enumerate(t) if w in directions]
    counted = sum(bool(COUNTS.intersection(t[max(0, i - 2):i + 3])) for t, i in told)
    screen = sum(counts[w] for w in SCREEN_DIRECTIONS)
    compass = sum(counts[w] for w in COMPASS_DIRECTIONS)
    return CrowdRates(
        commands=n, mean_words=round(sum(lengths) / n, 2), median_words=float(lengths[n // 2]), length_bins=bins,
        out_of_dictionary=_share(len(unknown), sum(lengths)),
        commands_with_typo=_share(sum(any(map(misspelt, t)) for t in texts), n),
        typo_kinds=_shares(Counter(_typo_kind(w, dictionary, known) for w in unknown)),
        polite=_share(sum(any(f" {p} " in s for p in POLITE) for s in padded), n),
        multi_sentence=_share(sum(bool(re.search(r"[.;!?]\s*\w", c)) for c in commands), n),
        comma=_share(sum("," in c for c in commands), n),
        room_named_twice=_share(sum(any(k >= 2 for k in Counter(r).values()) for r in rooms), n),
        room_without_article=_share(bare, sum(len(r) for r in rooms)),
        missing_preposition=_share(bare_motions, motions),
        route_only=_share(len(routes), n),
        object_without_room=_share(sum(not r and any(w in CANDIDATE_OBJECTS for w in t) for r, t in zip(rooms, texts)),
                                   n),
        door=_share(sum(any(w.startswith("door") for w in t) for t in texts), n),
        screen_directions=_share(screen, screen + compass),
        counted_directions=_share(counted, len(told)),
        directions_per_route=round(len(told) / len(routes), 2) if routes else 0.0,
        turns=_share(sum("turn" in t for t in texts), n),
        colour_words=_colour_words(texts, formulas, colour_of_proposition),
        object_words=_shares(Counter(w for _, w in objects)),
        coloured_object=_share(sum(before in CANDIDATE_COLOURS for before, _ in objects), len(objects)),
    )
