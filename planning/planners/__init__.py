"""Planners: value iteration, RTDP, BRTDP and A*, one contract ``plan(problem) -> Policy``."""

from .astar import AStar, PlanPolicy
from .base import BackupBudget, Planner, PlannerStats, PlanningFailure, Policy, ValuePolicy, greedy_action
from .brtdp import BRTDP
from .rtdp import RTDP
from .value_iteration import ValueIteration

__all__ = [
    "AStar", "BRTDP", "BackupBudget", "PlanPolicy", "Planner", "PlannerStats", "PlanningFailure", "Policy",
    "RTDP", "ValueIteration", "ValuePolicy", "greedy_action",
]
