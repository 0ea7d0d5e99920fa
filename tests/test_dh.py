"""DH tables: the chain's transforms, and the URDF that Pinocchio and pybullet load."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pybullet
import pytest
from pydantic import ValidationError
from robobasis.core.framework.adapter import DHAdapter
from robobasis.core.kinematics import dh
from robobasis.core.kinematics.dh import dh_forward_kinematics, dh_to_urdf
from robobasis.core.kinematics.model import RobotModel
from robobasis.schemas.dh import DHJoint, DHTable


def _table(convention: str) -> DHTable:
    rows = [
        (0.3, 0.4, 0.1, -1.2),
        (-0.5, 0.0, 0.35, 0.0),
        (0.2, 0.1, 0.05, 1.57),
        (0.0, -0.3, 0.0, 0.7),
    ]
    return DHTable(
        convention=convention,
        joints=[
            DHJoint(
                name=f"j{i}",
                theta_offset=o,
                d=d,
                a=a,
                alpha=al,
                lower=-3,
                upper=3,
                velocity=1,
                effort=5,
            )
            for i, (o, d, a, al) in enumerate(rows)
        ],
    )


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_urdf_model_matches_the_dh_product(convention: str, rng: np.random.Generator) -> None:
    """FK of the generated URDF equals the product of the DH transforms (1e-12)."""
    table = _table(convention)
    model = RobotModel.from_urdf(dh_to_urdf(table, "arm"), table.base_frame, table.tool_frame)
    for _ in range(50):
        q = rng.uniform(-3, 3, 4)
        assert np.allclose(model.fk(q).homogeneous, dh_forward_kinematics(table, q), atol=1e-12)


def test_standard_convention_follows_the_thesis_equation_2_1() -> None:
    """One standard row is Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha), thesis Eq. 2.1."""
    joint = DHJoint(
        name="j", theta_offset=0.0, d=0.2, a=0.3, alpha=0.4, lower=-1, upper=1, velocity=1, effort=1
    )
    th, d, a, al = 0.5, 0.2, 0.3, 0.4
    expected = np.array(
        [
            [
                math.cos(th),
                -math.sin(th) * math.cos(al),
                math.sin(th) * math.sin(al),
                a * math.cos(th),
            ],
            [
                math.sin(th),
                math.cos(th) * math.cos(al),
                -math.cos(th) * math.sin(al),
                a * math.sin(th),
            ],
            [0, math.sin(al), math.cos(al), d],
            [0, 0, 0, 1],
        ]
    )
    table = DHTable(joints=[joint])
    assert np.allclose(dh_forward_kinematics(table, [th]), expected)


def test_generated_urdf_loads_in_pybullet_with_the_same_joints(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """pybullet loads the generated URDF: same movable joints, limits, positive masses."""
    table = _table("standard")
    path = tmp_path / "arm.urdf"
    path.write_text(dh_to_urdf(table, "arm"))
    client = pybullet.connect(pybullet.DIRECT)
    try:
        body = pybullet.loadURDF(str(path), useFixedBase=True, physicsClientId=client)
        infos = [
            pybullet.getJointInfo(body, i, physicsClientId=client)
            for i in range(pybullet.getNumJoints(body, physicsClientId=client))
        ]
        movable = [info for info in infos if info[2] == pybullet.JOINT_REVOLUTE]
        assert [info[1].decode() for info in movable] == ["j0", "j1", "j2", "j3"]
        assert all(info[8] == -3 and info[9] == 3 for info in movable)
        masses = [
            pybullet.getDynamicsInfo(body, i, physicsClientId=client)[0] for i in range(len(infos))
        ]
        assert all(m > 0 for m in masses[: len(movable)])
    finally:
        pybullet.disconnect(client)


def test_dh_adapter_builds_a_model() -> None:
    """DHAdapter is the public way to define a robot from a DH table."""
    adapter = DHAdapter("arm4", _table("modified"))
    assert adapter.model().dof == 4
    assert adapter.model() is adapter.model()


def test_limits_must_be_ordered() -> None:
    """A joint with lower >= upper is rejected, naming the joint."""
    with pytest.raises(
        ValidationError, match=r"joint 'j': lower limit 1\.0 must be below upper 0\.5"
    ):
        DHJoint(name="j", d=0, a=0, alpha=0, lower=1.0, upper=0.5, velocity=1, effort=1)


def test_joint_names_must_be_unique() -> None:
    """Repeated joint names are rejected, listing the repeats."""
    j = DHJoint(name="j", d=0, a=0, alpha=0, lower=-1, upper=1, velocity=1, effort=1)
    with pytest.raises(ValidationError, match="repeated: j"):
        DHTable(joints=[j, j])


def test_non_finite_values_are_rejected() -> None:
    """NaN or infinite DH values are rejected at validation."""
    with pytest.raises(ValidationError, match="finite"):
        DHJoint(name="j", d=float("nan"), a=0, alpha=0, lower=-1, upper=1, velocity=1, effort=1)


def test_tool_offset_is_applied_after_the_last_frame(rng: np.random.Generator) -> None:
    """tool_offset moves the tool frame in both the URDF and the DH product."""
    from robobasis.schemas.pose import Pose

    table = _table("standard").model_copy(
        update={"tool_offset": Pose(position=(0.0, 0.0, 0.1), quaternion_xyzw=(1.0, 0.0, 0.0, 0.0))}
    )
    plain = _table("standard")
    model = RobotModel.from_urdf(dh_to_urdf(table, "arm"), table.base_frame, table.tool_frame)
    for _ in range(10):
        q = rng.uniform(-3, 3, 4)
        with_offset = dh_forward_kinematics(table, q)
        assert np.allclose(model.fk(q).homogeneous, with_offset, atol=1e-12)
        expected = dh_forward_kinematics(plain, q) @ np.diag([1.0, -1.0, -1.0, 1.0])
        expected[:3, 3] = dh_forward_kinematics(plain, q)[:3, :3] @ [0, 0, 0.1] + expected[:3, 3]
        assert np.allclose(with_offset, expected, atol=1e-12)


def test_the_urdf_comes_from_the_cache_once_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """dh_to_urdf writes yourdfpy's text once; the next call reads the same text back without
    writing, and a changed table gets its own URDF, not the cached one."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    table = _table("standard")
    written = dh._written_urdf(table, "arm")
    calls: list[str] = []

    def write(table: DHTable, name: str) -> str:
        calls.append(name)
        return written

    monkeypatch.setattr(dh, "_written_urdf", write)
    assert dh_to_urdf(table, "arm") == written and calls == ["arm"]
    assert dh_to_urdf(table, "arm") == written and calls == ["arm"]
    monkeypatch.undo()
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    joints = [table.joints[0].model_copy(update={"upper": 2.5}), *table.joints[1:]]
    changed = dh_to_urdf(table.model_copy(update={"joints": joints}), "arm")
    assert changed != written and 'upper="2.5"' in changed


def test_a_cached_dh_robot_is_built_without_yourdfpy(tmp_path: Path) -> None:
    """With its URDF cached, building the HP3JC's model (as `robobasis robots` does) imports
    neither yourdfpy nor trimesh: 0.7-1.8 s of every such process before."""
    probe = (
        "import sys\n"
        "from robobasis.core.framework.registry import RobotRegistry\n"
        "RobotRegistry.load(None).robot('hp3jc')\n"
        "print(sorted(m for m in ('yourdfpy', 'trimesh') if m in sys.modules))\n"
    )
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}
    runs = [
        subprocess.run(
            [sys.executable, "-c", probe], capture_output=True, text=True, env=env, timeout=120
        )
        for _ in range(2)
    ]
    assert all(run.returncode == 0 for run in runs), runs[-1].stderr
    assert [run.stdout.split() for run in runs] == [["['trimesh',", "'yourdfpy']"], ["[]"]]
