"""Planning around obstacles: RRT-Connect (OMPL) in joint space, simplified, and checked.

OMPL checks its edges at a resolution (`RESOLUTION`), which is fast and no guarantee; every
edge of the path it returns is then certified by `CollisionChecker.path_collision` (every
pair's approach bounded between checks), and an edge that fails is replaced by a detour that
OMPL plans with that check as its motion validator (slower, but the edge is short).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.planning.collision import CollisionChecker

PLANNING_TIME = 2.0
"""Seconds one planning attempt may take."""
ATTEMPTS = 3
"""Attempts before the planner gives up."""
RESOLUTION = 0.03
"""m: OMPL checks an edge where the farthest-reaching joint has moved a robot point this far
(3 cm: 2-5x faster planning than 1 cm on `robobasis bench collision`'s scenes; at 5 cm every
fourth plan had an edge to repair, at 3 cm one in ten)."""
RANGE = 1.0
"""rad: the longest edge RRT-Connect grows in one step (its default, a fifth of the space's
diagonal, is 5.6 rad on the UR5, whose trees then reach across the whole space and whose
first path swings the wrists through turns: 7 rad long for a 0.6 rad goal, and 4x slower)."""
LOCAL_MARGIN = math.pi / 2
"""rad: the first attempt samples joints within this of the span from start to goal (inside
the limits); the later ones, the whole range. A detour rarely needs a joint beyond it, and
the smaller space is found 1.5-3x sooner."""


_SEEDED = False


def _quiet_ompl() -> None:
    """OMPL's warnings off the terminal (robobasis says why a plan fails); its random seed
    fixed once (it can be set only once)."""
    global _SEEDED
    from ompl import util

    util.setLogLevel(util.LogLevel.LOG_ERROR)
    if not _SEEDED:
        util.RNG.setSeed(1)
        _SEEDED = True


def plan_joint_path(
    checker: CollisionChecker,
    start: ArrayLike,
    goal: ArrayLike,
    *,
    seconds: float = PLANNING_TIME,
    attempts: int = ATTEMPTS,
) -> FloatArray | None:
    """A collision-free joint path from start to goal within the joint limits (N x dof, the
    waypoints of straight joint steps), or None when none was found in the attempts."""
    if checker.contact(start) is not None or checker.contact(goal) is not None:
        return None  # no path leaves or reaches a configuration in collision
    _quiet_ompl()
    for attempt in range(attempts):
        margin = LOCAL_MARGIN if attempt == 0 else None
        path = _rrt_connect(checker, start, goal, seconds, certified=False, margin=margin)
        if path is None:
            continue
        path = _repaired(checker, path, seconds)
        if path is not None:
            return path
    return None


def _repaired(checker: CollisionChecker, path: FloatArray, seconds: float) -> FloatArray | None:
    """The path with every edge that fails the certified check replaced by a detour planned
    with that check (a short problem: the edge's ends are close); None when one is not found."""
    out = [path[0]]
    for a, b in itertools.pairwise(path):
        if checker.path_collision(np.array([a, b])) is None:
            out.append(b)
            continue
        detour = _rrt_connect(checker, a, b, seconds / 2, certified=True, margin=LOCAL_MARGIN)
        if detour is None:
            return None
        out.extend(detour[1:])
    return np.array(out)


def _rrt_connect(
    checker: CollisionChecker,
    start: ArrayLike,
    goal: ArrayLike,
    seconds: float,
    certified: bool,
    margin: float | None = None,
) -> FloatArray | None:
    """RRT-Connect, simplified: edges checked at RESOLUTION, or certified by path_collision;
    joints sampled within margin of the start-goal span (None: their whole range)."""
    from ompl import base as ob
    from ompl import geometric as og

    model = checker.model
    dof = model.dof
    lower, upper = np.array(model.limits.lower, float), np.array(model.limits.upper, float)
    if margin is not None:
        ends = np.array([start, goal], dtype=float)
        lower = np.maximum(lower, ends.min(axis=0) - margin)
        upper = np.minimum(upper, ends.max(axis=0) + margin)
    space = ob.RealVectorStateSpace(dof)
    bounds = ob.RealVectorBounds(dof)
    for j in range(dof):
        bounds.setLow(j, float(lower[j]))
        bounds.setHigh(j, float(upper[j]))
    space.setBounds(bounds)

    def joints(state: object) -> FloatArray:
        return np.array([state[j] for j in range(dof)])  # type: ignore[index]

    def free(state: object) -> bool:
        return checker.contact(joints(state)) is None

    class CertifiedMotion(ob.MotionValidator):  # type: ignore[misc]
        def checkMotion(self, a: object, b: object) -> bool:
            return checker.path_collision(np.array([joints(a), joints(b)])) is None

    setup = og.SimpleSetup(space)
    setup.setStateValidityChecker(free)
    info = setup.getSpaceInformation()
    if certified:
        info.setMotionValidator(CertifiedMotion(info))
    else:
        radians = RESOLUTION / float(np.max(checker.geometry.reach))
        info.setStateValidityCheckingResolution(radians / space.getMaximumExtent())
    start_state, goal_state = space.allocState(), space.allocState()
    for j in range(dof):
        start_state[j] = float(np.asarray(start)[j])
        goal_state[j] = float(np.asarray(goal)[j])
    setup.setStartAndGoalStates(start_state, goal_state)
    planner = og.RRTConnect(info)
    planner.setRange(RANGE)
    setup.setPlanner(planner)
    if not setup.solve(seconds):
        return None
    setup.simplifySolution()
    path = setup.getSolutionPath()
    return np.array([joints(path.getState(i)) for i in range(path.getStateCount())])


__all__ = ["ATTEMPTS", "LOCAL_MARGIN", "PLANNING_TIME", "RANGE", "RESOLUTION", "plan_joint_path"]
