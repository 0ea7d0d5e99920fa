"""Inverse kinematics: a typed result, a small solver interface, and a numeric solver.

`IKSolver.solve_pose` / `solve_position` are template methods: they validate the target and
the seed, call the solver's own algorithm, and then guarantee the contract every caller
relies on: the joints returned are always inside the position limits, and success means the
target was met within the tolerances. An unreachable target is an ordinary failed result.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from pydantic import BaseModel, ConfigDict, Field
from robobasis.core._lapack import lapack
from robobasis.core.kinematics.frames import FloatArray, pose_errors, pose_errors_many
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.seed_table import seed_table

REASON_CONVERGED = "converged"
REASON_UNREACHABLE = "unreachable"
REASON_INVALID = "invalid target"


def joint_jump_reason(jump: float) -> str:
    """Why a path failed where its solution jumped by jump (rad) between two waypoints."""
    return f"joint jump of {jump:.3f} rad (a singularity or a joint limit on the way)"


TABLE_RESTARTS = 4
"""Restarts from the seed table's configurations nearest the target, before the others."""
FAR_SEED = 4.0
"""Squared log error (m^2 + rad^2) between the seed's tool pose and a pose target above
which the seed table's configurations nearest the target are tried before the seed (2 m,
or about 115 degrees, apart). From so far, a seed says little about where an attempt
ends: on Baxter half the attempts from a random seed fail, against 29 % from the table's
entry nearest the target. Of the TABLE_RESTARTS entries, the one nearest the seed in joint
space goes first, so the solution stays about as near the seed. On three sets of 300
Baxter targets from random seeds: median iterations 12 -> 7 (mean 13.3 -> 9.9), the
largest joint's move from the seed 2.72 -> 2.78 rad on average, all solved, the 95th
percentile no higher (26 -> 26, 25 -> 22, 23 -> 22); 80 % of those seeds were far. A
nearer seed, a warm start, starts from itself as before: of 900 seeds within 0.3 rad (a
normal spread per joint) of a solution, 2 were far."""

# Squared task error below which the posture pull starts (about 3 cm or 0.03 rad).
_POSTURE_ZONE = 1e-3
ORTHONORMAL_TOLERANCE = 1e-6
"""Largest deviation of R R^T from the identity that a target's orientation may have."""

# One attempt from a start configuration: (joints, squared error, iterations, converged).
_Attempt = Callable[[NDArray[np.float64]], tuple[NDArray[np.float64], float, int, bool]]
# Residual at q: (error, Jacobian, squared error norm, converged).
_Residual = Callable[
    [NDArray[np.float64]], tuple[NDArray[np.float64], NDArray[np.float64], float, bool]
]


class IKResult(NamedTuple):
    """Outcome of one IK call. `joints` always lies inside the joint limits."""

    success: bool
    """True when the target was met within the tolerances."""
    joints: FloatArray
    """Solution (radians), or the closest configuration found when success is False."""
    position_error: float
    """Distance between the reached and the target tool position (m)."""
    rotation_error: float
    """Angle between the reached and the target tool orientation (rad); 0 when the call
    constrained the position only."""
    iterations: int
    """Solver iterations over all attempts."""
    restarts: int
    """Attempts before the one that converged, or all but one when none did (the seed
    table's configurations nearest the target, the seed, mid-range, random ones)."""
    reason: str
    """'converged', 'unreachable' (no solution within the budget), or 'invalid target: ...'."""


class PathIKResult(NamedTuple):
    """Outcome of IK along a path."""

    success: bool
    joints: FloatArray
    """Solutions of the waypoints solved (all of them on success), K x dof."""
    failed_index: int | None
    """The first waypoint that could not be solved."""
    reason: str


class IKOptions(BaseModel):
    """Tolerances and budgets of an IK call."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    position_tolerance: float = Field(1e-6, gt=0)
    """Largest position error accepted as success (m)."""
    rotation_tolerance: float = Field(1e-6, gt=0)
    """Largest rotation error accepted as success (rad)."""
    time_budget: float | None = Field(None, gt=0)
    """Seconds of wall clock spent on restarts before the target is declared unreachable;
    None (the default): no clock, only max_attempts ends the search. With a clock the answer
    depends on the machine's speed and load: under a 50 ms budget, a reachable Baxter pose
    that needed 36 restarts (12 ms here) would be reported unreachable on a machine four
    times slower, and the UR10 of docs/adding-a-robot.md needs 42 ms for its hardest pose
    on a quiet one."""
    max_attempts: int = Field(200, ge=1)
    """Attempts (the seed's plus restarts) before the target is declared unreachable: the
    search's bound in work, the same on every machine (an unreachable pose costs 25-55 ms of
    200 attempts on this project's 2-core machine)."""
    max_iterations: int = Field(40, ge=1)
    """Iterations of one attempt."""
    stall_iterations: int = Field(2, ge=1)
    """An attempt stops after this many iterations without a 10 % error decrease (2 against
    3: fewer iterations per solve on every robot's pose and position targets, the same 100 %
    success; on Baxter poses 13.3-14.5 instead of 14.4-15.7, the 95th percentile -10-30 %)."""
    max_step: float = Field(1.5, gt=0)
    """Largest joint step of one iteration (rad)."""
    damping: float = Field(0.05, ge=0)
    """Levenberg-Marquardt damping per unit of squared error (Sugihara 2011)."""
    posture_gain: float = Field(0.2, ge=0)
    """Null-space pull toward the preferred posture, per iteration, for redundant tasks."""
    random_seed: int = 0
    """Seed of the restart generator: the same call gives the same answer (on any machine,
    unless a time_budget is set)."""


class IKSolver(ABC):
    """Solves IK for one RobotModel. Subclasses implement `_solve_pose` and `_solve_position`."""

    def __init__(self, model: RobotModel, options: IKOptions | None = None) -> None:
        self.model = model
        self.options = options or IKOptions()

    def solve_pose(
        self,
        target: pin.SE3,
        seed: ArrayLike | None = None,
        *,
        posture: ArrayLike | None = None,
    ) -> IKResult:
        """Joints that put the tool at `target` (a pose in the base frame).

        seed: the configuration to start from (default: mid-range); the solution nearest it
        is preferred (a seed whose tool is far from the target starts after the seed
        table's configurations nearest the target, the one nearest the seed first:
        `FAR_SEED`). posture: a configuration the null space of a redundant task is pulled
        toward (none by default); along a path pass the previous solution so that successive
        solutions stay continuous.
        """
        problem = self._validate(target.translation, seed, posture, target.rotation)
        if isinstance(problem, IKResult):
            return problem
        q0, preferred = problem
        return self._guard(self._solve_pose(target, q0, preferred), target, position_only=False)

    def solve_position(
        self,
        position: ArrayLike,
        seed: ArrayLike | None = None,
        *,
        posture: ArrayLike | None = None,
    ) -> IKResult:
        """Joints that put the tool origin at `position` (base frame), any orientation.

        The orientation is left free; the null space is pulled toward `posture` if given.
        """
        problem = self._validate(position, seed, posture, None)
        if isinstance(problem, IKResult):
            return problem
        q0, preferred = problem
        target = pin.SE3(np.eye(3), np.asarray(position, dtype=float).reshape(3))
        return self._guard(
            self._solve_position(target.translation, q0, preferred), target, position_only=True
        )

    def solve_path(
        self,
        targets: Sequence[pin.SE3],
        seed: ArrayLike,
        *,
        position_only: bool = False,
        max_joint_step: float = 0.25,
    ) -> PathIKResult:
        """IK of each waypoint (base frame), warm-started from the previous solution.

        Each step is the damped least-squares (minimum-norm) joint change from the previous
        solution, which is what keeps a redundant arm's joint path continuous; a solver may
        take a faster route for a waypoint next to the last (see `_path_step`), or for the
        whole path at once (see `_solve_dense`).

        A waypoint whose solution lies more than max_joint_step (rad) from the previous one
        means the solver switched branch (a singularity or a limit on the way): the path
        fails there. Every waypoint is verified by FK against the tolerances at the end.
        """
        q = self.model.joint_vector(seed)
        lim = self.model.limits
        q = np.minimum(np.maximum(q, lim.lower), lim.upper)
        dof = self.model.dof
        dense = None
        if len(targets) and not position_only:
            poses = np.array([target.homogeneous for target in targets])
            dense = self._solve_dense(poses, q, max_joint_step)
        if dense is not None:
            if not dense.success:
                return dense
            joints = dense.joints
        else:
            solved: list[FloatArray] = []
            for k, target in enumerate(targets):
                result = self._path_step(target, q, position_only)
                if not result.success:
                    return PathIKResult(False, np.array(solved).reshape(-1, dof), k, result.reason)
                jump = float(np.max(np.abs(result.joints - q)))
                if k > 0 and jump > max_joint_step:
                    return PathIKResult(
                        False, np.array(solved).reshape(-1, dof), k, joint_jump_reason(jump)
                    )
                q = np.asarray(result.joints)
                solved.append(q)
            joints = np.array(solved).reshape(-1, dof)
        bad = self._verify_path(targets, joints, position_only)
        if bad is not None:
            return PathIKResult(False, joints[:bad], bad, f"{REASON_UNREACHABLE}: verification")
        return PathIKResult(True, joints, None, REASON_CONVERGED)

    def _verify_path(
        self, targets: Sequence[pin.SE3], joints: FloatArray, position_only: bool
    ) -> int | None:
        """Index of the first waypoint outside the limits or the tolerances, else None.

        The bulk form of the guard: the limits and the FK of every waypoint, vectorised."""
        if len(joints) == 0:
            return None
        lim = self.model.limits
        inside = np.asarray(((joints >= lim.lower) & (joints <= lim.upper)).all(axis=1))
        outside = ~inside  # a NaN is outside
        reached = self.model.fk_many(np.where(outside[:, None], lim.lower, joints))
        wanted = np.array([t.homogeneous for t in targets])
        position_error, rotation_error = pose_errors_many(
            reached, wanted[:, :3, 3], None if position_only else wanted[:, :3, :3]
        )
        slack = 1.0 + 1e-9
        bad = outside | (position_error**2 > self.options.position_tolerance**2 * slack)
        if rotation_error is not None:
            bad |= rotation_error**2 > self.options.rotation_tolerance**2 * slack
        first = np.flatnonzero(bad)
        return int(first[0]) if first.size else None

    def _path_step(self, target: pin.SE3, q: FloatArray, position_only: bool) -> IKResult:
        """One waypoint of solve_path, from the previous waypoint's solution."""
        if position_only:
            return self._solve_position(np.asarray(target.translation), q, None)
        return self._solve_pose(target, q, None)

    def _solve_dense(
        self, poses: FloatArray, seed: FloatArray, max_joint_step: float
    ) -> PathIKResult | None:
        """Every waypoint of a pose path (N x 4 x 4, base frame) from the one before's
        solution, the first from seed, as `solve_path` solves them (the same failures:
        a waypoint out of reach, a joint jump above max_joint_step after the first), where
        the solver does that faster than a keyed path's keys and curves; None (the
        default) where it does not."""
        return None

    @abstractmethod
    def _solve_pose(
        self, target: pin.SE3, seed: FloatArray, posture: FloatArray | None
    ) -> IKResult:
        """The algorithm proper; inputs are validated and the seed is inside the limits."""

    @abstractmethod
    def _solve_position(
        self, position: FloatArray, seed: FloatArray, posture: FloatArray | None
    ) -> IKResult:
        """Position-only variant of `_solve_pose`."""

    # helpers --------------------------------------------------------------------------------

    def _validate(
        self,
        position: ArrayLike,
        seed: ArrayLike | None,
        posture: ArrayLike | None,
        rotation: ArrayLike | None,
    ) -> tuple[FloatArray, FloatArray | None] | IKResult:
        # Python floats throughout: on 3 x 3 and 7-value arrays each numpy call costs more
        # than its arithmetic, and this is the entry of every solve.
        model = self.model
        q0 = model.joint_vector(self._mid_range if seed is None else seed)
        preferred = None if posture is None else model.joint_vector(posture)
        p = np.asarray(position, dtype=float).reshape(-1)
        bad = None
        # a NaN or an infinity makes the sum, or the rotation's error, NaN (not <= anything)
        if p.shape != (3,) or not math.isfinite(sum(p.tolist())):
            bad = f"position must be 3 finite numbers, got {p.tolist()}"
        elif rotation is not None:
            R = np.asarray(rotation, dtype=float)
            if R.shape != (3, 3) or not _is_rotation(R.tolist()):
                bad = "orientation is not a rotation (check that the quaternion is unit and finite)"
        # A seed outside the limits is moved inside: it is a starting guess, not a command.
        q0 = self._inside(q0)
        if bad is not None:
            return IKResult(False, q0, math.inf, math.inf, 0, 0, f"{REASON_INVALID}: {bad}")
        return q0, None if preferred is None else self._inside(preferred)

    def _inside(self, q: FloatArray) -> FloatArray:
        """q moved inside the position limits (q itself when it is inside)."""
        if self.model.within_limits(q):
            return q
        lim = self.model.limits
        return np.minimum(np.maximum(q, lim.lower), lim.upper)

    @property
    def _mid_range(self) -> FloatArray:
        lim = self.model.limits
        return (lim.lower + lim.upper) / 2

    def _guard(self, result: IKResult, target: pin.SE3, *, position_only: bool) -> IKResult:
        """Re-measures the result against the target and enforces the limits contract."""
        q = result.joints
        if type(q) is not np.ndarray or q.dtype != np.float64:
            q = np.asarray(q, dtype=float)
        success, reason = result.success, result.reason
        if not self.model.within_limits(q):
            # A solver bug must never reach a caller as an out-of-limit command.
            lim = self.model.limits
            q = np.minimum(np.maximum(q, lim.lower), lim.upper)
            success, reason = False, f"{REASON_UNREACHABLE}: the solver left the joint limits"
        position_error, rotation_error = pose_errors(self.model.fk(q), target)
        if position_only:
            rotation_error = 0.0
        slack = 1.0 + 1e-9
        opts = self.options
        met = position_error <= opts.position_tolerance * slack and (
            rotation_error <= opts.rotation_tolerance * slack
        )
        if success and not met:
            success, reason = False, REASON_UNREACHABLE
        return IKResult(
            success, q, position_error, rotation_error, result.iterations, result.restarts, reason
        )


class LevenbergMarquardtIK(IKSolver):
    """Damped least squares with an active set at the limits, null-space posture, restarts.

    Each attempt runs Levenberg-Marquardt on the SE3 log error (damping proportional to the
    squared error, after Sugihara 2011). Joints pinned at a limit with the step pushing
    outward leave the Jacobian for that iteration, so the other joints take up the motion
    instead of the step being clipped away. An attempt that stalls gives way to one from a
    configuration (mid-range first, then random), until the time or attempt budget runs out.
    """

    def __init__(self, model: RobotModel, options: IKOptions | None = None) -> None:
        super().__init__(model, options)
        # Made here, not kept in self.__dict__ at the first solve: writing __dict__ gives
        # the instance a dict of its own, which every later attribute read goes through.
        self._eye = np.eye(model.dof)
        self._data = model.pin_model.createData()
        """Pinocchio's workspace of this solver (a solver is not shared between threads)."""
        self._lows = model.limits.lower.tolist()
        self._highs = model.limits.upper.tolist()
        """The limits as Python floats, which the step's clamp reads joint by joint."""

    def _solve_pose(
        self, target: pin.SE3, seed: FloatArray, posture: FloatArray | None
    ) -> IKResult:
        root_target = self.model.in_root(target)
        return self._restarts(
            lambda q0: self._attempt_pose(root_target, q0, posture),
            seed,
            lambda: seed_table(self.model).nearest(target, TABLE_RESTARTS),
            table_first=self._seed_error2(root_target, seed) > FAR_SEED,
        )

    def _seed_error2(self, root_target: pin.SE3, seed: FloatArray) -> float:
        """The squared log error of the seed's tool pose against the target (root frame):
        what an attempt from the seed measures first."""
        m = self.model
        return _pose_residual(m.pin_model, self._data, m.tool_frame_id, root_target, 0.0)(seed)[2]

    def _solve_position(
        self, position: FloatArray, seed: FloatArray, posture: FloatArray | None
    ) -> IKResult:
        root_position = self.model.root_T_base.act(np.asarray(position, dtype=float))
        return self._restarts(
            lambda q0: self._attempt_position(root_position, q0, posture),
            seed,
            lambda: seed_table(self.model).nearest(position, TABLE_RESTARTS),
        )

    def _path_step(self, target: pin.SE3, q: FloatArray, position_only: bool) -> IKResult:
        # Next to the last solution one attempt nearly always converges in 1-2 iterations;
        # restarts (and their bookkeeping) only when it does not.
        if position_only:
            position = self.model.root_T_base.act(np.asarray(target.translation))
            qk, _, its, ok = self._attempt_position(position, q, None)
        else:
            qk, _, its, ok = self._attempt_pose(self.model.in_root(target), q, None)
        if ok:
            return IKResult(True, qk, 0.0, 0.0, its, 0, REASON_CONVERGED)
        return super()._path_step(target, q, position_only)

    def _restarts(
        self,
        attempt: _Attempt,
        seed: FloatArray,
        nearest: Callable[[], FloatArray],
        *,
        table_first: bool = False,
    ) -> IKResult:
        """Attempts from the seed, then (nearest(), asked for on the first restart) the seed
        table's configurations nearest the target, then mid-range, then random ones; with
        table_first, the table's configurations first (the one nearest the seed in joint
        space first), then the seed, then mid-range and random ones."""
        opts = self.options
        budget = opts.time_budget  # None: attempts only, no clock (IKOptions.time_budget)
        rng: np.random.Generator | None = None  # made when needed: it costs ~15 us
        # The attempts' LAPACK routines first, imported on a process's first solve: scipy's
        # import (0.2-0.5 s) is not time spent on restarts, and counted it ended the first
        # solve after its first attempt, a reachable target reported unreachable.
        lapack()
        starts: list[FloatArray] = []
        if table_first:  # popped from the end
            table = _seed_nearest_first(nearest(), seed)
            starts = [self._mid_range, seed, *reversed(table)]
        start = time.perf_counter()  # after a far seed's lookup (the table's build: ~10-20 ms)
        best_q, best_err = seed, math.inf
        iterations = 0
        q0 = starts.pop() if starts else seed
        for n in range(opts.max_attempts):
            q, err, its, ok = attempt(q0)
            iterations += its
            if ok:
                return IKResult(True, q, 0.0, 0.0, iterations, n, REASON_CONVERGED)
            if err < best_err:
                best_q, best_err = q, err
            if budget is not None and time.perf_counter() - start > budget:
                break
            if n == 0 and not table_first:
                # Mid-range, far from every limit, converges more often than a random start
                # (measured on baxter: 0.75 restarts per solve instead of 1.27, p95 -40 %);
                # next to the target, more often still (core/kinematics/seed_table.py).
                asked = time.perf_counter()
                starts = [*nearest(), self._mid_range][::-1]
                # the table's one-time build (~10-20 ms) is not time spent on restarts
                start += time.perf_counter() - asked
            if starts:
                q0 = starts.pop()
                continue
            if rng is None:
                rng = np.random.default_rng(opts.random_seed)
            q0 = self.model.random_configuration(rng)
        return IKResult(False, best_q, math.inf, math.inf, iterations, n, REASON_UNREACHABLE)

    def _attempt_pose(
        self, target: pin.SE3, q: FloatArray, posture: FloatArray | None
    ) -> tuple[FloatArray, float, int, bool]:
        m = self.model
        model, data, fid = m.pin_model, self._data, m.tool_frame_id
        # A quarter of the smaller tolerance: the log's parts only approximate the errors.
        tol2 = (0.5 * min(self.options.position_tolerance, self.options.rotation_tolerance)) ** 2
        return self._iterate(q, posture, _pose_residual(model, data, fid, target, tol2), m.dof > 6)

    def _attempt_position(
        self, position: FloatArray, q: FloatArray, posture: FloatArray | None
    ) -> tuple[FloatArray, float, int, bool]:
        m = self.model
        model, data, fid = m.pin_model, self._data, m.tool_frame_id
        tol2 = self.options.position_tolerance**2
        return self._iterate(
            q, posture, _position_residual(model, data, fid, position, tol2), m.dof > 3
        )

    def _iterate(
        self,
        q: FloatArray,
        posture: FloatArray | None,
        residual: _Residual,
        redundant: bool,
    ) -> tuple[FloatArray, float, int, bool]:
        # The normal equations go to BLAS and LAPACK directly (dsyrk fills H = J^T J + lam I
        # in one call, dposv solves it): each numpy expression costs ~1-2 us of overhead on
        # 7 x 7 arrays, most of an iteration. Products are ndarray.dot, which costs half of
        # the @ operator's dispatch on arrays this small.
        dsyrk, dposv = lapack()
        opts = self.options
        lows, highs, eye = self._lows, self._highs, self._eye
        damping, stall_limit, max_step = opts.damping, opts.stall_iterations, opts.max_step
        pull = posture if redundant and opts.posture_gain > 0 else None
        q = q.copy()
        values = q.tolist()
        joints = range(len(values))
        # The joints at a limit: only they can be blocked by a step pushing outward. The
        # clamp below keeps the list, so that a step with none at a limit skips the test of
        # every joint (2-3 us of a ~20 us iteration).
        pinned = [i for i in joints if not lows[i] < values[i] < highs[i]]
        best, since = math.inf, 0
        err2 = math.inf
        for it in range(opts.max_iterations):
            e, J, err2, done = residual(q)
            if done:
                return q, err2, it + 1, True
            if err2 < best * 0.9:
                best, since = err2, 0
            else:
                since += 1
                if since >= stall_limit:
                    return q, err2, it + 1, False
            lam = damping * err2 + 1e-6
            # the upper triangle dposv reads; (alpha, a, beta, c, trans) by position: f2py's
            # keyword parsing cost 0.25 us of the call's 1.1
            H = dsyrk(1.0, J, lam, eye, 1)
            b = e.dot(J)
            dq = dposv(H, b)[1]
            if pinned:
                # Joints pinned at a limit with the step pushing outward: they leave the
                # system, so the others take up the motion. Zeroing a joint's row and column
                # of H (diagonal lam) and its entry of b is the same system as zeroing its
                # column of J.
                steps = dq.tolist()
                blocked = [
                    i
                    for i in pinned
                    if (values[i] <= lows[i] and steps[i] < 0)
                    or (values[i] >= highs[i] and steps[i] > 0)
                ]
                if blocked:
                    if pull is not None:
                        J = J.copy()
                    for i in blocked:
                        H[i, :] = 0.0
                        H[:, i] = 0.0
                        H[i, i] = lam
                        b[i] = 0.0
                        if pull is not None:
                            J[:, i] = 0.0
                    dq = dposv(H, b)[1]
            if pull is not None and err2 < _POSTURE_ZONE:
                # Null-space pull toward the preferred posture, once near the target: far
                # away (heavy damping) the projection leaks into the task and stalls it.
                # The step is bounded by the task error so that it fades as the task
                # converges instead of undoing it (second-order drift of a large step).
                z = opts.posture_gain * (pull - q)
                z_norm = math.sqrt(z.dot(z))
                if z_norm > math.sqrt(err2):
                    z *= math.sqrt(err2) / z_norm
                dq += z - dposv(H, J.dot(z).dot(J))[1]
            steps = dq.tolist()
            norm = math.hypot(*steps)
            if norm > max_step:
                scale = max_step / norm
                steps = [step * scale for step in steps]
            # q + dq clamped into the limits, as Python floats indexed joint by joint
            # (numpy's three calls cost more on 6-7 values, and zip's tuples twice the
            # indexing), noting the joints left at a limit
            pinned = []
            for i in joints:
                v = values[i] + steps[i]
                if v <= lows[i]:
                    values[i] = lows[i]
                    pinned.append(i)
                elif v >= highs[i]:
                    values[i] = highs[i]
                    pinned.append(i)
                else:
                    values[i] = v
            q = np.array(values)
        return q, err2, opts.max_iterations, False


def _seed_nearest_first(near: FloatArray, seed: FloatArray) -> list[FloatArray]:
    """The table's entries nearest the target (nearest first), the one nearest the seed
    (by its largest joint's move) moved to the front: the caller's preference first, then
    the entries likeliest to converge (on 300 Baxter targets, 26 iterations a solve at the
    95th percentile against 27 with all four in seed order)."""
    rows = list(near)
    if rows:
        moves = np.abs(near - seed).max(axis=1).tolist()
        rows.insert(0, rows.pop(moves.index(min(moves))))
    return rows


def _pose_residual(
    model: pin.Model, data: pin.Data, fid: int, target: pin.SE3, tol2: float
) -> _Residual:
    """The residual of a pose target at q: the log error in the tool frame, its Jacobian."""

    def residual(q: FloatArray) -> tuple[FloatArray, FloatArray, float, bool]:
        pin.computeJointJacobians(model, data, q)
        current = pin.updateFramePlacement(model, data, fid)
        # Error in the tool frame; its Jacobian is the LOCAL frame Jacobian (Jlog6 ~ I).
        # Near the target the log's parts are the position and rotation errors, and the
        # guard re-measures both exactly, so one norm test suffices here. (Not
        # computeFrameJacobian: it leaves the placements updateFramePlacement reads stale.)
        e = pin.log6(current.actInv(target)).vector
        err2 = float(e.dot(e))
        J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL)
        return e, J, err2, err2 <= tol2

    return residual


def _position_residual(
    model: pin.Model, data: pin.Data, fid: int, position: FloatArray, tol2: float
) -> _Residual:
    """The residual of a position target at q: the offset, the linear Jacobian."""

    def residual(q: FloatArray) -> tuple[FloatArray, FloatArray, float, bool]:
        pin.computeJointJacobians(model, data, q)
        current = pin.updateFramePlacement(model, data, fid)
        e = position - current.translation
        err2 = float(e.dot(e))
        J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3]
        return e, J, err2, err2 <= tol2

    return residual


def _is_rotation(rows: list[list[float]]) -> bool:
    """True when the 3 x 3 rows are orthonormal within ORTHONORMAL_TOLERANCE and right-handed
    (a reflection is no orientation). NaN compares False, so a NaN entry is no rotation."""
    a, b, c = rows
    tol = ORTHONORMAL_TOLERANCE
    pairs = ((a, a, 1.0), (b, b, 1.0), (c, c, 1.0), (a, b, 0.0), (a, c, 0.0), (b, c, 0.0))
    for u, v, wanted in pairs:
        if not abs(u[0] * v[0] + u[1] * v[1] + u[2] * v[2] - wanted) <= tol:
            return False
    # the determinant, a . (b x c): +1 for a rotation, -1 for a reflection
    det = (
        a[0] * (b[1] * c[2] - b[2] * c[1])
        - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
    )
    return det > 0.0
