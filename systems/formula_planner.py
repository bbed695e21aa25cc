"""LTL formulas to the product planner in a continuous Cleanup World (placeholder until the LTL spec planner lands)."""

from __future__ import annotations


def formula_planner(world, agent: str):
    """The formula spec planner for ``world``, or None when the world labels no rooms."""
    return None
