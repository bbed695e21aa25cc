"""Real commands run end to end in Drake: grounding accuracy and execution success, apart and together.

The benchmark of ``groundplan bench commands``: from the RSS 2017 corpus
(Arumugam et al. 2017; shipped in ``datasets/``) it draws, seeded, L1 and L2
commands whose gold goal the scenario can realise (it binds to the
scenario's objects and does not hold at the start), trains the multi-level
Single-RNN classifier on every other command of the corpus, grounds each
drawn command with it and runs the grounded goal in the station. A
grounding is correct when it binds to the same propositions as the gold
goal in the scenario (``agentInRegion roomIsGreen`` at L1 and ``agentInRoom
roomIsGreen`` at L2 are the same goal). An unsure grounding does not move
the robot and counts as a failed execution.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np

from ..datasets import RSS2017_CORPUS
from ..grounding.dataset import label_space_of, load_multilevel_corpus
from ..grounding.grounders import ClassifierGrounder
from ..grounding.lifting import BindingError, bind_goal
from ..grounding.reward_functions import load_label_space
from ..grounding.training import train_classifier
from ..planning.task_spec import GoalSpec, parse_reward_function
from .episode import run_episode
from .scenario import Scenario
from .state_projection import state_template


@dataclass(frozen=True)
class CommandRun:
    """One drawn command: its gold and predicted goals, whether they agree, and how the run ended."""

    text: str
    level: int
    gold: str
    predicted: str
    probability: float
    unsure: bool
    grounded_correctly: bool
    executed: bool
    succeeded: bool
    sim_s: float
    reason: str


def realisable(scenario: Scenario, lifted: str) -> bool:
    """Whether the lifted goal binds to the scenario's objects and does not already hold at its start."""
    state = start_state(scenario)
    try:
        props = bind_goal(GoalSpec(parse_reward_function(lifted, grounded=False)), state)
    except (BindingError, ValueError):
        return False
    return bool(props) and not all(p.holds(state) for p in props)


def start_state(scenario: Scenario):
    """The scenario's grid state at its start: its blocks where they are, the robot where it starts."""
    s = scenario.start
    return state_template(scenario.world_data, at=(s.x, s.y, s.yaw))


def draw_commands(scenario: Scenario, count: int, seed: int):
    """``count`` distinct L1/L2 corpus commands with realisable gold goals (seeded), and the rest of the corpus."""
    examples = load_multilevel_corpus(RSS2017_CORPUS).examples
    candidates = sorted({(e.text, e.level, e.lifted) for e in examples
                         if e.level in (1, 2) and realisable(scenario, e.lifted)})
    if len(candidates) < count:
        raise ValueError(f"only {len(candidates)} realisable L1/L2 commands, asked for {count}")
    rng = np.random.default_rng(seed)
    drawn = [candidates[i] for i in rng.choice(len(candidates), size=count, replace=False)]
    held_out = {text for text, _, _ in drawn}
    return drawn, [e for e in examples if e.text not in held_out]


def _bound(spec: GoalSpec, state) -> frozenset | None:
    try:
        return frozenset(map(str, bind_goal(spec, state)))
    except (BindingError, ValueError):
        return None


def run_command_benchmark(scenario: Scenario, count: int = 20, seed: int = 0, epochs: int = 20,
                          on_trained: Callable[[], None] | None = None,
                          on_run: Callable[[CommandRun], None] | None = None) -> list[CommandRun]:
    """Draw, train on the rest, ground and run each drawn command; see the module docstring."""
    drawn, train = draw_commands(scenario, count, seed)
    labels = label_space_of(load_label_space(RSS2017_CORPUS), train)
    grounder = ClassifierGrounder(train_classifier("single-rnn", train, labels, seed=seed, epochs=epochs))
    if on_trained is not None:
        on_trained()
    state = start_state(scenario)
    runs = []
    for index, (text, level, gold) in enumerate(drawn):
        grounding = grounder.ground(text, state)
        gold_props = _bound(GoalSpec(parse_reward_function(gold, grounded=False)), state)
        predicted_props = _bound(grounding.spec, state) if grounding.spec.step is None else None
        correct = predicted_props is not None and predicted_props == gold_props
        executed = not grounding.unsure and predicted_props is not None
        succeeded, sim_s, reason = False, 0.0, grounding.unsure_reason or "the goal binds to nothing here"
        if executed:
            report = run_episode(scenario, seed=seed + index, specs=[grounding.spec])
            succeeded, sim_s, reason = report.success, report.sim_s, report.reason
        run = CommandRun(text, level, gold, str(grounding.spec), grounding.probability, grounding.unsure, correct,
                         executed, succeeded, sim_s, reason)
        runs.append(run)
        if on_run is not None:
            on_run(run)
    return runs


def summarise(runs: list[CommandRun]) -> dict:
    """Grounding accuracy, execution success given a correct grounding, and end-to-end success."""
    correct = [r for r in runs if r.grounded_correctly]
    return {
        "commands": len(runs),
        "grounding_accuracy": len(correct) / len(runs),
        "execution_success_given_correct": (sum(r.succeeded for r in correct) / len(correct)) if correct else None,
        "execution_success_of_executed": (sum(r.succeeded for r in runs if r.executed)
                                          / max(1, sum(r.executed for r in runs))),
        "end_to_end_success": sum(r.grounded_correctly and r.succeeded for r in runs) / len(runs),
        "unsure": sum(r.unsure for r in runs),
        "runs": [asdict(r) for r in runs],
    }
