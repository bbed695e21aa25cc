"""CLI options every verb shares, validated where they are read (before any work starts).

Exit codes, the same for every verb (``groundplan --help``, README): 0
success, 1 the task failed (no plan, unsatisfiable, goal not reached, a
command not understood, Ctrl-C), 2 bad input (an option, a file, a formula,
a scenario). A benchmark reports failed trials as data and exits 0 unless it
could not run.

- :func:`seed_option`: ``--seed`` in ``[0, 2**32 - 1]`` (every generator the
  project seeds accepts it, ``numpy.random.RandomState`` included), so
  ``--seed -1`` is a usage error (exit 2), never a traceback or a failed trial.
- :func:`output_file_option` / :func:`output_dir_option`: ``--json`` and
  ``--out`` paths checked when the command line is read, so a folder given
  as a file (or a file as a folder, or a folder that cannot be written)
  fails before training or benchmarking, not after.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Optional

import typer

SEED_MAX = 2**32 - 1


def seed_option(default: Optional[int] = 0, help: str = "Random seed.", metavar: str = "SEED") -> Any:
    """The ``--seed/-s`` option: an integer in ``[0, SEED_MAX]``."""
    return typer.Option(default, "--seed", "-s", metavar=metavar, min=0, max=SEED_MAX, help=help)


def _writable_ancestor(path: Path) -> Path:
    """The nearest existing ancestor of ``path`` (where its missing folders would be made)."""
    ancestor = path.absolute().parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    return ancestor


def check_output_file(path: Optional[Path]) -> Optional[Path]:
    """``path`` if a file can be written there: not a folder, under folders that exist or can be made."""
    if path is None:
        return None
    if path.is_dir():
        raise typer.BadParameter(f"{path} is a folder: give a file path")
    _check_parent(path)
    return path


def check_output_dir(path: Optional[Path]) -> Optional[Path]:
    """``path`` if it is a folder or one can be made there."""
    if path is None:
        return None
    if path.exists() and not path.is_dir():
        raise typer.BadParameter(f"{path} is a file, not a folder")
    if not path.exists():
        _check_parent(path)
    elif not os.access(path, os.W_OK):
        raise typer.BadParameter(f"cannot write in {path}")
    return path


def _check_parent(path: Path) -> None:
    ancestor = _writable_ancestor(path)
    if not ancestor.is_dir():
        raise typer.BadParameter(f"{ancestor} is a file: {path} cannot be made under it")
    if not os.access(ancestor, os.W_OK):
        raise typer.BadParameter(f"cannot write in {ancestor}")


def output_file_option(default: Optional[Path], *names: str, metavar: str = "PATH", help: str = "") -> Any:
    """A file the command writes (``--json``, ``--out FILE``), checked before the command runs."""
    return typer.Option(default, *names, metavar=metavar, help=help, callback=check_output_file)


def output_dir_option(default: Optional[Path], *names: str, metavar: str = "DIR", help: str = "") -> Any:
    """A folder the command writes into (``--out DIR``), checked before the command runs."""
    return typer.Option(default, *names, metavar=metavar, help=help, callback=check_output_dir)
