"""Terminal output shared by the ``groundplan`` CLI and its command modules.

``cli.py`` assembles the app; every verb module under :mod:`groundplan.commands`
prints through the same two consoles and fails the same way, so they import
these from here rather than from ``cli`` (which imports them in turn).
"""

from __future__ import annotations

import sys

import typer
from rich.console import Console
from rich.markup import escape

#: Columns of output written to a file or a pipe (rich would use 80 and squeeze the benchmark tables).
LOG_WIDTH = 160


def make_console(stderr: bool = False) -> Console:
    """A console on stdout (or stderr): the terminal's width, or :data:`LOG_WIDTH` columns when redirected."""
    stream = sys.stderr if stderr else sys.stdout
    return Console(stderr=stderr, highlight=False, width=None if stream.isatty() else LOG_WIDTH)


console = make_console()
err_console = make_console(stderr=True)


def fail(message: str, code: int = 1) -> None:
    """Print ``error: message`` on stderr and exit with ``code`` (1: the run failed, 2: bad usage)."""
    err_console.print(f"[bold red]error:[/bold red] {escape(message)}", soft_wrap=True)
    raise typer.Exit(code)


def format_seconds(seconds: float | None) -> str:
    """A duration in the unit that reads best (µs, ms or s); ``None`` is a dash."""
    if seconds is None:
        return "—"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.0f} µs"
    if seconds < 1.0:
        return f"{seconds * 1e3:.1f} ms"
    return f"{seconds:.2f} s"
