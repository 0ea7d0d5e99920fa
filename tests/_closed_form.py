"""A check shared by the closed-form IK tests."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robobasis.benchmarks.ik import IndependentFK
from robobasis.core.kinematics.ik import IKSolver, LevenbergMarquardtIK, PathIKResult


def assert_agrees_with_the_numeric_solver(
    closed: IKSolver, rng: np.random.Generator, poses: int
) -> None:
    """The closed form and the numeric solver both solve random poses, seeded 0.01 rad
    from the configuration, to that configuration (the closed form to 1e-6 rad; the
    numeric one meets the 1e-6 m tolerance up to ~1e-4 rad in joint space near a
    stretched elbow, so 1e-3)."""
    model = closed.model
    numeric = LevenbergMarquardtIK(model)
    for _ in range(poses):
        q = model.random_configuration(rng)
        target = model.fk(q)
        a, b = closed.solve_pose(target, q + 0.01), numeric.solve_pose(target, q + 0.01)
        assert a.success and b.success
        assert np.allclose(a.joints, q, atol=1e-6) and np.allclose(b.joints, q, atol=1e-3)


def assert_singular_wrists_solved_from_any_seed(
    closed: IKSolver, rng: np.random.Generator, poses: int
) -> None:
    """Poses with joint 5 at 0 (the wrist singular, a joint left to the seed) are solved
    from random seeds, within 1e-6 m and 1e-6 rad on a separately built model."""
    model = closed.model
    check = IndependentFK(model)
    for _ in range(poses):
        q = model.random_configuration(rng)
        q[4] = 0.0
        target = model.fk(q)
        result = closed.solve_pose(target, model.random_configuration(rng))
        assert result.success, result.reason
        reached = check.pose(result.joints)
        assert np.linalg.norm(reached.translation - target.translation) < 1e-6
        assert np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)) < 1e-6


def one_step_at_a_time(
    solver: IKSolver, poses: np.ndarray, seed: np.ndarray, max_joint_step: float = 0.25
) -> PathIKResult:
    """The reference for a whole path solved at once: the solver's single `_path_step`
    along the poses (N x 4 x 4), each from the one before's solution, failing at the first
    waypoint it cannot solve or whose solution jumps more than max_joint_step after the
    first (solve_path's loop, written out here apart from the solver's batch)."""
    q = np.asarray(seed, dtype=float)
    solved: list[np.ndarray] = []
    for k, pose in enumerate(poses):
        result = solver._path_step(pin.SE3(pose), q, False)
        if not result.success:
            return PathIKResult(False, np.array(solved).reshape(-1, len(q)), k, result.reason)
        jump = float(np.max(np.abs(result.joints - q)))
        if k > 0 and jump > max_joint_step:
            reason = f"joint jump of {jump:.3f} rad (a singularity or a joint limit on the way)"
            return PathIKResult(False, np.array(solved).reshape(-1, len(q)), k, reason)
        q = np.asarray(result.joints)
        solved.append(q)
    return PathIKResult(True, np.array(solved).reshape(-1, len(q)), None, "converged")
