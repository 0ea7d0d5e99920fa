"""Collision checks of configurations and of whole joint paths, with a guarantee between samples.

A `CollisionChecker` holds one robot's shapes and the obstacles around it (world objects, the
floor, other robots' shapes where they stand), all padded by a safety margin. A configuration
is free when no checked pair is closer than the padding. A path is checked at configurations
spaced so that between two checks no pair of shapes can close in by more than its distance at
the last check (the bound comes from the joint steps and each joint's reach,
`RobotGeometry.relative_rate`): between two free configurations the robot cannot reach an
obstacle, nor itself, whatever the sampling. How far a check lets the path step is found on a
ladder (`STEP_LEVELS`): a configuration where every pair is farther apart than its rate times
h lets every joint move h before the next check (conservative advancement, with collision
queries only); where none is, no robot point may move more than half the padding.
"""

from __future__ import annotations

import bisect
import functools
import json
import math
import weakref
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Literal, NamedTuple

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from robobasis.core.errors import InvalidValue
from robobasis.core.fileio.cache import cached_text
from robobasis.core.kinematics import model as model_module
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.planning import geometry as geometry_module
from robobasis.core.planning.geometry import RobotGeometry, bounding_radius

DEFAULT_PADDING = 0.005
"""Safety margin around every shape (m)."""
STEP_LEVELS = (0.04, 0.02, 0.012, 0.004)
"""Joint steps (rad, the largest joint's) a free configuration is tried for, largest first:
the margin of each pair is its relative rate times the step (never less than the padding).
(The 0.02 rung: the UR5's base and upper arm, 14 mm apart at 0.54 m/rad all along the
benchmark's skill, hold it where 0.04 fails; that path takes 108 checks, not 180 at 0.012.)"""
CLIMB_WAIT = 8
"""Most checks a path waits, after failed tries, before it tries a larger step again."""
ACM_SAMPLES = 1000
"""Random configurations that decide which self pairs always collide (MoveIt's sampling)."""


class Obstacle(NamedTuple):
    """A shape that does not move during a motion."""

    name: str
    """How messages name it: 'cube', 'floor', 'hp3jc.joint_u_link'."""
    shape: coal.CollisionGeometry
    pose: pin.SE3
    """Its placement in the world frame."""
    exact: coal.CollisionGeometry | None = None
    """The exact mesh when shape is its hull (another robot's link): a hull contact with it
    is confirmed on this."""


class Contact(NamedTuple):
    """Two shapes closer than the padding."""

    first: str
    """The robot's link."""
    second: str
    """Another of its links, or an obstacle."""

    def __str__(self) -> str:
        return f"{self.first} / {self.second}"


class PathCollision(NamedTuple):
    """Where a path first collides."""

    contact: Contact
    fraction: float
    """How far along the path, 0 (start) to 1 (end), by waypoint index."""
    joints: FloatArray
    """The colliding configuration."""
    segment: int
    """It lies between waypoints segment - 1 and segment (0: the first waypoint)."""
    within: float
    """How far between those two waypoints, 0 to 1."""


class Step(NamedTuple):
    """How far a path may move from a checked configuration before the next check."""

    limit: Literal["joint", "point", "collision"]
    """joint: every pair is farther apart than its relative rate times size, so no joint may
    move more than size (rad); point: the configuration is free, no robot point may move
    more than size (m, half the padding); collision: it is not free."""
    size: float
    level: int
    """The rung of the ladder (`STEP_LEVELS`) that held; its length for point."""
    contact: Contact | None
    """The pair in collision, for limit collision."""


def allowed_self_pairs(
    geometry: RobotGeometry,
    padding: float,
    home: ArrayLike | None = None,
    samples: int = ACM_SAMPLES,
    seed: int = 0,
) -> set[frozenset[str]]:
    """Link pairs never checked against each other (MoveIt's setup assistant's rules):
    joined by a joint, moved by the same joint (their distance never changes), in contact at
    the home configuration (the robot's design puts them there; exact meshes), or in contact
    in every sampled configuration (as hulls: a pair whose hulls always touch is one the
    links' shapes hold together)."""
    allowed: set[frozenset[str]] = set(geometry.adjacent)
    # every pair of shapes on links moved by different joints, joined by no joint
    candidates = CollisionChecker(
        geometry,
        pin.SE3.Identity(),
        padding=padding,
        allowed=set(allowed),
        mounted=set(),
    )
    if home is not None:  # confirmed on the exact meshes: hulls would disable too many
        allowed |= {frozenset(contact) for contact in candidates.contacts(home)}
    hits = np.zeros(candidates.pairs, dtype=int)
    for q in geometry.model.random_configurations(np.random.default_rng(seed), samples):
        hits[candidates._hull_hits(q)] += 1
    names = candidates.checked_pairs()
    allowed |= {frozenset(names[k]) for k in np.flatnonzero(hits == samples)}
    return allowed


def mounted_links(
    geometry: RobotGeometry,
    obstacle: Obstacle,
    world_T_base: pin.SE3,
    padding: float,
    samples: int = 200,
    seed: int = 0,
) -> set[str]:
    """The links that touch an obstacle in every sampled configuration: the robot is mounted
    on it (the first link of an arm turning on the floor), so that pair is not checked."""
    checker = CollisionChecker(
        geometry,
        world_T_base,
        [obstacle],
        padding=padding,
        allowed=set(),
        mounted=set(),
        self_collision=False,
    )
    rng = np.random.default_rng(seed)
    always: set[str] | None = None
    for _ in range(samples):
        touching = {a for a, _ in checker.contacts(geometry.model.random_configuration(rng))}
        always = touching if always is None else always & touching
        if not always:
            return set()
    return always or set()


def spacing(padding: float) -> float:
    """The largest displacement of any robot point between two checked configurations: half
    the padding (two links of the robot may both move toward each other)."""
    return padding / 2


def densified(path: ArrayLike, geometry: RobotGeometry, step: float) -> FloatArray:
    """The joint path with waypoints added so that no point of the robot moves more than
    step (m) between two of them."""
    q = np.asarray(path, dtype=float)
    out = [q[0]]
    for k in range(1, len(q)):
        steps = max(1, math.ceil(geometry.max_displacement(q[k] - q[k - 1]) / step))
        out += [q[k - 1] + (q[k] - q[k - 1]) * s / steps for s in range(1, steps + 1)]
    return np.array(out)


def _all_pairs(n: int) -> Iterable[tuple[int, int]]:
    return ((i, j) for i in range(n) for j in range(i + 1, n))


_ALLOWED: weakref.WeakKeyDictionary[RobotGeometry, dict[tuple[object, ...], set[frozenset[str]]]]
_ALLOWED = weakref.WeakKeyDictionary()
_MOUNTED: weakref.WeakKeyDictionary[RobotGeometry, dict[tuple[object, ...], set[str]]]
_MOUNTED = weakref.WeakKeyDictionary()


def cached_self_pairs(
    geometry: RobotGeometry, padding: float, home: ArrayLike
) -> set[frozenset[str]]:
    """allowed_self_pairs, computed once per robot model, padding and home, and kept on disk
    for the next process, as MoveIt's setup assistant writes them into the SRDF once (the
    sampling takes 30-110 ms a robot). The entry is keyed by everything the pairs depend
    on: the shapes and the kinematic model as built (`RobotGeometry.digest`), the padding,
    the home configuration, the code that samples and collides, the libraries' versions."""
    home = np.asarray(home, dtype=float)
    key = (padding, home.tobytes())
    per_model = _ALLOWED.setdefault(geometry, {})
    if key not in per_model:
        text = cached_text(
            "self-collision-pairs",
            _self_pairs_inputs(geometry, padding, home),
            lambda: json.dumps(
                sorted(sorted(p) for p in allowed_self_pairs(geometry, padding, home))
            ),
        )
        per_model[key] = {frozenset(pair) for pair in json.loads(text)}
    return per_model[key]


def _self_pairs_inputs(geometry: RobotGeometry, padding: float, home: FloatArray) -> list[str]:
    """Everything allowed_self_pairs' answer depends on, as text."""
    # the code: this module's, the shapes' and the model's (which draws the samples)
    files = (__file__, geometry_module.__file__, model_module.__file__)
    sources = [Path(f).read_text(encoding="utf-8") for f in files if f is not None]
    versions = [
        f"numpy {np.__version__}",
        f"pinocchio {pin.__version__}",
        f"coal {coal.__version__}",
    ]
    return [geometry.digest, repr(padding), home.tobytes().hex(), *sources, *versions]


def cached_mounted_links(
    geometry: RobotGeometry, obstacle: Obstacle, world_T_base: pin.SE3, padding: float
) -> set[str]:
    """mounted_links, computed once per robot model, padding and floor seen from the base."""
    relative = world_T_base.actInv(obstacle.pose).homogeneous
    key = (padding, obstacle.name, np.round(relative, 9).tobytes())
    per_model = _MOUNTED.setdefault(geometry, {})
    if key not in per_model:
        per_model[key] = mounted_links(geometry, obstacle, world_T_base, padding)
    return per_model[key]


class CollisionChecker:
    """One robot's shapes against itself and its obstacles, padded."""

    def __init__(
        self,
        geometry: RobotGeometry,
        world_T_base: pin.SE3,
        obstacles: Sequence[Obstacle] = (),
        *,
        padding: float = DEFAULT_PADDING,
        allowed: set[frozenset[str]] | None = None,
        mounted: set[str] | None = None,
        self_collision: bool = True,
    ) -> None:
        """allowed: link pairs not checked (default: allowed_self_pairs); mounted: links not
        checked against the obstacle named 'floor' (default: mounted_links)."""
        if not (math.isfinite(padding) and padding > 0):
            raise InvalidValue(f"collision padding must be a finite number > 0 m, got {padding}")
        self.geometry = geometry
        self.model = geometry.model
        self.padding = padding
        self.allowed = allowed if allowed is not None else allowed_self_pairs(geometry, padding)
        floor = [o for o in obstacles if o.name == "floor"]
        if mounted is None:
            mounted = (
                cached_mounted_links(geometry, floor[0], world_T_base, padding) if floor else set()
            )
        self.mounted = mounted
        self.obstacles = list(obstacles)
        geom = geometry.geometry.copy()
        geom.removeAllCollisionPairs()
        root_T_world = self.model.root_T_base * world_T_base.inverse()
        first_obstacle = geom.ngeoms
        for obstacle in obstacles:
            obj = pin.GeometryObject(
                obstacle.name, 0, 0, root_T_world * obstacle.pose, obstacle.shape
            )
            geom.addGeometryObject(obj)
        shapes = geometry.shapes
        self._names: list[tuple[str, str]] = []
        for i, j in _all_pairs(first_obstacle) if self_collision else ():
            a, b = shapes[i], shapes[j]
            if a.joint == b.joint or (a.joint == 0 and b.joint == 0):
                continue
            if frozenset((a.link, b.link)) in self.allowed:
                continue
            self._add(geom, i, j, a.link, b.link)
        for i in geometry.moving:
            for k, obstacle in enumerate(obstacles):
                if obstacle.name == "floor" and shapes[i].link in self.mounted:
                    continue
                self._add(geom, i, first_obstacle + k, shapes[i].link, obstacle.name)
        self._geom = geom
        self._exact = dict(geometry.meshes)
        """Per geometry index: the exact mesh behind a hull, which confirms its contacts."""
        for k, obstacle in enumerate(obstacles):
            if obstacle.exact is not None:
                self._exact[first_obstacle + k] = obstacle.exact
        self._pin_data = self.model.pin_model.createData()
        self._data, self._broadphase = self._margins(np.full((geom.ngeoms,) * 2, padding))
        self._first_hit = pin.CollisionCallBackDefault(geom, self._data, True)
        self._candidates = pin.CollisionCallBackCollect(geom, self._data)

    @functools.cached_property
    def _levels(
        self,
    ) -> list[tuple[float, pin.GeometryData, pin.BroadPhaseManager_NaiveCollisionManager]]:
        """Per rung of STEP_LEVELS: its step and the data that checks it (built at the first
        path check: the checkers that only sample configurations never need them)."""
        geom = self._geom
        rates = np.zeros((geom.ngeoms, geom.ngeoms))
        objects = geom.geometryObjects
        robot_shapes = len(self.geometry.radii)
        obstacle_radii = [  # from the model's root, where the obstacles are placed
            bounding_radius(obj.geometry, obj.placement) for obj in objects[robot_shapes:]
        ]
        radii = self.geometry.radii + obstacle_radii
        for pair in geom.collisionPairs:
            i, j = pair.first, pair.second
            rates[i, j] = rates[j, i] = self.geometry.relative_rate(
                objects[i].parentJoint, objects[j].parentJoint, radii[i], radii[j]
            )
        return [(h, *self._margins(np.maximum(rates * h, self.padding))) for h in STEP_LEVELS]

    def _margins(
        self, margins: FloatArray
    ) -> tuple[pin.GeometryData, pin.BroadPhaseManager_NaiveCollisionManager]:
        """Geometry data whose pairs collide closer than their margins, and its broadphase:
        each shape's box, inflated by its margins, against every other box, in index order
        (deterministic). Among a few dozen shapes this beats coal's trees: on the UR5 among
        10 boxes and the HP3JC 16 us against 28 us for a dynamic AABB tree, on Baxter 36
        against 120 us, and all of them cull the pairs whose boxes are apart."""
        data = self._geom.createData()
        data.setSecurityMargins(self._geom, margins)
        manager = pin.BroadPhaseManager_NaiveCollisionManager(
            self.model.pin_model, self._geom, data
        )
        return data, manager

    def _add(self, geom: pin.GeometryModel, i: int, j: int, a: str, b: str) -> None:
        geom.addCollisionPair(pin.CollisionPair(i, j))
        self._names.append((a, b))

    def checked_pairs(self) -> list[tuple[str, str]]:
        """The (link, link or obstacle) pairs checked, by name."""
        return list(self._names)

    def _hull_hits(self, q: ArrayLike) -> list[int]:
        """Indices of the pairs whose hulls are closer than the padding at q (every pair),
        ascending. Only the pairs whose padded boxes overlap are queried: reading every pair's
        result back from Pinocchio cost ~1.2 us a pair (Baxter's 500: 590 us a
        configuration, against 86 us this way)."""
        candidates = self._candidates
        pin.computeCollisions(
            self.model.pin_model, self._pin_data, self._broadphase, candidates, np.asarray(q)
        )
        geom, data = self._geom, self._data
        return sorted(k for k in candidates.pair_indexes if pin.computeCollision(geom, data, k))

    def hull_contacts(self, q: ArrayLike) -> list[Contact]:
        """Every pair whose hulls (the fast first stage) are closer than the padding at q."""
        return [Contact(*self._names[k]) for k in self._hull_hits(q)]

    @property
    def pairs(self) -> int:
        """Shape pairs checked per configuration."""
        return len(self._names)

    def contact(self, q: ArrayLike) -> Contact | None:
        """The first pair closer than the padding at q, or None when q is free. When the
        first hull contact is not confirmed on the exact meshes, the other pairs whose boxes
        overlap are checked one by one (never every pair)."""
        hit = self._first_hit
        if not pin.computeCollisions(
            self.model.pin_model, self._pin_data, self._broadphase, hit, q
        ):
            return None
        first = int(hit.collisionPairIndex)
        if self._confirmed(first):
            return Contact(*self._names[first])
        pin.computeCollisions(self._broadphase, self._candidates)  # the boxes only
        for k in self._candidates.pair_indexes:
            if (
                k != first
                and pin.computeCollision(self._geom, self._data, k)
                and self._confirmed(k)
            ):
                return Contact(*self._names[k])
        return None

    def _confirmed(self, k: int) -> bool:
        """Whether pair k, in contact as hulls, is in contact as exact meshes too."""
        pair = self._geom.collisionPairs[k]
        first, second = pair.first, pair.second
        meshes = self._exact
        if first not in meshes and second not in meshes:
            return True
        objects = self._geom.geometryObjects
        shape_a = meshes.get(first, objects[first].geometry)
        shape_b = meshes.get(second, objects[second].geometry)
        request = coal.CollisionRequest()
        request.security_margin = self.padding
        result = coal.CollisionResult()
        placement_a, placement_b = self._data.oMg[first], self._data.oMg[second]
        return bool(
            coal.collide(
                shape_a,
                coal.Transform3s(placement_a.rotation, placement_a.translation),
                shape_b,
                coal.Transform3s(placement_b.rotation, placement_b.translation),
                request,
                result,
            )
        )

    def step(self, q: ArrayLike, first: int = 0) -> Step:
        """How far a path may move from q before the next check. Rungs of the ladder from
        `first` on are tried (a path starts one above the rung that held last, or at it while
        it waits after a failed climb)."""
        for level in range(first, len(self._levels)):
            h, _, manager = self._levels[level]
            if not pin.computeCollisions(self.model.pin_model, self._pin_data, manager, q, True):
                return Step("joint", h, level, None)
        contact = self.contact(q)
        if contact is None:
            return Step("point", self.spacing(), len(self._levels), None)
        return Step("collision", 0.0, 0, contact)

    def contacts(self, q: ArrayLike) -> list[Contact]:
        """Every pair closer than the padding at q (hull contacts confirmed on the meshes)."""
        return [Contact(*self._names[k]) for k in self._hull_hits(q) if self._confirmed(k)]

    def densified(self, path: ArrayLike) -> FloatArray:
        """The path with waypoints added so that no robot point moves more than spacing()
        between two of them (the checks path_collision makes where clearance is least)."""
        return densified(path, self.geometry, self.spacing())

    def spacing(self) -> float:
        """The largest displacement of any robot point between two checked configurations."""
        return spacing(self.padding)

    def path_collision(self, path: ArrayLike) -> PathCollision | None:
        """The first colliding configuration along a joint path (straight joint steps between
        its waypoints), checked densely enough that nothing between the checks is missed:
        each check says how far the path may go before the next one (`step`), waypoints or
        not."""
        q = np.asarray(path, dtype=float)
        if q.ndim != 2 or q.shape[1] != self.model.dof:
            raise InvalidValue(f"a joint path is N x {self.model.dof} values, got {q.shape}")
        last = max(len(q) - 1, 1)
        steps = np.diff(q, axis=0)
        dq = np.abs(steps)
        # the path's length so far, per segment end: in the largest joint's radians, and in
        # metres of the farthest-moving robot point (Python lists: the loop below reads them
        # a few hundred times per path, where numpy's per-call cost would be most of its time)
        move_arrays = {"joint": dq.max(axis=1, initial=0.0), "point": dq @ self.geometry.reach}
        moves = {kind: m.tolist() for kind, m in move_arrays.items()}
        travelled = {kind: [0.0, *np.cumsum(m).tolist()] for kind, m in move_arrays.items()}
        u = 0.0  # where on the path: segment index + how far within it
        level = 0  # the rung that held last
        # A check first tries the rung above the last that held, to climb back into larger
        # steps where the clearance grows. Where the clearance stays, that try fails every
        # time: after a failed try the next ones wait 1, 2, 4 ... up to CLIMB_WAIT checks.
        wait, backoff = 0, 1
        while True:
            k = min(int(u), len(q) - 2) if len(q) > 1 else 0
            within = u - k
            sample = q[k] + steps[k] * within if len(q) > 1 else q[0]
            climbing = wait == 0 and level > 0
            first = level - 1 if climbing else min(level, len(STEP_LEVELS) - 1)
            step = self.step(sample, first)
            if step.contact is not None:
                segment, inside = (0, 1.0) if u == 0.0 else (k + 1, within)
                return PathCollision(step.contact, u / last, np.array(sample), segment, inside)
            if climbing:
                if step.level > first:  # the rung above did not hold
                    wait, backoff = backoff, min(2 * backoff, CLIMB_WAIT)
                else:
                    backoff = 1
            elif wait:
                wait -= 1
            level = step.level
            if u >= len(q) - 1:
                return None
            u = _advance(travelled[step.limit], moves[step.limit], u, step.size)


def _advance(travelled: list[float], moves: list[float], u: float, step: float) -> float:
    """The path position step farther than u, along a length that grows by moves[k] over
    segment k (travelled: its running sum); the path's end where it is nearer."""
    k = min(int(u), len(moves) - 1)
    target = travelled[k] + (u - k) * moves[k] + step
    if target >= travelled[-1]:
        return float(len(moves))
    k = bisect.bisect_right(travelled, target) - 1  # travelled[k] <= target
    return k + (target - travelled[k]) / moves[k]


__all__ = [
    "ACM_SAMPLES",
    "DEFAULT_PADDING",
    "STEP_LEVELS",
    "CollisionChecker",
    "Contact",
    "Obstacle",
    "PathCollision",
    "Step",
    "allowed_self_pairs",
    "cached_mounted_links",
    "cached_self_pairs",
    "mounted_links",
]
