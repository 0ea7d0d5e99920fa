"""Planning around obstacles: RRT-Connect (OMPL) in joint space, simplified, and checked.

OMPL checks its edges at a resolution, not with a guarantee; the path it returns is checked
again by `CollisionChecker.path_collision`, whose sampling bounds every robot point's motion,
and a path that fails that check is planned again.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.planning.collision import CollisionChecker

PLANNING_TIME = 2.0
"""Seconds one planning attempt may take."""
ATTEMPTS = 3
"""Attempts before the planner gives up (each checked with the guarantee)."""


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
    from ompl import base as ob
    from ompl import geometric as og

    if checker.contact(start) is not None or checker.contact(goal) is not None:
        return None  # no path leaves or reaches a configuration in collision
    _quiet_ompl()
    model = checker.model
    lower, upper = model.limits.lower, model.limits.upper
    space = ob.RealVectorStateSpace(model.dof)
    bounds = ob.RealVectorBounds(model.dof)
    for j in range(model.dof):
        bounds.setLow(j, float(lower[j]))
        bounds.setHigh(j, float(upper[j]))
    space.setBounds(bounds)
    q = np.zeros(model.dof)
    # OMPL checks an edge every `resolution` x the space's extent: make that about four
    # times the guaranteed spacing of robot motion, so that the final check rarely rejects
    resolution = min(
        0.01,
        4 * checker.spacing() / (float(np.max(checker.geometry.reach)) * space.getMaximumExtent()),
    )

    def free(state: object) -> bool:
        for j in range(model.dof):
            q[j] = state[j]  # type: ignore[index]
        return checker.contact(q) is None

    for _ in range(attempts):
        setup = og.SimpleSetup(space)
        setup.setStateValidityChecker(free)
        info = setup.getSpaceInformation()
        info.setStateValidityCheckingResolution(resolution)
        start_state, goal_state = space.allocState(), space.allocState()
        for j in range(model.dof):
            start_state[j] = float(np.asarray(start)[j])
            goal_state[j] = float(np.asarray(goal)[j])
        setup.setStartAndGoalStates(start_state, goal_state)
        setup.setPlanner(og.RRTConnect(info))
        if not setup.solve(seconds):
            continue
        setup.simplifySolution()
        path = setup.getSolutionPath()
        waypoints = np.array(
            [[path.getState(i)[j] for j in range(model.dof)] for i in range(path.getStateCount())]
        )
        if checker.path_collision(waypoints) is None:
            return waypoints
    return None


__all__ = ["ATTEMPTS", "PLANNING_TIME", "plan_joint_path"]
