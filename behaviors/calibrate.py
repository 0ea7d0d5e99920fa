"""calibrate: the camera-to-world transform from paired marker observations (thesis 3.2-3.3).

The observations are given, or made by a sweep (the thesis's Table 3.2 procedure): the robot
takes the marker on its tool to each station in joint space, and the camera of its simulated
cell looks for the marker there. Each observation pairs a marker position seen in the camera
frame with the tool position in the robot's base frame (given, or by FK of the joints). The
rigid transform is the least-squares optimum (Arun et al. 1987, the thesis's Algorithm 1
with the reflection fix); the outcome reports every residual and a verdict, and a
calibration that explains the data poorly is flagged as not usable even though its
transform is returned.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robobasis.core.errors import ConfigError
from robobasis.core.execution.errors import TrajectoryRefused
from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import pose_from_se3, quaternion_xyzw_to_matrix
from robobasis.core.kinematics.rigid_fit import fit_rigid_transform
from robobasis.core.perception.detection import detect_in_frame
from robobasis.core.planning.errors import CollisionRefused
from robobasis.schemas.calibrate import (
    CalibrateInput,
    CalibrateOutcome,
    CalibrationObservation,
    MarkerSweep,
    Quality,
)
from robobasis.schemas.colors import hue_range
from robobasis.schemas.motion import MotionInput
from robobasis.schemas.world import World

from . import _motion

DEGENERATE_CONDITIONING = 0.02
"""Below this ratio of the camera points' second to first singular value they lie too close
to a line for the rotation about it to be determined."""


class Calibrate(Behavior[CalibrateInput, CalibrateOutcome]):
    """Fits base_p = R camera_p + d; the camera pose in the world follows from the base pose."""

    name = "calibrate"
    input_model = CalibrateInput
    outcome_model = CalibrateOutcome
    moves = False

    def moves_with(self, inputs: CalibrateInput) -> bool:
        """A sweep moves the robot; fitting given observations does not."""
        return inputs.sweep is not None

    def check(self, robot: Robot | None, world: World, inputs: CalibrateInput) -> list[Problem]:
        """Each observation's joints have one value per joint of this robot; a sweep's robot
        has a camera to look with."""
        if robot is None:
            return []
        if inputs.sweep is not None:
            if robot.scene is None or robot.scene.camera is None:
                return [Problem(("sweep",), _no_camera(robot))]
            return []
        return [
            Problem(
                ("observations", k, "joints"),
                f"{robot.name} has {robot.dof} joints ({', '.join(robot.model.joint_names)}), "
                f"got {len(obs.joints)} values",
            )
            for k, obs in enumerate(inputs.observations or [])
            if obs.joints is not None and len(obs.joints) != robot.dof
        ]

    def _run(self, robot: Robot, world: World, inputs: CalibrateInput) -> CalibrateOutcome:
        skipped: list[str] = []
        if inputs.sweep is not None:
            observations = self._sweep(robot, world, inputs, inputs.sweep, skipped)
            if len(observations) < 3:
                return self.outcome(
                    robot,
                    "failed",
                    "degenerate",
                    f"the sweep saw the marker at {len(observations)} of "
                    f"{len(inputs.sweep.stations)} stations, and a fit needs 3: "
                    + "; ".join(skipped),
                    observations=observations,
                    skipped=skipped,
                )
        else:
            observations = list(inputs.observations or [])
        return self._fit(robot, inputs, observations, skipped)

    def _sweep(
        self,
        robot: Robot,
        world: World,
        inputs: CalibrateInput,
        sweep: MarkerSweep,
        skipped: list[str],
    ) -> list[CalibrationObservation]:
        """Take the marker to every station and look at it there."""
        cell = robot.cell
        if cell is None:
            raise ConfigError(_no_camera(robot))
        rotation = quaternion_xyzw_to_matrix(sweep.orientation)
        offset = np.asarray(inputs.marker_offset, dtype=float)
        motion = MotionInput(speed_scale=sweep.speed_scale)
        observations = []
        for k, station in enumerate(sweep.stations):
            # the marker at the station: the tool stands back from it by the offset
            target = pin.SE3(rotation, np.asarray(station, dtype=float) - rotation @ offset)
            start = robot.state()
            plan, _ = _motion.plan_motion(robot, world, start, target, False, motion, "joint")
            if plan.path is None:
                skipped.append(f"station {k + 1}: {plan.reason}")
                continue
            try:
                state, _, _ = _motion.execute(robot, world, plan.path, motion)
            except CollisionRefused as exc:
                skipped.append(f"station {k + 1}: collision ({exc})")
                continue
            except TrajectoryRefused as exc:  # the joint limits' speeds or the envelope
                skipped.append(f"station {k + 1}: limits ({exc})")
                continue
            cell.show_marker(
                state.tool_in_world.act(offset), sweep.marker_radius, sweep.marker_color
            )
            try:
                frame = cell.capture()
            finally:
                cell.hide_marker()
            found = detect_in_frame(
                frame, hue_range(sweep.marker_color), shape="sphere", size=sweep.marker_radius
            )
            if found.centre is None or len(found.blobs) != 1:
                seen = "not seen" if found.centre is None else f"{len(found.blobs)} blobs seen"
                skipped.append(f"station {k + 1}: marker {seen}")
                continue
            observations.append(
                CalibrationObservation(
                    camera_position=tuple(float(v) for v in found.centre),
                    joints=[float(v) for v in state.joints],
                )
            )
        return observations

    def _fit(
        self,
        robot: Robot,
        inputs: CalibrateInput,
        observations: list[CalibrationObservation],
        skipped: list[str],
    ) -> CalibrateOutcome:
        """The least-squares transform of the observations, with its verdict."""
        marker = np.asarray(inputs.marker_offset, dtype=float)
        camera, tool = [], []
        for obs in observations:
            camera.append(obs.camera_position)
            if obs.joints is not None:
                tool.append(robot.model.fk(obs.joints).act(marker))
            else:
                tool.append(np.asarray(obs.tool_position, dtype=float))
        tool_points = np.array(tool)
        if inputs.points_in == "world":  # only the given tool positions; FK ones are in the base
            base_T_world = robot.world_T_base.inverse()
            for k, obs in enumerate(observations):
                if obs.tool_position is not None:
                    tool_points[k] = base_T_world.act(tool_points[k])
        fit = fit_rigid_transform(np.array(camera), tool_points)
        if not (np.isfinite(fit.rotation).all() and np.isfinite(fit.residuals).all()):
            return self.outcome(
                robot,
                "failed",
                "degenerate",
                "the fit is not finite (points too far apart for double precision)",
                observations=observations,
                skipped=skipped,
            )
        max_residual = float(fit.residuals.max())
        quality: Quality
        if fit.conditioning < DEGENERATE_CONDITIONING:
            quality = "degenerate"
        elif fit.rms <= inputs.good_rms:
            quality = "good"
        elif fit.rms <= inputs.usable_rms:
            quality = "marginal"
        else:
            quality = "poor"
        usable = quality in ("good", "marginal")
        camera_in_base = pin.SE3(fit.rotation, fit.translation)
        message = (
            f"RMS residual {fit.rms * 1e3:.2f} mm, largest {max_residual * 1e3:.2f} mm over "
            f"{len(camera)} observations: {quality}"
        )
        if skipped:
            message += f"; {len(skipped)} station(s) left out: " + "; ".join(skipped)
        if quality == "degenerate":
            message += " (the points lie almost on a line; spread them out)"
        elif quality == "poor":
            message += f" (above the usable bar of {inputs.usable_rms * 1e3:.1f} mm)"
        return self.outcome(
            robot,
            "succeeded" if usable else "failed",
            "calibrated" if usable else ("degenerate" if quality == "degenerate" else "poor_fit"),
            message,
            camera_pose=pose_from_se3(robot.world_T_base * camera_in_base),
            camera_in_base=pose_from_se3(camera_in_base),
            rotation=fit.rotation.tolist(),
            translation=tuple(float(v) for v in fit.translation),
            residuals=fit.residuals.tolist(),
            rms=fit.rms,
            max_residual=max_residual,
            quality=quality,
            usable=usable,
            observations=observations,
            skipped=skipped,
        )


def _no_camera(robot: Robot) -> str:
    return (
        f"{robot.name} has no camera to look at the marker: a sweep needs the robot on the "
        "pybullet executor in a task file whose simulation: has a camera (or give "
        "observations)"
    )
