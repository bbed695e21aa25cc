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
- :func:`backend_option` / :func:`address_option` / :func:`workers_option`:
  where a sweep's jobs run (:mod:`groundplan.sweep`): ``--backend local``
  (spawned processes) or ``ray`` (a private head on 127.0.0.1, or the
  cluster at ``--address HOST:PORT``), ``--workers`` tasks at once on
  either. ``--backend ray`` without Ray installed is a usage error naming
  ``pip install -e '.[ray]'``. A sweep stopped by Ctrl-C writes what
  finished to ``--json`` marked ``"interrupted": true`` and exits 1.
"""

from __future__ import annotations

import contextlib
import importlib.util
import re
import tempfile
from pathlib import Path
from typing import Any, Iterator, Optional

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
    else:
        _check_writable(path)
    return path


def _check_parent(path: Path) -> None:
    ancestor = _writable_ancestor(path)
    if not ancestor.is_dir():
        raise typer.BadParameter(f"{ancestor} is a file: {path} cannot be made under it")
    _check_writable(ancestor)


def _check_writable(folder: Path) -> None:
    """A file can be made in ``folder``: tried with a temporary file that is gone at once, since
    ``os.access`` answers yes to root everywhere, even on read-only file systems such as ``/proc``."""
    try:
        tempfile.TemporaryFile(dir=folder).close()
    except OSError as err:
        raise typer.BadParameter(f"cannot write in {folder} ({err.strerror or err})") from None


def output_file_option(default: Optional[Path], *names: str, metavar: str = "PATH", help: str = "") -> Any:
    """A file the command writes (``--json``, ``--out FILE``), checked before the command runs."""
    return typer.Option(default, *names, metavar=metavar, help=help, callback=check_output_file)


def output_dir_option(default: Optional[Path], *names: str, metavar: str = "DIR", help: str = "") -> Any:
    """A folder the command writes into (``--out DIR``), checked before the command runs."""
    return typer.Option(default, *names, metavar=metavar, help=help, callback=check_output_dir)


def check_backend(value: str) -> str:
    """``local`` or ``ray`` (this one only where Ray is installed)."""
    from ..sweep import BACKENDS, RAY_INSTALL

    if value not in BACKENDS:
        raise typer.BadParameter(f"{value!r}: choose one of {', '.join(BACKENDS)}")
    if value == "ray" and importlib.util.find_spec("ray") is None:
        raise typer.BadParameter(f"Ray is not installed (an optional extra): {RAY_INSTALL}")
    return value


_ADDRESS = re.compile(r"^(\[[0-9A-Fa-f:.]+\]|[^\s:/\[\]]+):\d{1,5}$")


def check_address(value: Optional[str]) -> Optional[str]:
    """A Ray cluster head's ``HOST:PORT``."""
    if value is not None and not _ADDRESS.match(value):
        raise typer.BadParameter(f"{value!r} is not HOST:PORT (e.g. 10.0.0.5:6379)")
    return value


def backend_option() -> Any:
    """``--backend local|ray``: where a sweep's jobs run (local processes by default)."""
    return typer.Option("local", "--backend", metavar="local|ray", callback=check_backend,
                        help="Where the jobs run: local processes, or Ray (a private head on 127.0.0.1, or the "
                             "cluster at --address); pip install -e '.\\[ray]' for Ray.")


def address_option() -> Any:
    """``--address HOST:PORT``: the Ray cluster to join (with ``--backend ray``)."""
    return typer.Option(None, "--address", metavar="HOST:PORT", callback=check_address,
                        help="With --backend ray: join the cluster whose head is here (ray start --head) "
                             "instead of starting a private one.")


def workers_option(default: int, help: str = "Jobs run at once (processes, or Ray tasks).") -> Any:
    """``--workers/-w N``: jobs run at once on either backend."""
    return typer.Option(default, "--workers", "-w", min=1, metavar="N", help=help)


def check_sweep(backend: str, address: Optional[str]) -> None:
    """``--address`` names a Ray cluster: a usage error with ``--backend local``, and one where no head answers
    (checked before the command's work starts)."""
    if address is not None and backend != "ray":
        raise typer.BadParameter("--address names a Ray cluster: add --backend ray", param_hint="'--address'")
    if address is not None:
        from ..sweep import check_reachable

        with backend_errors():
            check_reachable(address)


@contextlib.contextmanager
def backend_errors() -> Iterator[None]:
    """A backend that cannot run (Ray missing, a head that would not be private, a cluster not reached):
    one line, exit 2."""
    from ..console import fail
    from ..sweep import BackendUnavailable

    try:
        yield
    except BackendUnavailable as error:
        fail(str(error), code=2)
