"""Pick-and-place command patterns (dissertation 5.3.2, :mod:`...planning.domains.pick_place`).

Patrol-and-bin ``G F & S A`` and ``G & U S ! A F A``, all-but-colour
``& G F & S N_red G ! binned_red``, never binning a colour ``G ! binned_red``
and scanning ``G F S``. A colour group ("the red ones", "pink blocks") is
marked as a referring expression of kind ``colour``.
"""

from __future__ import annotations

from ..ltl_spans import mark
from .phrasing import Phrasing

BLOCKS = ("blocks", "cubes", "objects", "items", "things")
BINS = ("the bin", "the basket", "the box", "the container", "the trash", "the bucket")
PUT = ("put", "place", "drop", "move", "bring", "throw", "toss")
PUTTING = ("putting", "placing", "dropping", "moving", "bringing", "throwing")
SCAN = ("scan the table", "watch the table", "look at the table", "keep scanning the table", "monitor the table",
        "check the table", "keep an eye on the table", "look around the table")
EXCEPT = (("except", "the {c} ones"), ("but not", "the {c} ones"), ("other than", "the {c} ones"),
          ("that are not", "{c}"), ("except", "{c} ones"), ("but leave", "the {c} ones"),
          ("apart from", "the {c} ones"), ("except for", "the {c} {b}"), ("leaving out", "the {c} {b}"),
          ("unless it is", "a {c} one"))
"""(words before, the colour group)."""


def _group(say: Phrasing, colour: str, text: str) -> str:
    """A marked colour group; the colour is said by its name (the crowd's other words were measured for rooms)."""
    return mark("colour", colour, text.format(c=colour, b=say.pick(BLOCKS)))


def _all_blocks(say: Phrasing) -> str:
    return say.pick((f"all the {say.pick(BLOCKS)}", f"every {say.pick(BLOCKS[:4])[:-1]}",
                     f"all {say.pick(BLOCKS)}", f"each {say.pick(BLOCKS[:4])[:-1]}", "everything"))


def patrol_and_bin(say, colours, props):
    core = say.pick((f"{say.pick(SCAN)} and {say.pick(PUT)} {_all_blocks(say)} you find in {say.pick(BINS)}",
                     f"keep {say.pick(PUTTING)} {_all_blocks(say)} that appear into {say.pick(BINS)}",
                     f"whenever a block shows up, {say.pick(PUT)} it in {say.pick(BINS)}",
                     f"{say.pick(SCAN)} for {say.pick(BLOCKS)} and bin {_all_blocks(say)}",
                     f"{say.pick(PUT)} {_all_blocks(say)} in {say.pick(BINS)} as they come, over and over",
                     f"{say.pick(SCAN)} and whenever you see a block {say.pick(PUT)} it in {say.pick(BINS)}",
                     f"every time a block appears on the table, {say.pick(PUT)} it in {say.pick(BINS)}",
                     f"bin {_all_blocks(say)} that {say.pick(('show up', 'appear', 'turn up', 'land'))} on the table",
                     f"keep {say.pick(('clearing', 'emptying', 'cleaning off'))} the table into {say.pick(BINS)} "
                     f"{say.pick(('', 'as blocks come', 'all the time', 'whenever there is something'))}",
                     f"{say.pick(SCAN)} {say.then()} if there is a block {say.pick(PUT)} it in {say.pick(BINS)}, "
                     "and keep doing that"))
    return core, f"G F & {props['scanned']} {props['all']}"


def scan_until(say, colours, props):
    core = say.pick((f"always {say.pick(SCAN)} until a block shows up, then {say.pick(PUT)} it in {say.pick(BINS)}",
                     f"keep scanning until there is a block to bin, and bin {_all_blocks(say)}",
                     f"scan while {say.pick(BINS)} is missing blocks and eventually bin {_all_blocks(say)}",
                     f"{say.pick(SCAN)} as long as no block is there, and {say.pick(PUT)} {_all_blocks(say)} in "
                     f"{say.pick(BINS)} in the end",
                     f"keep {say.pick(('scanning', 'watching', 'looking at'))} the table till every block is in "
                     f"{say.pick(BINS)}, and {say.pick(('get', 'put', 'drop'))} them all in there"))
    s, a = props["scanned"], props["all"]
    return core, f"G & U {s} ! {a} F {a}"


def all_but_colour(say, colours, props):
    (c,) = colours
    before, group = EXCEPT[int(say.rng.integers(len(EXCEPT)))]
    except_ = f"{before} {_group(say, c, group)}"
    core = say.pick((f"{say.pick(SCAN)} and {say.pick(PUT)} {_all_blocks(say)} {except_} in {say.pick(BINS)}",
                     f"keep {say.pick(PUTTING)} {_all_blocks(say)} {except_} into {say.pick(BINS)}",
                     f"{say.pick(('bin', 'throw away', 'get rid of'))} every {say.pick(BLOCKS)[:-1]} you see {except_}",
                     f"{say.pick(PUT)} everything but {_group(say, c, 'the {c} {b}')} in {say.pick(BINS)} "
                     "as they arrive",
                     f"{say.pick(SCAN)}, {say.pick(PUT)} {_all_blocks(say)} in {say.pick(BINS)} {except_}"))
    return core, f"& G F & {props['scanned']} {props['all_but'][c]} G ! {props['binned'][c]}"


def never_bin_colour(say, colours, props):
    (c,) = colours
    core = say.pick((f"never put {_group(say, c, 'a {c} block')} in {say.pick(BINS)}",
                     f"do not ever {say.pick(PUT)} {_group(say, c, '{c} {b}')} into {say.pick(BINS)}",
                     f"keep {_group(say, c, '{c} {b}')} out of {say.pick(BINS)}",
                     f"{_group(say, c, 'the {c} {b}')} must never go in {say.pick(BINS)}"))
    return core, f"G ! {props['binned'][c]}"


def scan(say, colours, props):
    core = say.pick((f"{say.pick(SCAN)} over and over", f"{say.pick(SCAN)} forever", f"{say.pick(SCAN)} all the time",
                     f"never stop {say.pick(('scanning', 'watching', 'checking'))} the {say.pick(('table', 'workspace'))}",
                     f"{say.pick(SCAN)} again and again",
                     f"{say.pick(SCAN)} without stopping"))
    return core, f"G F {props['scanned']}"


PICK_PLACE_PATTERNS = (
    ("patrol-and-bin", 0, 3, patrol_and_bin),
    ("scan-until", 0, 2, scan_until),
    ("all-but-colour", 1, 4, all_but_colour),
    ("never-bin-colour", 1, 1, never_bin_colour),
    ("scan", 0, 1, scan),
)
"""(pattern, colours it needs, relative frequency, builder)."""
