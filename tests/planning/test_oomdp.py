import pytest

from groundplan.planning.oomdp import ObjectInstance, OOState, PropositionalFunction


def make_state():
    return OOState([ObjectInstance("agent0", "agent", x=1, y=2),
                    ObjectInstance("room0", "room", colour="red"),
                    ObjectInstance("room1", "room", colour="blue")])


def test_states_are_immutable_values():
    a, b = make_state(), make_state()
    assert a == b and hash(a) == hash(b)
    moved = a.with_values("agent0", x=5)
    assert moved.object("agent0")["x"] == 5 and a.object("agent0")["x"] == 1
    assert moved != a and len({a, b, moved}) == 2


def test_objects_of_class_and_errors_name_what_is_missing():
    s = make_state()
    assert [o.name for o in s.objects_of_class("room")] == ["room0", "room1"]
    with pytest.raises(KeyError, match="block9"):
        s.object("block9")
    with pytest.raises(KeyError, match="colour"):
        s.object("agent0")["colour"]


def test_dict_round_trip_in_design_format():
    s = make_state()
    data = s.to_dict()
    assert data["objects"]["room1"] == {"class": "room", "colour": "blue"}
    assert OOState.from_dict(data) == s
    with pytest.raises(ValueError, match="'x'.*class|class"):
        OOState.from_dict({"objects": {"x": {"colour": "red"}}})


def test_propositional_functions_are_typed_and_groundable():
    in_blue = PropositionalFunction("inBlue", ("agent", "room"), lambda s, a, r: r["colour"] == "blue")
    s = make_state()
    assert [str(g) for g in in_blue.groundings(s)] == ["inBlue agent0 room0", "inBlue agent0 room1"]
    assert in_blue("agent0", "room1").holds(s) and not in_blue("agent0", "room0").holds(s)
    with pytest.raises(ValueError, match="room0 .*agent|is a room"):
        in_blue.holds(s, "room0", "room1")
