"""The ``groundplan`` command line: the app, its command groups and its entry point.

Every verb lives in a capability module of :mod:`groundplan.commands`
(``watch``, ``plan`` and ``bench planning`` in ``commands.planning``, the
grounding and seq2seq verbs in theirs, the robot demo and benchmarks in
theirs), which adds it to the groups assembled here; a capability joins the
CLI without editing this file. Output and errors go through
:mod:`groundplan.console`.
"""

from __future__ import annotations

import typer

from .commands.renamed import RenamedSpellings
from .console import console

#: Verbs listed first in ``groundplan --help``, in this order (the main demo, then the planner views).
FIRST_VERBS = ("demo", "watch", "plan")

app = typer.Typer(
    name="groundplan",
    help=(
        "groundplan turns natural-language instructions into plans and robot behaviour.\n\n"
        "Start with [bold]groundplan demo[/bold]: a simulated Turtlebot pushes a block into the "
        "blue room, planned by the AMDP and shown live in Meshcat.\n\n"
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan demo[/cyan]                              the Turtlebot in Meshcat\n\n"
        "  [cyan]groundplan watch --domain taxi --seed 3[/cyan]      the AMDP task stack in Taxi\n\n"
        "  [cyan]groundplan plan --domain taxi --method brtdp[/cyan] one episode, flat BRTDP\n\n"
        "  [cyan]groundplan bench planning -d cleanup-3rm[/cyan]     completion vs backup budget\n\n"
        "Run [cyan]groundplan COMMAND --help[/cyan] for a command's options.\n\n"
        "Exit codes (every command): 0 success; 1 the task failed (no plan, unsatisfiable, goal not reached, a "
        "command not understood, interrupted by Ctrl-C); 2 bad input (an option, a file, a formula, a scenario), "
        "named in one line. A benchmark reports failed episodes as data and exits 0; interrupted, a sweep (bench "
        "planning, eval grounding, eval seq2seq, bench turtlebot, formulas, table, symbols) first writes what "
        "finished to --json, marked interrupted. Sweeps run on --backend local|ray (README). A spelling renamed "
        "in this release is refused with its new name."
    ),
    cls=RenamedSpellings,
    no_args_is_help=True,
    add_completion=False,
    rich_markup_mode="rich",
    context_settings={"help_option_names": ["-h", "--help"]},
)

bench_app = typer.Typer(
    help=(
        "Benchmarks that reproduce the dissertation's experiments.\n\n"
        "Example: [cyan]groundplan bench planning --domain taxi --episodes 20[/cyan]"
    ),
    cls=RenamedSpellings,
    no_args_is_help=True,
    rich_markup_mode="rich",
)
app.add_typer(bench_app, name="bench")

train_app = typer.Typer(
    help="Train models (grounding, seq2seq, ...) on a corpus and save them to a file.",
    cls=RenamedSpellings,
    no_args_is_help=True,
    rich_markup_mode="rich",
)
eval_app = typer.Typer(
    help="Evaluate models by cross-validation on a corpus and print the published tables.",
    cls=RenamedSpellings,
    no_args_is_help=True,
    rich_markup_mode="rich",
)


def _version(value: bool) -> None:
    if value:
        from . import __version__

        console.print(f"groundplan {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, metavar="",
                                 help="Print the version and exit."),
) -> None:
    """groundplan turns natural-language instructions into plans and robot behaviour."""


def _verb_order(command) -> int:
    return FIRST_VERBS.index(command.name) if command.name in FIRST_VERBS else len(FIRST_VERBS)


def _register_commands() -> None:
    from .commands import Apps, register_all

    register_all(Apps(root=app, bench=bench_app, train=train_app, evaluate=eval_app))
    app.registered_commands.sort(key=_verb_order)  # stable: the other verbs keep their registration order
    bench_app.registered_commands.sort(key=lambda command: command.name != "planning")
    for group, name in ((train_app, "train"), (eval_app, "eval")):
        if group.registered_commands:
            app.add_typer(group, name=name)


_register_commands()


def main() -> None:
    """Console-script entry point (``groundplan``)."""
    app(prog_name="groundplan")


if __name__ == "__main__":
    main()
