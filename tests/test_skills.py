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
from robobasis.core.learning.skills import (
    Skill,
    SkillExists,
    SkillLibrary,
    load_skill,
    save_skill,
)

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
    path = library.save(_skill(), replace=False)
    assert library.names() == ["wave"]
    assert library.load("wave").name == "wave" and library.load(str(path)).name == "wave"
    with pytest.raises(UnknownNameError, match=r"unknown skill .* 'wav'; available: wave"):
        library.load("wav")


def test_writes_are_atomic_and_leave_no_temporary_files(tmp_path: Path) -> None:
    """Saving twice replaces the file whole; no temporary file remains; mode follows umask."""
    library = SkillLibrary(tmp_path)
    library.save(_skill(), replace=False)
    library.save(_skill(), replace=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == [".library.lock", "wave.skill.json"]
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


def test_an_existing_skill_is_replaced_only_when_asked(tmp_path: Path) -> None:
    """A second save of 'wave' without replace is refused naming the file and the fix, and
    the first skill is kept byte for byte."""
    library = SkillLibrary(tmp_path)
    path = library.save(_skill(), replace=False)
    before = path.read_bytes()
    with pytest.raises(SkillExists) as info:
        library.save(Skill.fit("wave", T, X, None, teacher="ur5"), replace=False)
    assert str(info.value) == (
        f"skill 'wave' already exists ({path}); pass --force to replace it, or teach it under "
        "another --name"
    )
    assert path.read_bytes() == before


def test_concurrent_writers_take_turns_and_one_is_refused(tmp_path: Path) -> None:
    """Two threads saving 'wave' at once: one writes it, the other is told it exists."""
    import threading

    library, barrier = SkillLibrary(tmp_path), threading.Barrier(2)
    outcomes: list[str] = []

    def teach() -> None:
        barrier.wait()
        try:
            library.save(_skill(), replace=False)
            outcomes.append("saved")
        except SkillExists:
            outcomes.append("exists")

    threads = [threading.Thread(target=teach) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert sorted(outcomes) == ["exists", "saved"]
    assert load_skill(tmp_path / "wave.skill.json").name == "wave"


def test_leftovers_of_killed_writes_are_removed(tmp_path: Path) -> None:
    """A .NAME.skill.json.*.tmp left by a killed write is gone after the next save."""
    stale = tmp_path / ".wave.skill.json.k3j2.tmp"
    stale.write_text("{half")
    SkillLibrary(tmp_path).save(_skill(), replace=False)
    assert not stale.exists()


@pytest.mark.parametrize("name", ["a/b", "..", ".hidden", "", "x" * 101, "wävé", "a b"])
def test_skill_names_are_portable_file_names(name: str) -> None:
    """'/', '..', a leading dot, empty, 101 characters, non-ASCII and spaces are refused."""
    with pytest.raises(ValueError, match="use 1 to 100 ASCII letters, digits"):
        Skill.fit(name, T, X, None, teacher="hp3jc")


def test_orientation_interpolation_is_the_per_sample_exponential() -> None:
    """The vectorised slerp equals R0 exp3(s log3(R0^T R1)) sample by sample (1e-12), and a
    rotation to itself stays put."""
    import pinocchio as pin
    from robobasis.core.learning.skills import _slerp

    rng = np.random.default_rng(7)
    s = np.linspace(0.0, 1.0, 50)
    for _ in range(5):
        R0, R1 = pin.exp3(rng.normal(size=3)), pin.exp3(rng.normal(size=3))
        w = pin.log3(R0.T @ R1)
        expected = np.array([R0 @ pin.exp3(si * w) for si in s])
        assert np.abs(_slerp(R0, R1, s) - expected).max() < 1e-12
    assert np.array_equal(_slerp(R0, R0, s), np.repeat(R0[None], len(s), axis=0))


def test_a_skill_is_read_again_only_when_its_file_changed(tmp_path: Path) -> None:
    """Libraries made anew (one per behavior call) share one reading of an unchanged file;
    a replaced skill, or a file edited in place, is read again."""
    SkillLibrary(tmp_path).save(_skill(), replace=False)
    first = SkillLibrary(tmp_path).load("wave")
    assert SkillLibrary(tmp_path).load("wave") is first
    assert SkillLibrary(tmp_path).load(str(tmp_path / "wave.skill.json")) is first
    SkillLibrary(tmp_path).save(Skill.fit("wave", T, X, None, teacher="ur5"), replace=True)
    replaced = SkillLibrary(tmp_path).load("wave")
    assert replaced.demonstration.teacher == "ur5" and replaced.orientation is None
    path = tmp_path / "wave.skill.json"
    data = json.loads(path.read_text())
    data["demonstration"]["teacher"] = "baxter"
    path.write_text(json.dumps(data))  # in place: same inode, new size and time
    assert SkillLibrary(tmp_path).load("wave").demonstration.teacher == "baxter"
