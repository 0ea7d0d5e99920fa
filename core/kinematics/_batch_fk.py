"""Tool poses of many configurations at once, for checks that run FK at every waypoint.

One Pinocchio call per configuration costs ~2-3 us from Python, most of it the call and the
pose's conversion to an array; a path check of ~800 waypoints spends ~2 ms there. A serial
chain of 1-DoF joints (what RobotModel holds) is a product of constant placements and
rotations about (or translations along) fixed axes, which numpy composes for every
configuration in one pass per joint: ~10 array operations per joint, whatever the count.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.frames import FloatArray

_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


class _Joint(NamedTuple):
    """One joint as constants: its placement in the parent joint R0, p0, and its axis a."""

    revolute: bool
    turn: tuple[FloatArray, FloatArray, FloatArray]
    """R0 a a^T, R0 (I - a a^T), R0 [a]x: R0 Rot(a, q) is their sum weighed by 1, cos q
    and sin q (revolute); R0 and zeros (prismatic)."""
    offset: FloatArray
    """p0, the joint's origin in the parent joint's frame."""
    slide: FloatArray
    """R0 a, the joint's travel per unit of q (prismatic)."""


def _axis(joint: pin.JointModel) -> tuple[bool, FloatArray] | None:
    """(revolute, unit axis in the joint frame) of a 1-DoF revolute or prismatic joint, or
    None for any other kind (helical, mimic, ...)."""
    name = str(joint.shortname())
    for prefix, revolute in (("JointModelR", True), ("JointModelP", False)):
        if not name.startswith(prefix):
            continue
        tail = name[len(prefix) :]
        if tail in _AXES:
            return revolute, np.array(_AXES[tail])
        if tail in ("evoluteUnaligned", "rismaticUnaligned"):
            axis = np.asarray(joint.extract().axis, dtype=float)
            return revolute, axis / np.linalg.norm(axis)
    return None


class BatchFK:
    """The tool pose in the base frame of a serial chain, for N configurations at once."""

    def __init__(self, model: pin.Model, tool_frame_id: int, base_T_root: pin.SE3) -> None:
        joints: list[_Joint] = []
        for jid in range(1, model.njoints):
            kind = _axis(model.joints[jid])
            if kind is None or model.parents[jid] != jid - 1:
                raise ValueError(f"joint {model.names[jid]} is no 1-DoF joint of a serial chain")
            revolute, a = kind
            placement = model.jointPlacements[jid]
            R0, p0 = np.array(placement.rotation), np.array(placement.translation)
            outer = np.outer(a, a)
            cross = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
            blocks = (
                (R0 @ outer, R0 @ (np.eye(3) - outer), R0 @ cross)
                if revolute
                else (R0, np.zeros((3, 3)), np.zeros((3, 3)))
            )
            joints.append(_Joint(revolute, blocks, p0, R0 @ a))
        self._joints = joints
        tool = model.frames[tool_frame_id]
        if tool.parentJoint != model.njoints - 1:
            raise ValueError("the tool frame is not on the chain's last joint")
        self._tool = (np.array(tool.placement.rotation), np.array(tool.placement.translation))
        self._base = (np.array(base_T_root.rotation), np.array(base_T_root.translation))

    def poses(self, joints: FloatArray) -> FloatArray:
        """N x 4 x 4 homogeneous tool poses of the N x dof configurations (no checks)."""
        n = len(joints)
        # A product with a constant matrix goes to BLAS as one (3N x 3) @ (3 x 3) product,
        # in place after: numpy's stacked 3 x 3 matmul, and strided slices, cost ~3x more.
        R = np.ascontiguousarray(np.broadcast_to(self._base[0], (n, 3, 3)))
        p = np.broadcast_to(self._base[1], (n, 3))
        for i, joint in enumerate(self._joints):
            flat = R.reshape(-1, 3)
            p = p + (flat @ joint.offset).reshape(n, 3)
            fixed, cosine, sine = joint.turn
            if joint.revolute:
                q = joints[:, i, None, None]
                R = (flat @ fixed).reshape(n, 3, 3)
                part = (flat @ cosine).reshape(n, 3, 3)
                part *= np.cos(q)
                R += part
                part = (flat @ sine).reshape(n, 3, 3)
                part *= np.sin(q)
                R += part
            else:
                p = p + joints[:, i, None] * (flat @ joint.slide).reshape(n, 3)
                R = (flat @ fixed).reshape(n, 3, 3)
        tool_R, tool_p = self._tool
        flat = R.reshape(-1, 3)
        out = np.zeros((n, 4, 4))
        out[:, :3, 3] = p + (flat @ tool_p).reshape(n, 3)
        out[:, :3, :3] = (flat @ tool_R).reshape(n, 3, 3)
        out[:, 3, 3] = 1.0
        return out
