"""Configurations spread over a robot's joint space with their tool poses: where an IK
restart starts, near the target in the task space instead of anywhere (and where a solve
from a seed far from a pose target starts first: `ik.FAR_SEED`).

A restart from a random configuration converges less often the farther it starts (Baxter:
47 % of solves from a random seed need one, 1.2-1.6 restarts each). The table's entry
nearest the target (position, and rotation-matrix entries weighted ROTATION_WEIGHT metres
each) starts next to it: 77 % of Baxter attempts from it converge, in 5-6 iterations. On
nine sets of 300 Baxter targets (seeds 0-7 and 11) no solve failed, and the 95th
percentile was 0.80-0.97 ms (with a weight of 0.1: 0.9-1.05 ms, and one target of seed 7
unsolved). The search is a brute-force distance over the table, not a k-d tree (scipy.spatial's
import alone costs 0.3 s): one matrix-vector product, |f|^2 - 2 f.w + |w|^2, and argmin per
entry returned (40 us for the 4 nearest of 5000 entries on this project's machine of
2026-12-23, where the differences f - w and an argpartition took 160-200; 9 us on the
faster one of 2026-12-24, with the features in single precision).
"""

from __future__ import annotations

import weakref

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel

ENTRIES = 5000
"""Configurations in a table, drawn uniformly inside the limits with a fixed seed."""
ROTATION_WEIGHT = 0.5
"""Metres of position that one unit of a rotation-matrix entry's difference counts as."""
TABLE_SEED = 0x5EED7AB1E
"""The generator seed of the table's configurations. Not a small integer: a table drawn
with default_rng(0) held, row for row, the configurations a caller (the IK benchmark, a
test) draws with default_rng(0), and its restarts then met such targets in one iteration."""
_ARGMIN_COUNT = 16
"""Up to this many entries, `nearest` takes repeated argmins instead of an argpartition."""


class SeedTable:
    """ENTRIES configurations of one model and their tool poses (base frame)."""

    def __init__(self, model: RobotModel, entries: int = ENTRIES, seed: int = TABLE_SEED) -> None:
        lim = model.limits
        rng = np.random.default_rng(seed)
        self.configurations = rng.uniform(lim.lower, lim.upper, (entries, model.dof))
        """entries x dof, drawn uniformly inside the limits."""
        poses = model.fk_many(self.configurations)
        features = np.hstack(
            [poses[:, :3, 3], ROTATION_WEIGHT * poses[:, :3, :3].reshape(entries, 9)]
        )
        # squared distance to w, less |w|^2 (the same for every entry): |f|^2 - 2 f.w; the
        # features stored feature by feature (12 x entries), so that w @ it reads them in
        # order (half the time of the entries x 12 matrix times w), the position's rows
        # first; in single precision, which halves the memory the product reads (a lookup
        # 9 us against 13): distances of order 1 to ~1e-7, and an entry's rank only decides
        # where an attempt starts (on 1200 targets of each thesis robot, the same 4 entries
        # in the same order as exact double-precision distances)
        self._minus_twice = np.ascontiguousarray(-2.0 * features.T, dtype=np.float32)
        self._squared = np.einsum("ij,ij->i", features, features).astype(np.float32)
        position = features[:, :3]
        self._position_squared = np.einsum("ij,ij->i", position, position).astype(np.float32)

    def nearest(self, target: pin.SE3 | FloatArray, count: int) -> FloatArray:
        """The `count` configurations whose tool is nearest target (base frame): a pose, or
        a position (3 values) for position-only IK; nearest first."""
        if isinstance(target, pin.SE3):
            wanted = np.concatenate([target.translation, ROTATION_WEIGHT * target.rotation.ravel()])
            distance = wanted.astype(np.float32) @ self._minus_twice
            distance += self._squared
        else:
            distance = np.asarray(target, dtype=np.float32) @ self._minus_twice[:3]
            distance += self._position_squared
        count = min(count, len(distance))
        if count > _ARGMIN_COUNT:
            closest = np.argpartition(distance, count - 1)[:count]
            return np.asarray(self.configurations[closest[np.argsort(distance[closest])]])
        chosen = []
        for _ in range(count):  # a few argmins cost less than one argpartition over the table
            k = int(distance.argmin())  # the method: np.argmin's dispatch costs 2 us more
            chosen.append(k)
            distance[k] = np.inf
        return np.asarray(self.configurations[chosen])


_TABLES: weakref.WeakKeyDictionary[RobotModel, SeedTable] = weakref.WeakKeyDictionary()


def seed_table(model: RobotModel) -> SeedTable:
    """The model's table, built on first use (~10 ms for 5000 entries) and kept while the
    model lives: models are immutable, and every solver of one shares it."""
    table = _TABLES.get(model)
    if table is None:
        table = _TABLES[model] = SeedTable(model)
    return table


__all__ = ["ENTRIES", "ROTATION_WEIGHT", "TABLE_SEED", "SeedTable", "seed_table"]
