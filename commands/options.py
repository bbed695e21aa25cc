"""The CLI's one vocabulary: the options verbs share, each declared once here and validated where it is read.

Exit codes, the same for every verb (``groundplan --help``, README): 0
success, 1 the task failed (no plan, unsatisfiable, goal not reached, a
command not understood, Ctrl-C), 2 bad input (an option, a file, a formula,
a scenario). A benchmark reports failed trials as data and exits 0 unless it
could not run.

Short flags: each means one long option in every verb that has it
(``tests/test_cli.py`` walks every verb to check):

====  ================  ==============================================
flag  long option       meaning
====  ================  ==============================================
-a    --attention       the seq2seq decoder's attention
-b    --budget          Bellman backups a planner may spend
-c    --corpus          the corpus to train or evaluate on
-d    --domain          a planning domain (scenario of the grid planners)
-e    --epochs          training epochs
-g    --grounder        the grounder kind (classifier, seq2seq, ...)
-h    --help            the verb's help
-k    --folds           cross-validation folds
-m    --model           a trained model FILE
-n    --episodes        simulated episodes (seeded starts)
-o    --out             the verb's product: a model file or a folder
-p    --propositions    proposition names that win over operator letters
-r    --runs            repeated training, evaluation or timing runs
-s    --seed            the random seed
-t    --tables          which tables ``eval grounding`` prints
-w    --workers         a sweep's jobs run at once
====  ================  ==============================================

One name per concept: ``--episodes N`` simulated episodes; ``--runs N``
repetitions of a training, an evaluation or a timing; ``--size N`` how many
items a generated set holds (a corpus, demonstrations); ``--gltl MU`` GLTL's
chance that an operator stays active each step; ``--plot PATH`` one picture;
``--json PATH`` the results as JSON; ``--model FILE`` always a trained model
file (an architecture or model-kind name is ``--arch NAME``, a grounder kind
``--grounder KIND``); ``--scenario NAME|FILE`` and ``--robot NAME`` a Drake
world and the robot in it. Spellings renamed in this release are refused
with the new name (:mod:`.renamed`).

- :func:`seed_option`: ``--seed`` in ``[0, 2**32 - 1]`` (every generator the
  project seeds accepts it, ``numpy.random.RandomState`` included), so
  ``--seed -1`` is a usage error (exit 2), never a traceback or a failed trial.
- :func:`output_file_option` / :func:`output_dir_option` (and :func:`json_option`,
  :func:`plot_option`, :func:`out_file_option`, :func:`out_dir_option` built on
  them): paths checked when the command line is read, so a folder given as a
  file (or a file as a folder, or a folder that cannot be written) fails
  before training or benchmarking, not after.
- :func:`with_sweep`: a sweep's ``--workers/-w N``, ``--backend local|ray``
  and ``--address HOST:PORT`` (:mod:`groundplan.sweep`), checked together
  and handed to the verb as one :class:`Sweep`: ``--backend local``
  (spawned processes) or ``ray`` (a private head on 127.0.0.1, or the
  cluster at ``--address``), ``--workers`` tasks at once on either.
  ``--backend ray`` without Ray installed is a usage error naming
  ``pip install -e '.[ray]'``. A sweep stopped by Ctrl-C writes what
  finished to ``--json`` marked ``"interrupted": true``
  (:meth:`Sweep.envelope`) and exits 1.
"""

from __future__ import annotations

import contextlib
import functools
import importlib.util
import inspect
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator, Optional, Sequence

import typer

SEED_MAX = 2**32 - 1

SCENARIO_HELP = ("An embedded scenario by name (cleanup-3room, cleanup-4room, baxter-table, corridor-...) or a "
                 "scenario YAML file.")
GROUNDER_HELP = ("classifier, seq2seq, parser or symbols; without --model, its default model, trained on first "
                 "use and cached. Default: classifier.")
MODEL_FILE_HELP = "A trained model file (`train grounding`, `train seq2seq`, ...); its kind is read from the file."


def seed_option(default: Optional[int] = 0, help: str = "Random seed.", metavar: str = "SEED") -> Any:
    """The ``--seed/-s`` option: an integer in ``[0, SEED_MAX]``."""
    return typer.Option(default, "--seed", "-s", metavar=metavar, min=0, max=SEED_MAX, help=help)


# --------------------------------------------------------------------------- files and folders the verb writes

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
    """A file the command writes, checked before the command runs."""
    return typer.Option(default, *names, metavar=metavar, help=help, callback=check_output_file)


def output_dir_option(default: Optional[Path], *names: str, metavar: str = "DIR", help: str = "") -> Any:
    """A folder the command writes into, checked before the command runs."""
    return typer.Option(default, *names, metavar=metavar, help=help, callback=check_output_dir)


def json_option(help: str = "Also write the results as JSON.") -> Any:
    """``--json PATH``: the results as JSON (none by default)."""
    return output_file_option(None, "--json", help=help)


def plot_option(default: Optional[Path], help: str = "Where to save the plot.") -> Any:
    """``--plot PATH``: one picture the verb draws."""
    return output_file_option(default, "--plot", help=help)


def out_file_option(default: Optional[Path], help: str = "Model file to write.", metavar: str = "FILE") -> Any:
    """``--out/-o FILE``: the file the verb makes (a trained model)."""
    return output_file_option(default, "--out", "-o", metavar=metavar, help=help)


def out_dir_option(default: Optional[Path], help: str) -> Any:
    """``--out/-o DIR``: the folder the verb writes its files into."""
    return output_dir_option(default, "--out", "-o", help=help)


# --------------------------------------------------------------------------- worlds, robots, grounders

def scenario_option(default: Optional[str] = None, help: str = SCENARIO_HELP) -> Any:
    """``--scenario NAME|FILE``: a Drake scenario, embedded or a file."""
    return typer.Option(default, "--scenario", metavar="NAME|FILE", help=help)


def robot_option(default: Optional[str], help: str) -> Any:
    """``--robot NAME``: a robot by its registry name."""
    return typer.Option(default, "--robot", metavar="NAME", help=help)


def grounder_option(help: str = GROUNDER_HELP) -> Any:
    """``--grounder/-g KIND``: which kind of grounder."""
    return typer.Option(None, "--grounder", "-g", metavar="KIND", help=help)


def model_option(default: Optional[Path] = None, help: str = MODEL_FILE_HELP) -> Any:
    """``--model/-m FILE``: a trained model file (``...``: required)."""
    return typer.Option(default, "--model", "-m", metavar="FILE", help=help)


def corpus_option(default: Optional[Path], help: str, metavar: str = "DIR") -> Any:
    """``--corpus/-c DIR|FILE``: the corpus a verb trains or evaluates on."""
    return typer.Option(default, "--corpus", "-c", metavar=metavar, help=help)


# --------------------------------------------------------------------------- repetitions and training

def episodes_option(default: int, help: str = "Seeded episodes per condition.") -> Any:
    """``--episodes/-n N``: simulated episodes."""
    return typer.Option(default, "--episodes", "-n", min=1, metavar="N", help=help)


def runs_option(default: int, help: str) -> Any:
    """``--runs/-r N``: repetitions of a training, an evaluation or a timing."""
    return typer.Option(default, "--runs", "-r", min=1, metavar="N", help=help)


def folds_option(default: int, help: str = "Cross-validation folds.") -> Any:
    """``--folds/-k K``: cross-validation folds (``None``: optional)."""
    return typer.Option(default, "--folds", "-k", min=2, metavar="K", help=help)


def epochs_option(default: Optional[int], help: str = "Training epochs.") -> Any:
    """``--epochs/-e N``."""
    return typer.Option(default, "--epochs", "-e", min=1, metavar="N", help=help)


def gltl_option(default: Optional[float], help: str) -> Any:
    """``--gltl MU``: GLTL's chance that an operator stays active each step, in (0, 1)."""
    return typer.Option(default, "--gltl", metavar="MU", help=help)


def check_gltl(mu: Optional[float]) -> None:
    """``--gltl MU`` in (0, 1), else a usage error naming the option."""
    if mu is not None and not 0.0 < mu < 1.0:
        raise typer.BadParameter(f"MU must be in (0, 1), got {mu}", param_hint="'--gltl'")


def threads_option() -> Any:
    """``--threads N``: torch CPU threads (:func:`set_torch_threads`)."""
    return typer.Option(1, "--threads", min=1, metavar="N", help="torch CPU threads.")


def set_torch_threads(threads: int) -> None:
    """torch's CPU threads (torch imported here, when a verb that trains runs)."""
    import torch

    torch.set_num_threads(threads)


def glove_option(help: str = "GloVe-format text vectors to start the word embeddings from.") -> Any:
    """``--glove FILE``: frozen or initial word vectors."""
    return typer.Option(None, "--glove", metavar="FILE", help=help)


def patience_option() -> Any:
    """``--patience N``: early stopping on a held-out share of the training data."""
    return typer.Option(5, "--patience", min=0, metavar="N",
                        help="Stop once N epochs in a row bring no gain on the held-out validation split of the "
                             "training data (0: train all --epochs).")


def validation_option() -> Any:
    """``--validation SHARE``: the training share held out for early stopping."""
    return typer.Option(0.1, "--validation", min=0.01, max=0.5, metavar="SHARE",
                        help="Share of the training pairs held out for early stopping.")


def batch_size_option() -> Any:
    """``--batch-size N``."""
    return typer.Option(32, "--batch-size", min=1, metavar="N", help="Commands per batch.")


# --------------------------------------------------------------------------- sweeps: --workers, --backend, --address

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


@dataclass(frozen=True)
class Sweep:
    """Where a verb's independent jobs run: ``workers`` at once on ``backend``, a Ray cluster at ``address``."""

    workers: int = 1
    backend: str = "local"
    address: Optional[str] = None

    def check(self) -> "Sweep":
        """``--address`` names a Ray cluster: a usage error with ``--backend local``, and one where no head
        answers (checked before the verb's work starts)."""
        if self.address is not None and self.backend != "ray":
            raise typer.BadParameter("--address names a Ray cluster: add --backend ray", param_hint="'--address'")
        if self.address is not None:
            from ..sweep import check_reachable

            with backend_errors():
                check_reachable(self.address)
        return self

    @property
    def where(self) -> dict:
        """``workers``, ``backend`` and ``address``: the keywords every sweep of the library takes."""
        return {"workers": self.workers, "backend": self.backend, "address": self.address}

    def envelope(self, interrupted: bool) -> dict:
        """The keys every sweep's ``--json`` carries: where it ran and whether Ctrl-C stopped it."""
        return {**self.where, "interrupted": interrupted}

    def collect(self, work: Callable[[Any], Any], jobs: Sequence[Any],
                on_result: Optional[Callable[[int, Any], None]] = None) -> tuple[dict[int, Any], bool]:
        """:func:`groundplan.sweep.collect_sweep` here: the results by index and whether Ctrl-C stopped it."""
        from ..sweep import collect_sweep

        with backend_errors():
            return collect_sweep(work, jobs, on_result=on_result, **self.where)


def print_interrupted(finished: int, total: int, what: str, note: str = "") -> None:
    """The line a sweep stopped by Ctrl-C prints before it writes what finished."""
    from ..console import console

    console.print(f"[yellow]interrupted[/yellow]: {finished} of {total} {what} finished{note}")


def with_sweep(workers: int = 1, help: str = "Jobs run at once (processes, or Ray tasks).") -> Callable:
    """Give a verb ``--workers/-w N`` (default ``workers``), ``--backend`` and ``--address`` in place of its
    ``sweep: Sweep`` parameter; the three are checked together (:meth:`Sweep.check`) before the verb runs."""
    options = {
        "workers": (int, typer.Option(workers, "--workers", "-w", min=1, metavar="N", help=help)),
        "backend": (str, typer.Option("local", "--backend", metavar="local|ray", callback=check_backend,
                                      help="Where the jobs run: local processes, or Ray (a private head on "
                                           "127.0.0.1, or the cluster at --address); pip install -e '.\\[ray]' "
                                           "for Ray.")),
        "address": (Optional[str], typer.Option(None, "--address", metavar="HOST:PORT", callback=check_address,
                                                help="With --backend ray: join the cluster whose head is here (ray "
                                                     "start --head) instead of starting a private one.")),
    }

    def decorate(verb: Callable) -> Callable:
        signature = inspect.signature(verb)
        parameters = []
        for parameter in signature.parameters.values():
            if parameter.name != "sweep":
                parameters.append(parameter)
                continue
            parameters += [inspect.Parameter(name, inspect.Parameter.POSITIONAL_OR_KEYWORD, default=option,
                                             annotation=kind) for name, (kind, option) in options.items()]

        @functools.wraps(verb)
        def run(*args, workers: int, backend: str, address: Optional[str], **kwargs):
            return verb(*args, sweep=Sweep(workers, backend, address).check(), **kwargs)

        run.__signature__ = signature.replace(parameters=parameters)
        run.__annotations__ = {**{k: v for k, v in verb.__annotations__.items() if k != "sweep"},
                               **{name: kind for name, (kind, _) in options.items()}}
        return run

    return decorate
