"""bench commands: which corpus commands the Turtlebot scenario can realise, and a seeded, held-out draw."""

from groundplan.systems.command_bench import CommandRun, draw_commands, realisable, summarise
from groundplan.systems.scenario import load_scenario

SCENARIO = load_scenario()


def test_realisable_goals_bind_here_and_do_not_hold_at_the_start():
    assert realisable(SCENARIO, "blockInRegion blockIsChair roomIsBlue")
    assert realisable(SCENARIO, "agentInRegion roomIsGreen")
    assert not realisable(SCENARIO, "agentInRegion roomIsBlue"), "the robot starts in the blue room"
    assert not realisable(SCENARIO, "blockInRegion blockIsBasket roomIsBlue"), "this world has no basket"


def test_the_draw_is_seeded_and_held_out_of_training():
    drawn, rest = draw_commands(SCENARIO, 20, seed=3)
    again, _ = draw_commands(SCENARIO, 20, seed=3)
    assert drawn == again and len({text for text, _, _ in drawn}) == 20
    assert {level for _, level, _ in drawn} <= {1, 2}
    assert not {text for text, _, _ in drawn} & {e.text for e in rest}


def test_summary_separates_grounding_from_execution():
    def run(correct, succeeded):
        return CommandRun("t", 2, "g", "p", 0.9, False, correct, True, succeeded, 1.0, "")
    summary = summarise([run(True, True), run(True, False), run(False, True), run(False, False)])
    assert summary["grounding_accuracy"] == 0.5
    assert summary["execution_success_given_correct"] == 0.5
    assert summary["end_to_end_success"] == 0.25
