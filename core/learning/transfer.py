"""Transfer: a Cartesian path in the world frame becomes a student's joint trajectory.

IK along the path (warm-started, limit-aware, redundancy resolved), solved at the waypoints
the path's accuracy needs and interpolated between them (kinematics/path_ik.py: every
waypoint within 0.1 mm and 1 mrad, the last exact), then timing: the path keeps its own
timing (a DMP rollout's) where the joint velocity and acceleration limits allow it, and is
slowed down uniformly where they do not. The path is never changed and nothing is clipped;
a point the student cannot reach fails the transfer before any motion, naming the point.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.execution.trajectory import JointTrajectory, slowed_to_limits
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import JointLimits
from robobasis.core.kinematics.path_ik import solve_keyed_path


class JointPathResult(NamedTuple):
    """A joint path for a Cartesian path, or where and why there is none."""

    joints: FloatArray | None
    """N x dof joint path, or None."""
    failed_index: int | None
    message: str


def follow_path(
    robot: Robot,
    positions: ArrayLike,
    rotations: ArrayLike | None,
    seed: ArrayLike,
    *,
    max_joint_step: float = 0.25,
    times: ArrayLike | None = None,
) -> JointPathResult:
    """Joint path through world-frame tool positions (N x 3) and rotations (N x 3 x 3, or
    None for position only), starting from seed; times: when the path passes each position,
    for positions not evenly spaced in time."""
    p = np.asarray(positions, dtype=float)
    base = robot.world_T_base.inverse()
    Rb, tb = base.rotation, base.translation
    p_base = p @ Rb.T + tb
    R_base = None if rotations is None else Rb @ np.asarray(rotations, dtype=float)
    result = solve_keyed_path(
        robot.ik,
        p_base,
        R_base,
        robot.model.joint_vector(seed),
        max_joint_step=max_joint_step,
        times=times,  # checked and converted by solve_keyed_path
    )
    if result.success:
        return JointPathResult(result.joints, None, "")
    k = int(result.failed_index or 0)
    x, y, z = p[k]
    return JointPathResult(
        None,
        k,
        f"path point {k + 1}/{len(p)} at ({x:+.4f}, {y:+.4f}, {z:+.4f}) m (world) is out of "
        f"{robot.name}'s reach: {result.reason}",
    )


def retime(
    times: ArrayLike, joints: ArrayLike, limits: JointLimits, *, speed_scale: float = 1.0
) -> tuple[JointTrajectory, float]:
    """The joint path on the given timing, slowed uniformly until the (scaled) velocity and
    acceleration limits hold; returns the trajectory and the slow-down factor (>= 1)."""
    t = np.asarray(times, dtype=float)
    q = np.asarray(joints, dtype=float)
    keep = np.concatenate([[True], np.diff(t) > 0])
    t, q = t[keep] - t[0], q[keep]
    vmax, amax = limits.velocity * speed_scale, limits.acceleration * speed_scale
    return slowed_to_limits(lambda c: _trajectory(t * c, q), vmax, amax)


def _trajectory(t: FloatArray, q: FloatArray) -> JointTrajectory:
    if len(t) < 2:
        return JointTrajectory(np.zeros(1), q[:1].copy(), np.zeros((1, q.shape[1])))
    velocities = np.gradient(q, t, axis=0)
    velocities[0] = velocities[-1] = 0.0
    return JointTrajectory(t, q.copy(), velocities)
