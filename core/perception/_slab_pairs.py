"""Pairs of points within a distance, listed slab by slab along x, the slabs in threads.

One k-d tree over a million points answers a pair query 1.5-2.5x slower than the same
query split over slabs of ~30,000 points (each slab's tree stays in the cache), and
scipy's queries release the GIL, so the slabs also share the cores. The points come in
the order of their voxels (x-major), so a slab is a contiguous slice: those of x cells
[start, stop), plus a margin of cells on either side that holds every partner within the
distance. Each pair is listed once, by the slab holding its lower index (`within`) or its
query point (`near`), so the result is the whole cloud's query, in another order.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray
from robobasis.core.kinematics.frames import FloatArray

SLAB_POINTS = 32_768
"""Points per slab (about). On the 1e6-point clouds of `robobasis bench vision` here,
2^13-2^15 points took within 10 % of each other, 2^16-2^17 up to 20 % longer (sparse
cloud); a uniform cloud's time hardly moved."""

_Result = TypeVar("_Result")


class SlabPairs:
    """Pair queries over points sorted by their x cell (of the given side)."""

    def __init__(self, points: FloatArray, x_cells: NDArray[np.int64], side: float) -> None:
        """points: N x 3; x_cells: each point's x cell, non-decreasing; side: the cells'."""
        if len(x_cells) > 1 and np.any(x_cells[1:] < x_cells[:-1]):
            raise ValueError("SlabPairs: the points must come in the order of their x cells")
        self.points = points
        self.x_cells = x_cells
        self.side = side

    def within(self, distance: float) -> NDArray[np.intp]:
        """Every pair (i, j), i < j, of points at most distance apart (cKDTree.query_pairs)."""
        from scipy.spatial import cKDTree

        margin = self._margin(distance)

        def pairs(start: int, stop: int) -> NDArray[np.intp]:
            end = self._index(self.x_cells[stop - 1] + 1 + margin)
            tree = cKDTree(self.points[start:end], balanced_tree=False, compact_nodes=False)
            found = tree.query_pairs(distance, output_type="ndarray")
            found.sort(axis=1)
            return np.asarray(found[found[:, 0] < stop - start] + start)  # this slab's own

        parts = self._map(pairs, distance)
        return np.vstack(parts) if parts else np.zeros((0, 2), dtype=np.intp)

    def near(
        self, queries: NDArray[np.intp], distance: float
    ) -> tuple[NDArray[np.intp], NDArray[np.intp], FloatArray]:
        """Every pair of a query point (an index into `queries`) and a point (an index into
        the points) at most distance apart, with the distance: cKDTree(points[queries])
        .sparse_distance_matrix(cKDTree(points), distance)'s i, j and v."""
        from scipy.spatial import cKDTree

        margin = self._margin(distance)
        order = np.argsort(queries, kind="stable")
        ordered = queries[order]

        def pairs(start: int, stop: int) -> tuple[NDArray[np.intp], NDArray[np.intp], FloatArray]:
            first, last = np.searchsorted(ordered, [start, stop])
            if first == last:
                return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp), np.zeros(0)
            low = self._index(self.x_cells[start] - margin)
            high = self._index(self.x_cells[stop - 1] + 1 + margin)
            asked = cKDTree(self.points[ordered[first:last]])
            held = cKDTree(self.points[low:high], balanced_tree=False, compact_nodes=False)
            found = asked.sparse_distance_matrix(held, distance, output_type="ndarray")
            return (
                np.asarray(found["i"] + first, dtype=np.intp),
                np.asarray(found["j"] + low, dtype=np.intp),
                np.asarray(found["v"], dtype=float),
            )

        parts = self._map(pairs, distance)
        if not parts:  # no points
            return pairs(0, 0)
        i, j, v = zip(*parts, strict=True)
        # i back to the caller's order of queries
        return order[np.concatenate(i)], np.concatenate(j), np.concatenate(v)

    def _margin(self, distance: float) -> int:
        """x cells beyond a slab that can hold a partner within distance (one more for
        rounding at the cells' edges)."""
        return math.floor(distance / self.side) + 2

    def _index(self, x_cell: int) -> int:
        """The first point whose x cell is at least x_cell."""
        return int(np.searchsorted(self.x_cells, x_cell))

    def _slabs(self, distance: float) -> Iterator[tuple[int, int]]:
        """(start, stop) point ranges of whole x cells, each ~SLAB_POINTS points and at
        least two margins wide (narrower slabs would repeat most of their neighbours')."""
        n = len(self.points)
        narrowest = 2 * self._margin(distance)
        start = 0
        while start < n:
            stop = min(start + SLAB_POINTS, n)
            if stop < n:
                stop = self._index(max(self.x_cells[stop], self.x_cells[start] + narrowest))
            if n - stop < SLAB_POINTS // 2:
                stop = n  # no sliver at the end
            yield start, stop
            start = stop

    def _map(self, job: Callable[[int, int], _Result], distance: float) -> list[_Result]:
        """job(start, stop) of every slab, in one thread per core when there are several."""
        slabs = list(self._slabs(distance))
        workers = min(len(slabs), _cores())
        if workers <= 1:
            return [job(start, stop) for start, stop in slabs]
        with ThreadPoolExecutor(workers) as pool:
            return list(pool.map(lambda slab: job(*slab), slabs))


def _cores() -> int:
    """The cores this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1
