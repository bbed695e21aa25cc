"""Hardware-style rate tests: run a diagram paced to wall clock and time every command.

:func:`with_command_logger` wraps any diagram with a :class:`CommandLogger` on
one of its output ports; the logger publishes at the command period (the
Turtlebot's 50 ms) and records, for every publication, the sim time, the
wall time and the value. :func:`run_paced` runs it at a target real-time
rate and returns a :class:`RateReport`: the sim-time periods (exactly the
configured one by construction of Drake's periodic events, so not reported
as a finding), the wall-clock
jitter of the publications against their schedule, and the deadline misses
(a publication later than one period behind its wall-clock schedule).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder, EventStatus, LeafSystem

from ..planning.deferred import FineSwitchInterval
from ..systems.log import Log


class CommandLogger(LeafSystem):
    """Records (sim time, wall time, value) of its vector input every ``period`` s.

    The log lives in the Context (abstract state, appended by the periodic
    event): a logger never outlives or leaks across runs.
    """

    def __init__(self, size: int, period: float):
        super().__init__()
        self.period = period
        self.DeclareVectorInputPort("command", size)
        self._log = self.DeclareAbstractState(AbstractValue.Make(Log()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._record)

    def _record(self, context, state) -> EventStatus:
        log: Log = context.get_abstract_state(self._log).get_value()
        row = (context.get_time(), time.perf_counter(), *self.get_input_port().Eval(context))
        state.get_mutable_abstract_state(self._log).set_value(log.append(row))
        return EventStatus.Succeeded()

    def rows(self, root_context) -> np.ndarray:
        return np.asarray(list(self.GetMyContextFromRoot(root_context).get_abstract_state(self._log).get_value()))


def with_command_logger(diagram: Diagram, port: str, period: float) -> tuple[Diagram, CommandLogger]:
    """``diagram`` with a logger on its output ``port``; its inputs are exported under the same names."""
    builder = DiagramBuilder()
    inner = builder.AddNamedSystem("system_under_test", diagram)
    logger = builder.AddNamedSystem("command_logger", CommandLogger(diagram.GetOutputPort(port).size(), period))
    builder.Connect(inner.GetOutputPort(port), logger.get_input_port())
    for i in range(inner.num_input_ports()):
        builder.ExportInput(inner.get_input_port(i), inner.get_input_port(i).get_name())
    return builder.Build(), logger


@dataclass
class RateReport:
    period: float
    publications: int
    sim_periods: np.ndarray
    lateness_s: np.ndarray
    intervals_s: np.ndarray
    realtime_rate: float
    measured_realtime_factor: float

    @property
    def deadline_misses(self) -> int:
        return int(np.sum(self.lateness_s > self.period))

    def jitter_ms(self) -> dict[str, float]:
        """Wall-clock interval minus period (ms): median absolute, 99th percentile absolute, max absolute."""
        dev = np.abs(self.intervals_s - self.period / self.realtime_rate) * 1e3
        if dev.size == 0:
            return {"median": 0.0, "p99": 0.0, "max": 0.0}
        return {"median": float(np.median(dev)), "p99": float(np.percentile(dev, 99)), "max": float(dev.max())}


def run_paced(diagram: Diagram, logger: CommandLogger, duration: float, context=None,
              realtime_rate: float = 1.0, on_period: Callable | None = None) -> RateReport:
    """Run ``duration`` s of sim time paced at ``realtime_rate`` and report on every logged publication.

    ``on_period(context)``, when given, runs after every logger period (a
    scripted person moving a block, say); its own time counts against the pace.
    """
    simulator = Simulator(diagram, context) if context is not None else Simulator(diagram)
    simulator.set_target_realtime_rate(realtime_rate)
    simulator.Initialize()
    start_sim = simulator.get_context().get_time()
    wall0 = time.perf_counter()
    with FineSwitchInterval():
        if on_period is None:
            simulator.AdvanceTo(start_sim + duration)
        else:
            while simulator.get_context().get_time() < start_sim + duration - 1e-9:
                simulator.AdvanceTo(min(start_sim + duration, simulator.get_context().get_time() + logger.period))
                on_period(simulator.get_context())
    wall = time.perf_counter() - wall0
    rows = logger.rows(simulator.get_context())
    sim_t, wall_t = rows[:, 0], rows[:, 1]
    schedule = wall_t[0] + (sim_t - sim_t[0]) / realtime_rate
    return RateReport(period=logger.period, publications=len(rows), sim_periods=np.diff(sim_t),
                      lateness_s=wall_t - schedule, intervals_s=np.diff(wall_t), realtime_rate=realtime_rate,
                      measured_realtime_factor=duration / wall if wall > 0 else float("inf"))
