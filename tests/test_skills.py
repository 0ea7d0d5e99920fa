"""Skill files and the motion library: exact round trips and clear errors."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from robobasis.benchmarks.dmp import demonstration
from robobasis.core.errors import ConfigError, UnknownNameError
from robobasis.core.learning.skills import Skill, SkillLibrary, load_skill, save_skill

T, X = demonstration()


def _skill() -> Skill:
    rotations = np.array([pin.exp3(np.array([0.0, 0.0, 0.4 * t / T[-1]])) for t in T])
    return Skill.fit("wave", T, X, rotations, teacher="hp3jc")


def test_save_and_load_give_bit_identical_rollouts(tmp_path: Path) -> None:
    """A skill written and read back rolls out to exactly the same numbers."""
    skill = _skill()
    loaded = load_skill(save_skill(skill, tmp_path / "wave.skill.json"))
    start = pin.SE3(pin.exp3(np.array([0.1, 0.0, 0.0])), np.array([0.3, 0.1, 0.2]))
    a = skill.rollout(start, [0.5, 0.0, 0.3], pin.exp3(np.array([0.0, 0.3, 0.0])))
    b = loaded.rollout(start, [0.5, 0.0, 0.3], pin.exp3(np.array([0.0, 0.3, 0.0])))
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.rotations, b.rotations)
    assert loaded.demonstration.teacher == "hp3jc" and loaded.demonstration.samples == len(T)


def test_file_is_versioned_and_validated(tmp_path: Path) -> None:
    """A file with another version, or weights of the wrong size, names the field."""
    path = save_skill(_skill(), tmp_path / "wave.skill.json")
    data = json.loads(path.read_text())
    data["version"] = 2
    path.write_text(json.dumps(data))
    with pytest.raises(ConfigError, match=r"wave\.skill\.json: version"):
        load_skill(path)
    data["version"] = 1
    data["position"]["weights"] = data["position"]["weights"][:10]
    path.write_text(json.dumps(data))
    with pytest.raises(ConfigError, match="n_kernels = 50 rows"):
        load_skill(path)
    path.write_text("{not json")
    with pytest.raises(ConfigError, match="not valid JSON"):
        load_skill(path)


def test_library_lookup_by_name_or_path(tmp_path: Path) -> None:
    """Skills are found by name or by path; an unknown name lists the library's skills."""
    library = SkillLibrary(tmp_path)
    path = library.save(_skill())
    assert library.names() == ["wave"]
    assert library.load("wave").name == "wave" and library.load(str(path)).name == "wave"
    with pytest.raises(UnknownNameError, match=r"unknown skill .* 'wav'; available: wave"):
        library.load("wav")


def test_writes_are_atomic_and_leave_no_temporary_files(tmp_path: Path) -> None:
    """Saving twice replaces the file whole; no temporary file remains; mode follows umask."""
    library = SkillLibrary(tmp_path)
    library.save(_skill())
    library.save(_skill())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["wave.skill.json"]
    umask = os.umask(0)
    os.umask(umask)
    assert (tmp_path / "wave.skill.json").stat().st_mode & 0o777 == 0o666 & ~umask
