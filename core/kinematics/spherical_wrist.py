"""Closed-form IK of a 6-joint arm with a spherical wrist, from its standard DH table.

Industrial six-axis arms (the HP3JC among them) have the S-L-U-R-B-T structure Pieper
showed to be solvable in closed form: the last three axes meet at the wrist centre, so the
first three joints place the wrist centre and the last three orient the tool.

Structure required (`spherical_wrist_geometry` says which row breaks it):
  joint 1 turns about the base z axis with its x axis in the arm's plane (alpha1 = +-90 deg,
  d2 + d3 the only offset out of the plane), joints 2 and 3 parallel (alpha2 = 0), joint 4's
  axis through the wrist centre (alpha3 = +-90 deg), and a spherical wrist: a4 = a5 = d5 = 0,
  alpha4 = -alpha5 = +-90 deg, alpha6 = 0.

Up to eight branches: shoulder front or back, elbow up or down, wrist flipped or not. At a
wrist singularity (joints 4 and 6 aligned) joint 4 keeps the seed's value; where that
leaves joint 6 outside its limits (a joint 6 of less than a turn), the numeric solver takes
the pose (`_seed_decides`), which another joint 4 may reach.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.closed_form import ClosedFormIK
from robobasis.core.kinematics.dh import dh_forward_kinematics, dh_tool_offset
from robobasis.core.kinematics.errors import ModelError
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.ik import IKOptions
from robobasis.core.kinematics.model import RobotModel
from robobasis.schemas.dh import DHTable

_RIGHT = math.pi / 2
_EPS = 1e-9
WRIST_ALIGNED = 1e-9
"""sin of joint 5 below which joints 4 and 6 count as aligned: joint 4 is then the seed's
(read from R36's entries directly, exact to ~1e-16, unlike a sine from a cosine)."""


class WristGeometry(NamedTuple):
    """What the closed form needs from a DH table (SI units, radians)."""

    d1: float
    a1: float
    alpha1: float
    out_of_plane: float
    """d2 + d3: the wrist centre's offset along joint 2's axis."""
    a2: float
    a3: float
    d4: float
    alpha3: float
    d6: float
    alpha4: float
    offsets: tuple[float, ...]
    """theta offsets of the six rows."""
    flange_from_tool: FloatArray
    """4 x 4 inverse of the tool offset after the last row."""


def spherical_wrist_geometry(table: DHTable) -> WristGeometry:
    """The table's geometry, or ModelError naming the row that breaks the structure."""
    if table.convention != "standard" or len(table.joints) != 6:
        raise ModelError("the spherical-wrist closed form needs a 6-row standard DH table")
    j = table.joints

    def require(ok: bool, what: str) -> None:
        if not ok:
            raise ModelError(f"no spherical-wrist closed form for this table: {what}")

    def right(angle: float) -> bool:
        return abs(abs(angle) - _RIGHT) < _EPS

    require(right(j[0].alpha), "alpha1 must be +-90 deg")
    require(abs(j[1].alpha) < _EPS, "joints 2 and 3 must be parallel (alpha2 = 0)")
    require(right(j[2].alpha), "alpha3 must be +-90 deg")
    require(
        abs(j[3].a) < _EPS and abs(j[4].a) < _EPS and abs(j[4].d) < _EPS,
        "the wrist is not spherical (a4, a5 and d5 must be 0)",
    )
    require(
        right(j[3].alpha) and abs(j[3].alpha + j[4].alpha) < _EPS and abs(j[5].alpha) < _EPS,
        "the wrist axes must be alpha4 = -alpha5 = +-90 deg, alpha6 = 0",
    )
    require(abs(j[5].a) < _EPS, "a6 must be 0")
    return WristGeometry(
        d1=j[0].d,
        a1=j[0].a,
        alpha1=j[0].alpha,
        out_of_plane=j[1].d + j[2].d,
        a2=j[1].a,
        a3=j[2].a,
        d4=j[3].d,
        alpha3=j[2].alpha,
        d6=j[5].d,
        alpha4=j[3].alpha,
        offsets=tuple(joint.theta_offset for joint in j),
        flange_from_tool=np.asarray(np.linalg.inv(dh_tool_offset(table)), dtype=np.float64),
    )


def spherical_wrist_branches(
    pose: FloatArray, g: WristGeometry, q4_hint: float = 0.0
) -> list[tuple[float, ...]]:
    """Every closed-form solution (joint values, offsets removed, not wrapped) of a 4 x 4
    tool pose in the DH base frame; none when it is out of reach."""
    return _branches(pose, g, q4_hint)[0]


def wrist_aligned(pose: FloatArray, g: WristGeometry) -> bool:
    """Whether some branch of the pose has joints 4 and 6 aligned (joint 5 at 0 or a half
    turn), where joint 4 is the seed's and joint 6 takes the rest."""
    return _branches(pose, g, 0.0)[1]


def _branches(
    pose: FloatArray, g: WristGeometry, q4_hint: float
) -> tuple[list[tuple[float, ...]], bool]:
    """The branches, and whether a wrist of one of them was aligned."""
    # R06 and the flange position as Python floats: scalar arithmetic from here on (on a
    # few dozen numbers, numpy's per-call cost is more than the arithmetic)
    (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz), _ = (
        pose @ g.flange_from_tool
    ).tolist()
    # the last row moves d6 along joint 6's axis
    wx, wy, wz = px - g.d6 * r02, py - g.d6 * r12, pz - g.d6 * r22
    rho = math.hypot(wx, wy)
    # joint 2's axis is joint 1's z turned by alpha1: the wrist centre sits d2 + d3 along it
    k = g.out_of_plane / -math.sin(g.alpha1)
    if rho < abs(k) - _EPS or rho < _EPS:
        return [], False
    psi = math.atan2(wy, wx)
    lean = math.asin(max(-1.0, min(1.0, k / rho)))
    # u: from joint 3's origin to the wrist centre, in joint 3's frame before its rotation
    u = (g.a3, -g.d4 * math.sin(g.alpha3))
    u_len, beta = math.hypot(*u), math.atan2(u[1], u[0])
    out: list[tuple[float, ...]] = []
    aligned = False
    off = g.offsets
    ca1, sa1 = math.cos(g.alpha1), math.sin(g.alpha1)
    ca3, sa3 = math.cos(g.alpha3), math.sin(g.alpha3)
    for theta1 in (psi - lean, psi - (math.pi - lean)):
        c1, s1 = math.cos(theta1), math.sin(theta1)
        # the columns of R01 = Rz(theta1) Rx(alpha1): x1, y1, z1
        y1x, y1y, y1z = -s1 * ca1, c1 * ca1, sa1
        z1x, z1y, z1z = s1 * sa1, -c1 * sa1, ca1
        dx, dy, dz = wx - g.a1 * c1, wy - g.a1 * s1, wz - g.d1
        x = c1 * dx + s1 * dy
        y = y1x * dx + y1y * dy + y1z * dz
        cos3 = (x * x + y * y - g.a2 * g.a2 - u_len * u_len) / (2 * g.a2 * u_len)
        if abs(cos3) > 1 + 1e-12:
            continue
        # B = R01^T R06: row i is R01's column i dotted with R06's columns
        b00, b01, b02 = c1 * r00 + s1 * r10, c1 * r01 + s1 * r11, c1 * r02 + s1 * r12
        b10 = y1x * r00 + y1y * r10 + y1z * r20
        b11 = y1x * r01 + y1y * r11 + y1z * r21
        b12 = y1x * r02 + y1y * r12 + y1z * r22
        b20 = z1x * r00 + z1y * r10 + z1z * r20
        b21 = z1x * r01 + z1y * r11 + z1z * r21
        b22 = z1x * r02 + z1y * r12 + z1z * r22
        elbow = math.acos(max(-1.0, min(1.0, cos3)))
        for theta3 in (elbow - beta, -elbow - beta):
            c3, s3 = math.cos(theta3), math.sin(theta3)
            vx = g.a2 + c3 * u[0] - s3 * u[1]
            vy = s3 * u[0] + c3 * u[1]
            theta2 = math.atan2(y, x) - math.atan2(vy, vx)
            # R36 = A^T B with A = Rz(theta2 + theta3) Rx(alpha3) (alpha2 = 0: one axis):
            # the entries the wrist needs, entry (i, j) being A's column i dotted with B's
            # column j; A's columns are (c, s, 0), (-s ca3, c ca3, sa3), (s sa3, -c sa3, ca3)
            c23, s23 = math.cos(theta2 + theta3), math.sin(theta2 + theta3)
            e0, e1 = -s23 * ca3, c23 * ca3
            f0, f1 = s23 * sa3, -c23 * sa3
            r36 = (
                c23 * b02 + s23 * b12,
                e0 * b02 + e1 * b12 + sa3 * b22,
                f0 * b02 + f1 * b12 + ca3 * b22,
                f0 * b00 + f1 * b10 + ca3 * b20,
                f0 * b01 + f1 * b11 + ca3 * b21,
            )
            aligned = aligned or math.hypot(r36[0], r36[1]) < WRIST_ALIGNED
            wrist = _wrist(
                r36,
                math.atan2(e0 * b00 + e1 * b10 + sa3 * b20, c23 * b00 + s23 * b10),
                g,
                q4_hint,
            )
            arm = (theta1 - off[0], theta2 - off[1], theta3 - off[2])
            out.extend((*arm, t4 - off[3], t5 - off[4], t6 - off[5]) for t4, t5, t6 in wrist)
    return out, aligned


def _wrist(
    r: tuple[float, ...],
    turn: float,
    g: WristGeometry,
    q4_hint: float,
) -> list[tuple[float, float, float]]:
    """The wrist's two solutions (DH angles): R36 = Rz(t4) Rx(a4) Rz(t5) Rx(-a4) Rz(t6),
    which is Rz(t4) Ry(-sign(a4) t5) Rz(t6), a z-y-z Euler decomposition. r: R36's entries
    (0,2), (1,2), (2,2), (2,0), (2,1); turn: atan2 of its (1,0) and (0,0) entries."""
    r02, r12, r22, r20, r21 = r
    sign = 1.0 if g.alpha4 > 0 else -1.0
    sin_b = math.hypot(r02, r12)
    if sin_b < WRIST_ALIGNED:  # joints 4 and 6 aligned: keep joint 4, joint 6 takes the rest
        t4 = q4_hint + g.offsets[3]
        # b = 0: R36 = Rz(t4 + t6); b = pi: R36 = Rz(t4 - t6) Ry(pi), whose x column is
        # -(cos, sin) of t4 - t6
        if r22 > 0:
            return [(t4, 0.0, turn - t4)]
        return [(t4, -sign * math.pi, t4 + math.pi - turn)]
    b = math.atan2(sin_b, r22)
    t4, t6 = math.atan2(r12, r02), math.atan2(r21, -r20)
    # the other: -b, with t4 and t6 half a turn on (sin b changes sign)
    return [(t4, -sign * b, t6), (t4 + math.pi, sign * b, t6 + math.pi)]


class SphericalWristIK(ClosedFormIK):
    """Closed-form pose IK of a DH arm with a spherical wrist (see the module), for the
    model built from the table (its base and tool frames being the table's)."""

    SELF_CHECKS = 8
    """Configurations at which construction checks the closed form against the model."""

    def __init__(self, model: RobotModel, table: DHTable, options: IKOptions | None = None) -> None:
        super().__init__(model, options)
        self.geometry = spherical_wrist_geometry(table)
        self._check(table)

    def _check(self, table: DHTable) -> None:
        """ModelError unless, at random configurations, the table's FK is the model's and
        one branch of it is that configuration (a table that only looks like the
        structure, or a model built otherwise, is refused here, not at a solve)."""
        rng = np.random.default_rng(0)
        for _ in range(self.SELF_CHECKS):
            q = self.model.random_configuration(rng)
            pose = dh_forward_kinematics(table, q)
            if not np.allclose(pose, self.model.fk(q).homogeneous, atol=1e-9):
                raise ModelError(f"{self.model.name}: the model is not its DH table's")
            rows = np.array(spherical_wrist_branches(pose, self.geometry, float(q[3])))
            gaps = np.abs((rows - q + math.pi) % (2 * math.pi) - math.pi).max(axis=1)
            if rows.size == 0 or gaps.min() > 1e-6:
                raise ModelError(f"{self.model.name}: the spherical-wrist closed form misses")

    def _branches(self, target: pin.SE3, seed: FloatArray) -> list[tuple[float, ...]]:
        return spherical_wrist_branches(target.homogeneous, self.geometry, float(seed[3]))

    def _seed_decides(self, target: pin.SE3) -> bool:
        return wrist_aligned(target.homogeneous, self.geometry)


__all__ = [
    "WRIST_ALIGNED",
    "SphericalWristIK",
    "WristGeometry",
    "spherical_wrist_branches",
    "spherical_wrist_geometry",
    "wrist_aligned",
]
