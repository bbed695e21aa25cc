"""The LTL corpus derived from the real RSS 2017 commands: the mapping and the shipped files."""

from __future__ import annotations

from groundplan.datasets import RSS2017_CORPUS, RSS2017_LTL_CORPUS
from groundplan.grounding.corpus import load_parallel
from groundplan.grounding.dataset import load_multilevel_corpus
from groundplan.grounding.ltl_from_goals import derive_ltl_pairs, formula_of
from groundplan.grounding.prediction import LiftedExample


def test_goals_with_an_ltl_reading_and_those_without():
    assert formula_of("agentInRegion roomIsGreen") == "F C"
    assert formula_of("agentInRoom roomIsRed") == "F R"
    assert formula_of("blockInRegion blockIsChair roomIsBlue") == "F chair_in_blue"
    assert formula_of("agentInRegion roomIsGreen blockInRegion blockIsChair roomIsBlue") == "F & chair_in_blue F C"
    for no_reading in ("goNorth", "agentInRegion doorJoinsBlueRed", "blockInRegion blockIsChair doorJoinsGreenRed",
                       "agentInRegion roomIsPurple"):
        assert formula_of(no_reading) is None, no_reading
    pairs = derive_ltl_pairs([LiftedExample("go up", 0, "goNorth", "L0.ml:1"),
                              LiftedExample("go to red", 2, "agentInRegion roomIsRed", "L2.ml:7")])
    assert [(p.text, p.formula, p.where) for p in pairs] == [("go to red", "F R", "L2.ml:7")]


def test_the_shipped_corpus_is_the_derivation_of_the_shipped_rss2017_corpus():
    derived = derive_ltl_pairs(load_multilevel_corpus(RSS2017_CORPUS).examples)
    shipped = load_parallel(RSS2017_LTL_CORPUS)
    assert len(shipped) == len(derived) == 2607
    assert [(e.text, e.label) for e in shipped] == [(p.text, p.formula) for p in derived]
