"""Spellings renamed in this release (README, "Renamed in this release"): an old one is refused with the new name.

A verb or an option of the old vocabulary is a usage error (exit 2) that
names what replaced it, e.g. ``error: --trials was renamed --episodes``,
rather than click's bare "No such option". :class:`RenamedSpellings` is the
click group class of every command group in ``cli.py``; the tables below are
the whole list (``tests/test_cli.py`` checks every old spelling is gone from
its verb and every new one is there).
"""

from __future__ import annotations

from typing import Any

from typer.core import TyperGroup

RENAMED_VERBS: dict[tuple[str, ...], str] = {
    ("bench", "baxter"): "bench table --robot baxter",
}
"""Old verb (its path of names) -> the command line that replaced it."""

RENAMED_OPTIONS: dict[tuple[str, ...], dict[str, str]] = {
    ("plan",): {"--picture": "--plot", "-p": "--plot", "-m": "--method"},
    ("watch",): {"--out": "--plot", "-o": "--plot"},
    ("demo",): {"-c": "--command"},
    ("ltl-corpus",): {"--count": "--size", "-n": "--size"},
    ("record-demos",): {"--count": "--size", "-n": "--per-behaviour"},
    ("bench", "planning"): {"--trials": "--episodes", "--trials-of": "--episodes-of", "--plots": "--out",
                            "-m": "--method"},
    ("bench", "table"): {"--gltl-mu": "--gltl"},
    ("bench", "commands"): {"--count": "--episodes"},
    ("bench", "ltl"): {"--mu": "--gltl", "--repeats": "--runs", "-n": "--runs", "--gltl-repeats": "--gltl-runs"},
    ("bench", "response"): {"--repeats": "--runs", "-n": "--runs", "--out": "--plot", "-o": "--plot"},
    ("bench", "soak"): {"--out": "--plot", "-o": "--plot"},
    ("train", "grounding"): {"--model": "--arch", "-m": "--arch"},
    ("train", "symbols"): {"-d": "--demos"},
    ("eval", "grounding"): {"--model": "--arch", "-m": "--arch"},
    ("eval", "seq2seq"): {"-d": "--decoding"},
    ("eval", "seq2seq-unseen"): {"--trials": "--runs", "-n": "--runs"},
    ("eval", "symbols"): {"-c": "--commands"},
}
"""Verb (its path of names) -> {old option: the option that replaced it}."""


def _path(ctx: Any) -> tuple[str, ...]:
    """The names of the groups from the root down to ``ctx``'s (the program's name left out)."""
    names = []
    while ctx.parent is not None:
        names.append(ctx.info_name)
        ctx = ctx.parent
    return tuple(reversed(names))


class RenamedSpellings(TyperGroup):
    """A command group that refuses the old spellings of its verbs and their options, naming the new ones."""

    def resolve_command(self, ctx, args):
        verb = (*_path(ctx), args[0]) if args else ()
        if verb in RENAMED_VERBS:
            ctx.fail(f"groundplan {' '.join(verb)} was renamed groundplan {RENAMED_VERBS[verb]}")
        name, command, rest = super().resolve_command(ctx, args)
        renamed = RENAMED_OPTIONS.get((*_path(ctx), name), {})
        for arg in rest:
            if arg == "--":
                break
            flag = arg.split("=", 1)[0]
            if flag in renamed:
                ctx.fail(f"{flag} was renamed {renamed[flag]} (groundplan {' '.join((*_path(ctx), name))} --help)")
        return name, command, rest
