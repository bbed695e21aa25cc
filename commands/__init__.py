"""Command groups of the ``groundplan`` CLI, one module per capability.

Each module defines ``register(apps: Apps)`` and adds its commands to the
typer groups in ``apps``; :func:`register_all` calls every module found here,
so a capability joins the CLI without editing ``cli.py``.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass

import typer


@dataclass(frozen=True)
class Apps:
    """The CLI's typer groups: ``groundplan``, ``bench``, ``train`` and ``eval``."""

    root: typer.Typer
    bench: typer.Typer
    train: typer.Typer
    evaluate: typer.Typer


def register_all(apps: Apps) -> None:
    """Import every module of this package and call its ``register(apps)`` (helpers such as
    :mod:`.options` define none)."""
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(module, "register"):
            module.register(apps)
