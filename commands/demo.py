"""``groundplan demo``: a robot in a Drake world, given a goal, a formula or typed commands, live in Meshcat."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, List, Optional

import numpy as np
import typer

from ..console import console, fail
from . import Apps
from .options import (check_gltl, gltl_option, grounder_option, model_option, out_dir_option, robot_option,
                      scenario_option, seed_option)

if TYPE_CHECKING:
    from ..planning.task_spec import TaskSpec
    from ..worlds.scenario import Scenario

ROBOT_HELP = ("Swap the scenario's robot (turtlebot, baxter, movo); a robot that does not fit the world is refused. "
              "Without --scenario, the robot's own scenario (baxter: baxter-table, movo: corridor-unseen-1).")
def robot_module_or_exit(name: str):
    """The robot module called ``name``; an unknown one exits 2 naming the known robots."""
    from ..robots import robot_module

    try:
        return robot_module(name)
    except KeyError as err:
        fail(f"--robot: {err.args[0]}", 2)


def load_scenario_or_exit(name: Optional[str], robot: Optional[str] = None) -> "Scenario":
    """The named or given scenario; a bad one exits 2 with the file and key named."""
    from ..robots import check_robot, load_scenario
    from ..worlds.schema import ScenarioError

    try:
        if name is not None and Path(name).suffix in (".json", ".jsonl"):
            from ..worlds.state_world import scenario_from_state

            return check_robot(scenario_from_state(name, robot))
        return load_scenario(name, robot=robot)
    except ScenarioError as err:
        fail(str(err), 2)


def ground_commands(scenario: "Scenario", commands: List[str], grounder_kind: Optional[str],
                    model: Optional[Path]) -> list["TaskSpec"]:
    """Each command's task spec from the chosen grounder, printed; unsure or unbindable: exit 1."""
    from ..planning.domains.cleanup_binding import BindingError, bound
    from ..grounding.parser.grounder import NoParseError
    from ..planning.task_spec import GoalSpec
    from .grounding import cli_grounder, print_grounding

    table = scenario.world_data.kind == "table"
    grounder = cli_grounder(grounder_kind, model, recipe=_table_translator() if table and model is None else None)
    corridor = scenario.world_data.kind == "corridor"
    if corridor != (grounder.kind == "symbols"):
        fail(f"the {grounder.kind} grounder cannot ground commands in scenario {scenario.name}: "
             + ("a corridor world has no rooms or objects to name; use --grounder symbols --model MODEL" if corridor
                else "learned symbols are for corridor worlds; choose a corridor scenario or another grounder"), 2)
    if grounder.kind == "symbols":
        from ..robots import robot_module

        profile = robot_module(scenario.robot).symbol_profile
        if profile is not None and grounder.model.scanner != profile.scanner:
            fail(f"--model {model}: its symbols were learned from another robot's scans than the {scenario.robot}'s", 2)
    world_state = None if table else scenario.world_data.state_template()
    specs = []
    for text in commands:
        try:
            grounding = grounder.ground(text, world_state)
        except NoParseError as err:
            fail(f"{err}; the robot does not move", 1)
        print_grounding(grounding)
        if getattr(grounding, "resolve_error", None):
            fail(f"{text!r}: {grounding.resolve_error}; the robot does not move", 1)
        if grounding.unsure:
            fail(f"the {grounder.kind} grounder is unsure of {text!r} ({grounding.unsure_reason}); "
                 "the robot does not move. Say it another way.", 1)
        spec = grounding.spec
        if isinstance(spec, GoalSpec):
            try:
                spec = bound(spec, world_state)
            except BindingError as err:
                fail(f"{text!r}: {err}; the robot does not move", 1)
        specs.append(spec)
    return specs


def _table_translator():
    """The default seq2seq translator of the pick-and-place domain (trained once on its synthetic corpus)."""
    from ..grounding.default_models import Seq2SeqRecipe
    from ..planning.domains import pick_place

    return Seq2SeqRecipe(domain=pick_place.NAME)


def task_specs(scenario: "Scenario", goal: Optional[str], ltl: Optional[str], gltl: Optional[float],
               commands: List[str], grounder: Optional[str], model: Optional[Path]) -> list["TaskSpec"]:
    """The specs the demo runs, from exactly one of --goal, --ltl, --command (default: the scenario's task)."""
    from ..planning.task_spec import TaskSpecError, parse_formula_spec, parse_goal

    given = [name for name, value in (("--goal", goal), ("--ltl", ltl), ("--command", commands)) if value]
    if len(given) > 1:
        fail(f"give one of --goal, --ltl, --command, not {' and '.join(given)}", 2)
    check_gltl(gltl)
    try:
        if goal:
            from ..planning.domains.cleanup_binding import bound

            return [bound(parse_goal(goal), scenario.world_data.state_template())]
        if ltl:
            propositions = scenario.world_data.formula_propositions()
            return [parse_formula_spec(ltl, propositions, "gltl" if gltl else "exact", gltl or 0.99)]
    except (TaskSpecError, ValueError) as err:
        fail(f"{'--goal' if goal else '--ltl'}: {err}", 2)
    if commands:
        return ground_commands(scenario, commands, grounder, model)
    spec = scenario.task_spec()
    if spec is None:
        fail(f"scenario {scenario.name} has no task of its own: give --command (a corridor world: with "
             "--grounder symbols --model MODEL)", 2)
    return [spec]


def demo(
    scenario_name: Optional[str] = scenario_option(),
    robot: Optional[str] = robot_option(None, help=ROBOT_HELP),
    command: List[str] = typer.Option([], "--command", metavar="TEXT",
                                      help="A command in English, grounded by --grounder/--model; repeat to run several in turn."),
    grounder: Optional[str] = grounder_option(),
    model: Optional[Path] = model_option(),
    goal: Optional[str] = typer.Option(None, "--goal", metavar="GOAL",
                                       help="A goal, lifted or grounded (blockInRoom block0 roomIsBlue), or goNorth/..."),
    ltl: Optional[str] = typer.Option(None, "--ltl", metavar="FORMULA", help="An LTL formula over the world's room letters (& F B G ! R)."),
    gltl: Optional[float] = gltl_option(None, help="Plan --ltl as GLTL with this MU."),
    seed: Optional[int] = seed_option(None, help="Random robot start (and block placement) instead of the scenario's."),
    perturb: bool = typer.Option(False, "--perturb", help="Mid-push, lift the block out of the prongs and put it elsewhere."),
    headless: bool = typer.Option(False, "--headless", help="No live view (servers, CI): simulate, report, and still "
                                                            "write the replay and the plot."),
    replay: bool = typer.Option(True, "--replay/--no-replay", help="Write OUT/replay.html (--no-replay skips it)."),
    realtime: Optional[bool] = typer.Option(None, "--realtime/--fast",
                                            help="Pace the simulation to wall clock (default: on with Meshcat, off headless)."),
    meshcat_host: str = typer.Option("127.0.0.1", "--meshcat-host", "--host", metavar="HOST",
                                     help="Interface Meshcat listens on (default: this machine only; '*' for every "
                                          "interface)."),
    out: Path = out_dir_option(Path("out/demo"), help="Folder for replay.html and trajectory.png."),
    blocks: int = typer.Option(8, "--blocks", min=1, max=16, metavar="N",
                               help="At a table: blocks the scripted person puts down, one at a time."),
) -> None:
    """A robot carries out a task in Drake: grounding, AMDP or LTL planning, OMPL and ruckig, live in Meshcat.

    Builds the station of the scenario's robot in its world, prints the
    Meshcat URL, runs the task (the scenario's, a --goal, an --ltl formula,
    or each --command in turn, grounded by a trained model) printing every
    change of the task stack, reports success, and writes OUT/replay.html (a
    self-contained Meshcat replay) and OUT/trajectory.png. Exit 0 on
    success, 1 when the task failed or a command was not understood, 2 on bad input.
    """
    from ..bench.episode import random_starts, run_station_episode
    from ..bench.perturbations import BlockLift
    from ..worlds.top_view import draw_episode

    if scenario_name is None and robot is not None:
        scenario_name = robot_module_or_exit(robot).demo.scenario
    scenario = load_scenario_or_exit(scenario_name, robot)
    defaults = robot_module_or_exit(scenario.robot).demo
    if scenario.world_data.kind == "table":
        if not (goal or ltl or command):
            command, grounder = [defaults.command], grounder or defaults.grounder
        specs = task_specs(scenario, goal, ltl, gltl, command, grounder, model)
        run_table_demo(scenario, specs[0], seed or 0, blocks, headless, realtime, meshcat_host, out, replay)
        return
    if scenario.world_data.kind == "corridor" and not (goal or ltl):
        command = command or ([defaults.command] if defaults.command else [])
        if command and model is None and grounder in (None, "symbols"):
            from .symbols import default_symbol_model

            grounder, model = "symbols", default_symbol_model(scenario.robot)
    specs = task_specs(scenario, goal, ltl, gltl, command, grounder, model)
    if seed is not None and scenario.world_data.kind == "corridor":
        fail("--seed draws random starts in Cleanup Worlds; a corridor scenario starts where its behaviours "
             "are written down", 2)
    if seed is not None:
        from ..planning.task_spec import FormulaSpec
        from ..bench.formulas import formula_start, globally_forbidden

        if isinstance(specs[0], FormulaSpec):
            forbidden = globally_forbidden(scenario.world_data, specs[0].formula)
            scenario = formula_start(scenario, seed, forbidden, outside=tuple(forbidden))
        else:
            scenario = random_starts(scenario, seed)
    meshcat = None
    if not headless or replay:  # a headless run records its replay in a Meshcat no one watches
        from ..systems.meshcat_server import start_meshcat

        meshcat = start_meshcat(meshcat_host)
        xmin, ymin, xmax, ymax = scenario.world_data.bounds
        cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
        meshcat.SetCameraPose([cx, cy - 1.6, 3.4], [cx, cy, 0.0])
        if not headless:
            console.print(f"Meshcat: [bold]{meshcat.web_url()}[/bold]  (open it in a browser to watch)")
    realtime = (not headless) if realtime is None else realtime
    s = scenario.start
    console.print(f"scenario {scenario.name}: {scenario.robot} in world {scenario.world_data.name}, "
                  f"start ({s.x:.2f}, {s.y:.2f}) m")
    out.mkdir(parents=True, exist_ok=True)

    def show_task(index: int, spec) -> None:
        console.print(f"task {index + 1}/{len(specs)}: [bold]{spec.kind} {spec}[/bold]"
                      + ("  (with perturbation)" if perturb else ""))

    def show(t: float, stack: tuple[str, ...]) -> None:
        console.print(f"  {t:6.2f} s  " + ("  >  ".join(stack) if stack else "(the task has ended)"))

    report = run_station_episode(scenario, specs, seed=seed or 0, perturbations=[BlockLift()] if perturb else [],
                                 meshcat=meshcat, pace=realtime, record_html=str(out / "replay.html") if replay else None,
                                 on_stack=show, on_task=show_task)
    if report.perturbed_at is not None:
        console.print(f"  (the block was moved by hand at {report.perturbed_at:.2f} s)")
    for result in report.tasks:
        verdict = "[green]success[/green]" if result.success else "[red]failure[/red]"
        console.print(f"{verdict}: {result.spec}: {result.reason} at {result.ended_at:.1f} s")
    console.print(f"{report.sim_s:.1f} s of sim time in {report.wall_s:.1f} s wall (real-time factor "
                  f"{report.realtime_factor:.2f}); planner tick median {np.median(report.tick_ms):.2f} ms, "
                  f"p99 {np.percentile(report.tick_ms, 99):.2f} ms; {report.plan_waits} control ticks held for a plan")
    for failure in report.failures:
        console.print(f"  skill failure: {failure}")
    draw_episode(scenario, report, out / "trajectory.png")
    console.print(f"saved {out / 'trajectory.png'}" + (f" and {out / 'replay.html'}" if replay else ""))
    if not report.success:
        raise typer.Exit(1)


def run_table_demo(scenario, spec, seed: int, blocks: int, headless: bool, realtime, meshcat_host: str,
                   out: Path, replay: bool = True) -> None:
    """Run ``spec`` at the table (:func:`groundplan.bench.table_episode.run_table_episode`), print what
    happens, write OUT/replay.html; exit 1 unless every block ended off the table, none red in the bin
    where the formula keeps red out of it."""
    from ..planning.domains.pick_place import from_corpus_letters
    from ..planning.ltl.formula import atoms
    from ..systems.station import build_station
    from ..bench.table_episode import run_table_episode

    meshcat = None
    if not headless or replay:
        from ..systems.meshcat_server import start_meshcat

        meshcat = start_meshcat(meshcat_host)
        table = scenario.world_data.table
        meshcat.SetCameraPose([1.9, table.y - 1.1, 1.8], [table.x, table.y, table.z])
        if not headless:
            console.print(f"Meshcat: [bold]{meshcat.web_url()}[/bold]  (open it in a browser to watch)")
    realtime = (not headless) if realtime is None else realtime
    out.mkdir(parents=True, exist_ok=True)
    console.print(f"scenario {scenario.name}: {scenario.robot} at {scenario.world_data.name}; task: "
                  f"[bold]{spec.kind} {spec}[/bold] ({spec.semantics}); {blocks} blocks put down one at a time")
    try:
        station = build_station(scenario, meshcat=meshcat, seed=seed)
    except ValueError as err:
        fail(str(err), 2)
    episode = run_table_episode(
        station, spec, seed=seed, blocks=blocks, pace=realtime,
        record_html=str(out / "replay.html") if replay else None,
        on_place=lambda t, name, colour: console.print(f"  {t:6.1f} s  a person puts down {name} ({colour})"),
        on_stack=lambda t, stack: console.print(f"  {t:6.1f} s  " + ("  >  ".join(stack) or "(idle)")))
    for failure in sorted(set(episode.failures)):
        console.print(f"  skill failure: {failure}")
    where = {b: episode.final_area.get(b) or "off the table" for b in episode.revealed}
    for block in episode.revealed:
        console.print(f"  {block} ({episode.colours[block]}): {where[block]}")
    console.print(f"{episode.sim_s:.1f} s of sim time in {episode.wall_s:.1f} s wall (real-time factor "
                  f"{episode.realtime_factor:.2f}); grasps {episode.grasp_successes}/{episode.grasp_attempts}")
    if replay:
        console.print(f"saved {out / 'replay.html'}")
    red_kept_out = bool({"N_red", "binned_red"} & atoms(from_corpus_letters(spec.formula)))
    if not episode.finished or (red_kept_out and episode.binned("red")):
        console.print("[red]failure[/red]: " + ("a red block is in the bin" if episode.finished else episode.reason))
        raise typer.Exit(1)
    console.print("[green]success[/green]: every block put down was dealt with")


def register(apps: Apps) -> None:
    apps.root.command("demo", epilog=(
        "[bold]Examples[/bold]\n\n"
        "  [cyan]groundplan demo[/cyan]\n\n"
        "  [cyan]groundplan demo --command \"take the chair to the blue room\"[/cyan]\n\n"
        "  [cyan]groundplan demo --perturb --seed 3[/cyan]\n\n"
        "  [cyan]groundplan demo --scenario cleanup-4room --ltl \"& F B G ! R\"[/cyan]\n\n"
        "  [cyan]groundplan demo --scenario cleanup-4room --grounder seq2seq "
        "--command \"go to the blue room but avoid the red room\"[/cyan]\n\n"
        "  [cyan]groundplan demo --robot baxter[/cyan]   (\"put all the blocks except the red ones in the bin\")\n\n"
        "  [cyan]groundplan demo --robot movo --scenario corridor-unseen-1 --command \"go straight and then turn right\"[/cyan]\n\n"
        "  [cyan]groundplan demo --robot baxter --ltl \"G F & S A\" --gltl 0.99[/cyan]"))(demo)
