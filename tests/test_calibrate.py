"""calibrate: the least-squares camera transform, its residuals and an honest verdict."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from robobasis.behaviors.calibrate import Calibrate
from robobasis.core.kinematics.frames import se3_from_pose
from robobasis.schemas.calibrate import CalibrateInput
from robobasis.schemas.world import World

from .test_hp3jc_adapter import TABLE_3_2_DEG, TABLE_3_3_DM

# Thesis Table 3.1: marker positions in the Kinect frame (mm).
TABLE_3_1_MM = np.array(
    [
        [-219.7, -358.8, -285.3, -37.2, 236.3, 61.0, 111.5, 71.6, -13.4, -105.1],
        [335.1, 174.4, 25.9, -60.0, 30.8, 267.2, 337.6, 409.9, 432.0, 414.1],
        [1243.7, 1189.7, 1094.5, 995.0, 1032.5, 1073.0, 1116.8, 1216.1, 1243.7, 1243.7],
    ]
).T


def _thesis_observations() -> list[dict[str, Any]]:
    return [
        {"camera_position": (c / 1000).tolist(), "tool_position": (p / 10).tolist()}
        for c, p in zip(TABLE_3_1_MM, TABLE_3_3_DM, strict=True)
    ]


def test_thesis_data_gives_the_optimum_and_is_flagged_poor(connected: Any) -> None:
    """On Tables 3.1/3.3 the fit is the least-squares optimum; residuals of 18-237 mm (RMS
    108 mm) mark the data as not a usable calibration."""
    robot = connected("hp3jc")
    out = Calibrate().run(robot, None, {"observations": _thesis_observations()})
    assert out.status == "failed" and out.reason == "poor_fit" and not out.usable
    assert out.quality == "poor"
    assert out.rms is not None and out.max_residual is not None and out.residuals is not None
    assert 0.100 < out.rms < 0.115 and 0.23 < out.max_residual < 0.24
    assert len(out.residuals) == 10
    R, d = np.array(out.rotation), np.array(out.translation)
    camera, tool = TABLE_3_1_MM / 1000, TABLE_3_3_DM / 10
    cost = np.sum(np.linalg.norm(camera @ R.T + d - tool, axis=1) ** 2)
    rng = np.random.default_rng(0)
    for _ in range(50):  # no nearby rigid transform explains the data better
        R2 = R @ pin.exp3(rng.normal(scale=1e-3, size=3))
        d2 = d + rng.normal(scale=1e-3, size=3)
        assert np.sum(np.linalg.norm(camera @ R2.T + d2 - tool, axis=1) ** 2) >= cost


def test_thesis_equation_3_4_is_worse_than_the_optimum() -> None:
    """The thesis's own R and d (Eq. 3.4, d read as mm) leave an RMS residual of 0.7 m."""
    R = np.array(
        [[-0.4448, 0.5112, -0.7354], [0.8956, 0.2449, -0.3715], [-0.0098, -0.8238, -0.5667]]
    )
    d = np.array([1065.9, 886.8, 1124.0]) / 1000
    residuals = np.linalg.norm(TABLE_3_1_MM / 1000 @ R.T + d - TABLE_3_3_DM / 10, axis=1)
    assert np.sqrt(np.mean(residuals**2)) > 0.7


def test_exact_observations_by_joints_recover_the_camera(connected: Any) -> None:
    """Markers seen by a known camera at the Table 3.2 poses: the camera pose comes back
    within 1e-9 m, residuals ~ 0, quality good; the world pose uses the base pose."""
    robot = connected("ur5")
    camera_in_base = pin.SE3(pin.exp3(np.array([0.2, -2.5, 0.4])), np.array([1.2, 0.3, 0.9]))
    rng = np.random.default_rng(1)
    observations = []
    for _ in range(10):
        q = robot.model.random_configuration(rng)
        tool = robot.model.fk(q).act(np.array([0.0, 0.0, 0.02]))
        observations.append(
            {"camera_position": camera_in_base.actInv(tool).tolist(), "joints": q.tolist()}
        )
    out = Calibrate().run(
        robot, None, {"observations": observations, "marker_offset": [0, 0, 0.02]}
    )
    assert out.status == "succeeded" and out.quality == "good" and out.usable
    assert out.rms is not None and out.camera_in_base is not None and out.camera_pose is not None
    assert out.rms < 1e-9
    assert np.allclose(
        se3_from_pose(out.camera_in_base).homogeneous, camera_in_base.homogeneous, atol=1e-9
    )
    world = robot.world_T_base * camera_in_base
    assert np.allclose(se3_from_pose(out.camera_pose).homogeneous, world.homogeneous, atol=1e-9)


def test_noisy_observations_are_marginal(connected: Any) -> None:
    """5 mm of noise: RMS between the good (2 mm) and usable (10 mm) bars -> marginal, usable."""
    robot = connected("ur5")
    rng = np.random.default_rng(2)
    points = rng.uniform(-0.4, 0.4, size=(12, 3))
    observations = [
        {
            "camera_position": (p + rng.normal(scale=0.005, size=3)).tolist(),
            "tool_position": p.tolist(),
        }
        for p in points
    ]
    out = Calibrate().run(robot, None, {"observations": observations})
    assert out.quality == "marginal" and out.usable and out.status == "succeeded"


def test_collinear_observations_are_degenerate(connected: Any) -> None:
    """Points on one line cannot fix a rotation: degenerate, not usable."""
    line = [[0.1 * k, 0.2 * k, 0.3 * k] for k in range(5)]
    observations = [{"camera_position": p, "tool_position": p} for p in line]
    out = Calibrate().run(connected("ur5"), None, {"observations": observations})
    assert out.quality == "degenerate" and not out.usable and out.reason == "degenerate"


def test_observation_needs_exactly_one_tool_source(connected: Any) -> None:
    """An observation with both joints and tool_position is refused."""
    obs = {"camera_position": [0, 0, 1], "tool_position": [0, 0, 0], "joints": [0] * 6}
    out = Calibrate().run(connected("ur5"), None, {"observations": [obs] * 3})
    assert out.status == "refused" and "exactly one of joints or tool_position" in out.message


def test_table_3_2_is_the_observation_pose_sequence(connected: Any) -> None:
    """Observations by the Table 3.2 joints use the HP3JC's FK (Table 3.3), same fit."""
    robot = connected("hp3jc")
    by_joints = [
        {"camera_position": (c / 1000).tolist(), "joints": np.radians(q).tolist()}
        for c, q in zip(TABLE_3_1_MM, TABLE_3_2_DEG, strict=True)
    ]
    a = Calibrate().run(robot, None, {"observations": by_joints})
    b = Calibrate().run(robot, None, {"observations": _thesis_observations()})
    assert a.rms is not None and b.rms is not None
    assert abs(a.rms - b.rms) < 1e-4


# a sweep: the robot makes the observations -------------------------------------------------

SWEEP_STATIONS = [
    [x, y, z]
    for z in (0.12, 0.28)
    for x in (0.25, 0.32, 0.40)
    for y in (-0.16, -0.08, 0.0, 0.08, 0.16)
]
"""The main job's stations: two heights, a 3 x 5 grid each."""


def test_a_sweep_recovers_the_true_camera_pose(ur5_in_scene: Any) -> None:
    """The UR5 takes the marker to 30 stations and the cell's camera sees it at each: the
    fitted camera is within 2 mm and 0.1 degree of the camera's true pose (a low residual
    alone would not show that), quality good, every observation kept."""
    robot = ur5_in_scene
    out = Calibrate().run(
        robot,
        None,
        {"sweep": {"stations": SWEEP_STATIONS}, "marker_offset": [0.0, 0.0, 0.04]},
    )
    assert out.status == "succeeded" and out.quality == "good", out.message
    assert len(out.observations) == 30 and out.skipped == []
    assert out.camera_pose is not None
    estimate, truth = se3_from_pose(out.camera_pose), robot.cell.camera_pose
    assert np.linalg.norm(estimate.translation - truth.translation) < 2e-3
    assert np.degrees(np.arccos((np.trace(estimate.rotation.T @ truth.rotation) - 1) / 2)) < 0.1
    assert robot.executor.connected


def test_a_sweep_leaves_out_stations_and_says_why(ur5_in_scene: Any) -> None:
    """A station out of reach (3 m away) is left out with its reason; with fewer than three
    seen the calibration fails and says how many it saw."""
    out = Calibrate().run(
        ur5_in_scene,
        None,
        {
            "sweep": {"stations": [[3.0, 0.0, 0.2], [0.32, 0.0, 0.12], [0.32, 0.08, 0.12]]},
            "marker_offset": [0.0, 0.0, 0.04],
        },
    )
    assert out.status == "failed" and out.reason == "degenerate"
    assert out.skipped == ["station 1: unreachable"]
    assert "saw the marker at 2 of 3 stations, and a fit needs 3" in out.message


def test_a_sweep_needs_a_camera(connected: Any) -> None:
    """On a robot without a simulated camera the check names the robot and the fix, and a
    run is refused the same way, with nothing moved."""
    robot = connected("ur5")
    inputs = {"sweep": {"stations": SWEEP_STATIONS[:3]}}
    problems = Calibrate().check(robot, World(), CalibrateInput.model_validate(inputs))
    assert [p.field for p in problems] == [("sweep",)]
    assert problems[0].message.startswith("ur5 has no camera to look at the marker: a sweep")
    before = robot.state().joints.copy()
    out = Calibrate().run(robot, None, inputs)
    assert out.status == "failed" and "has no camera" in out.message
    assert np.array_equal(robot.state().joints, before)


def test_observations_or_a_sweep_not_both() -> None:
    """The input takes exactly one source of observations."""
    import pydantic

    with pytest.raises(pydantic.ValidationError, match="give exactly one of observations or sweep"):
        CalibrateInput.model_validate({})
    with pytest.raises(pydantic.ValidationError, match="give exactly one of observations or sweep"):
        CalibrateInput.model_validate(
            {"observations": _thesis_observations(), "sweep": {"stations": SWEEP_STATIONS[:3]}}
        )


def test_a_sweep_leaves_out_a_station_in_a_keep_out_box(registry: Any) -> None:
    """A station whose motion would take the tool into a keep-out box is left out with the
    refusal's reason, and the sweep goes on to the next: the fit uses the other three."""
    from ._scene import SCENE

    box = {"min": [0.30, -0.02, 0.14], "max": [0.34, 0.02, 0.18], "name": "fixture"}
    robot = registry.robot("ur5").reconfigured(executor="pybullet", keep_out=[box]).in_scene(SCENE)
    robot.connect()
    try:
        out = Calibrate().run(
            robot,
            None,
            {
                "sweep": {
                    "stations": [
                        [0.32, 0.0, 0.12],
                        [0.25, -0.16, 0.12],
                        [0.40, 0.16, 0.12],
                        [0.32, 0.08, 0.28],
                    ]
                },
                "marker_offset": [0.0, 0.0, 0.04],
            },
        )
    finally:
        robot.executor.disconnect()
    assert len(out.skipped) == 1 and out.skipped[0].startswith("station 1: limits (")
    assert "keep-out box 'fixture'" in out.skipped[0]
    assert len(out.observations) == 3 and out.status == "succeeded", out.message
