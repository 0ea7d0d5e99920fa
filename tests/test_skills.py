"""Skill files and the motion library: exact round trips and clear errors."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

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


def _damaged(tmp_path: Path, change: Any, name: str = "wave.skill.json") -> Path:
    """A saved skill file with one change applied to its JSON data."""
    path = save_skill(_skill(), tmp_path / "wave.skill.json")
    data = json.loads(path.read_text())
    change(data)
    target = tmp_path / name
    target.write_text(json.dumps(data))
    return target


@pytest.mark.parametrize(
    ("rotation", "detail"),
    [
        ([[2, 0, 0], [0, 2, 0], [0, 0, 2]], "R^T R is 3 from the identity and det R = 8"),
        ([[0, 0, 0], [0, 0, 0], [0, 0, 0]], "det R = 0"),
        ([[-1, 0, 0], [0, 1, 0], [0, 0, 1]], "det R = -1"),
    ],
)
def test_rotations_must_be_rotations(tmp_path: Path, rotation: list[Any], detail: str) -> None:
    """2 I, all zeros and a reflection are refused as start rotations, naming the field."""

    def change(data: dict[str, Any]) -> None:
        data["orientation"]["start_rotation"] = rotation

    with pytest.raises(ConfigError) as info:
        load_skill(_damaged(tmp_path, change))
    assert "orientation.start_rotation" in str(info.value)
    assert "not a rotation matrix" in str(info.value) and detail in str(info.value)


def test_weights_and_durations_are_bounded(tmp_path: Path) -> None:
    """A weight of 1e308 and a demonstration lasting 1e6 s are refused with the field."""

    def huge_weight(data: dict[str, Any]) -> None:
        data["position"]["weights"][3][1] = 1e308

    with pytest.raises(
        ConfigError, match=r"position\.weights\.3\.1.*less than or equal to 1000000"
    ):
        load_skill(_damaged(tmp_path, huge_weight))

    def month(data: dict[str, Any]) -> None:
        data["demonstration"]["duration"] = 1e6

    with pytest.raises(ConfigError, match=r"demonstration\.duration.*less than or equal to 3600"):
        load_skill(_damaged(tmp_path, month))


def test_the_file_name_must_match_the_skill_name(tmp_path: Path) -> None:
    """A skill named 'wave' in other.skill.json is refused, naming both and the fix."""
    path = _damaged(tmp_path, lambda data: None, name="other.skill.json")
    with pytest.raises(ConfigError) as info:
        load_skill(path)
    assert str(info.value) == (
        f"{path}: the skill inside is named 'wave', so its file must be named wave.skill.json "
        "(rename the file, or the skill's name field)"
    )
