"""The planner LeafSystem's task port: what it refuses, and which changed specs preempt the running task."""

import copy

from pydrake.systems.analysis import Simulator

from groundplan.planning.task_spec import SymbolSequenceSpec, parse_goal
from groundplan.systems.state_projection import ProjectedState
from groundplan.systems.task_planner import TaskPlannerSystem


def _memory_after_a_tick(task):
    planner = TaskPlannerSystem({}, rate_hz=10.0, latency_s=0.0)
    context = planner.CreateDefaultContext()
    planner.GetInputPort("state").FixValue(context, ProjectedState({}, {}, None))
    planner.GetInputPort("task").FixValue(context, task)
    simulator = Simulator(planner, context)
    simulator.AdvanceTo(0.15)
    return planner.memory(simulator.get_context())


def test_the_task_port_refuses_what_is_no_task_spec():
    assert _memory_after_a_tick("go to the blue room").error == "the task port holds a str, not a task spec"
    goal = parse_goal("agentInRoom agent0 roomIsBlue")
    assert _memory_after_a_tick(goal).error.startswith("this station plans no task specs, not a goal")
    assert _memory_after_a_tick(None).error is None


class _Model:
    """A stand-in for a symbol model: only its identity matters to the spec."""

    def __deepcopy__(self, memo):
        return self


def test_a_symbol_sequence_of_another_model_is_another_task():
    first, second = _Model(), _Model()
    spec = SymbolSequenceSpec(("k0.0", "k1.0"), first)
    assert spec == SymbolSequenceSpec(("k0.0", "k1.0"), first)
    assert spec == copy.deepcopy(spec)  # a cloned Context shares the model, so the task does not restart
    assert spec != SymbolSequenceSpec(("k0.0", "k1.0"), second)
    assert spec != SymbolSequenceSpec(("k0.0",), first)
    assert len({spec, SymbolSequenceSpec(("k0.0", "k1.0"), first)}) == 1
