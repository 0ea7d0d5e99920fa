"""The Yaskawa Motoman HP3JC from the thesis's DH table (Li 2016, Table 2.1), corrected.

The thesis prints Table 2.1 in decimetres and degrees; this module keeps its numbers
verbatim and converts to SI at the edge.

Why Table 2.1 needs a correction
--------------------------------
Table 2.1 as printed does not reproduce the thesis's own Table 3.3: FK of the Table 3.2
joint angles lands up to 0.57 m away from the listed points. At the zero configuration it
puts the tool at (0, -4.05, 4.47) dm instead of (4.05, 0, 4.47) dm, and theta2 = -70 deg
swings the arm down where Table 3.3 has it rise to z = 6.368 dm.

Table 3.3 itself is consistent with the HP3JC's real geometry: base height 1.57, upper arm
2.60, elbow offset 0.30, forearm 2.70 and tool 1.35 dm (flange plus the 45 mm JR3 sensor)
give r = 4.05, z = 4.47 at theta2 = 0 and r = -1.340, z = 6.368 at theta2 = -70 deg.

The fault is in the twist column. The printed alpha2 = +90 deg makes the U axis (joint 3)
perpendicular to the L axis (joint 2), which leaves the forearm parallel to the L axis;
on the HP3JC, as on every S-L-U-R-B-T arm, L and U are parallel, so alpha2 = 0. With
alpha2 = 0, frame 2's z axis no longer flips, so alpha3 must change sign (-90 -> +90 deg)
to keep d4 = -2.70 dm pointing the forearm forward along the R axis.

A search over every edit of up to three entries (sign flips of d, a and alpha; alpha set to
0; theta offsets of +-90 and 180 deg; reversed joint senses) found this two-entry change to
be the smallest that reproduces Table 3.3 and keeps the arm's real structure (z0 _|_ z1,
z1 || z2, forearm along z3, spherical wrist). A single change, alpha3 = 0, also fits
Table 3.3 but makes joint 3 roll about the forearm, which the HP3JC's U axis does not do.
With the correction, FK reproduces all ten Table 3.3 points within 0.077 mm, the rounding
of the table's three decimals (tests/test_hp3jc_adapter.py).

Table 3.2 exercises only joints 1 and 2, so the senses of joints 3 to 6 rest on the
printed table (right-handed about each DH z axis); they are not confirmed by data.

Limits: ASSUMED. The thesis gives none. The values below follow the HP3 series' published
ranges and speeds as far as their sign convention can be matched to the thesis's (its
theta2 = -70 deg leans the arm back, which the range of L must include); the efforts and
link masses are estimates for the physics simulation (about 27 kg in all, as the HP3).
"""

from __future__ import annotations

import math

from robobasis.schemas.dh import DHJoint, DHTable
from robobasis.schemas.pose import Pose

# Table 2.1 as printed: (theta offset deg, d dm, a dm, alpha deg).
TABLE_2_1_AS_PRINTED: tuple[tuple[float, float, float, float], ...] = (
    (0.0, 1.57, 0.0, -90.0),
    (-90.0, 0.0, 2.60, 90.0),
    (0.0, 0.0, 0.30, -90.0),
    (0.0, -2.70, 0.0, 90.0),
    (0.0, 0.0, 0.0, -90.0),
    (0.0, -1.35, 0.0, 0.0),
)

# The correction (see the module docstring): alpha2 90 -> 0 deg, alpha3 -90 -> +90 deg.
TABLE_2_1_CORRECTED: tuple[tuple[float, float, float, float], ...] = (
    (0.0, 1.57, 0.0, -90.0),
    (-90.0, 0.0, 2.60, 0.0),
    (0.0, 0.0, 0.30, 90.0),
    (0.0, -2.70, 0.0, 90.0),
    (0.0, 0.0, 0.0, -90.0),
    (0.0, -1.35, 0.0, 0.0),
)

# ASSUMED limits per joint: (name, lower deg, upper deg, speed deg/s, effort N m, mass kg).
JOINT_LIMITS_ASSUMED: tuple[tuple[str, float, float, float, float, float], ...] = (
    ("joint_s", -170.0, 170.0, 180.0, 120.0, 7.0),
    ("joint_l", -110.0, 110.0, 180.0, 120.0, 6.0),
    ("joint_u", -120.0, 120.0, 225.0, 60.0, 4.0),
    ("joint_r", -190.0, 190.0, 300.0, 15.0, 3.0),
    ("joint_b", -125.0, 125.0, 300.0, 15.0, 1.5),
    ("joint_t", -360.0, 360.0, 420.0, 10.0, 0.5),
)

DECIMETRE = 0.1


def hp3jc_dh_table(
    rows: tuple[tuple[float, float, float, float], ...] = TABLE_2_1_CORRECTED,
) -> DHTable:
    """The HP3JC's DH table in SI units (default: the corrected Table 2.1)."""
    joints = [
        DHJoint(
            name=name,
            theta_offset=math.radians(offset),
            d=d * DECIMETRE,
            a=a * DECIMETRE,
            alpha=math.radians(alpha),
            lower=math.radians(lower),
            upper=math.radians(upper),
            velocity=math.radians(speed),
            effort=effort,
            mass=mass,
        )
        for (offset, d, a, alpha), (name, lower, upper, speed, effort, mass) in zip(
            rows, JOINT_LIMITS_ASSUMED, strict=True
        )
    ]
    return DHTable(
        convention="standard",
        base_frame="base_link",
        tool_frame="tool0",
        joints=joints,
        # d4 and d6 are negative: the last DH z axis points back into the arm. Turning the
        # tool frame by pi about x makes tool0's z axis the approach direction out of the
        # flange, as on the UR5 and Baxter; its origin (Table 3.3's point) is unchanged.
        tool_offset=Pose(quaternion_xyzw=(1.0, 0.0, 0.0, 0.0)),
    )
