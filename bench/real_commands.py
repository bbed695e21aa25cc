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

import numpy as np

from ..datasets import RSS2017_CORPUS
from ..grounding.dataset import label_space_of, load_multilevel_corpus
from ..grounding.grounders import ClassifierGrounder
from ..planning.domains.cleanup_binding import BindingError, bind_goal
from ..grounding.reward_functions import load_label_space
from ..grounding.training import train_classifier
from ..planning.task_spec import GoalSpec, TaskSpec, parse_reward_function
from .episode import run_station_episode
from ..worlds.scenario import Scenario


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
    return scenario.world_data.state_template(at=(s.x, s.y, s.yaw))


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


@dataclass(frozen=True)
class GroundedCommand:
    """A drawn command grounded before any episode runs: the verdicts that do not need the station, and what its
    episode needs (the goal and the episode's seed; ``reason``: why it does not run, when it does not). A sweep
    job of ``bench commands``: it holds no model and no Drake object, so it pickles."""

    text: str
    level: int
    gold: str
    spec: TaskSpec
    probability: float
    unsure: bool
    grounded_correctly: bool
    executed: bool
    reason: str
    episode_seed: int


def ground_commands(scenario: Scenario, count: int = 20, seed: int = 0, epochs: int = 20) -> list[GroundedCommand]:
    """Draw ``count`` commands, train on the rest and ground each in the scenario's start state (see the module
    docstring); command ``index`` runs with episode seed ``seed + index``."""
    drawn, train = draw_commands(scenario, count, seed)
    labels = label_space_of(load_label_space(RSS2017_CORPUS), train)
    grounder = ClassifierGrounder(train_classifier("single-rnn", train, labels, seed=seed, epochs=epochs))
    state = start_state(scenario)
    grounded = []
    for index, (text, level, gold) in enumerate(drawn):
        grounding = grounder.ground(text, state)
        gold_props = _bound(GoalSpec(parse_reward_function(gold, grounded=False)), state)
        predicted_props = _bound(grounding.spec, state) if grounding.spec.step is None else None
        executed = not grounding.unsure and predicted_props is not None
        grounded.append(GroundedCommand(
            text, level, gold, grounding.spec, grounding.probability, grounding.unsure,
            predicted_props is not None and predicted_props == gold_props, executed,
            "" if executed else grounding.unsure_reason or "the goal binds to nothing here", seed + index))
    return grounded


def run_grounded(scenario: Scenario, command: GroundedCommand) -> CommandRun:
    """The command's episode in the station (when it is executed) and its row."""
    succeeded, sim_s, reason = False, 0.0, command.reason
    if command.executed:
        report = run_station_episode(scenario, seed=command.episode_seed, specs=[command.spec])
        succeeded, sim_s, reason = report.success, report.sim_s, report.reason
    return CommandRun(command.text, command.level, command.gold, str(command.spec), command.probability,
                      command.unsure, command.grounded_correctly, command.executed, succeeded, sim_s, reason)


def summarise(runs: list[CommandRun]) -> dict:
    """Grounding accuracy, execution success given a correct grounding, and end-to-end success (rates None
    over no runs: a bench stopped before its first episode ended)."""
    correct = [r for r in runs if r.grounded_correctly]
    executed = [r for r in runs if r.executed]
    return {
        "commands": len(runs),
        "grounding_accuracy": len(correct) / len(runs) if runs else None,
        "execution_success_given_correct": (sum(r.succeeded for r in correct) / len(correct)) if correct else None,
        "execution_success_of_executed": (sum(r.succeeded for r in executed) / max(1, len(executed))) if runs else None,
        "end_to_end_success": sum(r.grounded_correctly and r.succeeded for r in runs) / len(runs) if runs else None,
        "unsure": sum(r.unsure for r in runs),
        "runs": [asdict(r) for r in runs],
    }
