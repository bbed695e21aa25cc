"""Lifting grounded reward functions to descriptions and binding them back (``bind`` and the planner's
``bind_goal``): ids, descriptions, the unnamed agent, L1 doors; ambiguity and impossibility reported."""

from __future__ import annotations

import pytest

from groundplan.grounding.dataset import corpus_world
from groundplan.planning.domains.cleanup_binding import (AmbiguousBinding, BindingError, ImpossibleBinding, bind, bind_goal,
                                                        bound, lift)
from groundplan.planning.domains.cleanup import AGENT, PROPOSITIONAL_FUNCTIONS, ROOM
from groundplan.planning.oomdp import GroundedProposition, ObjectInstance, OOState
from groundplan.planning.task_spec import Atom, GoalSpec, RewardFunction, parse_reward_function


def test_lift_replaces_ids_by_attributes_and_drops_the_agent():
    world = corpus_world()
    assert str(lift("agentInRegion agent0 room1", world)) == "agentInRegion roomIsGreen"
    assert str(lift("blockInRoom block0 room2", world)) == "blockInRoom blockIsChair roomIsBlue"
    assert str(lift("agentInRegion agent0 door0", world)) == "agentInRegion doorJoinsBlueRed"
    assert str(lift("goEast", world)) == "goEast"


@pytest.mark.parametrize("grounded", ["agentInRegion agent0 room0", "agentInRegion agent0 door1 blockInRegion block0 room2",
                                      "agentInRoom agent0 room1 blockInRoom block0 room0", "goSouth"])
def test_bind_inverts_lift(grounded):
    world = corpus_world()
    assert str(bind(lift(grounded, world), world)) == grounded


def test_two_blue_rooms_are_ambiguous():
    world = corpus_world()
    world = world.replace(world.object("room1").with_values(colour="blue"))
    with pytest.raises(AmbiguousBinding, match=r"'roomIsBlue' fits 2 objects \(room1, room2\)"):
        bind("agentInRegion roomIsBlue", world)


def test_no_yellow_room_is_impossible():
    with pytest.raises(ImpossibleBinding, match=r"no room is 'roomIsYellow' .*roomIsBlue, roomIsGreen, roomIsRed"):
        bind("agentInRegion roomIsYellow", corpus_world())
    with pytest.raises(ImpossibleBinding, match="not a lifted description"):
        bind("agentInRegion kitchen", corpus_world())


def test_binding_follows_the_current_world():
    world = corpus_world()
    recoloured = world.replace(world.object("room1").with_values(colour="yellow"),
                               world.object("room2").with_values(colour="green"))
    assert [o.name for o in recoloured.objects_of_class(ROOM) if o["colour"] == "green"] == ["room2"]
    assert str(bind("agentInRegion roomIsGreen", recoloured)) == "agentInRegion agent0 room2"


def _props(goal: str, world=None, level=None) -> list[str]:
    spec = GoalSpec(parse_reward_function(goal, grounded=False), level)
    return [str(p) for p in bind_goal(spec, corpus_world() if world is None else world)]


@pytest.mark.parametrize("goal, expected", [
    ("blockInRoom block0 room2", ["blockInRoom block0 room2"]),  # object ids
    ("blockInRoom blockIsChair roomIsBlue", ["blockInRoom block0 room2"]),  # lifted
    ("blockInRoom block0 roomIsBlue & agentInRoom agent0 room0", ["blockInRoom block0 room2", "agentInRoom agent0 room0"]),
    ("agentInRoom agent0 roomIsGreen", ["agentInRoom agent0 room1"]),  # agent named
    ("agentInRoom roomIsGreen", ["agentInRoom agent0 room1"]),  # agent left out
    ("agentInRegion roomIsGreen", ["agentInRoom agent0 room1"]),  # L1/L2 region that is a room
    ("agentInRegion doorJoinsBlueRed", ["agentInDoor agent0 door0"]),  # L1 region that is a door
    ("blockInRegion blockIsChair door1 agentInRegion agent0 roomIsRed",
     ["blockInDoor block0 door1", "agentInRoom agent0 room0"]),
    ("agentInDoor door0", ["agentInDoor agent0 door0"]),
])
def test_bind_goal_accepts_ids_descriptions_and_the_unnamed_agent(goal, expected):
    props = bind_goal(GoalSpec(parse_reward_function(goal, grounded=False), 1), corpus_world())
    assert [str(p) for p in props] == expected
    assert all(isinstance(p, GroundedProposition) and p.function is PROPOSITIONAL_FUNCTIONS[p.function.name]
               for p in props)


def test_bind_goal_leaves_steps_to_the_planner():
    assert _props("goNorth", level=0) == []
    with pytest.raises(BindingError, match="'goWest' is a goal of its own"):
        _props("agentInRoom roomIsRed goWest")


def test_bind_goal_errors_name_token_class_and_candidates():
    world = corpus_world()
    two_blue = world.replace(world.object("room1").with_values(colour="blue"))
    with pytest.raises(AmbiguousBinding, match=r"'roomIsBlue' fits 2 objects \(room1, room2\); say which one"):
        _props("blockInRoom block0 roomIsBlue", two_blue)
    with pytest.raises(ImpossibleBinding, match=r"no room is 'roomIsYellow' in this world \(there are: roomIsBlue, "
                                                r"roomIsGreen, roomIsRed\)"):
        _props("agentInRegion roomIsYellow")
    with pytest.raises(ImpossibleBinding, match=r"'doorJoinsBlueRed' describes a door, expected a room"):
        _props("agentInRoom doorJoinsBlueRed")
    with pytest.raises(ImpossibleBinding, match=r"'room1' is a room, expected a block"):
        _props("blockInRoom room1 room2")
    with pytest.raises(ImpossibleBinding, match=r"'room7' is not an object of this world and not a lifted description"):
        _props("agentInRoom agent0 room7")
    with pytest.raises(BindingError, match=r"blockInRoom takes 2 arguments \(block, room\), got 1"):
        _props("blockInRoom roomIsBlue")
    with pytest.raises(BindingError, match=r"unknown function 'teleport'"):
        bind_goal(GoalSpec(RewardFunction((Atom("teleport", ("block0", "room2")),))), world)


def test_an_unnamed_agent_needs_exactly_one():
    world = corpus_world()
    agent = world.object("agent0")
    two = OOState([*world.objects(), ObjectInstance("agent1", AGENT, agent.attributes)])
    with pytest.raises(AmbiguousBinding, match=r"the world has 2 agents \(agent0, agent1\), expected one: name it"):
        _props("agentInRegion roomIsGreen", two)
    assert _props("agentInRegion agent1 roomIsGreen", two) == ["agentInRoom agent1 room1"]
    no_agent = OOState(o for o in world.objects() if o.cls != AGENT)
    with pytest.raises(ImpossibleBinding, match=r"the world has 0 agents \(none\), expected one"):
        _props("agentInRegion roomIsGreen", no_agent)
    assert _props("blockInRoom blockIsChair roomIsBlue", no_agent) == ["blockInRoom block0 room2"]


def test_the_goal_parser_knows_every_function_the_binder_does():
    from groundplan.planning.domains.cleanup_binding import SIGNATURES
    from groundplan.planning.task_spec import CLEANUP_GOAL_ARITY

    assert {name: len(classes) for name, classes in SIGNATURES.items()} == CLEANUP_GOAL_ARITY


def test_a_goal_is_bound_once_where_it_is_given():
    world = corpus_world()
    spec = bound(GoalSpec(parse_reward_function("blockInRoom block0 roomIsBlue", grounded=False), 1), world)
    assert [(p.function.name, p.arguments) for p in spec.propositions] == [("blockInRoom", ("block0", "room2"))]
    assert bind_goal(spec, OOState([])) == spec.propositions  # bound: nothing is resolved again
    assert bound(spec, OOState([])) is spec
    assert spec != GoalSpec(spec.goal, spec.level)  # a bound spec is the task on those objects
    with pytest.raises(BindingError):
        bound(GoalSpec(parse_reward_function("blockInRoom block0 roomIsPurple", grounded=False)), world)
