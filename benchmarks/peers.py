"""The peer libraries `robobasis bench ik|dmp|vision --peers` measures against, on the same
problems.

They come with the `bench` extra (`pip install "robobasis[bench]"`) and stay out of the
normal install. Every peer is handed the robot's own URDF (geometry stripped: kinematics
need none) or, for a closed form, checked against the robot's FK before it is used, so the
peers solve exactly the chain robobasis solves.

Accuracy is matched, not left at each library's default: robobasis solves to 1e-6 m and
rad, so robotics-toolbox gets a residual tolerance of 1e-12 (its residual is half the
squared error: errors of about 1.4e-6) and TRAC-IK an epsilon of 1e-6. At its default
(1e-6 on half the squared error, errors up to about 1.4e-3) robotics-toolbox is faster and
often misses the benchmark's 0.1 mm criterion.
"""

from __future__ import annotations

import importlib
import tempfile
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel

from .errors import PeerMismatch, PeerMissing

INSTALL_HINT = 'pip install "robobasis[bench]"'
RTB_TOLERANCE = 1e-12
TRAC_IK_EPSILON = 1e-6
TRAC_IK_TIMEOUT = 0.005  # seconds, TRAC-IK's default
# The closed-form peers by robot name: ur-analytic-ik's module for each UR arm.
UR_ANALYTIC = {"ur5": "ur5"}


class PeerIK(NamedTuple):
    """One peer solver bound to one robot."""

    name: str
    """The library and its solver, as the report prints it."""
    solve: Callable[[pin.SE3, FloatArray], FloatArray | None]
    """(target in the robot's base frame, seed joints) -> joints, or None on failure."""


def require(module: str, distribution: str) -> ModuleType:
    """The peer's module, or PeerMissing saying how to install it."""
    try:
        return importlib.import_module(module)
    except ImportError as error:
        raise PeerMissing(
            f"the benchmark peer {distribution} is not installed ({error}); "
            f"install the peers with: {INSTALL_HINT}"
        ) from None


def kinematic_urdf(model: RobotModel) -> str:
    """The robot's URDF without visuals, collisions and inertias: the chain alone."""
    root = ET.fromstring(model.urdf_xml)
    for link in root.findall("link"):
        for tag in ("visual", "collision", "inertial"):
            for element in link.findall(tag):
                link.remove(element)
    return ET.tostring(root, encoding="unicode")


def ik_peers(model: RobotModel) -> list[PeerIK]:
    """Every peer that solves this robot's IK: a closed form where one exists, and the
    numeric solvers of robotics-toolbox and TRAC-IK."""
    peers = [_ur_analytic(model)] if model.name in UR_ANALYTIC else []
    return [*peers, _robotics_toolbox(model), _trac_ik(model)]


def _robotics_toolbox(model: RobotModel) -> PeerIK:
    rtb = require("roboticstoolbox", "robotics-toolbox-python")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"{model.name}.urdf"
        path.write_text(kinematic_urdf(model), encoding="utf-8")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            robot = rtb.Robot.URDF(str(path))
    chain = robot.ets(start=model.base_frame, end=model.tool_frame)
    # rtb 1.5 keeps the whole robot's joint indices in a sub-chain (Baxter's right arm reads
    # q[1..7]), which its compiled solver then indexes out of the 7 values it is given.
    for index, joint in enumerate(et for et in chain if et.isjoint):
        joint.jindex = index
    chain = rtb.ETS(list(chain))
    _check_fk(model, lambda q: np.asarray(chain.eval(q)), "robotics-toolbox")

    def solve(target: pin.SE3, seed: FloatArray) -> FloatArray | None:
        solution = chain.ik_LM(target.homogeneous, q0=seed, tol=RTB_TOLERANCE)
        return np.asarray(solution.q) if solution.success else None

    return PeerIK("robotics-toolbox ik_LM", solve)


def _trac_ik(model: RobotModel) -> PeerIK:
    tracik = require("pytracik", "pytracik")
    solver = tracik.TRAC_IK(
        model.base_frame,
        model.tool_frame,
        kinematic_urdf(model),
        TRAC_IK_TIMEOUT,
        TRAC_IK_EPSILON,
        tracik.SolveType.Speed,
    )
    # It reads the URDF's limits as float32 (Baxter's s0: -1.70167994 becomes -1.7016799449920654,
    # 6e-9 rad wider): solutions on a limit then leave robobasis's limits. Its limits are set
    # from the model's doubles instead.
    tracik.set_joint_limits(solver, model.limits.lower.tolist(), model.limits.upper.tolist())

    def solve(target: pin.SE3, seed: FloatArray) -> FloatArray | None:
        x, y, z = target.translation
        qx, qy, qz, qw = pin.Quaternion(target.rotation).coeffs()
        # pytracik returns [status, q...]; a status <= 0 is a failure.
        out = np.asarray(tracik.ik(solver, seed, x, y, z, qx, qy, qz, qw))
        return out[1:] if out[0] > 0 else None

    return PeerIK("TRAC-IK (pytracik)", solve)


def _ur_analytic(model: RobotModel) -> PeerIK:
    module = require("ur_analytic_ik", "ur-analytic-ik")
    arm: Any = getattr(module, UR_ANALYTIC[model.name])
    zero = np.zeros(model.dof)
    # ur-analytic-ik works in the DH base frame; the URDF's base_link is turned from it.
    base_T_dh = model.fk(zero).homogeneous @ np.linalg.inv(arm.forward_kinematics(*zero))
    _check_fk(model, lambda q: base_T_dh @ arm.forward_kinematics(*q), "ur-analytic-ik")
    dh_T_base = np.linalg.inv(base_T_dh)
    lower, upper = model.limits.lower, model.limits.upper

    def solve(target: pin.SE3, seed: FloatArray) -> FloatArray | None:
        # Its `inverse_kinematics_closest` ignores the limits (the UR5's elbow has +-pi):
        # the nearest of all eight solutions within the limits, each joint turned by whole
        # turns toward the seed, is the problem robobasis solves.
        solutions = np.asarray(arm.inverse_kinematics(dh_T_base @ target.homogeneous))
        if not solutions.size:
            return None
        turned = solutions + 2 * np.pi * np.round((seed - solutions) / (2 * np.pi))
        turned = np.where((turned >= lower) & (turned <= upper), turned, solutions)
        inside = ((turned >= lower) & (turned <= upper)).all(axis=1)
        if not inside.any():
            return None
        distance = np.where(inside, np.abs(turned - seed).sum(axis=1), np.inf)
        return np.asarray(turned[int(np.argmin(distance))])

    return PeerIK("ur-analytic-ik in limits", solve)


def _check_fk(model: RobotModel, peer_fk: Callable[[FloatArray], Any], name: str) -> None:
    """The peer's FK must be the robot's: otherwise its times are for another problem."""
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = model.random_configuration(rng)
        gap = float(np.abs(np.asarray(peer_fk(q)) - model.fk(q).homogeneous).max())
        if gap > 1e-9:
            raise PeerMismatch(
                f"{name}'s FK of {model.name} differs from robobasis's by {gap:.3g} at "
                f"q = {np.round(q, 4).tolist()}: the peer solves another chain"
            )


class PeerDMP(NamedTuple):
    """A peer's DMP of one formulation: learn a demonstration, then roll it out."""

    name: str
    fit: Callable[[FloatArray, FloatArray], Any]
    """(times, positions N x dims) -> the learned DMP, 50 kernels per dimension."""
    rollout: Callable[[Any, FloatArray, FloatArray, float], tuple[FloatArray, FloatArray]]
    """(dmp, start, goal, tau) -> (times, positions), at the demonstration's time step."""


MOVEMENT_PRIMITIVES_SMOOTH = {"hoffmann": True, "ijspeert": False}
"""movement-primitives' DMP in each formulation: Ijspeert et al. 2013's transformation
system, with Pastor et al. 2009's "smooth scaling" term (the goal-offset term of Hoffmann's
formulation) for hoffmann."""


def dmp_peer(formulation: str, kernels: int = 50) -> PeerDMP:
    """movement-primitives (DFKI)'s DMP in the formulation, integrated with its compiled
    Runge-Kutta step at the demonstration's time step."""
    require("pytransform3d", "pytransform3d")  # movement_primitives.dmp imports it
    dmp_module = require("movement_primitives.dmp", "movement-primitives")
    smooth = MOVEMENT_PRIMITIVES_SMOOTH[formulation]

    def fit(t: FloatArray, x: FloatArray) -> Any:
        dt = float(t[1] - t[0])
        dmp = dmp_module.DMP(
            n_dims=x.shape[1],
            execution_time=float(t[-1] - t[0]),
            dt=dt,
            n_weights_per_dim=kernels,
            int_dt=dt,
            smooth_scaling=smooth,
        )
        dmp.imitate(t - t[0], x)
        return dmp

    def rollout(
        dmp: Any, start: FloatArray, goal: FloatArray, tau: float
    ) -> tuple[FloatArray, FloatArray]:
        dmp.configure(start_y=start, goal_y=goal)
        if tau == 1.0:  # the timed rollout: no forcing-term rebuilds around it
            times, positions = dmp.open_loop()
            return np.asarray(times), np.asarray(positions)
        duration = dmp.execution_time_
        dmp.execution_time_ = duration * tau  # the setter rebuilds the forcing term
        try:
            times, positions = dmp.open_loop()
        finally:
            dmp.execution_time_ = duration
        return np.asarray(times), np.asarray(positions)

    return PeerDMP(f"movement-primitives DMP (smooth_scaling={smooth})", fit, rollout)


__all__ = [
    "INSTALL_HINT",
    "PeerDMP",
    "PeerIK",
    "dmp_peer",
    "ik_peers",
    "kinematic_urdf",
    "require",
]
