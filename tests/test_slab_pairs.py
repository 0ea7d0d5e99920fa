"""Pair queries slab by slab: the whole cloud's k-d tree query, pair for pair, whatever the
slabs' sizes and the cloud's spread."""

from __future__ import annotations

import math

import numpy as np
import pytest
from robobasis.core.perception import _slab_pairs
from robobasis.core.perception._slab_pairs import SlabPairs
from scipy.spatial import cKDTree

DISTANCE = 0.02
SIDE = DISTANCE / math.sqrt(3.0)


def _sorted_by_x_cell(points: np.ndarray, side: float = SIDE) -> tuple[np.ndarray, np.ndarray]:
    x_cells = np.floor((points[:, 0] - points[:, 0].min()) / side).astype(np.int64)
    order = np.argsort(x_cells, kind="stable")
    return points[order], x_cells[order]


def _clouds() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(3)
    clumps = rng.uniform(0.0, 0.4, (10, 3))[:, None, :] + 0.01 * rng.normal(size=(10, 300, 3))
    return {
        "uniform": rng.uniform(0.0, 0.4, (6000, 3)),
        "clumps": np.vstack([clumps.reshape(-1, 3), rng.uniform(0.0, 0.4, (2000, 3))]),
        # a thin wall across x: one x cell holds more points than a slab
        "wall": np.column_stack(
            [rng.normal(0.2, 0.001, 5000), rng.uniform(0, 0.4, 5000), rng.uniform(0, 0.4, 5000)]
        ),
    }


@pytest.fixture(params=[1, 2])
def cores(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> int:
    """One core (the slabs in turn) and two (in threads)."""
    monkeypatch.setattr(_slab_pairs, "_cores", lambda: request.param)
    return int(request.param)


@pytest.mark.parametrize("slab_points", [150, 1000, 100_000])
@pytest.mark.parametrize("cloud", ["uniform", "clumps", "wall"])
def test_within_lists_the_whole_trees_pairs_once_each(
    cloud: str, slab_points: int, cores: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    """within(d) is cKDTree.query_pairs(d) of the whole cloud, each pair once with i < j,
    for slabs of a few points (many margins), of a thousand, and one slab."""
    monkeypatch.setattr(_slab_pairs, "SLAB_POINTS", slab_points)
    points, x_cells = _sorted_by_x_cell(_clouds()[cloud])
    found = SlabPairs(points, x_cells, SIDE).within(DISTANCE)
    expected = cKDTree(points).query_pairs(DISTANCE, output_type="ndarray")
    assert found.shape[1] == 2 and np.all(found[:, 0] < found[:, 1])
    expected.sort(axis=1)
    n = len(points)
    assert np.array_equal(
        np.sort(found[:, 0] * n + found[:, 1]), np.sort(expected[:, 0] * n + expected[:, 1])
    )


@pytest.mark.parametrize("distance", [DISTANCE, 3 * DISTANCE])
@pytest.mark.parametrize("cloud", ["uniform", "clumps", "wall"])
def test_near_lists_the_whole_trees_pairs_with_their_distances(
    cloud: str, distance: float, cores: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    """near(queries, d) is cKDTree(points[queries]).sparse_distance_matrix(cKDTree(points),
    d): the same (query, point) pairs, each once, with the same distances, for queries in
    no particular order and at distances beyond the cell side."""
    monkeypatch.setattr(_slab_pairs, "SLAB_POINTS", 400)
    points, x_cells = _sorted_by_x_cell(_clouds()[cloud])
    queries = np.random.default_rng(0).choice(len(points), 700, replace=False)
    i, j, v = SlabPairs(points, x_cells, SIDE).near(queries, distance)
    whole = cKDTree(points[queries]).sparse_distance_matrix(
        cKDTree(points), distance, output_type="ndarray"
    )
    n = len(points)
    found, expected = i * n + j, whole["i"] * n + whole["j"]
    assert np.array_equal(np.sort(found), np.sort(expected))  # each pair once
    np.testing.assert_allclose(v[np.argsort(found)], whole["v"][np.argsort(expected)], atol=1e-15)


def test_no_queries_or_no_points_find_nothing() -> None:
    """No query points, or no points at all: no pairs (the arrays empty, not an error)."""
    points, x_cells = _sorted_by_x_cell(_clouds()["uniform"])
    none = np.zeros(0, dtype=np.intp)
    i, j, v = SlabPairs(points, x_cells, SIDE).near(none, DISTANCE)
    assert len(i) == len(j) == len(v) == 0
    empty = SlabPairs(np.zeros((0, 3)), np.zeros(0, dtype=np.int64), SIDE)
    assert empty.within(DISTANCE).shape == (0, 2)
    assert [len(a) for a in empty.near(none, DISTANCE)] == [0, 0, 0]


def test_points_out_of_x_cell_order_are_refused() -> None:
    """Slabs are slices of the points: points not in x-cell order are an error, not a
    silently partial answer."""
    points = np.random.default_rng(0).uniform(0.0, 0.4, (100, 3))
    x_cells = np.floor(points[:, 0] / SIDE).astype(np.int64)
    with pytest.raises(ValueError, match="in the order of their x cells"):
        SlabPairs(points, x_cells, SIDE)
