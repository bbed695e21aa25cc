"""Symbolic planning core: OO-MDPs, planners, Abstract MDPs and domains.

Nothing here imports ``pydrake.systems``: the core stays fast to test and
usable without a simulator.
"""
