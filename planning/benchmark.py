"""Planning benchmarks: completion rate, steps, backups and wall time against a backup budget.

Reproduces the experiments of Gopalan et al., "Planning with Abstract Markov
Decision Processes" (ICAPS 2017, section 5; dissertation section 3.5): every
method of a scenario runs ``trials`` seeded episodes at each total backup
budget, and a trial *completes* when the scenario's goal holds within its
``max_steps`` primitive steps. Trial ``i`` uses seed ``seed + i`` for every
method and budget, so all of them start from the same states and see the
same noise: like is compared with like. This module runs the episodes and
keeps one :class:`Record` per cell; :mod:`.benchmark_summary` reads the
records (budget to 99 % completion, wall-time ratios) and writes them as JSON.

A domain is named as ``--domain`` names it (see
:func:`groundplan.planning.domains.load_planning_scenario`). Episodes are the jobs of
:func:`groundplan.sweep.run_sweep`: with ``workers > 1`` or on Ray each
worker rebuilds the scenarios from these names, so nothing unpicklable
crosses processes, and each episode carries its own seed.
"""

from __future__ import annotations

import functools
import math
import statistics
import time
from collections import Counter
from dataclasses import asdict, dataclass, field
from typing import Any, Iterable, Sequence

from ..sweep import collect_sweep
from .domains import load_planning_scenario
from .scenario import PlanningScenario

#: How many distinct failure reasons a record keeps (the rest are counted as "other").
MAX_REASONS = 5
_REASON_CHARS = 160


class UnknownMethod(KeyError):
    """No chosen scenario has this method (the message lists theirs); ``option`` is
    the command-line option that named it."""

    def __init__(self, message: str, option: str = "--method"):
        super().__init__(message)
        self.option = option

    def __str__(self) -> str:
        return str(self.args[0])


# --------------------------------------------------------------------------- records

@dataclass
class Record:
    """The outcome of ``trials`` episodes of one method at one budget in one domain.

    ``completion`` is the fraction of trials that reached the goal within
    the scenario's ``max_steps``; ``mean_steps`` averages the primitive steps
    of the completed trials only (``None`` when none completed); ``backups``
    and ``wall_s`` are means over all trials and ``wall_s_median`` the median
    wall time per episode. ``failures`` counts the reasons the other trials
    ended, most common first. ``budget`` ``None`` means unlimited.
    """

    domain: str
    method: str
    budget: int | None
    trials: int
    completion: float
    mean_steps: float | None
    backups: float
    wall_s: float
    wall_s_median: float
    failures: dict[str, int] = field(default_factory=dict)
    seed: int = 0

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "Record":
        return cls(**{k: data[k] for k in cls.__dataclass_fields__ if k in data})


@dataclass
class _Trial:
    success: bool
    steps: int
    backups: int
    wall_s: float
    reason: str


def _run_trial(scenario: PlanningScenario, method: str, budget: int | None, seed: int) -> _Trial:
    """One episode. An exception in a planner is that trial's failure, not the benchmark's."""
    try:
        result = scenario.run(method, budget, seed)
    except (KeyboardInterrupt, SystemExit):
        raise
    except Exception as error:  # noqa: BLE001 - reported in the record's failures
        return _Trial(False, 0, 0, 0.0, f"{type(error).__name__}: {error}")
    return _Trial(result.success, result.steps, result.backups, result.wall_s, result.reason)


def _record(domain: str, method: str, budget: int | None, seed: int, trials: list[_Trial]) -> Record:
    done = [t for t in trials if t.success]
    walls = [t.wall_s for t in trials]
    reasons = Counter(_short(t.reason) for t in trials if not t.success)
    failures = dict(reasons.most_common(MAX_REASONS))
    other = sum(reasons.values()) - sum(failures.values())
    if other:
        failures["other reasons"] = other
    return Record(
        domain=domain,
        method=method,
        budget=budget,
        trials=len(trials),
        completion=len(done) / len(trials),
        mean_steps=statistics.fmean(t.steps for t in done) if done else None,
        backups=statistics.fmean(t.backups for t in trials),
        wall_s=statistics.fmean(walls),
        wall_s_median=statistics.median(walls),
        failures=failures,
        seed=seed,
    )


def _short(reason: str) -> str:
    reason = " ".join(reason.split())
    return reason if len(reason) <= _REASON_CHARS else reason[: _REASON_CHARS - 1] + "…"


# --------------------------------------------------------------------------- the benchmark

def budget_key(budget: int | None) -> float:
    """Sort key of a budget: ``None`` (unlimited) after every number."""
    return math.inf if budget is None else budget


def benchmark_plan(
    scenarios: dict[str, PlanningScenario],
    methods: Sequence[str] | None = None,
    budgets: Sequence[int | None] | None = None,
) -> list[tuple[str, str, int | None]]:
    """The ``(domain spec, method, budget)`` cells a benchmark runs, in report order.

    Methods default to each scenario's ``benchmark_methods`` (else all its
    methods) and budgets to its budgets for that method. A requested method is
    skipped in domains that lack it; one that no domain has is an error.
    """
    if methods is not None:
        unknown = [m for m in methods if not any(m in s.methods for s in scenarios.values())]
        if unknown:
            known = sorted({m for s in scenarios.values() for m in s.methods})
            raise UnknownMethod(f"unknown method {unknown[0]!r}; the chosen domains have: {', '.join(known)}")
    cells = []
    for spec, scen in scenarios.items():
        chosen = list(methods) if methods is not None else list(scen.benchmark_methods or scen.methods)
        for m in chosen:
            if m not in scen.methods:
                if methods is None:
                    raise ValueError(f"scenario {scen.name!r} lists benchmark method {m!r} but has no such method")
                continue
            for b in sorted(dict.fromkeys(budgets if budgets is not None else scen.budgets_of(m)),
                            key=budget_key):
                cells.append((spec, m, b))
    return cells


def run_planning_benchmark(
    domains: Iterable[str | PlanningScenario],
    methods: Sequence[str] | None = None,
    budgets: Sequence[int | None] | None = None,
    trials: int = 100,
    seed: int = 0,
    workers: int = 1,
    progress: bool = True,
    method_trials: dict[str, int] | None = None,
    backend: str = "local",
    address: str | None = None,
) -> list[Record]:
    """Run every method at every budget for ``trials`` seeded episodes per domain.

    ``domains`` are scenario names (see :func:`load_planning_scenario`) or, with
    ``workers == 1``, scenario objects. ``methods`` and ``budgets`` default
    per scenario (see :func:`benchmark_plan`). Each method runs ``trials``
    episodes per budget, or fewer where its scenario caps them
    (``method_trials``), or exactly ``method_trials[m]`` when given here.
    Trial ``i`` uses seed ``seed + i``. ``workers > 1`` runs that many
    episodes at once, in spawned processes (``backend="local"``) or as Ray
    tasks (``"ray"``, ``address`` a cluster's, else a private head; see
    :mod:`groundplan.sweep`); wall times are then per episode in a worker,
    still comparable between methods. ``progress`` shows a rich progress bar
    on stderr. Ctrl-C raises :class:`BenchmarkInterrupted` with the cells
    that finished.
    """
    method_trials = dict(method_trials or {})
    for n in (trials, *method_trials.values()):
        if n < 1:
            raise ValueError(f"trials must be at least 1, got {n}")
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    scenarios: dict[str, PlanningScenario] = {}
    for d in domains:
        if isinstance(d, PlanningScenario):
            if workers > 1 or backend != "local":
                raise ValueError("with workers > 1 or on Ray pass domains by name, so that each worker can "
                                 "rebuild them")
            scenarios[d.name] = d
        else:
            scenarios[d] = load_planning_scenario(d)
    cells = benchmark_plan(scenarios, methods, budgets)
    chosen = {m for _, m, _ in cells}
    for m in method_trials:
        if m not in chosen:
            raise UnknownMethod(f"episodes given for method {m!r}, which this benchmark does not run; "
                                f"it runs: {', '.join(sorted(chosen))}", option="--episodes-of")
    count = {(spec, m, b): method_trials.get(m, min(trials, scenarios[spec].method_trials.get(m, trials)))
             for spec, m, b in cells}
    jobs = [(spec, m, b, seed + i) for spec, m, b in cells for i in range(count[(spec, m, b)])]
    results: dict[tuple, list[_Trial]] = {cell: [None] * count[cell] for cell in cells}

    left = dict(count)

    def finished(cell: tuple) -> str | None:
        left[cell] -= 1
        return None if left[cell] else f"{scenarios[cell[0]].name} {cell[1]} @ {format_budget(cell[2])}"

    in_process = workers == 1 and backend == "local"  # the scenarios as given (objects too), not rebuilt by name
    episode = (lambda job: _run_trial(scenarios[job[0]], *job[1:])) if in_process else _episode
    with _Progress(progress, len(jobs)) as bar:
        bar.describe(f"{len(jobs)} episodes on {workers} {backend} worker{'s' if workers > 1 else ''}")

        def placed(index: int, trial: _Trial) -> None:
            spec, m, b, s = jobs[index]
            results[(spec, m, b)][s - seed] = trial
            bar.describe(f"{scenarios[spec].name} {m} @ {format_budget(b)}")
            bar.advance(finished((spec, m, b)))

        _done, stopped = collect_sweep(episode, jobs, workers, backend, address, placed)
    if stopped:
        kept = [_record(scenarios[spec].name, m, b, seed, results[(spec, m, b)]) for spec, m, b in cells
                if not left[(spec, m, b)]]
        raise BenchmarkInterrupted(kept, len(cells))

    return [_record(scenarios[spec].name, m, b, seed, results[(spec, m, b)]) for spec, m, b in cells]


class BenchmarkInterrupted(KeyboardInterrupt):
    """Ctrl-C during a benchmark: ``records`` of the cells (domain, method, budget) finished, of ``cells``."""

    def __init__(self, records: list[Record], cells: int):
        super().__init__(f"interrupted after {len(records)} of {cells} cells")
        self.records = records
        self.cells = cells


_scenario_named = functools.lru_cache(maxsize=None)(load_planning_scenario)
"""A domain's scenario rebuilt by name once per worker process."""


def _episode(job: tuple[str, str, int | None, int]) -> _Trial:
    """A sweep's unit of work: one seeded episode of the scenario ``job`` names."""
    spec, method, budget, seed = job
    return _run_trial(_scenario_named(spec), method, budget, seed)


class _Progress:
    """A rich progress bar on stderr; when stderr is not a terminal (a log
    file), one line per finished cell (method and budget); or nothing."""

    def __init__(self, enabled: bool, total: int):
        self.enabled = enabled
        self.total = total
        self._bar = None
        self._done = 0
        self._t0 = time.perf_counter()

    def __enter__(self) -> "_Progress":
        if self.enabled:
            from rich.console import Console
            from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn,
                                       TimeRemainingColumn)

            self._console = Console(stderr=True)
            if self._console.is_terminal:
                self._bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                     TimeElapsedColumn(), TimeRemainingColumn(), console=self._console,
                                     transient=True)
                self._bar.__enter__()
                self._task = self._bar.add_task("benchmark", total=self.total)
        return self

    def describe(self, text: str) -> None:
        if self._bar is not None:
            self._bar.update(self._task, description=text)

    def advance(self, finished_cell: str | None = None) -> None:
        """One more episode done; ``finished_cell`` names the cell it completed, if any."""
        self._done += 1
        if self._bar is not None:
            self._bar.advance(self._task)
        elif self.enabled and finished_cell is not None:
            self._console.print(f"[{time.perf_counter() - self._t0:6.0f} s] {self._done}/{self.total} episodes: "
                                f"{finished_cell} done", highlight=False, soft_wrap=True)

    def __exit__(self, *exc) -> None:
        if self._bar is not None:
            self._bar.__exit__(*exc)


def format_budget(budget: int | None) -> str:
    """A backup budget as the reports print it: ``1,000``, or ``unlimited`` for ``None``."""
    return "unlimited" if budget is None else f"{budget:,}"
