"""Results and skill files are written atomically: a crash leaves the old file whole."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from robobasis.core.fileio.atomic import write_atomically


def test_a_crash_before_the_rename_leaves_the_old_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """os.replace failing (the crash point) keeps the old content and leaves no temporary."""
    path = tmp_path / "results.json"
    write_atomically(path, '{"old": true}\n')

    def crash(src: str, dst: str) -> None:
        raise OSError("power lost")

    monkeypatch.setattr("os.replace", crash)
    with pytest.raises(OSError, match="power lost"):
        write_atomically(path, '{"new": true, "half": ')
    assert path.read_text() == '{"old": true}\n'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.json"]


def test_the_new_content_appears_whole(tmp_path: Path) -> None:
    """A successful write replaces the file in one step."""
    path = tmp_path / "skill.json"
    write_atomically(path, "a" * 100_000)
    assert path.read_text() == "a" * 100_000 and os.path.getsize(path) == 100_000
