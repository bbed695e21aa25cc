"""Baxter as a robot module: the table arm (:mod:`.table_arm_module`) with Baxter's values (dissertation 5.3.2).

The dissertation's second robot: at a table, its left arm commanded at 10 Hz
(:data:`~.table_arm.BAXTER`), its hand camera rendering only the hand and
the gripper.
"""

from __future__ import annotations

from pydrake.math import RigidTransform

from .base import DemoDefaults
from .baxter_model import CAMERA_BODY, HAND_FRAME
from .table_arm import BAXTER
from .table_arm_module import TABLE_COMMAND, TableArmDriver, TableArmModule


class BaxterDriver(TableArmDriver):
    """Baxter's left arm driver, at 10 Hz."""

    def __init__(self, actuator_joints: list[str], offset_s: float = 0.001):
        super().__init__(actuator_joints, BAXTER, offset_s)


SEEN_BY_WRIST = ("left_hand", "left_gripper", "l_gripper")
"""Baxter's bodies the wrist camera renders (the rest of the robot is never in its view)."""


class BaxterModule(TableArmModule):
    """Rethink's Baxter at a table, its left arm working (dissertation 5.3.2)."""

    name = "baxter"
    arm = BAXTER
    control_rate_hz = 1.0 / BAXTER.period_s
    hand = HAND_FRAME
    base_body = "base"
    camera_body = CAMERA_BODY
    X_BC = RigidTransform()
    seen_by_wrist = SEEN_BY_WRIST
    demo = DemoDefaults("baxter-table", TABLE_COMMAND, "seq2seq")
