"""The Franka Emika Panda as a robot module: at Baxter's table, doing Baxter's task with its own arm.

Everything but the Panda's values is the table arm's
(:class:`groundplan.robots.table_arm_module.TableArmModule`): the model
(:mod:`.panda_model`), the command port ``[valid, q_1..q_7, finger, scan]``
latched by :class:`~.table_arm_module.TableArmDriver` into the PD-controlled
actuators with the step's velocity as feed-forward, the ``joints`` output
(the 7 arm joints, then the two fingers), the wrist camera
(a :class:`~.base.WristCameraMount`, built by the station) on the hand at
:data:`~.panda_model.X_HC`, and the table skills (scan, bin, aside, wait; a
scan as recovery) planned by IK and OMPL under Drake's collision checker and
timed by ruckig (:mod:`.table_arm`, :mod:`.table_skills`).

Control rate: 20 Hz joint position commands. The real Panda's FCI takes a
command every millisecond (1 kHz), torques or joint positions, and its own
joint controller tracks them; here the plant's PD servo, stepped implicitly
at the plant's 2 ms, stands for that inner loop, and what the skills send is
the outer loop's joint targets, interpolated by the driver's feed-forward
velocity. 20 Hz is twice Baxter's 10 Hz, so a 0.5 m/s hand moves 2.5 cm
between targets rather than 5, and it is a rate this machine holds
in a paced run: a control tick (the skill executor's step, a copy of its
skill, the projection) costs a few milliseconds of Python, and a scan's
render plus tag detection a few tens, within one 50 ms period.
"""

from __future__ import annotations

from .base import DemoDefaults
from .table_arm_module import TABLE_COMMAND, TableArmModule
from .panda_model import HAND_BODY, PANDA, X_HC


class PandaModule(TableArmModule):
    """Franka Emika's Panda welded on a stand beside the table, its hand camera looking down."""

    name = "panda"
    arm = PANDA
    control_rate_hz = 1.0 / PANDA.period_s
    hand = HAND_BODY
    base_body = "panda_link0"
    camera_body = HAND_BODY
    X_BC = X_HC
    seen_by_wrist = ("panda_hand", "panda_leftfinger", "panda_rightfinger")
    """The hand and its fingers: the rest of the arm is never in the camera's view."""
    demo = DemoDefaults("panda-table", TABLE_COMMAND, "seq2seq")
