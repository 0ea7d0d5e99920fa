"""calibrate: the camera-to-world transform from paired marker observations (thesis 3.2-3.3).

Each observation pairs a marker position seen in the camera frame with the tool position in
the robot's base frame (given, or by FK of the joints). The rigid transform is the
least-squares optimum (Arun et al. 1987, the thesis's Algorithm 1 with the reflection fix);
the outcome reports every residual and a verdict, and a calibration that explains the data
poorly is flagged as not usable even though its transform is returned.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import pose_from_se3
from robobasis.core.kinematics.rigid_fit import fit_rigid_transform
from robobasis.schemas.calibrate import CalibrateInput, CalibrateOutcome, Quality
from robobasis.schemas.world import World

DEGENERATE_CONDITIONING = 0.02
"""Below this ratio of the camera points' second to first singular value they lie too close
to a line for the rotation about it to be determined."""


class Calibrate(Behavior[CalibrateInput, CalibrateOutcome]):
    """Fits base_p = R camera_p + d; the camera pose in the world follows from the base pose."""

    name = "calibrate"
    input_model = CalibrateInput
    outcome_model = CalibrateOutcome
    moves = False

    def check(self, robot: Robot | None, world: World, inputs: CalibrateInput) -> list[Problem]:
        """Each observation's joints have one value per joint of this robot."""
        if robot is None:
            return []
        return [
            Problem(
                ("observations", k, "joints"),
                f"{robot.name} has {robot.dof} joints ({', '.join(robot.model.joint_names)}), "
                f"got {len(obs.joints)} values",
            )
            for k, obs in enumerate(inputs.observations)
            if obs.joints is not None and len(obs.joints) != robot.dof
        ]

    def _run(self, robot: Robot, world: World, inputs: CalibrateInput) -> CalibrateOutcome:
        marker = np.asarray(inputs.marker_offset, dtype=float)
        camera, tool = [], []
        for obs in inputs.observations:
            camera.append(obs.camera_position)
            if obs.joints is not None:
                tool.append(robot.model.fk(obs.joints).act(marker))
            else:
                tool.append(np.asarray(obs.tool_position, dtype=float))
        tool_points = np.array(tool)
        if inputs.points_in == "world":  # only the given tool positions; FK ones are in the base
            base_T_world = robot.world_T_base.inverse()
            for k, obs in enumerate(inputs.observations):
                if obs.tool_position is not None:
                    tool_points[k] = base_T_world.act(tool_points[k])
        fit = fit_rigid_transform(np.array(camera), tool_points)
        if not (np.isfinite(fit.rotation).all() and np.isfinite(fit.residuals).all()):
            return self.outcome(
                robot,
                "failed",
                "degenerate",
                "the fit is not finite (points too far apart for double precision)",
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
        )
