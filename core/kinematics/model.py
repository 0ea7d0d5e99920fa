"""A robot's kinematic model: a fixed-base chain from a base frame to a tool frame, on Pinocchio.

The model is immutable after construction. Poses and Jacobians are expressed in the base
frame; the world placement of the base belongs to the robot's configuration, not the model.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from robobasis.core.errors import InvalidValue, UnknownNameError
from robobasis.core.kinematics._batch_fk import BatchFK
from robobasis.core.kinematics.errors import FrameNotFound, JointCountError, ModelError
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.robot_data import package_dirs_for, resolve_package_uris
from robobasis.core.kinematics.urdf_text import with_tool_link


class JointLimits(NamedTuple):
    """Per-joint limits in SI units, ordered like the model's joints."""

    lower: FloatArray
    """Lowest position (rad or m)."""
    upper: FloatArray
    """Highest position (rad or m)."""
    velocity: FloatArray
    """Largest speed (rad/s or m/s), > 0."""
    effort: FloatArray
    """Largest torque or force (N m or N)."""
    acceleration: FloatArray
    """Largest acceleration (rad/s^2 or m/s^2), > 0. URDFs carry none: unless the adapter
    gives them, they are assumed to be DEFAULT_ACCELERATION_PER_VELOCITY x velocity."""


def _read_only(values: ArrayLike) -> FloatArray:
    """A float copy that cannot be written to (limits are shared by every robot of an adapter)."""
    array = np.array(values, dtype=float)
    array.flags.writeable = False
    return array


DEFAULT_ACCELERATION_PER_VELOCITY = 2.0
"""Assumed acceleration limit per unit of velocity limit (full speed in 0.5 s)."""
BATCH_ROWS = 64
"""fk_many composes this many configurations or more at once (BatchFK); fewer get one fk
each. BatchFK's passes cost ~0.25 ms whatever the count, an fk ~5 us: on the UR5, 5 rows
took 262 us at once against 28 one by one, 200 rows 547 against 951."""


_FRAME_PREFERENCE = (
    pin.FrameType.BODY,
    pin.FrameType.FIXED_JOINT,
    pin.FrameType.OP_FRAME,
    pin.FrameType.JOINT,
)
"""When a link and a joint share a name (a URDF may name both 'tool0'), the link is meant."""


_FLOAT64 = np.dtype(np.float64)

_Kinematics = Callable[[pin.Model, pin.Data, ArrayLike], object]
"""pin.forwardKinematics or pin.computeJointJacobians: either updates the joints' placements."""


def frame_id(model: pin.Model, frame: str) -> int:
    """The id of the frame called frame: the link of that name if a joint or another frame
    shares it (Pinocchio's own lookup refuses: 'Several frames match the filter');
    FrameNotFound listing the links if there is none."""
    matches = [i for i, f in enumerate(model.frames) if f.name == frame]
    if not matches:
        links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
        raise FrameNotFound(frame, links)
    return min(matches, key=lambda i: _FRAME_PREFERENCE.index(model.frames[i].type))


def _batch_fk(model: pin.Model, tool_id: int, base_T_root: pin.SE3) -> BatchFK | None:
    """The chain's poses for many configurations at once, or None for a joint kind BatchFK
    does not compose (fk_many then calls fk per row)."""
    try:
        return BatchFK(model, tool_id, base_T_root)
    except ValueError:
        return None


class RobotModel:
    """Kinematics of one serial chain, `base_frame` to `tool_frame`.

    Build one with `RobotModel.from_urdf` (which also handles `package://` meshes and
    locks the joints a 7-DoF arm of a larger robot does not use).
    """

    def __init__(
        self,
        name: str,
        model: pin.Model,
        base_frame: str,
        tool_frame: str,
        urdf_xml: str,
        locked_joints: Mapping[str, float] | None = None,
        acceleration: ArrayLike | None = None,
    ) -> None:
        self.name = name
        self.pin_model = model
        self.urdf_xml = urdf_xml
        """The URDF text (absolute mesh paths) that pybullet loads for the same robot."""
        self.locked_joints: dict[str, float] = dict(locked_joints or {})
        """Joints of the URDF that this model holds fixed, with their values."""
        self._data = model.createData()
        self.base_frame = base_frame
        self.tool_frame = tool_frame
        self._base_id = self._frame_id(base_frame)
        self._tool_id = self._frame_id(tool_frame)
        self.joint_names: list[str] = [str(n) for n in model.names[1:]]
        self._check_joint_types()
        self._check_chain()
        pin.framesForwardKinematics(model, self._data, pin.neutral(model))
        self._root_T_base = pin.SE3(self._data.oMf[self._base_id])
        self._base_T_root = self._root_T_base.inverse()
        self._base_is_root = bool(self._root_T_base.isIdentity(1e-12))
        """The base frame is the model's root (most URDFs): no transform to apply."""
        self._shape = (len(model.names) - 1,)
        self.limits = JointLimits(
            lower=_read_only(model.lowerPositionLimit),
            upper=_read_only(model.upperPositionLimit),
            velocity=_read_only(model.velocityLimit),
            effort=_read_only(model.effortLimit),
            acceleration=_read_only(
                DEFAULT_ACCELERATION_PER_VELOCITY * np.array(model.velocityLimit, dtype=float)
                if acceleration is None
                else np.asarray(acceleration, dtype=float).reshape(-1)
            ),
        )
        """Read-only arrays: every robot of an adapter shares them, so none may change them."""
        self._position_limits = list(
            zip(self.limits.lower.tolist(), self.limits.upper.tolist(), strict=True)
        )
        self._check_limits()
        # Built here (0.2 ms), not a functools.cached_property: that writes the instance's
        # __dict__, which gives the instance a dict of its own, and from then on each of
        # fk's five attribute reads goes through it: 0.25-0.3 us more a call (1.5 -> 1.8).
        self._batch_fk = _batch_fk(model, self._tool_id, self._base_T_root)

    # construction ---------------------------------------------------------------------------

    @classmethod
    def from_urdf(
        cls,
        urdf: Path | str,
        base_frame: str,
        tool_frame: str,
        *,
        joints: Sequence[str] | None = None,
        locked_values: Mapping[str, float] | None = None,
        name: str | None = None,
        package_dirs: Sequence[Path] | None = None,
        tool_offset: pin.SE3 | None = None,
    ) -> RobotModel:
        """Model of a URDF file (a Path) or URDF text (a str starting with '<').

        joints: the joints to keep, in order; every other movable joint is locked at its
        value in locked_values (default 0, or the nearest limit when 0 is outside them).
        package_dirs: the folders `package://NAME/...` resolves in (NAME/ inside one of
        them); default, for a file: found from the file's place (and example-robot-data).
        tool_offset: a fixed transform from link tool_frame to the point robobasis controls,
        added to the URDF as a link TOOL_FRAME_offset that becomes the model's tool frame.
        """
        if isinstance(urdf, Path) or not urdf.lstrip().startswith("<"):
            path = Path(urdf)
            if not path.is_file():
                raise ModelError(f"URDF file {path} does not exist")
            dirs = list(package_dirs) if package_dirs is not None else package_dirs_for(path)
            xml = resolve_package_uris(path.read_text(), dirs)
            label = name or path.stem
        else:
            xml = resolve_package_uris(urdf, list(package_dirs or []))
            label = name or "robot"
        if tool_offset is not None:
            xml = with_tool_link(xml, tool_frame, f"{tool_frame}_offset", tool_offset)
            tool_frame = f"{tool_frame}_offset"
        try:
            full = pin.buildModelFromXML(xml)
        except (RuntimeError, ValueError) as exc:
            raise ModelError(f"Pinocchio cannot read the URDF of {label}: {exc}") from exc
        names = [str(n) for n in full.names[1:]]
        keep = list(joints) if joints is not None else names
        unknown = [j for j in keep if j not in names]
        if unknown:
            raise UnknownNameError("joint", unknown[0], names)
        if len(set(keep)) != len(keep):
            raise ModelError(f"joints to keep are listed twice: {keep}")
        values = dict(locked_values or {})
        for jname in values:
            if jname not in names:
                raise UnknownNameError("joint in locked_values", jname, names)
            if jname in keep:
                raise ModelError(
                    f"locked_values names joint '{jname}', which is kept (in joints); lock it "
                    "by leaving it out of joints, or drop it from locked_values"
                )
        q_ref = pin.neutral(full)
        locked: dict[str, float] = {}
        lock_ids = []
        for jname in names:
            if jname in keep:
                continue
            jid = full.getJointId(jname)
            idx = full.joints[jid].idx_q
            lo, hi = full.lowerPositionLimit[idx], full.upperPositionLimit[idx]
            value = float(np.clip(values.get(jname, 0.0), lo, hi))
            q_ref[idx] = value
            locked[jname] = value
            lock_ids.append(jid)
        model = pin.buildReducedModel(full, lock_ids, q_ref) if lock_ids else full
        order = [str(n) for n in model.names[1:]]
        if order != keep:
            raise ModelError(
                f"{label}: keep joints in chain order {order} (got {keep}); robobasis "
                "orders joint vectors as the URDF's tree does"
            )
        return cls(label, model, base_frame, tool_frame, xml, locked)

    # checks ---------------------------------------------------------------------------------

    def _frame_id(self, frame: str) -> int:
        return frame_id(self.pin_model, frame)

    def _check_joint_types(self) -> None:
        m = self.pin_model
        for jid in range(1, m.njoints):
            if m.joints[jid].nq != 1 or m.joints[jid].nv != 1:
                raise ModelError(
                    f"{self.name}: joint '{m.names[jid]}' ({m.joints[jid].shortname()}) is not "
                    "a bounded 1-DoF joint; robobasis needs revolute or prismatic joints with "
                    "limits (make continuous joints revolute with limits in the URDF)"
                )

    def _check_chain(self) -> None:
        m = self.pin_model
        if m.frames[self._base_id].parentJoint != 0:
            raise ModelError(
                f"{self.name}: base frame '{self.base_frame}' moves with joint "
                f"'{m.names[m.frames[self._base_id].parentJoint]}'; pick a link upstream of "
                "every kept joint"
            )
        chain = set(m.supports[m.frames[self._tool_id].parentJoint])
        off_chain = [self.joint_names[j - 1] for j in range(1, m.njoints) if j not in chain]
        if off_chain:
            raise ModelError(
                f"{self.name}: joints {off_chain} do not move tool frame '{self.tool_frame}'; "
                "lock them (leave them out of `joints`) or pick another tool frame"
            )

    def _check_limits(self) -> None:
        lim = self.limits
        if lim.acceleration.shape != (self.dof,) or not np.all(
            np.isfinite(lim.acceleration) & (lim.acceleration > 0)
        ):
            raise ModelError(
                f"{self.name}: acceleration limits must be {self.dof} finite values > 0, got "
                f"{lim.acceleration.tolist()}"
            )
        for i, jname in enumerate(self.joint_names):
            lo, hi, vel = lim.lower[i], lim.upper[i], lim.velocity[i]
            if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                raise ModelError(
                    f"{self.name}: joint '{jname}' has position limits [{lo}, {hi}]; they must "
                    "be finite with lower < upper (set <limit lower= upper=> in the URDF)"
                )
            if not (np.isfinite(vel) and vel > 0):
                raise ModelError(
                    f"{self.name}: joint '{jname}' has velocity limit {vel}; it must be a "
                    "finite value > 0 (set <limit velocity=> in the URDF)"
                )

    # queries --------------------------------------------------------------------------------

    @property
    def dof(self) -> int:
        """Number of joints."""
        return len(self.joint_names)

    def is_revolute(self, index: int) -> bool:
        """Whether joint index (0-based) turns (its values are angles) rather than slides."""
        shortname = str(self.pin_model.joints[index + 1].shortname())
        return shortname.startswith("JointModelR")

    def joint_vector(self, q: ArrayLike) -> FloatArray:
        """q as a float array, after checking its length and that every value is finite."""
        if (
            type(q) is np.ndarray
            and q.dtype is _FLOAT64
            and q.shape == self._shape
            and math.isfinite(sum(q.tolist()))
        ):  # the common case, checked in under a microsecond (numpy's own reductions take
            # two on a short vector): a NaN or an infinity makes the sum NaN or infinite,
            # and finite joint values cannot add up to an overflow
            return q
        arr = np.asarray(q, dtype=float).reshape(-1)
        if arr.shape[0] != self.dof:
            raise JointCountError(self.name, self.joint_names, arr.shape[0])
        if not np.isfinite(arr).all():
            raise InvalidValue(f"{self.name}: joint values must be finite, got {arr.tolist()}")
        return arr

    def within_limits(self, q: ArrayLike, tolerance: float = 0.0) -> bool:
        """True when every joint of q lies inside its position limits (± tolerance)."""
        if isinstance(q, np.ndarray) and q.shape == self._shape:
            # one configuration, the guard of every IK solve: compared as Python floats in
            # a plain loop, 1.4 us against 2.9 for all() over a generator and 4-6 for numpy's
            # reductions (a NaN compares False either way)
            for v, (lo, hi) in zip(q.tolist(), self._position_limits, strict=True):
                if not lo - tolerance <= v <= hi + tolerance:
                    return False
            return True
        arr = np.asarray(q, dtype=float)
        lim = self.limits
        return bool((arr >= lim.lower - tolerance).all() and (arr <= lim.upper + tolerance).all())

    def limit_violations(self, q: ArrayLike) -> list[str]:
        """One line per joint of q outside its limits, e.g. 'elbow_joint = 3.5 > 3.1416'
        (a NaN is outside every limit, as `within_limits` has it)."""
        arr = np.asarray(q, dtype=float)
        lim = self.limits
        out = []
        for i, jname in enumerate(self.joint_names):
            if arr[i] < lim.lower[i]:
                out.append(f"{jname} = {arr[i]:.6g} < {lim.lower[i]:.6g}")
            elif arr[i] > lim.upper[i]:
                out.append(f"{jname} = {arr[i]:.6g} > {lim.upper[i]:.6g}")
            elif math.isnan(arr[i]):
                out.append(f"{jname} = nan, not a position")
        return out

    def random_configuration(self, rng: np.random.Generator) -> FloatArray:
        """A configuration drawn uniformly inside the position limits."""
        return rng.uniform(self.limits.lower, self.limits.upper)

    def random_configurations(self, rng: np.random.Generator, count: int) -> FloatArray:
        """count x dof configurations drawn uniformly inside the position limits: the same
        draws, row by row, as count calls of random_configuration, at a fraction of the
        cost (each call costs ~25 us)."""
        return rng.uniform(self.limits.lower, self.limits.upper, (count, self.dof))

    def fk(self, q: ArrayLike) -> pin.SE3:
        """Pose of the tool frame in the base frame."""
        # _tool_placement inlined: fk is the innermost call of every path check
        model, data = self.pin_model, self._data
        try:
            pin.forwardKinematics(model, data, q)
        except (TypeError, ValueError, RuntimeError):
            pin.forwardKinematics(model, data, self.joint_vector(q))
        root_T_tool: pin.SE3 = pin.updateFramePlacement(model, data, self._tool_id)
        if not root_T_tool.isApprox(root_T_tool):
            self._refuse_non_finite(q)
        return root_T_tool if self._base_is_root else self._base_T_root * root_T_tool

    def fk_many(self, joints: ArrayLike) -> FloatArray:
        """Tool poses in the base frame of N configurations (N x dof), as N x 4 x 4
        homogeneous matrices: `fk` of each row, composed for all rows at once (from
        BATCH_ROWS rows on; fewer are `fk`'s own)."""
        arr = np.asarray(joints, dtype=float)
        if arr.ndim != 2 or arr.shape[1] != self.dof:
            raise InvalidValue(
                f"{self.name}: configurations are N x {self.dof} values, got shape {arr.shape}"
            )
        finite = np.isfinite(arr).all(axis=1)
        if not finite.all():
            row = int(np.flatnonzero(~finite)[0])
            raise InvalidValue(
                f"{self.name}: joint values must be finite, got {arr[row].tolist()} (row {row})"
            )
        batch = self._batch_fk
        if batch is None or len(arr) < BATCH_ROWS:  # None: a joint kind BatchFK cannot compose
            return np.array([self.fk(q).homogeneous for q in arr]).reshape(-1, 4, 4)
        return batch.poses(arr)

    def _tool_placement(self, q: ArrayLike, kinematics: _Kinematics) -> pin.SE3:
        """kinematics(model, data, q), then the root-to-tool placement (Pinocchio returns a
        copy), with q checked at the cost of one C++ call: Pinocchio refuses what it cannot
        read as dof floats (then `joint_vector` reads or refuses it), and a NaN or an
        infinity among the joints (each one moves the tool: `_check_chain`) leaves a NaN in
        the pose, which then differs from itself."""
        try:
            kinematics(self.pin_model, self._data, q)
        except (TypeError, ValueError, RuntimeError):
            kinematics(self.pin_model, self._data, self.joint_vector(q))
        root_T_tool: pin.SE3 = pin.updateFramePlacement(self.pin_model, self._data, self._tool_id)
        if not root_T_tool.isApprox(root_T_tool):
            self._refuse_non_finite(q)
        return root_T_tool

    def _refuse_non_finite(self, q: ArrayLike) -> None:
        self.joint_vector(q)  # raises InvalidValue naming the values
        raise InvalidValue(f"{self.name}: the tool's pose at {q!r} is not finite")

    def frame_pose(self, q: ArrayLike, frame: str) -> pin.SE3:
        """Pose of any model frame in the base frame."""
        fid = self._frame_id(frame)
        arr = self.joint_vector(q)
        pin.forwardKinematics(self.pin_model, self._data, arr)
        return self._base_T_root * pin.updateFramePlacement(self.pin_model, self._data, fid)

    def jacobian(self, q: ArrayLike) -> FloatArray:
        """6 x dof Jacobian of the tool frame: rows are (linear, angular) velocity of the tool
        origin, both expressed in the base frame axes."""
        self._tool_placement(q, pin.computeJointJacobians)
        J: FloatArray = pin.getFrameJacobian(
            self.pin_model, self._data, self._tool_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        if self._base_is_root:
            return J
        R = self._base_T_root.rotation
        J[:3] = R @ J[:3]
        J[3:] = R @ J[3:]
        return J

    def numeric_jacobian(self, q: ArrayLike, step: float = 1e-6) -> FloatArray:
        """The Jacobian by central differences of FK (same layout as `jacobian`): the
        independent check of the analytic one."""
        arr = self.joint_vector(q)
        J = np.zeros((6, self.dof))
        for i in range(self.dof):
            dq = np.zeros(self.dof)
            dq[i] = step
            plus, minus = self.fk(arr + dq), self.fk(arr - dq)
            J[:3, i] = (plus.translation - minus.translation) / (2 * step)
            J[3:, i] = pin.log3(plus.rotation @ minus.rotation.T) / (2 * step)
        return J

    def with_tool_frame(self, tool_frame: str) -> RobotModel:
        """The same robot with another tool frame (a link or frame of the model)."""
        return RobotModel(
            self.name,
            self.pin_model,
            self.base_frame,
            tool_frame,
            self.urdf_xml,
            self.locked_joints,
            self.limits.acceleration,
        )

    @property
    def tool_frame_id(self) -> int:
        """Pinocchio frame id of the tool frame."""
        return self._tool_id

    @property
    def root_T_base(self) -> pin.SE3:
        """Constant pose of the base frame in the model's root frame."""
        return pin.SE3(self._root_T_base)

    def in_root(self, base_T_pose: pin.SE3) -> pin.SE3:
        """A pose given in the base frame, in the model's root frame (the frame Pinocchio's
        placements are in): the same object when the base is the root."""
        return base_T_pose if self._base_is_root else self._root_T_base * base_T_pose

    def __repr__(self) -> str:
        return f"RobotModel({self.name!r}, dof={self.dof}, {self.base_frame} -> {self.tool_frame})"
