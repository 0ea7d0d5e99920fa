"""Skills and the motion library: Cartesian DMPs (position and orientation) saved as files.

A skill is learned in the world frame from a teacher's tool poses, and rolled out from any
start pose toward any goal. Files are JSON written atomically; floats survive the round
trip exactly, so a saved and reloaded skill gives bit-identical rollouts.
"""

from __future__ import annotations

import functools
import json
import re
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from filelock import FileLock
from numpy.typing import ArrayLike
from pydantic import ValidationError
from robobasis.core.errors import ConfigError, InvalidValue, UnknownNameError
from robobasis.core.fileio.atomic import write_atomically
from robobasis.core.fileio.folders import check_output_folder
from robobasis.core.fileio.reading import read_text
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.learning.dmp import DMPParameters, OrientationDMP, PositionDMP
from robobasis.schemas.skill import (
    MAX_NAME_LENGTH,
    NAME_PATTERN,
    Demonstration,
    OrientationPrimitive,
    PositionPrimitive,
    SkillFile,
)

SKILL_SUFFIX = ".skill.json"
DEFAULT_LIBRARY = Path("skills")
SKILL_NAME = re.compile(NAME_PATTERN)
"""What a skill name may hold: the skill file schema's rule (schemas/skill.py)."""
LOCK_NAME = ".library.lock"
"""The lock file that serialises writers of one motion library folder."""


class SkillExists(ConfigError):
    """A skill of that name is in the library and replacing it was not asked for."""


class CartesianRollout(NamedTuple):
    """Tool poses over time."""

    times: FloatArray
    positions: FloatArray
    """N x 3 (world, m)."""
    rotations: FloatArray
    """N x 3 x 3 (world)."""
    converged: bool


class Skill:
    """A named Cartesian movement primitive."""

    def __init__(
        self,
        name: str,
        position: PositionDMP,
        orientation: OrientationDMP | None,
        demonstration: Demonstration,
    ) -> None:
        if len(name) > MAX_NAME_LENGTH or not SKILL_NAME.fullmatch(name):
            raise InvalidValue(
                f"skill name {name[:120]!r}: use 1 to 100 ASCII letters, digits, '_', '-' and "
                f"'.', not starting with '.' (it names the file NAME{SKILL_SUFFIX} in the "
                "motion library)"
            )
        self.name = name
        self.position = position
        self.orientation = orientation
        self.demonstration = demonstration

    @classmethod
    def fit(
        cls,
        name: str,
        times: ArrayLike,
        positions: ArrayLike,
        rotations: ArrayLike | None,
        *,
        teacher: str,
        parameters: DMPParameters | None = None,
        source: str = "",
    ) -> Skill:
        """Learn from tool positions (N x 3) and rotations (N x 3 x 3, optional) over time."""
        params = parameters or DMPParameters()
        t = np.asarray(times, dtype=float)
        position = PositionDMP.fit(t, positions, params)
        orientation = None if rotations is None else OrientationDMP.fit(t, rotations, params)
        demo = Demonstration(
            teacher=teacher, duration=position.duration, samples=len(t), source=source
        )
        return cls(name, position, orientation, demo)

    def rollout(
        self,
        start: pin.SE3,
        goal_position: ArrayLike,
        goal_rotation: ArrayLike | None = None,
        *,
        tau: float = 1.0,
        dt: float | None = None,
    ) -> CartesianRollout:
        """From the start pose to the goal (rotation kept from the start when not given)."""
        step = dt if dt is not None else self.position.duration * tau / 500.0
        p = self.position.rollout(start.translation, goal_position, tau=tau, dt=step)
        goal_R = start.rotation if goal_rotation is None else np.asarray(goal_rotation, dtype=float)
        if self.orientation is None:
            rotations = _slerp(start.rotation, goal_R, np.clip(p.times / p.times[-1], 0, 1))
            return CartesianRollout(p.times, p.positions, rotations, p.converged)
        o = self.orientation.rollout(start.rotation, goal_R, tau=tau, dt=step)
        n = max(len(p.times), len(o.times))
        positions = _hold(p.positions, n)
        rotations = _hold(o.rotations, n)
        times: FloatArray = np.arange(n, dtype=float) * step
        return CartesianRollout(times, positions, rotations, p.converged and o.converged)

    def to_file(self) -> SkillFile:
        """The file model of this skill."""
        prm = self.position.parameters
        orientation = None
        if self.orientation is not None:
            orientation = OrientationPrimitive(
                weights=self.orientation.weights.tolist(),
                start_rotation=self.orientation.start.tolist(),
                goal_rotation=self.orientation.goal.tolist(),
            )
        return SkillFile(
            name=self.name,
            parameters=prm,
            position=PositionPrimitive(
                weights=self.position.weights.tolist(),
                start=self.position.start.tolist(),
                goal=self.position.goal.tolist(),
                amplitude=self.position.amplitude.tolist(),
            ),
            orientation=orientation,
            demonstration=self.demonstration,
        )

    @classmethod
    def from_file(cls, data: SkillFile) -> Skill:
        """The skill a file describes."""
        params = data.parameters
        duration = data.demonstration.duration
        position = PositionDMP(
            params,
            np.array(data.position.weights),
            np.array(data.position.start),
            np.array(data.position.goal),
            duration,
            np.array(data.position.amplitude),
        )
        orientation = None
        if data.orientation is not None:
            orientation = OrientationDMP(
                params,
                np.array(data.orientation.weights),
                np.array(data.orientation.start_rotation),
                np.array(data.orientation.goal_rotation),
                duration,
            )
        return cls(data.name, position, orientation, data.demonstration)


def _hold(values: FloatArray, n: int) -> FloatArray:
    """values padded to n rows by repeating the last (a converged rollout stays put)."""
    if len(values) >= n:
        return values[:n]
    return np.concatenate([values, np.repeat(values[-1:], n - len(values), axis=0)])


def _slerp(R0: FloatArray, R1: FloatArray, s: FloatArray) -> FloatArray:
    """R0 exp(s log(R0^T R1)) for each s, by Rodrigues' formula on all of them at once (an
    exp3 per sample took 15 ms of a 1500-sample rollout)."""
    w = pin.log3(R0.T @ R1)
    angle = float(np.linalg.norm(w))
    if angle < 1e-12:
        return np.repeat(R0[None], len(s), axis=0)
    K = pin.skew(w / angle)
    theta = np.asarray(s, dtype=float) * angle
    sin, versine = np.sin(theta)[:, None, None], (1.0 - np.cos(theta))[:, None, None]
    return np.asarray(R0 + sin * (R0 @ K) + versine * (R0 @ K @ K))


def save_skill(skill: Skill, path: Path) -> Path:
    """Write the skill file (JSON, exact floats) atomically."""
    write_atomically(path, json.dumps(skill.to_file().model_dump(mode="json"), indent=1) + "\n")
    return path


def load_skill(path: Path) -> Skill:
    """Read and validate a skill file; ConfigError names the file and the field."""
    try:
        data = json.loads(read_text(path))
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the skill file: {exc}") from exc
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{path}: not valid JSON: {exc}") from exc
    try:
        skill_file = SkillFile.model_validate(data)
    except ValidationError as exc:
        from robobasis.core.fileio.messages import format_validation_error

        raise ConfigError(format_validation_error(exc, str(path), SkillFile)) from exc
    expected = f"{skill_file.name}{SKILL_SUFFIX}"
    if path.name != expected:
        raise ConfigError(
            f"{path}: the skill inside is named '{skill_file.name}', so its file must be named "
            f"{expected} (rename the file, or the skill's name field)"
        )
    return Skill.from_file(skill_file)


class SkillLibrary:
    """A folder of skill files, NAME.skill.json."""

    def __init__(self, folder: Path | str = DEFAULT_LIBRARY) -> None:
        self.folder = Path(folder)

    def path_for(self, name: str) -> Path:
        return self.folder / f"{name}{SKILL_SUFFIX}"

    def names(self) -> list[str]:
        if not self.folder.is_dir():
            return []
        return sorted(p.name[: -len(SKILL_SUFFIX)] for p in self.folder.glob(f"*{SKILL_SUFFIX}"))

    def check_writable(self) -> None:
        """ConfigError now, before the work whose skills it will hold, if the folder cannot
        be written (a file, under a file, or read-only)."""
        check_output_folder(self.folder, "motion library")

    def save(self, skill: Skill, *, replace: bool) -> Path:
        """Write the skill as NAME.skill.json. Writers of the folder take turns (a lock file
        in it), leftovers of killed writes are removed, and an existing skill of that name is
        replaced only if replace (else SkillExists, naming it and the fix)."""
        self.folder.mkdir(parents=True, exist_ok=True)
        path = self.path_for(skill.name)
        with FileLock(self.folder / LOCK_NAME):
            for stale in self.folder.glob(f".*{SKILL_SUFFIX}.*.tmp"):  # no writer holds them
                stale.unlink(missing_ok=True)
            if path.exists() and not replace:
                raise SkillExists(
                    f"skill '{skill.name}' already exists ({path}); pass --force to replace "
                    "it, or teach it under another --name"
                )
            return save_skill(skill, path)

    def load(self, name_or_path: str) -> Skill:
        """A skill by name (in the library) or by path; UnknownNameError lists the names."""
        candidate = Path(name_or_path)
        path = (
            candidate
            if candidate.suffix == ".json" and candidate.is_file()
            else self.path_for(name_or_path)
        )
        if not path.is_file():
            raise UnknownNameError(f"skill (in {self.folder})", name_or_path, self.names())
        stat = path.stat()
        return _load_unchanged(path.resolve(), (stat.st_mtime_ns, stat.st_size, stat.st_ino))


@functools.lru_cache(maxsize=64)
def _load_unchanged(path: Path, stamp: tuple[int, int, int]) -> Skill:
    """The skill in path, read again only when the file's stamp (modification time, size and
    inode: a save replaces the file) changed. Shared by every library of the process: a
    behavior makes one per call, and reading and validating a file cost a reach 0.5 ms."""
    return load_skill(path)
