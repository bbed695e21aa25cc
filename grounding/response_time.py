"""How fast the robot responds: command to a policy ready to execute (Arumugam et al., RSS 2017; Figure 4.6).

For every (correctly grounded) command, the time from its grounded goal to
the first primitive action: for the AMDP planners the top-down solve down
to the first primitive, for flat BRTDP its planning call. Three planners
(:mod:`groundplan.grounding.goal_planning`): AMDP, NH and BASE, on the
corpus's layout and on the layout doubled in size. Planning time depends
only on the goal and its level, so each distinct (planner, level, goal) is
timed ``repeats`` times (median kept) and shared by the commands naming it;
BASE plans the ground goal, whatever the level. Times are this process's
CPU time (one thread), so other work on a shared machine does not inflate
them; wall times are reported beside them. A planner that exhausts the
backup cap answers with its best policy so far; such times are flagged
censored (lower bounds, which makes AMDP/BASE ratios conservative).

Each distinct (layout, planner, level, goal) is one job of the shared sweep
runner (:mod:`groundplan.sweep`), timed inside its worker (which builds and
warms up each layout once); timings are placed by job, so the commands'
rows keep their order on any worker count (CPU times aside, the same
backups and caps). Ctrl-C keeps the commands whose three planners finished.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
from scipy.stats import wilcoxon

from ..planning.domains.cleanup import CleanupConfig, CleanupLayout
from ..planning.planners.base import BackupBudget
from ..sweep import collect_sweep
from .dataset import corpus_layout, corpus_world
from .goal_planning import PLANNERS, PlanningWorld, doubled, make_actor
from ..planning.domains.cleanup_binding import bind
from .prediction import LiftedExample

RATIOS = (("AMDP/BASE", "amdp", "base"), ("NH/BASE", "nh", "base"), ("AMDP/NH", "amdp", "nh"))
FAST = 0.1  # seconds: the 100 ms target


@dataclass
class Timing:
    """Wall time, this process's CPU time (what an unloaded core would take), backups, cap reached."""

    seconds: float
    cpu_seconds: float
    backups: int
    censored: bool


def time_first_action(world: PlanningWorld, planner: str, level: int, goal: str, seed: int,
                      budget: int | None) -> Timing:
    """Build the planner for the goal and time its first ``act`` on the start state."""
    cap = BackupBudget(budget)
    actor = make_actor(world, planner, level, goal, seed, cap)
    t0, c0 = time.perf_counter(), time.process_time()
    actor.act(world.initial)
    return Timing(time.perf_counter() - t0, time.process_time() - c0, cap.spent, cap.exhausted)


@dataclass
class LayoutReport:
    """Per-command times of each planner on one layout, their summary and the paired ratio tests."""

    name: str
    state_count: int
    levels: list[int]
    seconds: dict[str, list[float]]
    wall_seconds: dict[str, list[float]]
    censored: dict[str, list[bool]]
    summary: dict[str, dict] = field(default_factory=dict)
    ratios: dict[str, dict] = field(default_factory=dict)

    @property
    def commands(self) -> int:
        return len(self.levels)

    def ratio_values(self, name: str, level: int | None = None) -> np.ndarray:
        _, a, b = next(r for r in RATIOS if r[0] == name)
        x, y = np.array(self.seconds[a]), np.array(self.seconds[b])
        keep = np.ones(len(x), bool) if level is None else np.array(self.levels) == level
        return x[keep] / np.maximum(y[keep], 1e-9)

    def to_dict(self) -> dict:
        return {"name": self.name, "state_count": self.state_count, "commands": self.commands,
                "summary": self.summary, "ratios": self.ratios}


@dataclass
class ResponseReport:
    """Every layout's report; ``interrupted``: Ctrl-C stopped the timings, and each layout holds the commands
    whose planners all finished (a layout with none is left out), ``timings`` of ``timings_total`` done."""

    layouts: list[LayoutReport]
    inference: dict | None
    settings: dict
    timings: int = 0
    timings_total: int = 0
    interrupted: bool = False

    def to_dict(self) -> dict:
        return {"settings": self.settings, "inference": self.inference, "layouts": [l.to_dict() for l in self.layouts],
                "timings": self.timings, "timings_total": self.timings_total, "interrupted": self.interrupted}


def _quantiles(values: Sequence[float]) -> dict:
    v = np.asarray(values, dtype=float)
    return {"median": float(np.median(v)), "q25": float(np.quantile(v, 0.25)), "q75": float(np.quantile(v, 0.75))}


def _summarise(report: LayoutReport, extra: np.ndarray) -> None:
    for planner in PLANNERS:
        total = np.array(report.seconds[planner]) + extra
        wall = np.array(report.wall_seconds[planner]) + extra
        report.summary[planner] = {"median_s": float(np.median(total)), "p90_s": float(np.quantile(total, 0.9)),
                                   "within_100ms": float(np.mean(total <= FAST)),
                                   "wall_median_s": float(np.median(wall)), "wall_p90_s": float(np.quantile(wall, 0.9)),
                                   "censored": float(np.mean(report.censored[planner]))}
    for name, a, b in RATIOS:
        ratio = report.ratio_values(name)
        x, y = np.array(report.seconds[a]), np.array(report.seconds[b])
        try:
            p = float(wilcoxon(x, y).pvalue)
        except ValueError:  # every paired difference is zero
            p = 1.0
        by_level = {f"L{lv}": _quantiles(report.ratio_values(name, lv)) for lv in sorted(set(report.levels))}
        report.ratios[name] = {**_quantiles(ratio), "at_most_one_eighth": float(np.mean(ratio <= 1 / 8)),
                               "wilcoxon_p": p, "by_level": by_level}


@lru_cache(maxsize=2)
def _warm_world(config: CleanupConfig, seed: int, budget: int | None) -> PlanningWorld:
    """The layout's planning world in this process, after a warm-up plan per planner (the first plan of a
    process pays for imports and caches, not for planning)."""
    world = PlanningWorld(CleanupLayout(config))
    for planner in PLANNERS:
        time_first_action(world, planner, 2, "agentInRegion agent0 room0", seed, budget)
    return world


def _timing_job(job: tuple) -> Timing:
    """A sweep's unit of work: one (planner, level, goal) on one layout, timed ``repeats`` times, medians kept."""
    config, planner, level, goal, seed, budget, repeats = job
    world = _warm_world(config, seed, budget)
    runs = [time_first_action(world, planner, level, goal, seed, budget) for _ in range(repeats)]
    return Timing(float(np.median([r.seconds for r in runs])), float(np.median([r.cpu_seconds for r in runs])),
                  runs[0].backups, any(r.censored for r in runs))


def run_response_benchmark(examples: Sequence[LiftedExample], classifier=None, repeats: int = 1, seed: int = 0,
                           budget: int | None = 100_000, layouts: dict[str, CleanupLayout] | None = None,
                           progress: Callable[[str], None] | None = None, workers: int = 1,
                           backend: str = "local", address: str | None = None) -> ResponseReport:
    """Time every command's goal with every planner on each layout (default: the corpus's and doubled);
    ``workers``, ``backend``, ``address``: :func:`groundplan.sweep.run_sweep`."""
    say = progress or (lambda message: None)
    world = corpus_world()
    inference = None
    commands = list(examples)
    if classifier is not None:
        seconds, kept_idx = [], []
        for i, ex in enumerate(commands):
            t0 = time.process_time()
            prediction = classifier.predict([ex.text])[0]
            seconds.append(time.process_time() - t0)
            if (prediction.level, prediction.lifted) == (ex.level, ex.lifted):
                kept_idx.append(i)
        inference = {"median_s": float(np.median(seconds)), "p90_s": float(np.quantile(seconds, 0.9)),
                     "correct": len(kept_idx), "of": len(commands)}
        extra = np.array([seconds[i] for i in kept_idx])
        commands = [commands[i] for i in kept_idx]
        say(f"{len(commands)} of {inference['of']} commands grounded correctly")
    else:
        extra = np.zeros(len(commands))
    goals = [(ex.level, str(bind(ex.lifted, world))) for ex in commands]
    base_layout = corpus_layout()
    layouts = layouts or {"corpus": base_layout, "doubled": CleanupLayout(doubled(base_layout.config))}
    keys, jobs, labels = {}, [], []  # (layout, planner, level or 0 for BASE, task) -> job index
    command_keys = {name: [] for name in layouts}
    for name, layout in layouts.items():
        planning_world = PlanningWorld(layout)
        for level, goal in goals:
            row = {}
            for planner in PLANNERS:
                key = (name, planner, 0 if planner == "base" else level, str(planning_world.task(goal)[0]))
                if key not in keys:
                    keys[key] = len(jobs)
                    jobs.append((layout.config, planner, level, goal, seed, budget, repeats))
                    labels.append(f"{name}: {planner} L{level} {goal}")
                row[planner] = keys[key]
            command_keys[name].append(row)

    def finished(index: int, timing: Timing) -> None:
        say(f"{labels[index]}: {timing.cpu_seconds * 1e3:.1f} ms CPU ({timing.seconds * 1e3:.1f} ms wall), "
            f"{timing.backups:,} backups{' (cap reached)' if timing.censored else ''}")

    say(f"{len(jobs)} distinct (layout, planner, level, goal) to time for {len(commands)} commands on "
        f"{len(layouts)} layouts, {workers} at once")
    try:
        done, stopped = collect_sweep(_timing_job, jobs, workers, backend, address, finished)
    finally:
        _warm_world.cache_clear()  # the worlds of an in-process sweep are not kept past it
    reports = []
    for name, layout in layouts.items():
        complete = [i for i, row in enumerate(command_keys[name]) if all(j in done for j in row.values())]
        if not complete:
            continue
        rows = [command_keys[name][i] for i in complete]
        seconds = {p: [done[row[p]].cpu_seconds for row in rows] for p in PLANNERS}
        wall_seconds = {p: [done[row[p]].seconds for row in rows] for p in PLANNERS}
        censored = {p: [done[row[p]].censored for row in rows] for p in PLANNERS}
        report = LayoutReport(name, layout.state_count(), [goals[i][0] for i in complete], seconds, wall_seconds,
                              censored)
        _summarise(report, extra[complete])
        reports.append(report)
    return ResponseReport(reports, inference, {"repeats": repeats, "seed": seed, "backup_cap": budget,
                                               "commands": len(commands)}, len(done), len(jobs), stopped)


def plot_ratios(report: ResponseReport, path: str | Path) -> Path:
    """Box plots of the three ratios per level, one panel per layout, log scale (after Figure 4.6)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, len(report.layouts), figsize=(5.5 * len(report.layouts), 4), squeeze=False)
    colours = ("#4c72b0", "#dd8452", "#55a868")
    for ax, layout in zip(axes[0], report.layouts):
        levels = sorted(set(layout.levels))
        width = 0.8 / len(RATIOS)
        for k, ((name, _, _), colour) in enumerate(zip(RATIOS, colours)):
            data = [layout.ratio_values(name, lv) for lv in levels]
            positions = [i + (k - 1) * width for i in range(len(levels))]
            parts = ax.boxplot(data, positions=positions, widths=width * 0.9, patch_artist=True, showfliers=False)
            for box in parts["boxes"]:
                box.set_facecolor(colour)
            ax.plot([], [], color=colour, lw=6, label=name)
        ax.axhline(1.0, color="black", lw=0.8)
        ax.axhline(1 / 8, color="grey", lw=0.8, ls="--")
        ax.set_yscale("log")
        ax.set_xticks(range(len(levels)), [f"L{lv}" for lv in levels])
        ax.set_ylabel("planning time ratio")
        ax.set_title(f"{layout.name} layout ({layout.state_count:,} states, {layout.commands} commands)", fontsize=9)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
