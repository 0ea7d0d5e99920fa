"""Teaching from joint files: CSV and NPY, timed or not, sparse pendant waypoints."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from robobasis.core.errors import ConfigError
from robobasis.core.learning.skills import SkillLibrary
from robobasis.core.learning.teach import densify_waypoints, read_joint_file, teach

from robobasis.cli import main


def test_csv_with_header_and_time_column(tmp_path: Path) -> None:
    """A header line is skipped; a leading time column is recognised."""
    path = tmp_path / "demo.csv"
    path.write_text("t,q1,q2\n0,0,0\n0.5,0.1,0.2\n1.0,0.2,0.4\n")
    times, joints = read_joint_file(path, 2)
    assert times is not None
    assert np.allclose(times, [0, 0.5, 1.0]) and joints.shape == (3, 2)


def test_npy_without_time_and_degrees(tmp_path: Path) -> None:
    """An N x dof array in degrees is read as radians, without times."""
    path = tmp_path / "demo.npy"
    np.save(path, np.array([[0.0, 90.0], [45.0, 0.0]]))
    times, joints = read_joint_file(path, 2, degrees=True)
    assert times is None and np.allclose(joints, [[0, np.pi / 2], [np.pi / 4, 0]])


def test_wrong_columns_name_the_file_and_the_expectation(tmp_path: Path) -> None:
    """A file with the wrong number of columns says how many were expected."""
    path = tmp_path / "demo.csv"
    path.write_text("0 1 2 3\n")
    with pytest.raises(ConfigError, match=r"demo.csv: expected 6 joint columns \(or time plus 6\)"):
        read_joint_file(path, 6)


def test_waypoints_are_joined_within_the_limits(connected: Any) -> None:
    """Sparse waypoints become rest-to-rest moves that respect velocity limits."""
    robot = connected("hp3jc")
    waypoints = np.radians([[0, 0, 0, 0, -90, 0], [45, -20, 10, 0, -90, 0], [90, 0, 0, 0, -90, 0]])
    times, joints = densify_waypoints(robot, waypoints)
    speeds = np.abs(np.diff(joints, axis=0) / np.diff(times)[:, None])
    assert np.all(speeds <= robot.model.limits.velocity * 1.001)
    assert np.allclose(joints[-1], waypoints[-1])


def test_out_of_limit_demonstration_is_refused(connected: Any) -> None:
    """A demonstration leaving the teacher's limits names the sample and the joint."""
    robot = connected("hp3jc")
    joints = np.zeros((5, 6))
    joints[3, 1] = 3.0
    with pytest.raises(ConfigError, match="sample 4 is outside hp3jc's limits: joint_l = 3"):
        teach(robot, np.linspace(0, 1, 5), joints, "bad")


def test_teach_command_writes_a_skill(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`robobasis teach` from Table-3.2-like pendant waypoints writes a loadable skill file."""
    joints = tmp_path / "pendant.csv"
    joints.write_text("# degrees\n-90 0 0 0 -90 0\n0 -40 20 0 -90 0\n45 -20 10 0 -90 0\n")
    code = main(
        [
            "teach",
            "hp3jc",
            "--joints",
            str(joints),
            "--name",
            "sweep",
            "--waypoints",
            "--deg",
            "--library",
            str(tmp_path / "lib"),
            "--json",
        ]
    )
    assert code == 0
    skill = SkillLibrary(tmp_path / "lib").load("sweep")
    assert skill.demonstration.teacher == "hp3jc" and skill.orientation is not None
    assert '"reproduction_rms_m"' in capsys.readouterr().out
