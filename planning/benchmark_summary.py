"""What a planning benchmark's records say, and the JSON file that keeps them.

:func:`summarise` finds, per domain and method, the smallest budget that
reaches the target completion rate (99 %) and the median wall time per
episode there, and the ratio of each flat method's wall time to the AMDP's at
the same completion level (the ICAPS 2017 claim, section 5: flat BRTDP needs
at least ten times AMDP's wall time to complete as often); a method that
never gets there is bounded below by its wall time at its largest budget.
:func:`write_json` stores records, summary, run options and provenance;
:func:`read_json` reads the records back (for plots and comparisons).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Sequence

from .. import provenance
from .benchmark import Record, budget_key

#: Completion rate that counts as "solved" in the summary (99 of 100 trials).
TARGET_COMPLETION = 0.99
#: The hierarchical method every flat method is compared with.
BASELINE_METHOD = "amdp"
#: The ICAPS 2017 claim: a flat planner needs at least this factor of AMDP's wall time.
CLAIM_FACTOR = 10.0


@dataclass
class MethodSummary:
    """The smallest budget at which ``method`` completes ``target`` of its trials in ``domain``.

    ``budget`` and ``wall_s_median`` are ``None`` when no budget reached
    the target; ``best_completion`` is the highest rate any budget reached.
    """

    domain: str
    method: str
    target: float
    budget: int | None
    wall_s_median: float | None
    reached: bool
    best_completion: float


@dataclass
class WallTimeRatio:
    """Median wall time of ``method`` over ``baseline``'s at the completion rate ``level``.

    ``level`` is the target completion rate, or the baseline's best rate
    when it falls short of the target (``at_target`` says which). When
    ``method`` reaches ``level`` too, the ratio compares the two at their
    smallest budgets reaching it. When it never does, ``lower_bound`` is set
    and the ratio uses ``method``'s wall time at its largest budget: its
    time to reach ``level`` is at least that. ``meets_claim`` is whether the
    ratio is at least the claim factor (10 in ICAPS 2017).
    """

    domain: str
    method: str
    baseline: str
    level: float
    at_target: bool
    budget: int | None
    baseline_budget: int | None
    wall_s_median: float
    baseline_wall_s_median: float
    ratio: float | None
    meets_claim: bool
    lower_bound: bool = False
    completion: float = 1.0


@dataclass
class Summary:
    target: float
    baseline: str
    claim_factor: float
    methods: list[MethodSummary]
    ratios: list[WallTimeRatio]

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def _smallest_reaching(records: list[Record], level: float) -> Record | None:
    for r in sorted(records, key=lambda r: budget_key(r.budget)):
        if r.completion >= level - 1e-9:
            return r
    return None


def summarise(
    records: Sequence[Record],
    target: float = TARGET_COMPLETION,
    baseline: str = BASELINE_METHOD,
    claim_factor: float = CLAIM_FACTOR,
) -> Summary:
    """Budget to ``target`` completion per domain and method, and wall-time ratios to ``baseline``.

    Every method other than ``baseline`` gets a ratio in each domain where
    both ran and the baseline completed at least one trial: the median
    per-episode wall time at the smallest budget reaching the level (the
    target, or the baseline's best rate if lower) over the baseline's at its
    own smallest such budget; budgets may differ, the comparison is at equal
    completion, as in ICAPS 2017 figure 3. A method that never reaches the
    level gets a lower bound (see :class:`WallTimeRatio`).
    """
    groups: dict[tuple[str, str], list[Record]] = {}
    for r in records:
        groups.setdefault((r.domain, r.method), []).append(r)
    methods = []
    for (domain, method), rs in groups.items():
        hit = _smallest_reaching(rs, target)
        methods.append(MethodSummary(domain, method, target, hit.budget if hit else None,
                                     hit.wall_s_median if hit else None, hit is not None,
                                     max(r.completion for r in rs)))
    ratios = []
    for (domain, method), rs in groups.items():
        base = groups.get((domain, baseline))
        if method == baseline or base is None:
            continue
        level = min(target, max(r.completion for r in base))
        if level <= 0.0:
            continue
        theirs = _smallest_reaching(base, level)
        mine = _smallest_reaching(rs, level)
        lower_bound = mine is None
        if lower_bound:
            mine = max(rs, key=lambda r: budget_key(r.budget))
        ratio = mine.wall_s_median / theirs.wall_s_median if theirs.wall_s_median > 0 else None
        ratios.append(WallTimeRatio(domain, method, baseline, level, level >= target - 1e-9, mine.budget,
                                    theirs.budget, mine.wall_s_median, theirs.wall_s_median, ratio,
                                    ratio is not None and ratio >= claim_factor, lower_bound, mine.completion))
    return Summary(target, baseline, claim_factor, methods, ratios)


# --------------------------------------------------------------------------- JSON

def to_json(records: Sequence[Record], summary: Summary | None = None, **meta: Any) -> dict[str, Any]:
    """The JSON document: ``records`` (one per domain, method and budget), ``summary``, ``meta``."""
    summary = summary if summary is not None else summarise(records)
    return {"records": [r.to_dict() for r in records], "summary": summary.to_dict(), "meta": meta}


def write_json(path: str | Path, records: Sequence[Record], summary: Summary | None = None, **meta: Any) -> Path:
    """Write :func:`to_json` with its provenance; the seeds recorded are the trials' base seeds."""
    seeds = {"seed": meta["seed"]} if "seed" in meta else {"seeds": sorted({r.seed for r in records})}
    return provenance.write_json(path, to_json(records, summary, **meta), seeds)


def read_json(path: str | Path) -> tuple[list[Record], dict[str, Any]]:
    """The records of a benchmark JSON file and its summary (as a plain dict)."""
    data = json.loads(Path(path).read_text())
    return [Record.from_dict(r) for r in data["records"]], data.get("summary", {})
