"""The on-disk cache of made text: one entry per set of inputs, damaged entries made again,
an unwritable folder costing only the time of making."""

from __future__ import annotations

from pathlib import Path

import pytest
from robobasis.core.fileio.cache import cache_folder, cached_text, distribution_versions


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    return tmp_path / "robobasis"


class Maker:
    """make() for cached_text that counts its calls."""

    def __init__(self, text: str) -> None:
        self.text, self.calls = text, 0

    def __call__(self) -> str:
        self.calls += 1
        return self.text


def test_the_folder_follows_xdg_cache_home(folder: Path) -> None:
    """cache_folder() is $XDG_CACHE_HOME/robobasis."""
    assert cache_folder() == folder


def test_the_same_inputs_read_the_text_made_the_first_time(folder: Path) -> None:
    """The second call with the same inputs reads the entry instead of making the text."""
    make = Maker("<robot/>\nsecond line\n")
    assert cached_text("kind", ["a", "b"], make) == make.text
    assert cached_text("kind", ["a", "b"], make) == make.text
    assert make.calls == 1
    assert len(list((folder / "kind").iterdir())) == 1


def test_other_inputs_make_their_own_entry(folder: Path) -> None:
    """Changed inputs never read an old entry, including lists that join to the same
    string."""
    first, second, third = Maker("one"), Maker("two"), Maker("three")
    assert cached_text("kind", ["ab", "c"], first) == "one"
    assert cached_text("kind", ["a", "bc"], second) == "two"
    assert cached_text("other", ["ab", "c"], third) == "three"
    assert (first.calls, second.calls, third.calls) == (1, 1, 1)


def test_a_damaged_entry_is_made_again_and_repaired(folder: Path) -> None:
    """An entry whose text no longer matches its checksum is not returned: the text is made
    again and the entry rewritten."""
    make = Maker("the text")
    cached_text("kind", ["x"], make)
    (entry,) = (folder / "kind").iterdir()
    header, _, _ = entry.read_text().partition("\n")
    entry.write_text(f"{header}\nthe teXt")
    assert cached_text("kind", ["x"], make) == "the text"
    assert make.calls == 2
    assert cached_text("kind", ["x"], make) == "the text" and make.calls == 2


def test_an_unwritable_folder_only_costs_the_making(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With the cache folder's place taken by a file, every call makes the text and none
    fails."""
    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked))
    make = Maker("text")
    assert cached_text("kind", ["x"], make) == "text"
    assert cached_text("kind", ["x"], make) == "text"
    assert make.calls == 2


def test_distribution_versions_name_each_library_or_its_absence() -> None:
    """Each name gets its installed version, or 'absent': an entry made without a library
    is never read once it is installed."""
    import numpy

    assert distribution_versions(["numpy", "no-such-distribution-xyz"]) == [
        f"numpy {numpy.__version__}",
        "no-such-distribution-xyz absent",
    ]
