"""The instruction generator: disjoint train and test phrasings, rotations said only for their own side, and
junction turns that do not name the junction."""

from groundplan.planning.domains.corridor import ALL_BEHAVIOURS
from groundplan.symbols.language import InstructionGenerator


def phrasings(behaviour: str) -> set[str]:
    split = InstructionGenerator(seed=0).split[behaviour]
    return set(split["train"]) | set(split["test"])


def test_train_and_test_phrasings_are_disjoint_for_every_behaviour():
    generator = InstructionGenerator(seed=3)
    for behaviour in ALL_BEHAVIOURS:
        split = generator.split[behaviour]
        assert split["train"] and split["test"] and not set(split["train"]) & set(split["test"])


def test_clockwise_is_a_right_turn_and_anticlockwise_a_left_one():
    for side, other in (("right", "left"), ("left", "right")):
        for kind in ("turn", "inplace"):
            words = {w for p in phrasings(f"{kind}_{side}") for w in p.split()}
            assert ("clockwise" in words) == (side == "right")
            assert bool({"counterclockwise", "anticlockwise"} & words) == (side == "left")
    assert not any("clockwise" in p for b in ("corridor_end", "intersection", "intersection_left") for p in phrasings(b))


def test_a_junction_turn_can_be_said_without_naming_the_junction():
    junction = ("intersection", "junction", "crossing", "crossroads", "cross")
    unnamed = [p for p in phrasings("intersection_left") if not any(w in p for w in junction)]
    assert "take the first left" in unnamed and "go straight and then turn left" in unnamed
    assert all("left" in p and "right" not in p for p in unnamed)
