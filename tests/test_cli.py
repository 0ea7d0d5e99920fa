"""The command line: JSON outputs, and one-line errors with the valid choices."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from robobasis.core.framework.registry import RobotRegistry

from robobasis.cli import main


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_robots_json_lists_dof_joints_and_limits(capsys: pytest.CaptureFixture[str]) -> None:
    """`robots --json` gives each robot's DoF, joint names and limits, and the failures."""
    code, out, _ = _run(capsys, "robots", "--json")
    data = json.loads(out)
    assert code == 0 and data["failed"] == []
    by_name = {r["name"]: r for r in data["robots"]}
    assert by_name["baxter"]["dof"] == 7
    assert by_name["ur5"]["joints"][0]["name"] == "shoulder_pan_joint"
    assert by_name["ur5"]["ik_solver"] == "URAnalyticIK"
    assert all(j["lower"] < j["upper"] for r in data["robots"] for j in r["joints"])


def test_fk_json_matches_the_model(
    capsys: pytest.CaptureFixture[str], registry: RobotRegistry
) -> None:
    """`fk ROBOT Q... --json` prints position, quaternion_xyzw and rotation rows."""
    q = [0.1, -1.2, 1.0, -0.4, 0.3, 0.2]
    code, out, _ = _run(capsys, "fk", "ur5", *map(str, q), "--json")
    data = json.loads(out)
    pose = registry.robot("ur5").model.fk(q)
    assert code == 0
    assert np.allclose(data["position"], pose.translation)
    assert np.allclose(data["rotation"], pose.rotation)
    assert math.isclose(sum(v * v for v in data["quaternion_xyzw"]), 1.0)


def test_fk_degrees(capsys: pytest.CaptureFixture[str]) -> None:
    """--deg reads degrees: Table 3.2 step 1 gives Table 3.3 step 1 (0, -0.405, 0.447) m."""
    code, out, _ = _run(capsys, "fk", "hp3jc", "-90", "0", "0", "0", "0", "0", "--deg", "--json")
    assert code == 0
    assert np.allclose(json.loads(out)["position"], [0.0, -0.405, 0.447], atol=1e-6)


def test_ik_json_round_trip(capsys: pytest.CaptureFixture[str], registry: RobotRegistry) -> None:
    """`ik ... --json` solves an FK pose and reports the contract's keys."""
    robot = registry.robot("baxter")
    pose = robot.model.fk(robot.home)
    from robobasis.core.kinematics.frames import matrix_to_quaternion_xyzw

    quat = matrix_to_quaternion_xyzw(pose.rotation)
    code, out, _ = _run(
        capsys,
        "ik",
        "baxter",
        "--position",
        *map(str, pose.translation),
        "--quaternion-xyzw",
        *map(str, quat),
        "--json",
    )
    data = json.loads(out)
    assert code == 0 and data["success"] and data["reason"] == "converged"
    assert set(data) >= {"success", "joints", "position_error", "rotation_error", "reason"}
    assert np.allclose(robot.model.fk(data["joints"]).translation, pose.translation, atol=1e-6)


def test_ik_unreachable_exits_non_zero(capsys: pytest.CaptureFixture[str]) -> None:
    """An unreachable target prints the failure and exits 1."""
    code, out, _ = _run(capsys, "ik", "hp3jc", "--position", "3", "0", "0", "--json")
    assert code == 1 and json.loads(out)["reason"].startswith("unreachable")


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (
            ["fk", "ur10", "0"],
            "robobasis fk: error: unknown robot 'ur10'; available: baxter, hp3jc, ur5",
        ),
        (["fk", "ur5", "0", "1"], "robobasis fk: error: ur5 has 6 joints (shoulder_pan_joint"),
        (["fk", "ur5", "a"], "robobasis fk: error: argument Q: invalid float value: 'a'"),
        (
            ["bench", "fly"],
            "robobasis bench: error: argument suite: invalid choice: 'fly' "
            "(choose from 'ik', 'dmp', 'transfer', 'vision', 'sweep')",
        ),
        (
            ["ik", "ur5", "--position", "0", "0", "0", "--quaternion-xyzw", "0", "0", "0", "0"],
            "robobasis ik: error: --quaternion-xyzw: quaternion [0.0, 0.0, 0.0, 0.0] has no "
            "direction",
        ),
        (["walk"], "robobasis: error: argument command: invalid choice: 'walk'"),
    ],
)
def test_bad_arguments_give_one_line_and_a_non_zero_status(
    capsys: pytest.CaptureFixture[str], argv: list[str], expected: str
) -> None:
    """Each bad argument gives exactly one stderr line naming it (and the choices)."""
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = int(exc.code or 0)
    err = capsys.readouterr().err
    assert code != 0
    assert err.count("\n") == 1 and err.startswith(expected), err
