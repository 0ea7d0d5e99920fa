"""YAML from untrusted files: duplicate keys, alias bombs, recursive anchors and deep nesting
are refused with the line; ordinary anchors still work."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from robobasis.core.fileio import yaml_safe
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.core.tasks.sequence import load

LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
    for p, c in zip("abcdefgh", "bcdefghi", strict=True)
)


def _refused(text: str) -> str:
    with pytest.raises(yaml.MarkedYAMLError) as info:
        yaml_safe.load(text)
    return str(info.value.problem)


def test_a_duplicate_key_names_both_lines(tmp_path: Path) -> None:
    """robot: ur5 then robot: baxter is refused (it ran on the Baxter), at the second key."""
    path = tmp_path / "task.yaml"
    path.write_text("robot: ur5\nrobot: baxter\nsteps:\n  - behavior: home\n")
    with pytest.raises(SequenceInvalid) as info:
        load(path)
    assert str(info.value) == (
        f"{path}:2:1: not valid YAML: duplicate key 'robot' (first on line 1); give each key once"
    )


def test_an_alias_bomb_is_refused_before_it_expands() -> None:
    """A 9^9-value billion-laughs document of a few hundred bytes is refused, not expanded."""
    assert len(LAUGHS) < 700
    assert "its aliases expand it to more than 100000 values" in _refused(LAUGHS)


def test_a_recursive_anchor_and_deep_nesting_are_refused() -> None:
    """An anchor used inside itself, 100 nested lists, and 20000 nested lists are refused."""
    assert _refused("a: &x [1, *x]\n") == "a recursive alias (an anchor used inside itself)"
    assert _refused("[" * 100 + "]" * 100) == "nested more than 64 levels deep"
    assert "nested too deeply" in _refused("[" * 20000 + "]" * 20000)


def test_ordinary_anchors_and_merge_keys_still_load() -> None:
    """A reused anchor and a merge key give the data PyYAML gives."""
    text = "base: &b {speed_scale: 0.5}\nstep: {<<: *b, behavior: home}\nagain: *b\n"
    assert yaml_safe.load(text) == yaml.safe_load(text)


@pytest.mark.parametrize(
    ("make", "expected"),
    [
        (
            lambda p: p.write_bytes(b"\xffrobot: ur5\n"),
            "not UTF-8 text (byte 0xff at offset 0); save it as UTF-8",
        ),
        (lambda p: p.mkdir(), "a folder, not a file"),
        (lambda p: None, "no such file"),
    ],
    ids=["latin-1", "folder", "missing"],
)
def test_unreadable_task_files_are_one_line_errors(
    tmp_path: Path, make: object, expected: str
) -> None:
    """A non-UTF-8 file, a folder and a missing file each give one line with the reason."""
    path = tmp_path / "task.yaml"
    make(path)  # type: ignore[operator]
    with pytest.raises(SequenceInvalid) as info:
        load(path)
    assert str(info.value) == f"{path}:1:1: {expected}"
