"""Thinning a sampled curve: what is kept reproduces every sample within the tolerance."""

from __future__ import annotations

import numpy as np
from robobasis.core.kinematics.polyline import simplified


def _interpolated(times: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(at, times, values[:, j]) for j in range(values.shape[1])])


def test_thinned_samples_stay_within_the_tolerance() -> None:
    """Linear interpolation between the kept samples of a smooth 6-joint signal stays
    within the tolerance of every sample, with far fewer samples kept."""
    t = np.linspace(0.0, 3.0, 3001)
    q = np.column_stack([np.sin(t * (k + 1)) * 0.8 + 0.1 * t**2 for k in range(6)])
    keep = simplified(t, q, 1e-3)
    error = np.max(np.abs(_interpolated(t[keep], q[keep], t) - q))
    assert error <= 1e-3
    assert len(keep) < len(t) / 10
    assert keep[0] == 0 and keep[-1] == len(t) - 1
