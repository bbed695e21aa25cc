"""From the wrist camera's block observations to the pick-and-place state at Baxter's table (dissertation 5.3.2).

:class:`TabletopProjection` keeps a record per block it has seen (by tag id;
a block seen without its tag is matched to the nearest record within
:data:`MATCH_RADIUS`, or becomes a new ``unknown<k>`` block): where it is
(W), its colour and where on the table that is (``table``, ``bin``,
``aside``). A scan taken over the table forgets the table blocks it no
longer sees inside its view: those whose top face the wrist camera (the
world's camera intrinsics, at the scan's pose) would have seen whole, at
least :data:`VIEW_EDGE_PX` pixels inside the image. From the records it builds the symbolic state
of :mod:`groundplan.planning.domains.pick_place`:

- ``pending`` (a placed block may be unseen, ``S`` false): no scan has been
  taken since the gripper last closed (the robot moved a block), or the last
  one is older than ``rescan_s`` (a person may have put a block down since:
  a block left in the workspace must then be dealt with before the next
  scan, as in the domain, where a scan reveals only into an empty workspace);
- ``workspace``: the colour (:data:`UNREAD_AS` when unreadable) of a block on the table outside the bin and the
  aside area (the lowest tag id first), whose name the state carries for the
  skills (:attr:`TabletopState.workspace_block`); none while the gripper has
  closed since the last scan (the table must be looked at again);
- ``aside``: the colours in the aside area; ``just_binned``: the colour of
  the block that entered the bin last, until the next block is revealed (so
  never beside a workspace block, as in the domain). A block seen in the air
  (in the hand) is on no part of the table: its record is dropped.

Output ``projected`` (a :class:`~.state_projection.ProjectedState`): the
blocks' planar poses (x, y, yaw), the base's pose as the agent's, the arm's
and then the fingers' joints, and the :class:`TabletopState`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from ..planning.domains.pick_place import PickPlaceState, TabletopState
from .block_clusters import Intrinsics
from .state_projection import ProjectedState
from ..worlds.table import ASIDE_AREA, BIN_AREA, TABLE, TabletopWorld

MATCH_RADIUS = 0.03
"""A block seen without its tag within this distance (m) of a known block is that block."""
UNREAD_AS = "red"
"""The colour the domain state gives a block whose colour the camera could not read (no tag, no clear
pixels): red, so that "all but red" never bins a block it cannot read."""
VIEW_EDGE_PX = 8
"""A table block is in a scan's view (forgotten if the scan did not see it) when its top face projects at least
this many pixels inside every edge of the image: a block cut by the image's edge may go unseen."""


@dataclass(frozen=True)
class BlockRecord:
    name: str
    tag_id: int | None
    colour: str | None
    p_W: np.ndarray
    yaw: float
    area: str
    seen_at: float


@dataclass
class ProjectionMemory:
    records: dict[str, BlockRecord] = field(default_factory=dict)
    scans: int = 0
    last_scan_at: float = -np.inf
    closed_since_scan: bool = False
    unknown: int = 0
    just_binned: str | None = None
    projected: ProjectedState = field(default_factory=lambda: ProjectedState({}, {}, None))


class TabletopProjection(LeafSystem):
    """Ports in: ``detections`` (the last scan's block observations), ``scan_count`` (1-vector),
    ``scan_camera`` (X_WC of the last scan, or None), ``joints`` (the arm's joints then the fingers');
    out: ``projected``. Updated at ``rate_hz`` from ``offset_s``; ``gripper_closed``: the robot's finger opening
    (m) below which the gripper has closed (the robot's :attr:`~groundplan.robots.base.RobotModule.gripper_closed_m`)."""

    def __init__(self, world: TabletopWorld, agent: str, arm_joints: int, rate_hz: float, offset_s: float = 0.0,
                 rescan_s: float = 3.0, *, gripper_closed: float):
        super().__init__()
        self._world, self._agent, self._arm = world, agent, arm_joints
        self._closed = gripper_closed
        self._rescan = rescan_s
        cam = world.camera
        self._intrinsics = Intrinsics.from_fov(cam.width, cam.height, cam.fov_y_deg)
        self._detections = self.DeclareAbstractInputPort("detections", AbstractValue.Make(()))
        self._scans = self.DeclareVectorInputPort("scan_count", 1)
        self._camera = self.DeclareAbstractInputPort("scan_camera", AbstractValue.Make(None))
        self._joints = self.DeclareVectorInputPort("joints", arm_joints + 2)
        self._memory = self.DeclareAbstractState(AbstractValue.Make(ProjectionMemory()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / rate_hz, offset_s, self._update)
        self.DeclareAbstractOutputPort("projected", lambda: AbstractValue.Make(ProjectedState({}, {}, None)),
                                       self._calc, prerequisites_of_calc={self.abstract_state_ticket(self._memory)})

    def memory(self, root_context) -> ProjectionMemory:
        return self.GetMyContextFromRoot(root_context).get_abstract_state(self._memory).get_value()

    def _calc(self, context, output) -> None:
        output.set_value(context.get_abstract_state(self._memory).get_value().projected)

    def _update(self, context, state) -> None:
        memory: ProjectionMemory = state.get_mutable_abstract_state(self._memory).get_value()
        now = context.get_time()
        joints = np.array(self._joints.Eval(context))
        fingers = joints[self._arm:]
        if np.max(np.abs(fingers)) < self._closed:
            memory.closed_since_scan = True
        scans = int(self._scans.Eval(context)[0])
        if scans != memory.scans:
            memory.scans, memory.last_scan_at, memory.closed_since_scan = scans, now, False
            self._absorb(memory, self._detections.Eval(context), self._camera.Eval(context), now)
        memory.projected = self._project(memory, joints, now)

    def _absorb(self, memory: ProjectionMemory, observations, X_WC: RigidTransform | None, now: float) -> None:
        """Update the records with one scan: matched or new blocks, table blocks gone from the view dropped."""
        records, seen = memory.records, set()
        was_binned = {n for n, r in records.items() if r.area == BIN_AREA}
        aloft = self._world.table.z + 2 * self._world.block_size
        for obs in observations:
            area = self._world.region_of(obs.p_W[0], obs.p_W[1])
            if obs.tag_id is not None and obs.p_W[2] > aloft:  # in the hand: on no part of the table
                records.pop(f"block{obs.tag_id}", None)
                continue
            if area is None or obs.p_W[2] > aloft:
                continue
            name = f"block{obs.tag_id}" if obs.tag_id is not None else self._nearest(records, obs.p_W)
            if name is None:
                memory.unknown += 1
                name = f"unknown{memory.unknown}"
            known = records.get(name)
            tag_id = obs.tag_id if obs.tag_id is not None else (known.tag_id if known else None)
            colour = known.colour if (obs.tag_id is None and known is not None and known.tag_id is not None) else obs.colour
            records[name] = BlockRecord(name, tag_id, colour, np.asarray(obs.p_W, float), float(obs.yaw), area, now)
            seen.add(name)
        if X_WC is not None:
            for name, record in list(records.items()):
                if name not in seen and record.area == TABLE and self._in_view(X_WC, record.p_W):
                    del records[name]
        entered = [r for n, r in sorted(records.items())
                   if r.area == BIN_AREA and n not in was_binned and r.colour is not None]
        if entered:
            memory.just_binned = entered[-1].colour
        elif any(n in seen and records[n].area == TABLE for n in records):
            memory.just_binned = None

    def _nearest(self, records: dict[str, BlockRecord], p_W: np.ndarray) -> str | None:
        best = min(records.values(), key=lambda r: np.linalg.norm(r.p_W[:2] - p_W[:2]), default=None)
        return best.name if best is not None and np.linalg.norm(best.p_W[:2] - p_W[:2]) < MATCH_RADIUS else None

    def _in_view(self, X_WC: RigidTransform, p_W: np.ndarray) -> bool:
        """Whether the camera at X_WC sees the whole top face of a block centred at ``p_W`` (any yaw: the
        face's circumscribed square), :data:`VIEW_EDGE_PX` inside the image and within its depth range."""
        k, cam, half = self._intrinsics, self._world.camera, self._world.block_size / 2
        corners = [np.asarray(p_W, float) + (dx * half * np.sqrt(2), dy * half * np.sqrt(2), half)
                   for dx in (-1.0, 1.0) for dy in (-1.0, 1.0)]
        for p_C in (X_WC.inverse() @ np.array(corners).T).T:
            if not cam.depth_min <= p_C[2] <= cam.depth_max:
                return False
            u, v = k.fx * p_C[0] / p_C[2] + k.cx, k.fy * p_C[1] / p_C[2] + k.cy
            edge = VIEW_EDGE_PX
            if not (edge <= u <= k.width - 1 - edge and edge <= v <= k.height - 1 - edge):
                return False
        return True

    def _project(self, memory: ProjectionMemory, joints: np.ndarray, now: float) -> ProjectedState:
        records = memory.records
        on_table = sorted((r for r in records.values() if r.area == TABLE),
                          key=lambda r: (r.tag_id is None, r.tag_id if r.tag_id is not None else 0, r.name))
        workspace = on_table[0] if on_table and not memory.closed_since_scan else None
        # after the robot moved a block, nothing on the table is known until it looks again
        pending = memory.closed_since_scan or now - memory.last_scan_at > self._rescan
        symbolic = PickPlaceState(
            pending=bool(pending), workspace=(workspace.colour or UNREAD_AS) if workspace else None,
            aside=frozenset(r.colour or UNREAD_AS for r in records.values() if r.area == ASIDE_AREA),
            just_binned=memory.just_binned if workspace is None else None)  # the domain forgets it on a reveal
        poses = {n: np.array([r.p_W[0], r.p_W[1], r.yaw]) for n, r in records.items()}
        poses[self._agent] = np.zeros(3)
        seen = {n: r.seen_at for n, r in records.items()}
        return ProjectedState(poses, seen, TabletopState(symbolic, workspace.name if workspace else None), joints)
