"""The HP3JC adapter reproduces the thesis's Table 3.3 from Table 3.2 (Li 2016)."""

from __future__ import annotations

import numpy as np
import pytest
from robobasis.adapters.hp3jc.dh_table import TABLE_2_1_AS_PRINTED, hp3jc_dh_table
from robobasis.core.kinematics.dh import dh_forward_kinematics
from robobasis.core.kinematics.model import RobotModel

# Table 3.2: joint angles (degrees) of the ten calibration steps; joints 3-6 are all zero.
TABLE_3_2_DEG = np.array(
    [
        [t1, t2, 0, 0, 0, 0]
        for t1, t2 in zip(
            [-90, -45, 0, 45, 90, -90, -45, 0, 45, 90], [0] * 5 + [-70] * 5, strict=True
        )
    ],
    dtype=float,
)
# Table 3.3: tool positions in the robot frame (decimetres).
TABLE_3_3_DM = np.array(
    [
        [0.000, 2.864, 4.050, 2.864, 0.000, 0.000, -0.947, -1.340, -0.947, 0.000],
        [-4.050, -2.864, 0.000, 2.864, 4.050, 1.340, 0.947, 0.000, -0.947, -1.340],
        [4.470] * 5 + [6.368] * 5,
    ]
).T


@pytest.mark.parametrize("step", range(10))
def test_fk_reproduces_table_3_3_within_a_tenth_of_a_millimetre(
    hp3jc_model: RobotModel, step: int
) -> None:
    """Each of the ten Table 3.2 configurations lands on its Table 3.3 point within 0.1 mm."""
    q = np.radians(TABLE_3_2_DEG[step])
    position = hp3jc_model.fk(q).translation
    error_mm = np.linalg.norm(position - TABLE_3_3_DM[step] * 0.1) * 1e3
    assert error_mm < 0.1, f"step {step + 1}: {error_mm:.3f} mm from Table 3.3"


def test_table_2_1_as_printed_does_not_reproduce_table_3_3() -> None:
    """The printed table misses Table 3.3 by decimetres: the correction is needed."""
    printed = hp3jc_dh_table(TABLE_2_1_AS_PRINTED)
    errors = [
        np.linalg.norm(dh_forward_kinematics(printed, np.radians(q))[:3, 3] - p * 0.1)
        for q, p in zip(TABLE_3_2_DEG, TABLE_3_3_DM, strict=True)
    ]
    assert max(errors) > 0.5


def test_table_3_2_configurations_are_inside_the_limits(hp3jc_model: RobotModel) -> None:
    """Every calibration configuration of Table 3.2 lies inside the (assumed) limits."""
    for q in np.radians(TABLE_3_2_DEG):
        assert hp3jc_model.within_limits(q), hp3jc_model.limit_violations(q)


def test_corrected_chain_has_parallel_l_and_u_axes(hp3jc_model: RobotModel) -> None:
    """The correction keeps the HP3JC's structure: L (joint 2) and U (joint 3) axes parallel."""
    import pinocchio as pin

    m = hp3jc_model.pin_model
    data = m.createData()
    pin.forwardKinematics(m, data, np.zeros(6))
    z = [data.oMi[j].rotation[:, 2] for j in range(1, 7)]
    assert abs(abs(z[1] @ z[2]) - 1) < 1e-12
    assert abs(z[0] @ z[1]) < 1e-12 and abs(z[2] @ z[3]) < 1e-12


def test_limits_are_in_si_units(hp3jc_model: RobotModel) -> None:
    """Limits are radians and rad/s (the thesis's degrees were converted at the edge)."""
    lim = hp3jc_model.limits
    assert np.all(np.abs(lim.lower) < 2 * np.pi + 1e-9) and np.all(
        np.abs(lim.upper) < 2 * np.pi + 1e-9
    )
    assert np.all(lim.velocity > 0) and np.all(lim.velocity < 10)


def test_tool_z_axis_points_out_of_the_flange(hp3jc_model: RobotModel) -> None:
    """At zero the arm stretches along +x; tool0's z axis (approach) points along +x too."""
    pose = hp3jc_model.fk(np.zeros(6))
    assert np.allclose(pose.rotation[:, 2], [1.0, 0.0, 0.0], atol=1e-12)
