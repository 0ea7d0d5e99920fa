"""Least-squares rigid transform between paired 3-D points by SVD (Arun et al. 1987).

This is the thesis's Algorithm 1 with its reflection fix: R = U diag(1, 1, det(U V^T)) V^T,
which keeps R a proper rotation when noise (or a bad pairing) would make the plain SVD
solution a reflection.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.errors import InvalidValue
from robobasis.core.kinematics.frames import FloatArray


class RigidFit(NamedTuple):
    """y ~ R x + d, fitted in the least-squares sense."""

    rotation: FloatArray
    """R (3 x 3), det +1."""
    translation: FloatArray
    """d (3)."""
    residuals: FloatArray
    """|R x_i + d - y_i| per pair."""
    rms: float
    """Root mean square residual."""
    conditioning: float
    """Smallest over largest singular value of the centred x cloud: near 0 when the points
    lie close to a line (the rotation about it is then undetermined)."""


def fit_rigid_transform(x: ArrayLike, y: ArrayLike) -> RigidFit:
    """The rotation and translation minimising sum |R x_i + d - y_i|^2."""
    xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if xs.shape != ys.shape or xs.ndim != 2 or xs.shape[1] != 3:
        raise InvalidValue(f"need two N x 3 arrays of paired points, got {xs.shape} and {ys.shape}")
    if xs.shape[0] < 3:
        raise InvalidValue(f"need at least 3 point pairs, got {xs.shape[0]}")
    if not (np.isfinite(xs).all() and np.isfinite(ys).all()):
        raise InvalidValue("points must be finite")
    x_mean, y_mean = xs.mean(axis=0), ys.mean(axis=0)
    A, B = (xs - x_mean).T, (ys - y_mean).T
    U, _, Vt = np.linalg.svd(B @ A.T)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt)) or 1.0])
    R = U @ D @ Vt
    d = y_mean - R @ x_mean
    residuals = np.linalg.norm(xs @ R.T + d - ys, axis=1)
    sv = np.linalg.svd(A, compute_uv=False)
    conditioning = float(sv[1] / sv[0]) if sv[0] > 0 else 0.0
    return RigidFit(R, d, residuals, float(np.sqrt(np.mean(residuals**2))), conditioning)
