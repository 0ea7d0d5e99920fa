"""`robobasis bench dmp` and `robobasis bench transfer`.

dmp: a 3-D, 1000-sample, 2 s demonstration, 50 kernels: fit + 1000-step rollout time,
reproduction RMS, 27 new goals (3 x 3 x 3, +-20 % of the reach length) end errors and peak
acceleration against the demonstration's, g == x0 in one dimension, tau = 2. With peers,
movement-primitives' DMP in the same two formulations on the same demonstration.
transfer: a 1000-waypoint Cartesian path (a skill rollout) to baxter: IK time and limit
violations.
"""

from __future__ import annotations

import gc
import itertools
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.learning.dmp import DMPParameters, PositionDMP
from robobasis.core.learning.transfer import follow_path, retime

from .ik import machine


def demonstration() -> tuple[np.ndarray, np.ndarray]:
    """Minimum-jerk reach of 0.3 m with a 10 cm bump across and a wave in z, 2 s, 1000 samples."""
    t = np.linspace(0.0, 2.0, 1000)
    s = t / 2.0
    mj = 10 * s**3 - 15 * s**4 + 6 * s**5
    x = np.column_stack(
        [0.3 * mj, 0.1 * np.sin(np.pi * mj), 0.2 * mj + 0.05 * np.sin(2 * np.pi * mj)]
    )
    return t, x


def _median_of(repeats: int, fn: Any) -> float:
    """Median seconds of repeats calls (robust to the odd slow run on a noisy machine)."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


Rollout = Callable[[np.ndarray, float], tuple[np.ndarray, np.ndarray]]
"""(goal, tau) -> (positions, accelerations) of a learned DMP from the demonstration's start."""


def run_dmp(formulation: str = "hoffmann", repeats: int = 30) -> dict[str, Any]:
    t, x = demonstration()
    dt = float(t[1] - t[0])
    params = DMPParameters(formulation=formulation)
    gc.disable()
    try:
        fit_s = _median_of(repeats, lambda: PositionDMP.fit(t, x, params))
        dmp = PositionDMP.fit(t, x, params)
        rollout_s = _median_of(repeats, lambda: dmp.rollout(dt=dt))
    finally:
        gc.enable()

    def rollout(goal: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray]:
        r = dmp.rollout(goal=goal, tau=tau, dt=dt)
        return r.positions, r.accelerations

    return {"formulation": formulation, **_figures(t, x, fit_s, rollout_s, rollout)}


def run_dmp_peer(formulation: str = "hoffmann", repeats: int = 10) -> dict[str, Any]:
    """The same demonstration, kernels and figures with the peer library's DMP of the same
    formulation (benchmarks/peers.py). Its rollouts give positions only: peak accelerations
    are their second finite differences."""
    from .peers import dmp_peer

    peer = dmp_peer(formulation)
    t, x = demonstration()
    dt = float(t[1] - t[0])
    gc.disable()
    try:
        fit_s = _median_of(repeats, lambda: peer.fit(t, x))
        dmp = peer.fit(t, x)
        rollout_s = _median_of(repeats, lambda: peer.rollout(dmp, x[0], x[-1], 1.0))
    finally:
        gc.enable()

    def rollout(goal: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray]:
        positions = peer.rollout(dmp, x[0], goal, tau)[1]
        return positions, np.gradient(np.gradient(positions, dt, axis=0), dt, axis=0)

    figures = _figures(t, x, fit_s, rollout_s, rollout)
    return {"peer": peer.name, "formulation": formulation, **figures}


def _figures(
    t: np.ndarray, x: np.ndarray, fit_s: float, rollout_s: float, rollout: Rollout
) -> dict[str, Any]:
    """The times, and the accuracy figures of a DMP learned from the demonstration (t, x)."""
    dt = float(t[1] - t[0])
    n = len(t)
    reproduction, _ = rollout(x[-1], 1.0)
    rms = float(np.sqrt(np.mean(np.sum((reproduction[:n] - x) ** 2, axis=1))))
    demo_acc = float(np.abs(np.gradient(np.gradient(x, t, axis=0), t, axis=0)).max())
    reach = float(np.linalg.norm(x[-1] - x[0]))
    errors, ratios = [], []
    for offset in itertools.product((-0.2, 0.0, 0.2), repeat=3):
        goal = x[-1] + np.array(offset) * reach
        positions, accelerations = rollout(goal, 1.0)
        errors.append(float(np.linalg.norm(positions[-1] - goal)))
        ratios.append(float(np.abs(accelerations).max() / demo_acc))
    flat, _ = rollout(np.array([x[-1, 0], x[0, 1], x[-1, 2]]), 1.0)  # y: g == x0
    stretched, _ = rollout(x[-1], 2.0)
    m = min(2 * n - 1, len(stretched))
    tt = np.arange(m) * dt
    reference = np.column_stack([np.interp(tt / 2, t, x[:, k]) for k in range(3)])
    return {
        "fit_ms": fit_s * 1e3,
        "rollout_1000_steps_ms": rollout_s * 1e3,
        "fit_plus_rollout_ms": (fit_s + rollout_s) * 1e3,
        "reproduction_rms_mm": rms * 1e3,
        "new_goals": len(errors),
        "new_goals_max_error_mm": max(errors) * 1e3,
        "new_goals_peak_acceleration_ratio": max(ratios),
        "flat_dimension_nan": bool(np.isnan(flat).any()),
        "flat_dimension_bump_mm": float(flat[:, 1].max() * 1e3),
        "tau2_rms_mm": float(
            np.sqrt(np.mean(np.sum((stretched[:m] - reference) ** 2, axis=1))) * 1e3
        ),
    }


def run_transfer(
    registry: RobotRegistry, robot_name: str = "baxter", repeats: int = 5
) -> dict[str, Any]:
    robot = registry.robot(robot_name)
    robot.executor.disconnect()
    state = robot.connect()
    t, x = demonstration()
    dmp = PositionDMP.fit(t, x)
    start = state.tool_in_world
    rollout = dmp.rollout(
        start.translation, start.translation + np.array([0.05, 0.15, -0.1]), dt=float(t[1] - t[0])
    )
    positions = rollout.positions[1:1001]
    turn = np.linspace(0.0, 0.5, len(positions))
    rotations = np.array([start.rotation @ pin.exp3(np.array([0.0, 0.0, a])) for a in turn])
    gc.disable()
    try:
        elapsed = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            result = follow_path(robot, positions, rotations, state.joints)
            elapsed.append(time.perf_counter() - t0)
    finally:
        gc.enable()
    joints = result.joints if result.joints is not None else np.zeros((0, robot.dof))
    violations = sum(bool(robot.model.limit_violations(q)) for q in joints)
    trajectory, factor = retime(rollout.times[: len(joints)], joints, robot.model.limits)
    return {
        "robot": robot_name,
        "waypoints": len(positions),
        "solved": len(joints),
        "median_ms": float(np.median(elapsed) * 1e3),
        "limit_violations": violations,
        "max_joint_step_rad": float(np.abs(np.diff(joints, axis=0)).max())
        if len(joints) > 1
        else 0.0,
        "slow_down_factor": factor,
        "duration_s": trajectory.duration,
    }


def report(kind: str, registry: RobotRegistry, *, peers: bool = False) -> dict[str, Any]:
    if kind == "dmp":
        formulations = ("hoffmann", "ijspeert")
        return {
            "benchmark": "dmp",
            "machine": machine(),
            "results": [
                *(run_dmp(f) for f in formulations),
                *(run_dmp_peer(f) for f in formulations if peers),
            ],
        }
    return {
        "benchmark": "transfer",
        "machine": machine(),
        "results": [
            run_transfer(registry),
            *(reach_with_skill(registry, name) for name in ("ur5", "baxter")),
        ],
    }


def reach_with_skill(registry: RobotRegistry, robot_name: str, repeats: int = 7) -> dict[str, Any]:
    """The reach behavior along a learned skill (the demonstration above) on the kinematic
    executor, from home each time: rollout, path IK, timing, collision checks, execution.
    The median is of the reaches after the first, which reuse the skill's forcing terms as
    any reach with a skill used before at that speed does (to any goal); first_reach_ms is
    the first, which also pays for every first use: the skill's file and kernels, and what
    the robot builds once (its collision model, the IK's seed table, modules imported)."""
    import tempfile

    from robobasis.core.learning.skills import Skill, SkillLibrary
    from robobasis.schemas.world import World

    robot = registry.robot(robot_name).reconfigured(executor="kinematic")
    reach = registry.behaviors.for_robot("reach", robot)
    t, x = demonstration()
    inputs = {
        "target_position": [0.35, 0.05, 0.2],
        "orientation": [1.0, 0.0, 0.0, 0.0],
        "skill": "wave",
    }
    with tempfile.TemporaryDirectory() as folder:
        SkillLibrary(folder).save(Skill.fit("wave", t, x, None, teacher="hp3jc"), replace=False)
        world = World(skill_library=folder)
        elapsed = []
        for _ in range(repeats + 1):  # the first warms the caches up
            robot.executor.disconnect()
            robot.connect()
            t0 = time.perf_counter()
            outcome = reach.run(robot, world, inputs)
            elapsed.append(time.perf_counter() - t0)
    return {
        "robot": robot_name,
        "reach_with_skill_median_ms": float(np.median(elapsed[1:]) * 1e3),
        "first_reach_ms": elapsed[0] * 1e3,
        "status": outcome.status,
        "position_error_m": outcome.position_error,
        "target_ms": 10.0,
    }
