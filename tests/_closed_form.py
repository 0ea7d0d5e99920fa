"""A check shared by the closed-form IK tests."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robobasis.benchmarks.ik import IndependentFK
from robobasis.core.kinematics.ik import IKSolver, LevenbergMarquardtIK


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
