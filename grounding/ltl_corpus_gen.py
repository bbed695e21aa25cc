"""Synthetic command-formula corpora for LTL grounding, and colour-substitution expansion.

Stand-ins for the crowd-sourced corpora of Gopalan et al. (RSS 2018,
dissertation ch. 5), which are not shipped: commands are composed from
phrase pools (verbs, room nouns, connectives, openers, polite endings, word
order variants, the odd typo) for the patterns the paper collected, each
paired with its prefix formula:

- Cleanup World, four rooms and a chair (:mod:`groundplan.planning.domains.cleanup_4room`):
  goal ``F B``; sequence ``F & B F C``; three-room sequence; via a room
  ``F & C F B``; via one of two rooms ``F & | R C F B``; avoidance
  ``& F B G ! R``; avoid until arrival ``U ! R B``; via and avoid; patrol
  between two rooms ``F & B F & C F & B F C``; the chair to a room
  ``F chair_in_blue``, then on to another room.
- Pick-and-place (dissertation 5.3.2, :mod:`groundplan.planning.domains.pick_place`):
  patrol-and-bin ``G F & S A`` and ``G & U S ! A F A``, all-but-colour
  ``& G F & S N_red G ! binned_red``, and scanning ``G F S``.

:func:`expand_colours` is the published augmentation for any corpus: every
colour word of a command and its proposition in the formula are swapped
consistently under each permutation of the colours.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, Mapping, Sequence

import numpy as np

from ..planning.domains import cleanup_4room, pick_place
from .ltl_spans import Span, Token, mark, render, tokens_of
from .seq2seq.vocabulary import tokenize_command


@dataclass(frozen=True)
class CommandPair:
    """A command, its prefix formula, the pattern that produced it and its referring expressions' spans."""

    command: str
    formula: str
    pattern: str
    spans: tuple[Span, ...] = ()


CLEANUP_ROOM_PROPOSITIONS = {colour: proposition for _, colour, proposition in cleanup_4room.ROOMS}
CLEANUP_CHAIR_PROPOSITIONS = {colour: f"chair_in_{colour}" for colour in CLEANUP_ROOM_PROPOSITIONS}
PICK_PLACE_SCANNED, PICK_PLACE_ALL_BINNED = "S", "A"
PICK_PLACE_ALL_BUT = {colour: f"N_{colour}" for colour in pick_place.COLOURS}
PICK_PLACE_BINNED = {colour: f"binned_{colour}" for colour in pick_place.COLOURS}

_OPENERS = ("", "", "", "", "please", "robot,", "can you", "i want you to", "now", "okay robot,", "could you",
            "you should", "i need you to", "go ahead and")
_ENDINGS = ("", "", "", "", "please", "now", "thanks", "quickly", "as soon as you can", "right away")
_GO = ("go to", "move to", "head to", "walk to", "navigate to", "enter", "get to", "make your way to",
       "travel to", "go into", "proceed to", "drive to", "visit", "reach", "find your way to")
_ROOM = ("room", "room", "room", "area", "region", "zone", "space")
_THEN = ("then", "and then", "after that", "and after that", "then go to", "and next", "followed by",
         "before heading to", "and afterwards", ", then")
_VIA = ("through", "via", "by way of", "passing through", "going through", "by going through", "across")
_AVOID_CLAUSE = ("but avoid", "while avoiding", "without entering", "but stay out of", "and never enter",
                 "but do not go into", "and keep away from", "without going through", "but don't enter",
                 "and stay away from", "avoiding", "never going into")
_AVOID_LEAD = ("avoid", "stay out of", "do not enter", "never enter", "keep away from", "don't go into",
               "steer clear of")
_UNTIL = ("stay out of {a} until you reach {g}", "do not enter {a} before you get to {g}",
          "avoid {a} until you are in {g}", "keep out of {a} until you have reached {g}",
          "don't go into {a} until you reach {g}")
_EITHER = ("either {a} or {b}", "{a} or {b}", "one of {a} and {b}", "{a} or else {b}")


def _pick(rng: np.random.Generator, options: Sequence[str]) -> str:
    return options[int(rng.integers(len(options)))]


def _room(rng: np.random.Generator, colour: str) -> str:
    noun = _pick(rng, _ROOM)
    form = int(rng.integers(5))
    if form == 0:
        text = f"{colour} {noun}"
    elif form == 1:
        text = f"the {noun} that is {colour}"
    else:
        text = f"the {colour} {noun}"
    return mark("room", colour, text)


def _sentence(rng: np.random.Generator, core: str) -> tuple[list[Token], list[tuple[str, str]]]:
    return tokens_of(" ".join(p for p in (_pick(rng, _OPENERS), core, _pick(rng, _ENDINGS)) if p))


def _typo(rng: np.random.Generator, words: list[Token], rate: float) -> list[Token]:
    """With probability ``rate``, swap two adjacent letters of one longer word (as people type)."""
    if rng.random() >= rate:
        return words
    long_words = [i for i, w in enumerate(words) if len(w.text) >= 5 and w.text.isalpha()]
    if not long_words:
        return words
    i = long_words[int(rng.integers(len(long_words)))]
    j = int(rng.integers(1, len(words[i].text) - 2))
    w = words[i].text
    return words[:i] + [Token(w[:j] + w[j + 1] + w[j] + w[j + 2:], words[i].referent)] + words[i + 1:]


# --------------------------------------------------------------------------- Cleanup World patterns

def _cleanup_goal(rng, colours, props):
    (g,) = colours
    core = _pick(rng, (f"{_pick(rng, _GO)} {_room(rng, g)}", f"end up in {_room(rng, g)}",
                       f"go into {_room(rng, g)} and stay there", f"make sure you end up in {_room(rng, g)}"))
    return core, f"F {props[g]}"


def _cleanup_sequence(rng, colours, props):
    a, b = colours
    core = _pick(rng, (f"{_pick(rng, _GO)} {_room(rng, a)} {_pick(rng, _THEN)} {_room(rng, b)}",
                       f"first {_pick(rng, _GO)} {_room(rng, a)} and then {_pick(rng, _GO)} {_room(rng, b)}",
                       f"{_pick(rng, _GO)} {_room(rng, b)} after you {_pick(rng, _GO)} {_room(rng, a)}",
                       f"visit {_room(rng, a)} and {_room(rng, b)} in that order"))
    return core, f"F & {props[a]} F {props[b]}"


def _cleanup_three(rng, colours, props):
    a, b, c = colours
    core = (f"{_pick(rng, _GO)} {_room(rng, a)} {_pick(rng, _THEN)} {_room(rng, b)} "
            f"{_pick(rng, ('and finally', 'then', 'and lastly', 'and then'))} {_room(rng, c)}")
    return core, f"F & {props[a]} F & {props[b]} F {props[c]}"


def _cleanup_via(rng, colours, props):
    goal, via = colours
    core = _pick(rng, (f"{_pick(rng, _GO)} {_room(rng, goal)} {_pick(rng, _VIA)} {_room(rng, via)}",
                       f"{_pick(rng, _VIA)} {_room(rng, via)}, {_pick(rng, _GO)} {_room(rng, goal)}",
                       f"pass through {_room(rng, via)} on your way to {_room(rng, goal)}",
                       f"{_pick(rng, _GO)} {_room(rng, goal)} but go through {_room(rng, via)} first"))
    return core, f"F & {props[via]} F {props[goal]}"


def _cleanup_via_either(rng, colours, props):
    goal, a, b = colours
    either = _pick(rng, _EITHER).format(a=_room(rng, a), b=_room(rng, b))
    core = _pick(rng, (f"{_pick(rng, _GO)} {_room(rng, goal)} {_pick(rng, _VIA)} {either}",
                       f"{_pick(rng, ('go through', 'pass through', 'use'))} {either} to {_pick(rng, _GO)} "
                       f"{_room(rng, goal)}"))
    return core, f"F & | {props[a]} {props[b]} F {props[goal]}"


def _cleanup_avoid(rng, colours, props):
    goal, avoid = colours
    core = _pick(rng, (f"{_pick(rng, _GO)} {_room(rng, goal)} {_pick(rng, _AVOID_CLAUSE)} {_room(rng, avoid)}",
                       f"{_pick(rng, _AVOID_LEAD)} {_room(rng, avoid)} and {_pick(rng, _GO)} {_room(rng, goal)}",
                       f"{_pick(rng, _AVOID_LEAD)} {_room(rng, avoid)} while you {_pick(rng, _GO)} "
                       f"{_room(rng, goal)}"))
    return core, f"& F {props[goal]} G ! {props[avoid]}"


def _cleanup_until(rng, colours, props):
    goal, avoid = colours
    return _pick(rng, _UNTIL).format(a=_room(rng, avoid), g=_room(rng, goal)), f"U ! {props[avoid]} {props[goal]}"


def _cleanup_via_avoid(rng, colours, props):
    goal, via, avoid = colours
    core = (f"{_pick(rng, _GO)} {_room(rng, goal)} {_pick(rng, _VIA)} {_room(rng, via)} "
            f"{_pick(rng, _AVOID_CLAUSE)} {_room(rng, avoid)}")
    return core, f"& F & {props[via]} F {props[goal]} G ! {props[avoid]}"


def _cleanup_patrol(rng, colours, props):
    a, b = colours
    core = _pick(rng, (f"go back and forth between {_room(rng, a)} and {_room(rng, b)} twice",
                       f"patrol between {_room(rng, a)} and {_room(rng, b)} two times",
                       f"{_pick(rng, _GO)} {_room(rng, a)} and {_room(rng, b)}, then do it again",
                       f"visit {_room(rng, a)} then {_room(rng, b)} and repeat that once"))
    pa, pb = props[a], props[b]
    return core, f"F & {pa} F & {pb} F & {pa} F {pb}"


_CHAIR = tuple(mark("object", "chair", c) for c in ("the chair", "the chair", "the seat"))
_TAKE = ("take", "bring", "push", "move", "carry", "get")


def _cleanup_chair(rng, colours, props):
    (g,) = colours
    core = _pick(rng, (f"{_pick(rng, _TAKE)} {_pick(rng, _CHAIR)} to {_room(rng, g)}",
                       f"put {_pick(rng, _CHAIR)} in {_room(rng, g)}",
                       f"{_pick(rng, _CHAIR)} belongs in {_room(rng, g)}, {_pick(rng, _TAKE)} it there"))
    return core, f"F {props['chair'][g]}"


def _cleanup_chair_then(rng, colours, props):
    g, then = colours
    core = (f"{_pick(rng, _TAKE)} {_pick(rng, _CHAIR)} to {_room(rng, g)} {_pick(rng, _THEN)} "
            f"{_room(rng, then)}")
    return core, f"F & {props['chair'][g]} F {props[then]}"


# (pattern, colours it needs, relative frequency, builder)
CLEANUP_PATTERNS = (
    ("goal", 1, 3, _cleanup_goal),
    ("sequence", 2, 2, _cleanup_sequence),
    ("sequence3", 3, 1, _cleanup_three),
    ("via", 2, 2, _cleanup_via),
    ("via-either", 3, 1, _cleanup_via_either),
    ("avoid", 2, 3, _cleanup_avoid),
    ("avoid-until", 2, 1, _cleanup_until),
    ("via-avoid", 3, 1, _cleanup_via_avoid),
    ("patrol", 2, 1, _cleanup_patrol),
    ("chair", 1, 2, _cleanup_chair),
    ("chair-then", 2, 1, _cleanup_chair_then),
)


# --------------------------------------------------------------------------- pick-and-place patterns

_BLOCKS = ("blocks", "cubes", "objects", "items", "things")
_BIN = ("the bin", "the basket", "the box", "the container")
_PUT = ("put", "place", "drop", "move", "bring")
_PUTTING = ("putting", "placing", "dropping", "moving", "bringing")
_SCAN = ("scan the table", "watch the table", "look at the table", "keep scanning the table",
         "monitor the table", "check the table")
_EXCEPT = (("except", "the {c} ones"), ("but not", "the {c} ones"), ("other than", "the {c} ones"),
           ("that are not", "{c}"), ("except", "{c} ones"), ("but leave", "the {c} ones"),
           ("apart from", "the {c} ones"))  # (words before, the colour group)


def _group(colour: str, text: str) -> str:
    return mark("colour", colour, text)


def _all_blocks(rng) -> str:
    return _pick(rng, (f"all the {_pick(rng, _BLOCKS)}", f"every {_pick(rng, _BLOCKS[:4])[:-1]}",
                       f"all {_pick(rng, _BLOCKS)}", f"each {_pick(rng, _BLOCKS[:4])[:-1]}"))


def _pick_place_patrol(rng, colours, props):
    core = _pick(rng, (f"{_pick(rng, _SCAN)} and {_pick(rng, _PUT)} {_all_blocks(rng)} you find in {_pick(rng, _BIN)}",
                       f"keep {_pick(rng, _PUTTING)} {_all_blocks(rng)} that appear into {_pick(rng, _BIN)}",
                       f"whenever a block shows up, {_pick(rng, _PUT)} it in {_pick(rng, _BIN)}",
                       f"{_pick(rng, _SCAN)} for {_pick(rng, _BLOCKS)} and bin {_all_blocks(rng)}"))
    s, a = props["scanned"], props["all"]
    return core, f"G F & {s} {a}"


def _pick_place_scan_until(rng, colours, props):
    core = _pick(rng, (f"always {_pick(rng, _SCAN)} until a block shows up, then {_pick(rng, _PUT)} it in "
                       f"{_pick(rng, _BIN)}",
                       f"keep scanning until there is a block to bin, and bin {_all_blocks(rng)}",
                       f"scan while {_pick(rng, _BIN)} is missing blocks and eventually bin {_all_blocks(rng)}"))
    s, a = props["scanned"], props["all"]
    return core, f"G & U {s} ! {a} F {a}"


def _pick_place_all_but(rng, colours, props):
    (c,) = colours
    before, group = _EXCEPT[int(rng.integers(len(_EXCEPT)))]
    except_ = f"{before} {_group(c, group.format(c=c))}"
    core = _pick(rng, (f"{_pick(rng, _SCAN)} and {_pick(rng, _PUT)} {_all_blocks(rng)} {except_} in {_pick(rng, _BIN)}",
                       f"keep {_pick(rng, _PUTTING)} {_all_blocks(rng)} {except_} into {_pick(rng, _BIN)}",
                       f"bin every block you see {except_}",
                       f"{_pick(rng, _PUT)} everything but {_group(c, f'the {c} {_pick(rng, _BLOCKS)}')} in {_pick(rng, _BIN)} "
                       "as they arrive"))
    s, n, binned = props["scanned"], props["all_but"][c], props["binned"][c]
    return core, f"& G F & {s} {n} G ! {binned}"


def _pick_place_never(rng, colours, props):
    (c,) = colours
    core = _pick(rng, (f"never put {_group(c, f'a {c} block')} in {_pick(rng, _BIN)}",
                       f"do not ever {_pick(rng, _PUT)} {_group(c, f'{c} {_pick(rng, _BLOCKS)}')} into "
                       f"{_pick(rng, _BIN)}",
                       f"keep {_group(c, f'{c} {_pick(rng, _BLOCKS)}')} out of {_pick(rng, _BIN)}"))
    return core, f"G ! {props['binned'][c]}"


def _pick_place_scan(rng, colours, props):
    core = _pick(rng, ("keep scanning the table", "scan the table over and over", "keep watching the table",
                       "never stop scanning"))
    return core, f"G F {props['scanned']}"


PICK_PLACE_PATTERNS = (
    ("patrol-and-bin", 0, 3, _pick_place_patrol),
    ("scan-until", 0, 2, _pick_place_scan_until),
    ("all-but-colour", 1, 4, _pick_place_all_but),
    ("never-bin-colour", 1, 1, _pick_place_never),
    ("scan", 0, 1, _pick_place_scan),
)


# --------------------------------------------------------------------------- generation

def _generate(patterns, colours: Sequence[str], props, count: int, seed: int, typo_rate: float) -> list[CommandPair]:
    if count < 0:
        raise ValueError(f"count must be non-negative, got {count}")
    rng = np.random.default_rng(seed)
    weights = np.array([w for _, _, w, _ in patterns], dtype=float)
    pairs = []
    for _ in range(count):
        name, needed, _, build = patterns[int(rng.choice(len(patterns), p=weights / weights.sum()))]
        chosen = [colours[i] for i in rng.permutation(len(colours))[:needed]]
        core, formula = build(rng, chosen, props)
        words, referents = _sentence(rng, core)
        command, spans = render(_typo(rng, words, typo_rate), referents)
        pairs.append(CommandPair(command, formula, name, spans))
    return pairs


def generate_cleanup(count: int = 3000, seed: int = 0, typo_rate: float = 0.03) -> list[CommandPair]:
    """``count`` Cleanup World commands over the four-room domain's propositions."""
    props = {**CLEANUP_ROOM_PROPOSITIONS, "chair": CLEANUP_CHAIR_PROPOSITIONS}
    return _generate(CLEANUP_PATTERNS, tuple(CLEANUP_ROOM_PROPOSITIONS), props, count, seed, typo_rate)


def generate_pick_place(count: int = 1000, seed: int = 0, typo_rate: float = 0.03) -> list[CommandPair]:
    """``count`` pick-and-place commands over the domain's propositions."""
    props = {"scanned": PICK_PLACE_SCANNED, "all": PICK_PLACE_ALL_BINNED, "all_but": PICK_PLACE_ALL_BUT,
             "binned": PICK_PLACE_BINNED}
    return _generate(PICK_PLACE_PATTERNS, tuple(PICK_PLACE_ALL_BUT), props, count, seed, typo_rate)


GENERATORS: Mapping[str, Callable[..., list[CommandPair]]] = {
    cleanup_4room.NAME: generate_cleanup,
    pick_place.NAME: generate_pick_place,
}
# Per domain: colour word -> the propositions naming that colour, for :func:`expand_colours`.
COLOUR_PROPOSITIONS: Mapping[str, Mapping[str, tuple[str, ...]]] = {
    cleanup_4room.NAME: {c: (p, CLEANUP_CHAIR_PROPOSITIONS[c]) for c, p in CLEANUP_ROOM_PROPOSITIONS.items()},
    pick_place.NAME: {c: (PICK_PLACE_ALL_BUT[c], PICK_PLACE_BINNED[c]) for c in PICK_PLACE_ALL_BUT},
}


# --------------------------------------------------------------------------- colour substitution

def expand_colours(pairs: Iterable[tuple[str, str]], colour_propositions: Mapping[str, Sequence[str]],
                   per_pair: int | None = None, seed: int = 0) -> list[tuple[str, str]]:
    """The colour-substitution expansion of Gopalan et al. (RSS 2018) for any corpus.

    ``colour_propositions`` maps each colour word to the propositions that
    name it, in the same order for every colour (``red: (R, chair_in_red)``).
    For every permutation of the colours, each command's colour words and
    each formula's colour propositions are swapped together; duplicates are
    dropped and each original pair comes first among its variants. A
    permutation that would move a colour the formula names but the command
    does not (real commands often leave the room unsaid: "go down four
    left five") is skipped: it would pair the same words with another
    formula. ``per_pair`` keeps at most that many variants per pair (the original and
    a seeded random choice of the others).
    """
    colours = list(colour_propositions)
    names = {c: tuple(colour_propositions[c]) for c in colours}
    if len({len(n) for n in names.values()}) > 1:
        raise ValueError(f"every colour needs as many propositions: {names}")
    flat = [p for n in names.values() for p in n]
    if len(set(flat)) != len(flat):
        raise ValueError(f"two colours share a proposition in {names}")
    if per_pair is not None and per_pair < 1:
        raise ValueError(f"per_pair must be at least 1, got {per_pair}")
    swaps = []
    for permutation in itertools.permutations(colours):
        words = dict(zip(colours, permutation))
        swaps.append((words, {p: q for c in colours for p, q in zip(names[c], names[words[c]])}))
    colour_of = {p: c for c in colours for p in names[c]}
    rng = np.random.default_rng(seed)
    out: list[tuple[str, str]] = []
    for command, formula in pairs:
        original = tokenize_command(command)
        variants: dict[tuple[str, str], None] = {(command, formula): None}
        unsaid = {colour_of[t] for t in formula.split() if t in colour_of} - set(original)
        for words, propositions in swaps:
            if any(words[c] != c for c in unsaid):
                continue
            swapped = [words.get(w, w) for w in original]
            text = command if swapped == original else " ".join(swapped)
            variants.setdefault((text, " ".join(propositions.get(t, t) for t in formula.split())), None)
        found = list(variants)
        if per_pair is not None and len(found) > per_pair:
            keep = rng.choice(np.arange(1, len(found)), size=per_pair - 1, replace=False)
            found = [found[0]] + [found[i] for i in sorted(keep)]
        out.extend(found)
    return out


def write_corpus(pairs: Iterable[tuple[str, str]], directory: str | Path, name: str) -> tuple[Path, Path]:
    """Write ``name.en`` and ``name.ml`` (DESIGN.md parallel format) in ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    commands, formulas = [], []
    for number, (command, formula) in enumerate(pairs, start=1):
        if "\n" in command or "\n" in formula or not formula.strip():
            raise ValueError(f"pair {number} cannot be one line each: {command!r} / {formula!r}")
        commands.append(command)
        formulas.append(formula)
    text_path, label_path = directory / f"{name}.en", directory / f"{name}.ml"
    text_path.write_text("".join(c + "\n" for c in commands), encoding="utf-8")
    label_path.write_text("".join(f + "\n" for f in formulas), encoding="utf-8")
    return text_path, label_path
