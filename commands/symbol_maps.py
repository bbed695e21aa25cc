"""Commands on unseen corridor maps: planned on the map, and run in the Drake station (``eval symbols``,
``bench symbols``), the Drake runs on the sweep runner (:func:`groundplan.sweep.run_sweep`)."""

from __future__ import annotations

import time
from typing import Optional

import numpy as np
from rich import box
from rich.table import Table

from ..console import console
from .options import Sweep
from .symbols import corridor_scenarios, progress_bar, start_of


def drake_run(scenario, spec, seed: int, localisation_errors: Optional[list] = None):
    """One symbol sequence run by the Drake station from the scenario's start: (final pose, report); a robot that
    localises itself appends its estimate's position error at every scan to ``localisation_errors``."""
    from ..bench.episode import run_station_episode
    from ..systems.station import build_station

    station = build_station(scenario, seed=seed)
    report = run_station_episode(station, specs=[spec], seed=seed, on_end=(
        None if localisation_errors is None else lambda context: localisation_errors.extend(localiser_errors(station, context))))
    return tuple(float(v) for v in report.trajectory[-1][1:4]), report


class MapsInterrupted(KeyboardInterrupt):
    """Ctrl-C during the Drake runs of :func:`evaluate_on_maps`: ``result`` is over the runs that finished."""

    def __init__(self, result: dict):
        super().__init__("interrupted")
        self.result = result


def symbol_drake_job(job: tuple) -> tuple:
    """A sweep's unit of work: one symbol sequence run in the Drake station of the corridor scenario named (loaded
    in the worker: a scenario does not pickle); (final pose, report, the localiser's errors)."""
    world, robot, spec, seed = job
    errors: list = []
    end, report = drake_run(corridor_scenarios(world, robot)[0], spec, seed, errors)
    return end, report, errors


def localiser_errors(station, context) -> list[float]:
    """The localiser's position error at every scan of a run (none for a robot without one)."""
    systems = {s.get_name(): s for s in station.diagram.GetSystems()}
    return [float(e) for e in systems["localiser"].errors(context)] if "localiser" in systems else []


def evaluate_on_maps(model, pairs, scenarios, drake: Optional[int], seed: int, robot: str = "turtlebot",
                     sweep: Sweep = Sweep()) -> dict:
    """Every (command, behaviour) in every scenario: on the map, and in Drake for the first ``drake`` pairs
    (on ``sweep``: :func:`groundplan.sweep.run_sweep`). Ctrl-C during the Drake runs raises
    :class:`MapsInterrupted` with the result over those that finished."""
    from ..robots import robot_module
    from ..symbols.evaluation import map_success, success_table, unseen_phrasing_accuracy
    from ..symbols.evaluation import MapRun

    footprint = robot_module(robot).footprint
    worlds = {s.name: (s.world_data.corridor_map, start_of(s), {b: g.region() for b, g in s.behaviours.items()})
              for s in scenarios}
    accuracy, per_behaviour = unseen_phrasing_accuracy(model.translator.translate, pairs, model.references)
    runs = map_success(model, pairs, worlds, footprint, model.references)
    table = success_table(runs)
    result = {"translation_accuracy": accuracy, "translation_per_behaviour": per_behaviour,
              "map_success_rate": table["success_rate"], "map_per_world": table["per_world"],
              "map_per_behaviour": table["per_behaviour"], "runs": len(runs)}
    limit = len(runs) if drake is None else min(drake, len(runs))
    drake_runs, errors, interrupted = [], [], False
    if limit:
        by_name = {s.name: s for s in scenarios}
        wall0, sim_total, wall_total = time.perf_counter(), 0.0, 0.0
        placed: list = [None] * limit
        jobs, where, specs = [], [], {}
        for k, run in enumerate(runs[:limit]):
            spec = specs[k] = model.ground(run.command).spec
            if spec.symbols:
                jobs.append((run.world, robot, spec, seed))
                where.append(k)
            else:
                placed[k] = MapRun(run.world, run.behaviour, run.command, spec.symbols, run.translated_right,
                                   False, None, "no symbol")
        with progress_bar("Drake station runs", limit) as advance:
            for _ in range(limit - len(jobs)):
                advance()
            done, interrupted = sweep.collect(symbol_drake_job, jobs, lambda _index, _result: advance())
        for index, (end, report, scan_errors) in sorted(done.items()):
            k, run = where[index], runs[where[index]]
            errors += scan_errors
            sim_total, wall_total = sim_total + report.sim_s, wall_total + report.wall_s
            ok = by_name[run.world].behaviours[run.behaviour].region().holds(*end)
            placed[k] = MapRun(run.world, run.behaviour, run.command, specs[k].symbols, run.translated_right, ok,
                               end, report.reason)
        drake_runs = [r for r in placed if r is not None]
        limit = len(drake_runs)
        drake_table = success_table(drake_runs)
        result.update({"drake_runs": limit, "drake_success_rate": drake_table["success_rate"],
                       "drake_per_world": drake_table["per_world"], "drake_per_behaviour": drake_table["per_behaviour"],
                       "drake_wall_s": time.perf_counter() - wall0,
                       "drake_failures": [vars(r) for r in drake_runs if not r.success],
                       "drake_realtime_factor": sim_total / wall_total if wall_total > 0 else float("nan")})
        if errors:
            result.update({"localisation_error_m_median": float(np.median(errors)),
                           "localisation_error_m_p95": float(np.percentile(errors, 95)), "localisation_scans": len(errors)})
            console.print(f"ICP localisation: position error median {np.median(errors) * 100:.1f} cm, p95 "
                          f"{np.percentile(errors, 95) * 100:.1f} cm over {len(errors)} scans")
        headline = drake_table
    else:
        headline = table
    result.update({"success_rate": headline["success_rate"], "per_world": headline["per_world"],
                   "per_behaviour": headline["per_behaviour"],
                   "success_from": "drake station" if limit else "map (no simulator)"})
    show = Table("", *table["per_world"], "all", box=box.SIMPLE_HEAD, title="success on unseen maps")
    show.add_row("map", *(f"{v:.0%}" for v in table["per_world"].values()), f"{table['success_rate']:.0%}")
    if limit:
        show.add_row(f"Drake ({limit} runs)", *(f"{drake_table['per_world'][w]:.0%}" if w in drake_table["per_world"]
                                                else "-" for w in table["per_world"]), f"{drake_table['success_rate']:.0%}")
    console.print(show)
    console.print(f"translation accuracy on these commands: {accuracy:.1%}")
    for r in (drake_runs or runs):
        if not r.success:
            console.print(f"  failed: {r.world} {r.behaviour} {r.command!r} -> {' '.join(r.symbols)}: {r.reason}")
    if interrupted:
        result["interrupted"] = True
        raise MapsInterrupted(result)
    return result
