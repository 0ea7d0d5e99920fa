"""Closed-form IK of the UR5 (after Hawkins 2013, "Analytic Inverse Kinematics for the
Universal Robots UR-5/UR-10 Arms"), all eight branches at once in vectorised numpy.

example-robot-data's `base_link` is the DH base turned by pi about z, and `tool0` is DH
frame 6 exactly (checked by tests/test_ur5_adapter.py against Pinocchio). Position-only
targets use the numeric solver.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.closed_form import TWO_PI, ClosedFormIK
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.ik import IKOptions
from robobasis.core.kinematics.model import RobotModel


class URGeometry(NamedTuple):
    """DH lengths of a UR arm (m); a2 and a3 are negative in UR's convention."""

    d1: float
    a2: float
    a3: float
    d4: float
    d5: float
    d6: float


UR5_GEOMETRY = URGeometry(d1=0.089159, a2=-0.425, a3=-0.39225, d4=0.10915, d5=0.09465, d6=0.0823)
WRIST_SINGULAR = 1e-8
"""|sin q5| below which the wrist counts as stretched and q6 is the seed's, measured from
(sin q6 sin q5, cos q6 sin q5), whose length is |sin q5| with an error of ~1e-16: sin q5
from cos q5 carries sqrt(eps) ~ 1.5e-8 of rounding (a pose of q5 = 0 gives 4e-8 there), and
q6 taken from that noise left the pose with no branch or wrong ones. The seed's q6 is off
the pose by at most this much times its error."""
# base_link = Rz(pi) * DH base
_BASE_LINK_T_DH = pin.SE3(np.diag([-1.0, -1.0, 1.0]), np.zeros(3))
_DH_T_BASE_LINK = _BASE_LINK_T_DH.inverse()


def _ur_branches(T: FloatArray, g: URGeometry, q6_hint: float) -> list[tuple[float, ...]]:
    """Closed-form solutions of a DH-frame tool pose T (up to eight; angles unwrapped)."""
    return _ur_solutions(T, g, q6_hint)[0]


def _stretched_wrist(T: FloatArray, g: URGeometry) -> bool:
    """Whether `_ur_branches` takes q6 from the seed for some branch of the DH-frame pose T
    (a stretched wrist: another seed's q6 may give branches where this one's gave none)."""
    return _ur_solutions(T, g, 0.0)[1]


def _ur_solutions(
    T: FloatArray, g: URGeometry, q6_hint: float
) -> tuple[list[tuple[float, ...]], bool]:
    """`_ur_branches`, and whether a branch took q6 from the hint.

    Scalar math: on 8 x 6 numbers numpy's per-call overhead costs more than the arithmetic.
    Each pair of branches shares its trigonometry: q5 and -q5 have the same cosine and
    opposite sines (and q6 turns by half a turn between them), q3 and -q3 likewise, and
    q2's first angle is theirs in common (a fifth less time than a call per branch).
    """
    (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz), _ = T.tolist()
    d1, a2, a3, d4, d5, d6 = g
    # Wrist centre (origin of DH frame 5) and the shoulder angle q1 (two branches).
    wx, wy = px - d6 * r02, py - d6 * r12
    r = math.hypot(wx, wy)
    if r < abs(d4):
        return [], False
    psi, phi = math.atan2(wy, wx), math.acos(d4 / r)
    solutions: list[tuple[float, ...]] = []
    seeded = False
    for q1 in (psi + phi + math.pi / 2, psi - phi + math.pi / 2):
        s1, c1 = math.sin(q1), math.cos(q1)
        c5 = (px * s1 - py * c1 - d4) / d6
        if abs(c5) > 1.0 + 1e-12:
            continue
        c5 = max(-1.0, min(1.0, c5))
        q5a, s5a = math.acos(c5), math.sqrt((1.0 - c5) * (1.0 + c5))
        # sin(q6) s5 and cos(q6) s5: q6 is their angle, for either sign of s5
        u, w = r11 * c1 - r01 * s1, r00 * s1 - r10 * c1
        for q5, s5 in ((q5a, s5a), (-q5a, -s5a)):
            if math.hypot(u, w) < WRIST_SINGULAR:  # q6 is free: the seed's
                q6, seeded = q6_hint, True
            elif s5 > 0:
                q6 = math.atan2(u, w)
            else:
                q6 = math.atan2(-u, -w)
            s6, c6 = math.sin(q6), math.cos(q6)
            # T14 = T01^-1 T T56^-1 T45^-1, reduced to the planar 3R problem it poses:
            # the position of frame 4 in frame 1 (x, y) and the angle q2 + q3 + q4.
            ox, oy, oz = d5 * s6, d5 * c6, -d6
            wx4 = r00 * ox + r01 * oy + r02 * oz + px
            wy4 = r10 * ox + r11 * oy + r12 * oz + py
            wz4 = r20 * ox + r21 * oy + r22 * oz + pz
            x, y = c1 * wx4 + s1 * wy4, wz4 - d1
            ax, ay, az = c6 * c5, -s6 * c5, -s5
            vx = r00 * ax + r01 * ay + r02 * az
            vy = r10 * ax + r11 * ay + r12 * az
            vz = r20 * ax + r21 * ay + r22 * az
            q234 = math.atan2(vz, c1 * vx + s1 * vy)
            c3 = (x * x + y * y - a2 * a2 - a3 * a3) / (2 * a2 * a3)
            if abs(c3) > 1.0 + 1e-12:
                continue
            c3 = max(-1.0, min(1.0, c3))
            q3a, s3a = math.acos(c3), math.sqrt((1.0 - c3) * (1.0 + c3))
            toward = math.atan2(y, x)
            for q3, s3 in ((q3a, s3a), (-q3a, -s3a)):
                q2 = toward - math.atan2(a3 * s3, a2 + a3 * c3)
                solutions.append((q1, q2, q3, q234 - q2 - q3, q5, q6))
    return solutions, seeded


def _ur_branches_many(T: FloatArray, g: URGeometry) -> FloatArray:
    """`_ur_branches` of N DH-frame tool poses (N x 4 x 4) at once: N x 8 x 6, the branches
    in the scalar's order (q1's two, then q5's, then q3's), a NaN row for one that does not
    exist, and every row of a pose NaN at a wrist singularity (where the scalar takes q6
    from the seed). The same formulas, on arrays with an axis per branch choice (N x 2 x 2
    x 2, broadcast), the rotation's products as matrix products: numpy's per-call cost, not
    the arithmetic, is most of the time."""
    d1, a2, a3, d4, d5, d6 = g
    R, p = T[:, :3, :3], T[:, :3, 3]
    px, py = p[:, 0, None, None, None], p[:, 1, None, None, None]  # N x 1 x 1 x 1
    with np.errstate(invalid="ignore", divide="ignore"):  # a missing branch is NaN
        wx, wy = px - d6 * R[:, 0, 2, None, None, None], py - d6 * R[:, 1, 2, None, None, None]
        phi = np.arccos(d4 / np.hypot(wx, wy))  # NaN out of reach (|d4| > the radius)
        psi = np.arctan2(wy, wx)
        q1 = np.concatenate([psi + phi + math.pi / 2, psi - phi + math.pi / 2], axis=1)
        s1, c1 = np.sin(q1), np.cos(q1)  # N x 2 x 1 x 1
        c5 = (px * s1 - py * c1 - d4) / d6
        c5[np.abs(c5) > 1.0 + 1e-12] = np.nan
        np.clip(c5, -1.0, 1.0, out=c5)
        u = R[:, 1, 1, None, None, None] * c1 - R[:, 0, 1, None, None, None] * s1
        w = R[:, 0, 0, None, None, None] * s1 - R[:, 1, 0, None, None, None] * c1
        q5a, s5a = np.arccos(c5), np.sqrt((1.0 - c5) * (1.0 + c5))
        q5 = np.concatenate([q5a, -q5a], axis=2)  # N x 2 x 2 x 1
        s5 = np.concatenate([s5a, -s5a], axis=2)
        q6 = np.where(s5 > 0, np.arctan2(u, w), np.arctan2(-u, -w))
        s6, c6 = np.sin(q6), np.cos(q6)
        # frame 4's origin and the approach vector, in the base: R times (3 x 4 per pose)
        offset = np.stack([d5 * s6, d5 * c6, np.broadcast_to(-d6, s6.shape)], axis=1)
        w4 = R @ offset.reshape(-1, 3, 4) + p[:, :, None]
        c5_4 = np.broadcast_to(c5, q5.shape)
        approach = np.stack([c6 * c5_4, -s6 * c5_4, -s5], axis=1)
        v = R @ approach.reshape(-1, 3, 4)
        c1_4, s1_4 = (np.broadcast_to(t, q5.shape).reshape(-1, 4) for t in (c1, s1))
        x = (c1_4 * w4[:, 0] + s1_4 * w4[:, 1]).reshape(q5.shape)
        y = (w4[:, 2] - d1).reshape(q5.shape)
        q234 = np.arctan2(v[:, 2], c1_4 * v[:, 0] + s1_4 * v[:, 1]).reshape(q5.shape)
        c3 = (x * x + y * y - a2 * a2 - a3 * a3) / (2 * a2 * a3)
        c3[np.abs(c3) > 1.0 + 1e-12] = np.nan
        np.clip(c3, -1.0, 1.0, out=c3)
        q3a, s3a = np.arccos(c3), np.sqrt((1.0 - c3) * (1.0 + c3))
        q3 = np.concatenate([q3a, -q3a], axis=3)  # N x 2 x 2 x 2
        s3 = np.concatenate([s3a, -s3a], axis=3)
        q2 = np.arctan2(y, x) - np.arctan2(a3 * s3, a2 + a3 * c3)
        shape = q2.shape
        branches = np.stack(
            [
                np.broadcast_to(q1, shape),
                q2,
                q3,
                q234 - q2 - q3,
                np.broadcast_to(q5, shape),
                np.broadcast_to(q6, shape),
            ],
            axis=-1,
        ).reshape(len(T), 8, 6)
    branches[np.isnan(branches).any(axis=2)] = np.nan  # a branch exists whole or not at all
    branches[(np.hypot(u, w) < WRIST_SINGULAR).reshape(len(T), -1).any(axis=1)] = np.nan
    return branches


def ur_ik_branches(T: FloatArray, g: URGeometry, q6_hint: float = 0.0) -> FloatArray:
    """All closed-form solutions (rows, radians in [-pi, pi)) of a DH-frame tool pose T.

    Branches that do not exist (target out of reach for them) are left out; at a wrist
    singularity (sin q5 = 0) joint 6 takes q6_hint, the seed's value.
    """
    rows = _ur_branches(T, g, q6_hint)
    if not rows:
        return np.zeros((0, 6))
    return np.asarray(np.mod(np.array(rows) + math.pi, TWO_PI) - math.pi, dtype=float)


class URAnalyticIK(ClosedFormIK):
    """Closed-form pose IK for a UR arm; the numeric solver handles what it cannot."""

    def __init__(
        self,
        model: RobotModel,
        options: IKOptions | None = None,
        geometry: URGeometry = UR5_GEOMETRY,
    ) -> None:
        super().__init__(model, options)
        self.geometry = geometry

    def _branches(self, target: pin.SE3, seed: FloatArray) -> list[tuple[float, ...]]:
        dh_target = (_DH_T_BASE_LINK * target).homogeneous
        return _ur_branches(dh_target, self.geometry, float(seed[5]))

    def _seed_decides(self, target: pin.SE3) -> bool:
        return _stretched_wrist((_DH_T_BASE_LINK * target).homogeneous, self.geometry)

    def _branches_many(self, targets: FloatArray) -> FloatArray:
        dh_targets = _DH_T_BASE_LINK.homogeneous @ targets
        return _ur_branches_many(dh_targets, self.geometry)
