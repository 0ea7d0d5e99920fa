"""Teaching: a teacher's joint trajectory becomes a skill in the world frame.

Joint files are CSV (comma or whitespace separated; '#' comments and a header line are
skipped) or NPY, with one column per joint, optionally preceded by a time column (s). Sparse
teach-pendant waypoints (like the thesis's Table 3.2) are joined by rest-to-rest joint moves
within the teacher's limits and sampled densely before learning.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
from robobasis.core.errors import ConfigError
from robobasis.core.execution.trajectory import time_parameterize
from robobasis.core.fileio.reading import check_file_size, read_text
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.learning.dmp import DMPParameters
from robobasis.core.learning.skills import Skill

DEFAULT_RATE = 500.0
"""Samples per second of a densified or untimed demonstration."""


def read_joint_file(
    path: Path, dof: int, *, degrees: bool = False
) -> tuple[FloatArray | None, FloatArray]:
    """(times or None, joints N x dof) from a CSV or NPY file; angles converted to radians."""
    if not path.is_file():
        raise ConfigError(f"{path}: no such joint file")
    check_file_size(path)
    if path.suffix == ".npy":
        data = np.load(path, allow_pickle=False).astype(float)
    else:
        rows = []
        for number, line in enumerate(read_text(path).splitlines(), start=1):
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            cells = [c for c in text.replace(",", " ").split()]
            try:
                rows.append([float(c) for c in cells])
            except ValueError:
                if rows:  # only a first line may be a header
                    raise ConfigError(
                        f"{path}:{number}: not a number in {line.strip()!r}"
                    ) from None
        if not rows:
            raise ConfigError(f"{path}: no numeric rows")
        widths = {len(r) for r in rows}
        if len(widths) != 1:
            raise ConfigError(f"{path}: rows have different numbers of columns: {sorted(widths)}")
        data = np.array(rows)
    if data.ndim != 2 or data.shape[1] not in (dof, dof + 1):
        raise ConfigError(
            f"{path}: expected {dof} joint columns (or time plus {dof}), got shape {data.shape}"
        )
    if not np.isfinite(data).all():
        raise ConfigError(f"{path}: values must be finite")
    times = data[:, 0] if data.shape[1] == dof + 1 else None
    joints = data[:, -dof:]
    if degrees:
        joints = np.radians(joints)
    if times is not None and np.any(np.diff(times) <= 0):
        raise ConfigError(f"{path}: the time column must increase strictly")
    return times, joints


def densify_waypoints(
    robot: Robot, waypoints: FloatArray, rate: float = DEFAULT_RATE
) -> tuple[FloatArray, FloatArray]:
    """Rest-to-rest joint moves through the waypoints, within the limits, sampled at rate."""
    times, joints = [0.0], [waypoints[0]]
    for a, b in itertools.pairwise(waypoints):
        if np.allclose(a, b):
            continue
        segment = time_parameterize(np.linspace(a, b, 50), robot.model.limits)
        t = np.arange(1, int(np.ceil(segment.duration * rate)) + 1) / rate
        t[-1] = segment.duration
        q = np.array([segment.sample(ti) for ti in t])
        times.extend((times[-1] + t).tolist())
        joints.extend(q)
    return np.array(times), np.array(joints)


def resample(
    times: FloatArray, joints: FloatArray, rate: float = DEFAULT_RATE
) -> tuple[FloatArray, FloatArray]:
    """The trajectory on a uniform time grid (linear interpolation)."""
    t = np.arange(0.0, times[-1] - times[0] + 0.5 / rate, 1.0 / rate)
    return t, np.column_stack(
        [np.interp(t, times - times[0], joints[:, j]) for j in range(joints.shape[1])]
    )


def teach(
    teacher: Robot,
    times: FloatArray,
    joints: FloatArray,
    name: str,
    *,
    parameters: DMPParameters | None = None,
    source: str = "",
) -> tuple[Skill, float]:
    """Fit a skill to the teacher's tool poses along the joint trajectory.

    Returns the skill and its reproduction error (RMS over the demonstration, m).
    """
    for k, q in enumerate(joints):
        violations = teacher.model.limit_violations(q)
        if violations:
            raise ConfigError(
                f"{source or 'demonstration'}: sample {k + 1} is outside {teacher.name}'s limits: "
                + "; ".join(violations)
            )
    poses = [teacher.fk_world(q) for q in joints]
    positions = np.array([p.translation for p in poses])
    rotations = np.array([p.rotation for p in poses])
    skill = Skill.fit(
        name,
        times,
        positions,
        rotations,
        teacher=teacher.name,
        parameters=parameters,
        source=source,
    )
    dt = float(np.median(np.diff(times)))
    rollout = skill.position.rollout(dt=dt)
    n = min(len(positions), len(rollout.positions))
    rms = float(np.sqrt(np.mean(np.sum((rollout.positions[:n] - positions[:n]) ** 2, axis=1))))
    return skill, rms
