"""The SVD rigid fit (Arun et al. 1987, thesis Algorithm 1) and its reflection fix."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from robobasis.core.kinematics.rigid_fit import fit_rigid_transform


def test_recovers_a_known_transform_exactly(rng: np.random.Generator) -> None:
    """Noise-free pairs give back R and d to machine precision, residuals ~ 0."""
    R, d = pin.exp3(rng.normal(size=3)), rng.normal(size=3)
    x = rng.normal(size=(10, 3))
    fit = fit_rigid_transform(x, x @ R.T + d)
    assert np.allclose(fit.rotation, R, atol=1e-12) and np.allclose(fit.translation, d, atol=1e-12)
    assert fit.rms < 1e-12


def test_reflection_is_never_returned(rng: np.random.Generator) -> None:
    """Mirrored data (the plain SVD answer would be a reflection) still gives det R = +1."""
    x = rng.normal(size=(8, 3))
    y = x * np.array([1.0, 1.0, -1.0])
    fit = fit_rigid_transform(x, y)
    assert np.isclose(np.linalg.det(fit.rotation), 1.0)


def test_least_squares_optimum(rng: np.random.Generator) -> None:
    """Small rotations or shifts of the fitted transform never lower the squared error."""
    x = rng.normal(size=(12, 3))
    y = x @ pin.exp3(np.array([0.3, -0.2, 0.5])).T + 1.0 + rng.normal(scale=0.05, size=(12, 3))
    fit = fit_rigid_transform(x, y)
    cost = np.sum(fit.residuals**2)
    for _ in range(50):
        R = fit.rotation @ pin.exp3(rng.normal(scale=1e-3, size=3))
        d = fit.translation + rng.normal(scale=1e-3, size=3)
        assert np.sum(np.linalg.norm(x @ R.T + d - y, axis=1) ** 2) >= cost


def test_collinear_points_show_poor_conditioning() -> None:
    """Points on a line give conditioning near 0."""
    x = np.outer(np.linspace(0, 1, 5), [1.0, 2.0, 3.0])
    assert fit_rigid_transform(x, x).conditioning < 1e-9


def test_bad_input_is_named() -> None:
    """Fewer than 3 pairs, mismatched shapes and NaN are errors."""
    with pytest.raises(ValueError, match="at least 3"):
        fit_rigid_transform(np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="paired points"):
        fit_rigid_transform(np.zeros((3, 3)), np.zeros((4, 3)))
    with pytest.raises(ValueError, match="finite"):
        fit_rigid_transform(np.full((3, 3), np.nan), np.zeros((3, 3)))
