"""The accuracy ceiling of a corpus and the kinds of grounding errors."""

from __future__ import annotations

from collections import Counter

from groundplan.grounding.error_analysis import (AGENT_VS_BLOCK, DIRECTION, KINDS, LEVEL_ONLY, ROOM, STEP_VS_GOAL,
                                                 ceiling, error_kind, error_table, ltl_reading_accuracy)
from groundplan.grounding.prediction import LiftedExample


def test_ceiling_counts_commands_no_text_only_model_can_get_right():
    examples = [LiftedExample("go north", 0, "goNorth")] * 3 + [LiftedExample("go north", 0, "goSouth")] \
        + [LiftedExample("go to the red room", 2, "agentInRegion roomIsRed"),
           LiftedExample("go to the red room", 1, "agentInRegion roomIsRed"),
           LiftedExample("go to the blue room", 2, "agentInRegion roomIsBlue")]
    bound = ceiling(examples)
    # "go north": one of four is unreachable; "go to the red room": one of two (its level too).
    assert (bound.commands, bound.ambiguous_texts, bound.unreachable, bound.level_unreachable) == (7, 2, 2, 1)
    assert abs(bound.accuracy - 5 / 7) < 1e-12 and abs(bound.level_accuracy - 6 / 7) < 1e-12
    assert ceiling([LiftedExample("a", 0, "goNorth"), LiftedExample("b", 0, "goSouth")]).accuracy == 1.0


def test_error_kinds():
    red, blue = "agentInRegion roomIsRed", "agentInRegion roomIsBlue"
    assert error_kind((2, red), (2, red)) is None
    assert error_kind((0, "agentInRoom roomIsRed"), (1, red)) == LEVEL_ONLY
    assert error_kind((0, "goNorth"), (0, "goSouth")) == DIRECTION
    assert error_kind((0, "goNorth"), (0, "agentInRoom roomIsRed")) == STEP_VS_GOAL
    assert error_kind((2, red), (2, "blockInRegion blockIsChair roomIsRed")) == AGENT_VS_BLOCK
    assert error_kind((2, "blockInRegion blockIsChair roomIsRed"),
                      (2, "agentInRegion roomIsRed blockInRegion blockIsChair roomIsRed")) == AGENT_VS_BLOCK
    assert error_kind((2, red), (2, blue)) == ROOM
    assert error_kind((1, red), (2, blue)) == ROOM


def test_error_table_counts_kinds_and_level_errors():
    red, blue = "agentInRegion roomIsRed", "agentInRegion roomIsBlue"
    confusion = Counter({((2, red), (2, red)): 10, ((2, red), (2, blue)): 3, ((1, red), (2, blue)): 1,
                         ((0, "goEast"), (0, "goWest")): 2})
    rows = {r.kind: r for r in error_table(confusion)}
    assert list(rows) == list(KINDS)
    assert rows[ROOM].count == 4 and rows[ROOM].level_wrong == 1
    assert rows[ROOM].example == (f"L2 {red}", f"L2 {blue}")
    assert rows[DIRECTION].count == 2 and rows[AGENT_VS_BLOCK].count == 0 and rows[AGENT_VS_BLOCK].example is None


def test_ltl_reading_accuracy_scores_goals_as_their_formulas_levels_aside():
    green, chair_blue = "agentInRegion roomIsGreen", "blockInRegion blockIsChair roomIsBlue"
    confusion = {
        ((2, green), (1, green)): 4,                    # level wrong, same formula: right
        ((2, green), (0, "agentInRoom roomIsGreen")): 1,  # L0 spelling of the same goal: right
        ((2, chair_blue), (2, green)): 2,               # another formula: wrong
        ((1, green), (0, "goNorth")): 3,                # a step has no formula: wrong
        ((0, "goSouth"), (0, "goNorth")): 7,            # gold without a formula: not counted
        ((1, "agentInRegion doorJoinsBlueRed"), (1, green)): 5,
    }
    assert ltl_reading_accuracy(confusion) == (5, 10)
    assert ltl_reading_accuracy({}) == (0, 0)


def test_the_hand_audit_of_errors_quotes_the_corpus():
    """``datasets/cleanup-rss2017/error_audit.tsv`` (50 wrong predictions read by hand): each row's command and gold
    label are those of the corpus line it names, the prediction differs, and each judgement is one of the three."""
    import csv

    from groundplan.datasets import RSS2017_CORPUS
    from groundplan.grounding.dataset import load_multilevel_corpus

    by_line = {e.where.rsplit("/", 1)[1]: e for e in load_multilevel_corpus(RSS2017_CORPUS).examples}
    with open(RSS2017_CORPUS / "error_audit.tsv", newline="") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    assert len(rows) == 50 and len({r["line"] for r in rows}) == 50
    for row in rows:
        example = by_line[row["line"]]
        assert row["command"] == example.text and row["gold"] == f"L{example.level} {example.lifted}", row
        assert row["predicted"] != row["gold"] and row["why"]
    assert Counter(r["judgement"] for r in rows) == {"not in the words": 23, "ambiguous": 20, "model": 7}
