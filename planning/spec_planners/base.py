"""The one online contract of task planning: a task spec and a state in, an active task out, which yields the next leaf.

A :class:`SpecPlanner` plans one kind of task spec (``kind``, the spec's own
``kind``): :meth:`SpecPlanner.start` takes the spec and the current symbolic
state and returns an :class:`ActiveTask`, whose :meth:`ActiveTask.act` gives
the leaf subtask (an :class:`~groundplan.planning.amdp.Invocation`) for each
new state until the task ends (None), with ``status`` saying how it ended and
``task_stack`` what it is doing (the online AMDP solver of ICAPS 2017,
Algorithm 1, is one such task). It is pomdp-py's one-method planner contract
(``plan(agent) -> action``) made incremental: the Drake planner LeafSystem
(:mod:`groundplan.systems.task_planner`) is a thin adapter over it, and every
spec planner is tested here, without a simulator.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Protocol

from ..amdp import Invocation, SolverStatus
from ..oomdp import OOState
from ..task_spec import TaskSpec


class ActiveTask(Protocol):
    """A task being solved: ``act`` gives the leaf for a state (None once ended), ``status`` how it ended."""

    status: SolverStatus
    task_stack: list[str]

    def act(self, state: OOState) -> Invocation | None: ...


class SpecPlanner(ABC):
    """Starts an :class:`ActiveTask` for a task spec of its ``kind`` in the current state."""

    kind: str

    @abstractmethod
    def start(self, spec: TaskSpec, state: OOState) -> ActiveTask:
        """The task solving ``spec`` from ``state``; raises ``ValueError`` naming what cannot be planned."""
