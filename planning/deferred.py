"""Planning off the control tick: plan requests run on a worker, results arrive in sim time.

A control tick must never wait for OMPL or an AMDP. A system that needs a
plan calls :func:`deferred_call` inside a *transaction* (:class:`Transaction`):
the first time, the call is submitted to the :class:`PlanWorker`'s process
and :class:`PlanPending` is raised; the system then discards what the
transaction changed, holds its output (the robot stands still) and keeps the
request and the inputs that led to it in its Context state. On each later
tick it replays the transaction with the same inputs; the call returns the
result once it is *due*: at sim time ``issued_at + latency`` (the modelled
planning latency) and not before the worker has finished it. Requests are
pure functions of their arguments (OMPL budgets are counted in edge checks,
seeded), so:

- ``blocking=True`` (a ``--fast`` run): at the due time the tick waits for the
  worker, so every result lands at the same sim time whatever the machine:
  runs are deterministic in sim time.
- ``blocking=False`` (a paced run): a result not finished at its due time is
  picked up at the first tick after it is, so the loop keeps its rate.

A pending request is a value that Context clones share (its result is the
same for both); everything else a transaction touches is copied.
"""

from __future__ import annotations

import contextvars
import sys
import threading
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Callable

from .plan_process import PlanProcess

_WORKER: "PlanWorker | None" = None
_WORKER_LOCK = threading.Lock()


class PlanWorker:
    """Runs plan requests in submission order: on a background thread, or in a worker process.

    Motion planning (:func:`deferred_call`) goes to the process: OMPL's
    ``solve`` keeps Python's global interpreter lock for the whole search
    (its validity checks are Python callables), so on a thread it would stop
    the control loop for as long as it plans. Its requests are pure
    functions of picklable arguments. Work on live Python objects (the AMDP's
    solver, closures and all) runs on the thread (:meth:`submit`), which
    gives the lock up every few hundred microseconds.
    """

    def __init__(self) -> None:
        self._thread = ThreadPoolExecutor(max_workers=1, thread_name_prefix="groundplan-planner")
        self._process: PlanProcess | None = None

    def submit(self, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Future:
        """``fn(*args, **kwargs)`` on the planner thread."""
        return self._thread.submit(fn, *args, **kwargs)

    def submit_to_process(self, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Future:
        """``fn(*args, **kwargs)`` in the planner process (:mod:`.plan_process`, started on first use)."""
        if self._process is None:
            self._process = PlanProcess()
        return self._process.submit(fn, *args, **kwargs)


def plan_worker() -> PlanWorker:
    """The process's plan worker (started on first use)."""
    global _WORKER
    with _WORKER_LOCK:
        if _WORKER is None:
            _WORKER = PlanWorker()
        return _WORKER


class PlanPending(Exception):
    """Raised inside a transaction whose plan request is not due yet."""


@dataclass(eq=False)
class PendingPlan:
    """A submitted request: its future, when it was issued and when its result is due (sim s)."""

    future: Future
    issued_at: float
    due_at: float

    def __deepcopy__(self, memo) -> "PendingPlan":
        return self

    def ready(self, now: float, blocking: bool) -> bool:
        if now + 1e-9 < self.due_at:
            return False
        if blocking:
            self.future.exception()
            return True
        return self.future.done()


@dataclass
class Transaction:
    """The plan requests of one replayable step: the ``i``-th call of the step is ``pending[i]``."""

    now: float
    latency: float
    blocking: bool
    pending: list[PendingPlan] = field(default_factory=list)
    calls: int = 0

    def call(self, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        index, self.calls = self.calls, self.calls + 1
        if index == len(self.pending):
            future = plan_worker().submit_to_process(fn, *args, **kwargs)
            self.pending.append(PendingPlan(future, self.now, self.now + self.latency))
        request = self.pending[index]
        if not request.ready(self.now, self.blocking):
            raise PlanPending(index)
        return request.future.result()


_CURRENT: contextvars.ContextVar[Transaction | None] = contextvars.ContextVar("groundplan_transaction", default=None)


def deferred_call(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``fn(*args, **kwargs)`` through the running transaction, or directly outside any (scripts, tests)."""
    transaction = _CURRENT.get()
    if transaction is None:
        return fn(*args, **kwargs)
    return transaction.call(fn, *args, **kwargs)


def run_transaction(transaction: Transaction, step: Callable[[], Any]) -> Any:
    """Run ``step()`` with ``transaction`` current; :class:`PlanPending` propagates to the caller."""
    token = _CURRENT.set(transaction)
    try:
        return step()
    finally:
        _CURRENT.reset(token)


class FineSwitchInterval:
    """A context in which the interpreter switches threads every 0.5 ms (default 5 ms), so a paced
    control loop is not kept waiting for the planner thread's turn; restored on exit."""

    def __init__(self, interval_s: float = 0.0005) -> None:
        self.interval = interval_s

    def __enter__(self) -> "FineSwitchInterval":
        self._previous = sys.getswitchinterval()
        sys.setswitchinterval(self.interval)
        return self

    def __exit__(self, *exc) -> None:
        sys.setswitchinterval(self._previous)
