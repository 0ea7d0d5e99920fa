"""HSV conversion, thresholds, blobs and outlier rejection on point clouds."""

from __future__ import annotations

import colorsys

import numpy as np
from robobasis.core.perception.color import cluster, hsv_mask, reject_outliers, rgb_to_hsv


def test_rgb_to_hsv_matches_colorsys(rng: np.random.Generator) -> None:
    """Hue (degrees), saturation and value agree with the standard library on random colors."""
    rgb = rng.integers(0, 256, size=(200, 3)).astype(float)
    ours = rgb_to_hsv(rgb)
    for (r, g, b), (h, s, v) in zip(rgb, ours, strict=True):
        eh, es, ev = colorsys.rgb_to_hsv(r / 255, g / 255, b / 255)
        assert np.isclose(s, es) and np.isclose(v, ev)
        if es > 0:
            assert np.isclose(h, eh * 360 % 360, atol=1e-9) or np.isclose(abs(h - eh * 360), 360)


def test_red_hue_range_wraps_through_zero() -> None:
    """A hue range with low > high (340..15) takes reds on both sides of 0 degrees."""
    hsv = rgb_to_hsv(np.array([[255, 0, 20], [255, 20, 0], [0, 255, 0]], dtype=float))
    assert hsv_mask(hsv, (340, 15), (0.4, 1), (0.2, 1)).tolist() == [True, True, False]


def test_clusters_are_separated_by_distance(rng: np.random.Generator) -> None:
    """Two groups 20 cm apart are two clusters at 2 cm linkage, largest first."""
    a = rng.normal(scale=0.005, size=(50, 3))
    b = rng.normal(scale=0.005, size=(30, 3)) + np.array([0.2, 0.0, 0.0])
    groups = cluster(np.vstack([b, a]), 0.02)
    assert [len(g) for g in groups] == [50, 30]


def test_outliers_far_from_the_median_are_dropped(rng: np.random.Generator) -> None:
    """Stray points far from the body are rejected; the body is kept."""
    body = rng.normal(scale=0.01, size=(100, 3))
    stray = np.array([[0.5, 0, 0], [0, 0.4, 0]])
    kept = reject_outliers(np.vstack([body, stray]), 3.0)
    assert kept.shape[0] >= 95 and np.abs(kept).max() < 0.1
