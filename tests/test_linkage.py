"""Single-linkage labels through voxels: scipy's single linkage on every kind of cloud, and
memory that grows with the points, not with the pairs."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
from robobasis.core.perception import _slab_pairs
from robobasis.core.perception._linkage import CROWDED, FLOAT_KEYS, single_linkage_labels
from scipy.cluster.hierarchy import fcluster, linkage


def _same_partition(a: np.ndarray, b: np.ndarray) -> bool:
    forward: dict[int, int] = {}
    for x, y in zip(a.tolist(), b.tolist(), strict=True):
        if forward.setdefault(x, y) != y:
            return False
    return len(set(forward.values())) == len(forward)


def _cloud(kind: str, rng: np.random.Generator) -> np.ndarray:
    if kind == "sparse":
        return rng.uniform(0.0, 1.0, size=(2500, 3))
    if kind == "medium":
        return rng.uniform(0.0, 0.3, size=(2500, 3))
    if kind == "planar":
        return np.asarray(rng.uniform(0.0, 0.5, size=(2500, 3)) * np.array([1.0, 1.0, 0.01]))
    # clumps of every density beside scattered points
    centres = rng.uniform(0.0, 0.5, size=(12, 3))
    spread = rng.uniform(0.002, 0.03, size=(12, 1, 1))
    clumps = (centres[:, None, :] + spread * rng.normal(size=(12, 150, 3))).reshape(-1, 3)
    return np.asarray(np.vstack([clumps, rng.uniform(0.0, 0.5, size=(700, 3))]))


@pytest.mark.parametrize("kind", ["sparse", "medium", "planar", "clumps"])
@pytest.mark.parametrize("seed", [0, 1])
def test_labels_are_scipys_single_linkage(kind: str, seed: int) -> None:
    """The partition equals scipy's single-linkage clusters cut at the same distance, on
    sparse, medium, near-planar and clumped clouds (voxel pairs decided by their
    representatives and point by point both occur in them)."""
    points = _cloud(kind, np.random.default_rng(seed))
    expected = fcluster(linkage(points, method="single"), t=0.02, criterion="distance")
    assert _same_partition(single_linkage_labels(points, 0.02), expected)


@pytest.mark.parametrize("kind", ["sparse", "medium", "planar", "clumps"])
def test_labels_from_many_slabs_in_threads_are_scipys_single_linkage(
    kind: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With slabs of 200 points, on two cores, the partition is still scipy's single
    linkage: the pairs across slab edges are all found."""
    monkeypatch.setattr(_slab_pairs, "SLAB_POINTS", 200)
    monkeypatch.setattr(_slab_pairs, "_cores", lambda: 2)
    points = _cloud(kind, np.random.default_rng(7))
    expected = fcluster(linkage(points, method="single"), t=0.02, criterion="distance")
    assert _same_partition(single_linkage_labels(points, 0.02), expected)


@pytest.mark.parametrize("kind", ["sparse", "clumps"])
@pytest.mark.parametrize("far", [3000.0, 20000.0])
def test_a_cloud_of_more_cells_than_float_keys_is_grouped_the_same(kind: str, far: float) -> None:
    """Spread over kilometres (more voxels than FLOAT_KEYS: the cells are numbered before
    the sort; at 20 km more than an int64 key can hold), clumps far apart still equal
    scipy's single linkage."""
    rng = np.random.default_rng(5)
    points = np.vstack([_cloud(kind, rng)[:800] + shift for shift in (0.0, far)])
    side = 0.02 / np.sqrt(3.0)
    assert float(np.prod(np.ptp(points, axis=0) / side + 1)) > FLOAT_KEYS
    expected = fcluster(linkage(points, method="single"), t=0.02, criterion="distance")
    assert _same_partition(single_linkage_labels(points, 0.02), expected)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_crowded_cloud_with_stragglers_is_scipys_single_linkage(seed: int) -> None:
    """Crowded voxels (face neighbours linked first), with stragglers joined only through
    other pairs and small clusters apart: the partition is still scipy's."""
    rng = np.random.default_rng(seed)
    crowd = rng.uniform(0.0, 0.12, size=(3000, 3))
    stragglers = rng.uniform(0.12, 0.3, size=(60, 3))
    apart = rng.uniform(0.5, 0.51, size=(60, 3))
    points = np.vstack([crowd, stragglers, apart])
    cells = np.floor((points - points.min(axis=0)) / (0.02 / np.sqrt(3.0)))
    assert len(np.unique(cells, axis=0)) <= CROWDED * len(points)
    labels = single_linkage_labels(points, 0.02)
    expected = fcluster(linkage(points, method="single"), t=0.02, criterion="distance")
    assert len(set(expected.tolist())) > 2  # more than the crowd and the far clump
    assert _same_partition(labels, expected)


def test_points_just_within_reach_across_voxels_link_and_just_beyond_do_not() -> None:
    """Two points 0.0199 apart are one cluster at 0.02, 0.0201 apart two, wherever the
    voxel boundaries fall."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        start = rng.uniform(0.0, 0.1, size=3)
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        near = np.array([start, start + 0.0199 * direction])
        far = np.array([start, start + 0.0201 * direction])
        assert len(set(single_linkage_labels(near, 0.02).tolist())) == 1
        assert len(set(single_linkage_labels(far, 0.02).tolist())) == 2


def test_a_dense_cloud_needs_memory_for_its_points_not_its_pairs() -> None:
    """200,000 points in a 10 cm cube at 2 cm linkage have ~7e8 pairs (11 GB as a pair
    list); the labels take under 60 MB, one cluster."""
    points = np.random.default_rng(0).uniform(0.0, 0.1, size=(200_000, 3))
    tracemalloc.start()
    try:
        labels = single_linkage_labels(points, 0.02)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert len(set(labels.tolist())) == 1
    assert peak < 60e6
