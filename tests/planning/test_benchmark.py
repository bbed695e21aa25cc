"""The planning benchmark on a small real scenario: a noisy 5x5 gridworld.

``grid_scenario`` is a complete :class:`PlanningScenario` (also used by
tests/test_cli.py, through the ``path/to/file.py:function`` domain syntax):
the agent starts in the south-west corner and must reach the north-east one;
each move goes where intended with probability 0.8 and sideways otherwise.
Methods: flat value iteration and BRTDP, and a two-level AMDP whose root
plans over cells and whose subtasks each make one intended move.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from groundplan.planning.amdp import AMDPHierarchy, AMDPNode, Invocation, OnlineAMDPSolver
from groundplan.planning.benchmark import Record, UnknownMethod, run_planning_benchmark
from groundplan.planning.benchmark_summary import read_json, summarise, write_json
from groundplan.planning.domains import UnknownDomain, load_planning_scenario
from groundplan.planning.execution import PolicyActor
from groundplan.planning.mdp import Domain, PredicateTask, Problem
from groundplan.planning.planners import BRTDP, ValueIteration
from groundplan.planning.scenario import PlanningScenario

SIZE = 5
GOAL = (SIZE - 1, SIZE - 1)
# West and south first: with no planning (all values tied) the greedy policy
# pushes into the start corner's walls and never reaches the goal.
MOVES = {"west": (-1, 0), "south": (0, -1), "east": (1, 0), "north": (0, 1)}
SIDEWAYS = {"west": ("south", "north"), "east": ("south", "north"), "south": ("west", "east"),
            "north": ("west", "east")}
SLIP = 0.2


def _inside(x: int, y: int) -> bool:
    return 0 <= x < SIZE and 0 <= y < SIZE


def _move(cell: tuple[int, int], name: str) -> tuple[int, int]:
    dx, dy = MOVES[name]
    nxt = (cell[0] + dx, cell[1] + dy)
    return nxt if _inside(*nxt) else cell


class NoisyGrid(Domain):
    """Cells ``(x, y)``; a move goes as intended w.p. 0.8, else to either side; walls stop it."""

    def actions(self, state):
        return tuple(MOVES)

    def transitions(self, state, action):
        outcomes: dict = {}
        for name, p in ((action, 1.0 - SLIP), *((side, SLIP / 2) for side in SIDEWAYS[action])):
            nxt = _move(state, name)
            outcomes[nxt] = outcomes.get(nxt, 0.0) + p
        return [(p, s) for s, p in outcomes.items()]


class CellMoves(Domain):
    """The AMDP root's abstract model: deterministic moves between cells, as ``go(dx, dy)`` subtasks."""

    def actions(self, state):
        return tuple(Invocation("go", d) for d in MOVES.values() if _inside(state[0] + d[0], state[1] + d[1]))

    def transitions(self, state, action):
        dx, dy = action.args
        return [(1.0, (state[0] + dx, state[1] + dy))]


def _go_task(args, start):
    target = (start[0] + args[0], start[1] + args[1])
    # A slip ends the subtask like any other step (no extra penalty), so the
    # subtask never prefers dithering against a wall to moving.
    return PredicateTask(goal=lambda s: s == target, failure=lambda s: s != start and s != target,
                         failure_reward=-1.0, description=f"reach {target}")


def _amdp(budget, seed):
    nodes = {
        "reach": AMDPNode("reach", 1, lambda args, s: s, CellMoves(), lambda args, s: PredicateTask(lambda c: c == GOAL),
                          ValueIteration),
        "go": AMDPNode("go", 0, lambda args, s: s, NoisyGrid(), _go_task, ValueIteration),
    }
    return OnlineAMDPSolver(AMDPHierarchy(nodes, Invocation("reach")), budget)


def _flat(make_planner):
    def method(budget, seed):
        return PolicyActor(make_planner(budget, seed), Problem(NoisyGrid(), GOAL_TASK, (0, 0)))

    return method


GOAL_TASK = PredicateTask(goal=lambda s: s == GOAL, description=f"at {GOAL}")


def _draw(trajectory, path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(3, 3))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.plot([s[0] for s in trajectory], [s[1] for s in trajectory], marker="o")
    ax.set_xlim(-0.5, SIZE - 0.5)
    ax.set_ylim(-0.5, SIZE - 0.5)
    fig.savefig(path)


def grid_scenario() -> PlanningScenario:
    return PlanningScenario(
        name="grid",
        description="A noisy 5x5 gridworld: from the south-west corner to the north-east one.",
        domain=NoisyGrid(),
        goal=GOAL_TASK,
        start=lambda rng: (0, 0),
        methods={"amdp": _amdp, "vi": _flat(lambda b, s: ValueIteration(b)),
                 "brtdp": _flat(lambda b, s: BRTDP(b, seed=s))},
        max_steps=40,
        state_count=SIZE * SIZE,
        optimal_steps=2 * (SIZE - 1),
        draw=_draw,
        describe_state=lambda s: f"cell {s}",
        default_budgets=(1, 100_000),
        benchmark_methods=("amdp", "brtdp"),
    )


GRID_SPEC = f"{Path(__file__).resolve()}:grid_scenario"

FIELDS = {"domain", "method", "budget", "trials", "completion", "mean_steps", "backups", "wall_s", "wall_s_median",
          "failures", "seed"}


@pytest.fixture(scope="module")
def records():
    return run_planning_benchmark([grid_scenario()], methods=["vi", "brtdp", "amdp"], budgets=[100_000, 1],
                                  trials=12, seed=3, progress=False)


def test_records_have_every_field(records):
    assert len(records) == 6
    for r in records:
        assert set(r.to_dict()) == FIELDS
        assert r.domain == "grid" and r.trials == 12 and r.seed == 3
    # methods in the order asked, budgets ascending
    assert [(r.method, r.budget) for r in records] == [
        ("vi", 1), ("vi", 100_000), ("brtdp", 1), ("brtdp", 100_000), ("amdp", 1), ("amdp", 100_000)]


def test_ample_budget_completes_and_one_backup_does_not(records):
    by = {(r.method, r.budget): r for r in records}
    for method in ("vi", "brtdp", "amdp"):
        ample = by[(method, 100_000)]
        assert ample.completion == 1.0, ample
        assert ample.mean_steps >= 8 and ample.failures == {}
        assert ample.backups > 1 and ample.wall_s > 0 and ample.wall_s_median > 0
    for method in ("vi", "brtdp"):
        starved = by[(method, 1)]
        assert starved.completion < 0.5, starved
        assert starved.backups <= 1
        assert sum(starved.failures.values()) == round(12 * (1 - starved.completion))
        assert "not solved within 40 steps" in starved.failures


def test_json_round_trip(records, tmp_path):
    path = write_json(tmp_path / "bench.json", records, trials=12)
    loaded, summary = read_json(path)
    assert loaded == records
    data = json.loads(path.read_text())
    assert data["meta"] == {"trials": 12}
    assert {m["method"] for m in summary["methods"]} == {"vi", "brtdp", "amdp"}


def test_summary_budget_to_target_and_ratios(records):
    summary = summarise(records)
    by = {m.method: m for m in summary.methods}
    assert by["vi"].reached and by["vi"].budget == 100_000 and by["vi"].wall_s_median > 0
    assert {r.method for r in summary.ratios} == {"vi", "brtdp"}
    for ratio in summary.ratios:
        assert ratio.baseline == "amdp" and ratio.at_target and ratio.level == 0.99
        assert ratio.ratio == pytest.approx(ratio.wall_s_median / ratio.baseline_wall_s_median)


def _rec(method, budget, completion, wall):
    return Record("d", method, budget, 10, completion, 5.0, budget, wall, wall)


def test_a_method_short_of_the_level_gets_a_lower_bound():
    records = [_rec("amdp", 10, 0.5, 0.01), _rec("amdp", 100, 1.0, 0.02),
               _rec("brtdp", 10, 0.0, 0.1), _rec("brtdp", 1000, 0.8, 0.5), _rec("brtdp", 100, 0.6, 0.3)]
    summary = summarise(records)
    by = {m.method: m for m in summary.methods}
    assert by["amdp"].budget == 100 and by["amdp"].wall_s_median == 0.02
    assert not by["brtdp"].reached and by["brtdp"].budget is None and by["brtdp"].best_completion == 0.8
    (ratio,) = summary.ratios
    assert ratio.lower_bound and ratio.at_target and ratio.level == 0.99
    assert ratio.budget == 1000 and ratio.completion == 0.8 and ratio.baseline_budget == 100
    assert ratio.ratio == pytest.approx(25.0) and ratio.meets_claim


def test_the_level_is_the_baselines_best_when_it_misses_the_target():
    records = [_rec("amdp", 10, 0.2, 0.01), _rec("amdp", 100, 0.5, 0.02),
               _rec("brtdp", 10, 0.0, 0.05), _rec("brtdp", 100, 0.5, 0.1)]
    (ratio,) = summarise(records).ratios
    assert ratio.level == 0.5 and not ratio.at_target and not ratio.lower_bound
    assert ratio.budget == 100 and ratio.ratio == pytest.approx(5.0) and not ratio.meets_claim


def test_no_ratio_when_the_baseline_never_completes():
    records = [_rec("amdp", 10, 0.0, 0.01), _rec("brtdp", 10, 0.5, 0.05)]
    assert summarise(records).ratios == []


def test_defaults_come_from_the_scenario():
    records = run_planning_benchmark([grid_scenario()], trials=2, progress=False)
    assert [(r.method, r.budget) for r in records] == [("amdp", 1), ("amdp", 100_000), ("brtdp", 1),
                                                        ("brtdp", 100_000)]


def test_a_scenario_gives_a_method_its_own_budgets_and_trial_cap():
    scen = grid_scenario()
    scen.method_budgets = {"brtdp": (100_000, 50_000)}
    scen.method_trials = {"brtdp": 2}
    records = run_planning_benchmark([scen], trials=3, progress=False)
    assert [(r.method, r.budget, r.trials) for r in records] == [
        ("amdp", 1, 3), ("amdp", 100_000, 3), ("brtdp", 50_000, 2), ("brtdp", 100_000, 2)]
    capped_below = run_planning_benchmark([scen], methods=["brtdp"], budgets=[100_000], trials=1, progress=False)
    assert [r.trials for r in capped_below] == [1]
    chosen = run_planning_benchmark([scen], methods=["brtdp"], budgets=[100_000], trials=1,
                                    method_trials={"brtdp": 4}, progress=False)
    assert [r.trials for r in chosen] == [4]


def test_progress_to_a_log_file_is_a_line_per_finished_cell(capsys):
    run_planning_benchmark([grid_scenario()], methods=["vi"], budgets=[1, 100_000], trials=2, progress=True)
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 2, lines
    assert lines[0].endswith("2/4 episodes: grid vi @ 1 done") and lines[1].endswith("4/4 episodes: grid vi @ 100,000 done")


def test_same_seeds_for_every_method():
    seen = []
    scen = grid_scenario()
    run = scen.run
    scen.run = lambda method, budget, seed, **kw: (seen.append((method, budget, seed)), run(method, budget, seed))[1]
    run_planning_benchmark([scen], budgets=[1, 100_000], trials=3, seed=7, progress=False)
    seeds = {}
    for method, budget, seed in seen:
        seeds.setdefault((method, budget), []).append(seed)
    assert all(s == [7, 8, 9] for s in seeds.values()) and len(seeds) == 4


def test_workers_rebuild_the_scenario_by_name():
    serial = run_planning_benchmark([GRID_SPEC], methods=["vi"], budgets=[1, 100_000], trials=4, progress=False)
    pooled = run_planning_benchmark([GRID_SPEC], methods=["vi"], budgets=[1, 100_000], trials=4, workers=2,
                                    progress=False)
    assert [(r.method, r.budget, r.completion, r.mean_steps, r.backups) for r in pooled] == \
        [(r.method, r.budget, r.completion, r.mean_steps, r.backups) for r in serial]


def test_unknown_names():
    with pytest.raises(UnknownDomain, match="no-such-domain"):
        load_planning_scenario("no-such-domain")
    with pytest.raises(UnknownMethod, match="astral"):
        run_planning_benchmark([grid_scenario()], methods=["astral"], trials=1, progress=False)
    with pytest.raises(ValueError, match="by name"):
        run_planning_benchmark([grid_scenario()], trials=1, workers=2, progress=False)


def test_plots_are_png_files(records, tmp_path):
    from groundplan.planning.benchmark_plots import plot_records

    paths = plot_records(records, tmp_path / "plots")
    assert sorted(p.name for p in paths) == ["grid-completion.png", "grid-steps.png"]
    for p in paths:
        data = p.read_bytes()
        assert len(data) > 1000 and data[:8] == b"\x89PNG\r\n\x1a\n"
