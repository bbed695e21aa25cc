"""Where a result came from: the code, the machine, the libraries, the command and the seeds.

Every ``--json`` the CLI writes carries ``"provenance": provenance(seeds)`` at
its top level, so a figure can be traced back to the commit that produced it
and compared only with figures from a like machine (issue 11, item 13).
Nothing here can fail a run: facts that cannot be read (no git checkout, no
``/proc``, a package not installed) are ``None``.
"""

from __future__ import annotations

import contextlib
import functools
import json
import os
import platform
import subprocess
import sys
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path
from typing import Any, Mapping

#: Distributions whose versions a result depends on (their names on PyPI).
PACKAGES = ("drake", "torch", "numpy", "ompl", "ruckig", "scikit-learn", "groundplan")

#: The package's own folder; in a checkout it is the repository root (pyproject maps the root to ``groundplan``).
_PACKAGE_ROOT = Path(__file__).resolve().parent


def provenance(seeds: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The provenance record of a result produced now, by this process, with these ``seeds``.

    Keys: ``git`` (``{"commit", "dirty"}``, or ``None`` outside a git checkout),
    ``machine`` (``os``, ``cores``, ``cpu_model``, ``memory_bytes``),
    ``python``, ``packages`` (distribution name to version, ``None`` when
    absent), ``command_line`` (``sys.argv``), ``utc`` (ISO 8601, seconds) and
    ``seeds`` (a copy of ``seeds``; empty when the result used none).
    """
    return {
        "git": git_state(),
        "machine": machine(),
        "python": platform.python_version(),
        "packages": package_versions(),
        "command_line": list(sys.argv),
        "utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "seeds": dict(seeds) if seeds else {},
    }


def write_json(path: str | Path, data: Mapping[str, Any], seeds: Mapping[str, Any] | None = None,
               indent: int = 2) -> Path:
    """Write ``data`` plus a top-level ``"provenance"`` (see :func:`provenance`) as JSON to ``path``.

    The parent folders are created; ``data`` must not already have a
    ``provenance`` key (it would be silently replaced otherwise).
    """
    if "provenance" in data:
        raise ValueError("data already has a 'provenance' key")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({**data, "provenance": provenance(seeds)}, indent=indent) + "\n")
    return path


def git_state(root: Path = _PACKAGE_ROOT) -> dict[str, Any] | None:
    """``{"commit": sha, "dirty": bool}`` of the checkout ``root`` is the top of, else ``None``.

    Dirty means tracked files differ from the commit (untracked files do
    not count, as for ``git describe --dirty``). An installed copy of the
    package (no ``.git`` at its root) gives ``None``, even inside some other
    repository.
    """
    def git(*args: str) -> str | None:
        try:
            done = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10)
        except (OSError, subprocess.SubprocessError):
            return None
        return done.stdout.strip() if done.returncode == 0 else None

    top = git("rev-parse", "--show-toplevel")
    if top is None or Path(top).resolve() != root.resolve():
        return None
    commit = git("rev-parse", "HEAD")
    if commit is None:
        return None
    status = git("status", "--porcelain", "--untracked-files=no")
    return {"commit": commit, "dirty": None if status is None else bool(status)}


@functools.lru_cache(maxsize=1)
def machine() -> dict[str, Any]:
    """The operating system, the cores this process may use, the CPU model and the memory."""
    try:
        usable = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        usable = os.cpu_count()
    return {
        "os": platform.platform(),
        "cores": usable,
        "cpu_count": os.cpu_count(),
        "cpu_model": _cpu_model(),
        "memory_bytes": _memory_bytes(),
    }


@functools.lru_cache(maxsize=1)
def package_versions() -> dict[str, str | None]:
    """The installed version of every distribution in :data:`PACKAGES` (``None`` when not installed)."""
    versions: dict[str, str | None] = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def _cpu_model() -> str | None:
    """The ``model name`` of the first processor in ``/proc/cpuinfo`` (Linux), else what ``platform`` says."""
    with contextlib.suppress(OSError), open("/proc/cpuinfo", encoding="utf-8", errors="replace") as info:
        for line in info:
            key, _, value = line.partition(":")
            if key.strip() == "model name":
                return value.strip()
    return platform.processor() or None


def _memory_bytes() -> int | None:
    """Total physical memory: ``MemTotal`` of ``/proc/meminfo``, or the page count times the page size."""
    with contextlib.suppress(OSError, ValueError, IndexError), open("/proc/meminfo", encoding="utf-8") as info:
        for line in info:
            if line.startswith("MemTotal:"):
                return int(line.split()[1]) * 1024
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return None
