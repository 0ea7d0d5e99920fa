"""Single-linkage clusters of a point cloud at a distance, exact, without listing every pair.

A k-d tree's pairs within the distance grow with the square of the density: a dense
all-red cloud of a million points has ~1e9 of them (bad_alloc). Here the points are first
binned into voxels of side distance / sqrt(3), inside which every two points are within the
distance: each voxel is one group from the start. Voxels are then linked through one
representative each (the point nearest the voxel's centre):

- representatives within the distance link their voxels (a true pair of points);
- voxels whose representatives are further apart than the distance plus both voxels' radii
  (the furthest point from the representative) hold no pair within the distance;
- only the pairs in between, and in different groups so far, are decided point by point.

In a dense cloud neighbouring representatives are a voxel apart and link at once; in a
sparse cloud most voxels hold one point, whose radius is zero. Both leave few pairs to
decide. Where voxels are crowded (fewer than CROWDED per point), face neighbours are linked
first, by looking each one up among the sorted cell keys. That joins most voxels into one
group, so the representatives' pairs need listing only from the voxels outside it: a
uniform cloud of 1e6 points has 4e6 such pairs in all. The representatives' pairs are
listed slab by slab along x, on every core (`SlabPairs`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.perception._slab_pairs import SlabPairs

BLOCK = 50_000
"""Representatives whose candidate pairs are listed at once (bounds the memory)."""
CROWDED = 0.75
"""Voxels per point at most for the face neighbours to be linked first (a uniform 1 m^3
cloud of 1e6 points has 0.51, where they join everything; a sparse one ~1, where they
would join little)."""
FLOAT_KEYS = 2.0**32
"""Below this many cells, a cell's integer key plus a fraction sorts as one float64 with the
fraction resolved to 2^-20 (a 5 m cloud at 2 cm has ~1e8 cells)."""


def single_linkage_labels(points: FloatArray, distance: float) -> NDArray[np.intp]:
    """A cluster label per point: two points share one when a chain of points, each within
    `distance` of the next, joins them."""
    side = distance / math.sqrt(3.0)
    corner = _column_extreme(points, np.min)
    scaled = points - corner
    scaled /= side
    floors = np.floor(scaled)
    cells = floors.astype(np.int64)
    # in [0, 0.25]: a point's squared distance from its voxel's centre, in 3 side^2
    scaled -= floors
    scaled -= 0.5
    nearness = np.einsum("ij,ij->i", scaled, scaled) / 3.0
    del scaled, floors
    by_voxel, starts = _grouped(cells, nearness)
    del cells
    voxels = len(starts) - 1
    counts = np.diff(starts)
    voxel_of = np.empty(len(points), dtype=np.intp)
    voxel_of[by_voxel] = np.repeat(np.arange(voxels), counts)
    # each voxel's points together, nearest its centre first (np.take: a third of the time
    # of indexing the rows)
    grouped = np.take(points, by_voxel, axis=0)
    reps = np.take(grouped, starts[:-1], axis=0)
    radius = _radii(grouped, reps, starts, counts)

    # the representatives' cells, by the same arithmetic as every point's above (bitwise
    # equal): a gather of the points' cells cost 2-3x as much
    rep_cells = np.floor((reps - corner) / side).astype(np.int64)
    pairs = SlabPairs(reps, rep_cells[:, 0], side)
    groups = _UnionFind(voxels)
    if voxels <= CROWDED * len(points):
        # Crowded voxels: a face neighbour's representative is about a side away. Linking
        # those first joins most voxels into one group, and of the pairs of representatives
        # within the distance only those with an end outside that group are left to list.
        groups.union_pairs(_face_pairs(rep_cells, reps, distance))
        roots = groups.labels()
        if np.all(roots == roots[0]):
            return roots[voxel_of]
        outside = np.flatnonzero(roots != np.bincount(roots).argmax())
        i, j, _ = pairs.near(outside, distance)
        groups.union_pairs(np.column_stack([outside[i], j]))
    else:
        groups.union_pairs(pairs.within(distance))
    # the voxels of more than one point: a one-point voxel's pairs are its representative's
    # (decided above) or found from the other end. In blocks of that many: a sparse cloud's
    # few thousand take one (blocks of every voxel took 0.36 s of 1.9 on 1e6 points, most
    # of it relabelling between empty blocks).
    multi = np.flatnonzero(radius > 0)
    reach = distance + 2.0 * float(radius.max(initial=0.0))
    for low in range(0, multi.size, BLOCK):
        roots = groups.labels()
        if np.all(roots == roots[0]):
            break  # a single group already
        block = multi[low : low + BLOCK]
        asked, b, gap = pairs.near(block, reach)
        a = block[asked]
        between = (
            (roots[a] != roots[b]) & (gap > distance) & (gap <= distance + radius[a] + radius[b])
        )
        for i, j in zip(a[between].tolist(), b[between].tolist(), strict=True):
            if groups.find(i) != groups.find(j) and _touch(
                grouped[starts[i] : starts[i + 1]], grouped[starts[j] : starts[j + 1]], distance
            ):
                groups.union(i, j)
    return groups.labels()[voxel_of]


def _column_extreme(values: NDArray[Any], extreme: Callable[..., Any]) -> NDArray[Any]:
    """extreme (np.min or np.max) of each column: over the rows of an N x 3 array, numpy's
    axis-0 reduction takes five times as long as a reduction per column."""
    return np.array([extreme(values[:, k]) for k in range(values.shape[1])])


def _radii(
    grouped: FloatArray, reps: FloatArray, starts: NDArray[np.intp], counts: NDArray[np.intp]
) -> FloatArray:
    """Per voxel, the farthest of its points from its representative (0 for one point: in a
    sparse cloud most voxels, whose offsets are not computed)."""
    radius = np.zeros(len(reps))
    several = np.flatnonzero(counts > 1)
    if several.size == len(reps):
        rows, firsts = grouped, starts[:-1]
    else:
        rows = grouped[np.repeat(counts > 1, counts)]
        firsts = np.cumsum(counts[several]) - counts[several]
    spread = rows - np.repeat(reps[several], counts[several], axis=0)
    if several.size:
        radius[several] = np.maximum.reduceat(
            np.sqrt(np.einsum("ij,ij->i", spread, spread)), firsts
        )
    return radius


def _grouped(
    cells: NDArray[np.int64], nearness: FloatArray
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """The points in voxel order (cells in lexicographic order), each voxel's by nearness,
    and where each voxel starts in that order (with the end last)."""
    dims = _column_extreme(cells, np.max) + 1
    total = float(np.prod(dims.astype(float)))
    if total < 2.0**62:  # one integer key per cell
        key = (cells[:, 0] * dims[1] + cells[:, 1]) * dims[2] + cells[:, 2]
        if total < FLOAT_KEYS:
            # one float sort on key + nearness (< 1): the integer part keeps the cells apart
            # and in order, the fraction orders each cell's points (a lexsort costs 3x more)
            order = np.argsort(key + nearness)
            return order, _run_starts(key[order])
        _, index = np.unique(key, return_inverse=True)
    else:
        _, index = np.unique(cells, axis=0, return_inverse=True)
    # more cells than a float can key with its fraction: number them first, sort on that
    number = np.asarray(index).reshape(-1)
    order = np.argsort(number + nearness)
    return order, _run_starts(number[order])


def _run_starts(sorted_keys: NDArray[np.int64]) -> NDArray[np.intp]:
    """Where each run of equal keys starts, then the end."""
    starts = np.flatnonzero(np.r_[True, sorted_keys[1:] != sorted_keys[:-1]])
    return np.asarray(np.r_[starts, len(sorted_keys)], dtype=np.intp)


def _face_pairs(cells: NDArray[np.int64], reps: FloatArray, distance: float) -> NDArray[np.intp]:
    """Pairs (i, j) of voxels sharing a face (cells: each voxel's, in lexicographic order)
    whose representatives lie within the distance of each other."""
    dims = _column_extreme(cells, np.max) + 1
    if float(np.prod(dims.astype(float))) >= 2.0**62:  # no integer key per cell
        return np.zeros((0, 2), dtype=np.intp)
    key = (cells[:, 0] * dims[1] + cells[:, 1]) * dims[2] + cells[:, 2]  # sorted
    found = []
    for axis, stride in enumerate((dims[1] * dims[2], dims[2], 1)):
        i = np.flatnonzero(cells[:, axis] + 1 < dims[axis])
        neighbour = key[i] + stride  # the cell one step along the axis
        j = np.minimum(np.searchsorted(key, neighbour), len(key) - 1)
        held = key[j] == neighbour
        i, j = i[held], j[held]
        gap = reps[i] - reps[j]
        close = np.einsum("ij,ij->i", gap, gap) <= distance * distance
        found.append(np.column_stack([i[close], j[close]]))
    return np.vstack(found)


def _touch(a: FloatArray, b: FloatArray, distance: float) -> bool:
    """Whether some point of a lies within distance of some point of b."""
    if len(a) * len(b) > 100_000:
        from scipy.spatial import cKDTree

        gaps, _ = cKDTree(b).query(a, distance_upper_bound=distance)
        return bool(np.isfinite(gaps).any())
    gap = a[:, None, :] - b[None, :, :]
    return bool((np.einsum("ijk,ijk->ij", gap, gap) <= distance * distance).any())


class _UnionFind:
    """Disjoint sets over 0..n-1 with path halving."""

    def __init__(self, n: int) -> None:
        self.parent = np.arange(n)

    def union_pairs(self, pairs: NDArray[np.intp]) -> None:
        """Join every pair at once (through connected components of the pair graph)."""
        if len(pairs) == 0:
            return
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import connected_components

        n = len(self.parent)
        joined = np.flatnonzero(self.parent != np.arange(n))  # the unions made before
        pairs = np.vstack([pairs, np.column_stack([joined, self.parent[joined]])])
        graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
        _, labels = connected_components(graph, directed=False)
        # every member of a component points at the component's first member
        first = np.full(labels.max() + 1, n)
        np.minimum.at(first, labels, np.arange(n))
        self.parent = first[labels]

    def find(self, i: int) -> int:
        parent = self.parent
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = int(parent[i])
        return i

    def union(self, i: int, j: int) -> None:
        self.parent[self.find(i)] = self.find(j)

    def labels(self) -> NDArray[np.intp]:
        """Each element's root, compressed."""
        parent = self.parent
        while True:
            grand = parent[parent]
            if np.array_equal(grand, parent):
                return parent
            parent = grand
