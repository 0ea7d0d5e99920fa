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
    """Closed-form solutions of a DH-frame tool pose T (up to eight; angles unwrapped).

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
        return []
    psi, phi = math.atan2(wy, wx), math.acos(d4 / r)
    solutions: list[tuple[float, ...]] = []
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
                q6 = q6_hint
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
    return solutions


def _stretched_wrist(T: FloatArray, g: URGeometry) -> bool:
    """Whether `_ur_branches` takes q6 from the seed for some branch of the DH-frame pose T
    (a stretched wrist: another seed's q6 may give branches where this one's gave none)."""
    (r00, r01, r02, px), (r10, r11, r12, py), _, _ = T.tolist()
    wx, wy = px - g.d6 * r02, py - g.d6 * r12
    r = math.hypot(wx, wy)
    if r < abs(g.d4):
        return False
    psi, phi = math.atan2(wy, wx), math.acos(g.d4 / r)
    for q1 in (psi + phi + math.pi / 2, psi - phi + math.pi / 2):
        s1, c1 = math.sin(q1), math.cos(q1)
        if math.hypot(r11 * c1 - r01 * s1, r00 * s1 - r10 * c1) < WRIST_SINGULAR:
            return True
    return False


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
