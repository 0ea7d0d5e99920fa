"""Bounds on requests: a value above its bound is refused naming the value, the bound and the
environment variable that moves it; nothing is clipped."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from robobasis.behaviors.find_colored_object import load_cloud
from robobasis.core.bounds import MAX_WORKERS, BoundExceeded
from robobasis.core.errors import ConfigError
from robobasis.core.fileio.reading import check_file_size, read_text
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.core.tasks.sequence import load
from robobasis.core.tasks.sweep_points import load_spec


def test_a_value_above_its_bound_names_both_and_the_variable() -> None:
    """64 workers pass, 65 are refused with the subject, the value, the bound and the fix."""
    MAX_WORKERS.check(64, "workers")
    with pytest.raises(BoundExceeded) as info:
        MAX_WORKERS.check(65, "workers")
    assert str(info.value) == (
        "workers: 65 workers, above the bound of 64 workers; set ROBOBASIS_MAX_WORKERS to "
        "allow more"
    )


def test_the_environment_moves_a_bound_and_a_bad_value_is_a_config_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """ROBOBASIS_MAX_WORKERS=128 allows 100 workers; 'many' is refused, naming the variable."""
    monkeypatch.setenv("ROBOBASIS_MAX_WORKERS", "128")
    MAX_WORKERS.check(100, "workers")
    monkeypatch.setenv("ROBOBASIS_MAX_WORKERS", "many")
    with pytest.raises(ConfigError, match="ROBOBASIS_MAX_WORKERS='many': expected a positive"):
        MAX_WORKERS.check(1, "workers")


def test_an_oversized_input_file_is_refused_before_it_is_read(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A task file larger than the file bound is refused, naming the file and its size."""
    monkeypatch.setenv("ROBOBASIS_MAX_FILE_BYTES", "100")
    path = tmp_path / "task.yaml"
    path.write_text("robot: ur5\nsteps:\n" + "  - behavior: home\n" * 20)
    with pytest.raises(
        BoundExceeded,
        match=rf"{path}: 398 bytes, above the bound of 100 bytes; set ROBOBASIS_MAX_FILE_BYTES",
    ):
        read_text(path)
    with pytest.raises(SequenceInvalid, match=r"task\.yaml:1:1: 398 bytes, above the bound"):
        load(path)


def test_an_npz_is_bounded_by_its_unpacked_size(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A small compressed .npz that unpacks to 8 MB is refused under a 1 MB bound."""
    path = tmp_path / "cloud.npz"
    np.savez_compressed(path, cloud=np.zeros((1_000_000, 1)))
    assert path.stat().st_size < 1_000_000
    monkeypatch.setenv("ROBOBASIS_MAX_FILE_BYTES", "1000000")
    with pytest.raises(BoundExceeded, match=r"cloud\.npz \(unpacked\): 8\d{6} bytes"):
        check_file_size(path)


def test_sweep_grids_and_point_clouds_are_bounded(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A 2 x 3 x 3 sweep above a 10-point bound, and a 50-point cloud above a 10-point bound,
    are refused naming the file."""
    monkeypatch.setenv("ROBOBASIS_MAX_SWEEP_POINTS", "10")
    monkeypatch.setenv("ROBOBASIS_MAX_CLOUD_POINTS", "10")
    spec = tmp_path / "sweep.yaml"
    spec.write_text("behavior: home\nrobots: [ur5, baxter]\ngrid: {x: [1, 2, 3], y: [1, 2, 3]}\n")
    with pytest.raises(BoundExceeded, match=r"sweep\.yaml: robots x grid: 18 points"):
        load_spec(spec)
    cloud = tmp_path / "cloud.npy"
    np.save(cloud, np.zeros((50, 6)))
    with pytest.raises(BoundExceeded, match=r"cloud_file .*cloud\.npy: 50 points, above the bound"):
        load_cloud(str(cloud))
