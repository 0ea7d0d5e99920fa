"""Mistakes a new robot's author makes, each caught at registration with the fix in the
message: ambiguous or offset tool frames, package folders, locked joints, hook names,
duplicate names, degrees, homes; and what `robobasis robots` shows of what is not in use."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from pydantic import ValidationError
from robobasis.adapters.hp3jc.dh_table import hp3jc_dh_table
from robobasis.core.errors import UnknownNameError
from robobasis.core.framework.adapter import DHAdapter, RobotAdapter, UrdfAdapter
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.framework.plugins import LOAD_ORDER, load_plugins
from robobasis.core.kinematics.errors import ModelError
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.robot_data import example_robot_data_share, example_robot_urdf
from robobasis.core.kinematics.urdf_text import with_negligible_inertials
from robobasis.schemas.dh import DHJoint
from robobasis.schemas.plugins_config import AdapterTable

UR5 = "ur_description/urdf/ur5_robot.urdf"
UR5_HOME = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0]

TWO_NAMES = """<robot name="twin">
  <link name="base"/>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"
    ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool0"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
  <joint name="tool0" type="fixed"><parent link="arm"/><child link="tool0"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/></joint>
</robot>"""
"""A link and a joint both called tool0, as some vendors' URDFs have."""


def test_a_tool_frame_shared_by_a_joint_and_a_link_is_the_link() -> None:
    """No raw 'Several frames match the filter': the link of that name is the tool."""
    model = RobotModel.from_urdf(TWO_NAMES, "base", "tool0")
    assert np.allclose(model.fk(np.array([np.pi / 2])).translation, [0.0, 0.3, 0.0])


def test_a_tool_offset_moves_the_tool_point_without_a_urdf_copy() -> None:
    """tool_offset adds the frame tool0_offset: its pose is tool0's times the offset."""
    offset = pin.SE3(pin.utils.rotate("y", np.pi / 2), np.array([0.0, 0.0, 0.12]))
    plain = UrdfAdapter("plain", example_robot_urdf(UR5), "base_link", "tool0").model()
    shifted = UrdfAdapter(
        "shifted", example_robot_urdf(UR5), "base_link", "tool0", tool_offset=offset
    ).model()
    q = np.array(UR5_HOME)
    assert shifted.tool_frame == "tool0_offset"
    assert np.allclose((plain.fk(q) * offset).homogeneous, shifted.fk(q).homogeneous)


def test_urdf_text_resolves_meshes_in_the_package_folders_given() -> None:
    """A URDF given as text finds package:// meshes in package_dirs; without them the error
    says to pass them."""
    text = example_robot_urdf(UR5).read_text()
    with pytest.raises(ModelError, match=r"cannot resolve package://.*: pass package_dirs"):
        UrdfAdapter("text_ur5", text, "base_link", "tool0").model()
    adapter = UrdfAdapter(
        "text_ur5", text, "base_link", "tool0", package_dirs=[example_robot_data_share()]
    )
    assert adapter.model().dof == 6


def test_an_unknown_locked_joint_is_named_with_the_joints() -> None:
    """A misspelt name in locked_values is an error listing the URDF's joints."""
    adapter = UrdfAdapter(
        "ur5_locked",
        example_robot_urdf(UR5),
        "base_link",
        "tool0",
        joints=["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint"],
        locked_values={"wrist_1_jiont": 0.5},
    )
    with pytest.raises(UnknownNameError) as caught:
        adapter.model()
    assert "unknown joint in locked_values 'wrist_1_jiont'; available: " in str(caught.value)
    assert "wrist_1_joint" in str(caught.value)


def _plugin_file(tmp_path: Path, body: str) -> Path:
    path = tmp_path / "arm.py"
    path.write_text(
        "from robobasis import UrdfAdapter, hookimpl\n"
        "from robobasis.core.kinematics.robot_data import example_robot_urdf\n\n" + body
    )
    return path


def _failures(tmp_path: Path, body: str) -> list[str]:
    from robobasis.schemas.plugins_config import PluginSources

    _plugin_file(tmp_path, body)
    loaded = load_plugins(PluginSources(files=["arm.py"]), base_dir=tmp_path)
    return [f.reason for f in loaded.failures if f.name.endswith("arm.py")]


def test_a_misspelt_hook_name_is_reported_with_the_right_one(tmp_path: Path) -> None:
    """robobasis_adapter (no s) would never be called: the load says so and names the hook."""
    reasons = _failures(tmp_path, "@hookimpl\ndef robobasis_adapter():\n    return []\n")
    assert reasons == [
        "robobasis_adapter is not a robobasis hook, so it is never called (did you mean "
        "robobasis_adapters? hooks: robobasis_adapters, robobasis_behavior_override, "
        "robobasis_behaviors, robobasis_executors)"
    ]


def test_a_hook_without_hookimpl_is_reported(tmp_path: Path) -> None:
    """A correctly named hook without the marker is ignored by pluggy: the load says so."""
    reasons = _failures(tmp_path, "def robobasis_adapters():\n    return []\n")
    assert reasons == [
        "robobasis_adapters is not marked @hookimpl (from robobasis import hookimpl), so it "
        "is never called"
    ]


def _twin(description: str) -> RobotAdapter:
    return UrdfAdapter(
        "twin",
        example_robot_urdf(UR5),
        "base_link",
        "tool0",
        home=UR5_HOME,
        description=description,
    )


def test_two_plugins_with_one_adapter_name_keep_the_first() -> None:
    """The first plugin loaded keeps the name and stays usable; the second is rejected by
    its own name, with the load order in the message."""

    class First:
        @hookimpl
        def robobasis_adapters(self) -> list[RobotAdapter]:
            return [_twin("the first")]

    class Second:
        @hookimpl
        def robobasis_adapters(self) -> list[RobotAdapter]:
            return [_twin("the second")]

    first, second = First(), Second()
    first.__name__, second.__name__ = "first", "second"  # type: ignore[attr-defined]
    loaded = load_plugins(extra=[first, second])
    assert loaded.adapters["twin"].description == "the first"
    (failure,) = [f for f in loaded.failures if "twin" in f.reason]
    assert failure.name == "second"
    assert failure.reason == (
        "adapter name 'twin' is already provided by registered directly, which loaded first "
        f"and keeps it (order: {LOAD_ORDER}); this one is ignored: rename it"
    )


def _joint(**change: float) -> dict[str, Any]:
    base = {"name": "j", "d": 0.3, "a": 0.2, "alpha": 1.5707963, "lower": -3.0, "upper": 3.0}
    return {**base, "velocity": 2.0, "effort": 10.0, **change}


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"alpha": 90.0}, "alpha 90 is more than a turn; it looks like degrees: give radians"),
        ({"theta_offset": -180.0}, "theta_offset -180 is more than a turn; it looks like"),
        ({"lower": -10.0, "upper": 10.0}, "limits [-10, 10] look like degrees: give radians"),
        ({"lower": -170.0, "upper": 170.0}, "([-2.9671, 2.9671])"),
    ],
)
def test_dh_values_in_degrees_are_refused(change: dict[str, float], expected: str) -> None:
    """Angles beyond a turn, and whole-number limits of 10 to 360, read as degrees."""
    with pytest.raises(ValidationError, match=re.escape(expected)):
        DHJoint.model_validate(_joint(**change))


def test_urdf_limits_in_whole_degrees_are_refused() -> None:
    """A URDF joint limited to +-10 (degrees meant, 10 rad read): its plugin fails with the
    radians to give; +-2 pi rad, as the UR5's, is fine."""
    xml = TWO_NAMES.replace('lower="-3" upper="3"', 'lower="-10" upper="10"')
    reason = _registration(UrdfAdapter("deg_arm", xml, "base", "tool0", description="degrees"))
    assert "joint 'j1': position limits [-10, 10] look like degrees: give radians" in reason


def test_dh_values_in_radians_pass() -> None:
    """Real radians (the HP3JC's table) and a +-9 rad limit are not taken for degrees."""
    hp3jc_dh_table()
    DHJoint.model_validate(_joint(lower=-9.0, upper=9.0))


def _registration(adapter: RobotAdapter) -> str:
    class Plugin:
        @hookimpl
        def robobasis_adapters(self) -> list[RobotAdapter]:
            return [adapter]

    loaded = load_plugins(extra=[Plugin()], entry_points=False)
    (failure,) = [f for f in loaded.failures if f.name == adapter.name]
    return failure.reason


def test_a_home_in_degrees_gets_the_radians() -> None:
    """A home typed in degrees names the joints outside their limits and gives the radians;
    it says home, the word the author wrote, not home_configuration."""
    reason = _registration(
        UrdfAdapter(
            "ur5_deg",
            example_robot_urdf(UR5),
            "base_link",
            "tool0",
            home=[0, -90, 90, -90, -90, 0],
            description="home in degrees",
        )
    )
    assert "home [0.0, -90.0, 90.0, -90.0, -90.0, 0.0] puts shoulder_lift_joint = -90" in reason
    assert "it looks like degrees: in radians [0.0, -1.5708, 1.5708" in reason
    assert "home_configuration" not in reason


def test_a_home_on_a_limit_is_refused() -> None:
    """A home exactly on a joint limit is refused, naming the joint."""
    table = hp3jc_dh_table()
    home = [0.0] * 6
    home[2] = table.joints[2].upper
    reason = _registration(DHAdapter("hp3jc_edge", table, home=home, description="on a limit"))
    assert f"puts {table.joints[2].name} on a limit" in reason


def test_the_default_home_keeps_away_from_the_limits() -> None:
    """The Unitree Z1's joints 2 and 3 have zero as a limit: the default home is inside,
    at least a tenth of each range from either limit, and passes registration."""
    adapter = UrdfAdapter(
        "z1",
        example_robot_urdf("z1_description/urdf/z1.urdf"),
        "link00",
        "link06",
        joints=[f"joint{i}" for i in range(1, 7)],
    )
    model = adapter.model()
    home = adapter.home_configuration(model)
    lim = model.limits
    margin = 0.1 * (lim.upper - lim.lower)
    assert np.all(home >= lim.lower + margin - 1e-12) and np.all(home <= lim.upper - margin + 1e-12)
    assert np.allclose(np.delete(home, [1, 2]), 0.0)


@pytest.mark.parametrize(
    ("table", "expected"),
    [
        ({"base_frame": "a", "tool_frame": "b"}, "give exactly one of urdf or dh_table"),
        ({"urdf": "arm.urdf"}, "a URDF adapter needs base_frame and tool_frame"),
        ({"dh_table": "arm.toml", "joints": ["j1"]}, "joints: for a URDF adapter only"),
    ],
)
def test_an_adapter_table_says_what_it_needs(table: dict[str, Any], expected: str) -> None:
    """An [adapters.NAME] table with both or neither source, or URDF-only keys on a DH one."""
    with pytest.raises(ValidationError, match=expected):
        AdapterTable.model_validate(table)


def test_a_broken_dh_table_file_fails_by_name(tmp_path: Path) -> None:
    """A DH table file with an angle in degrees fails its adapter, naming the file and key."""
    from robobasis.core.framework.registry import RobotRegistry

    (tmp_path / "arm.toml").write_text(
        '[[joints]]\nname = "j1"\nd = 0.3\na = 0.0\nalpha = 90\nlower = -3\nupper = 3\n'
        "velocity = 2\neffort = 10\n"
    )
    config = tmp_path / "plugins.toml"
    config.write_text('[adapters.arm]\ndh_table = "arm.toml"\n')
    registry = RobotRegistry.load(config, entry_points=False)
    (failure,) = [f for f in registry.failures if f.name == "arm"]
    assert failure.source == f"{config} [adapters.arm]"
    assert f"{tmp_path / 'arm.toml'}: joints.0: " in failure.reason
    assert "alpha 90 is more than a turn" in failure.reason


def test_robots_shows_unconfigured_adapters_and_the_executors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """An adapter that loaded but no [robots] table uses is listed with the table to paste;
    the executors are listed with their options."""
    from robobasis.cli import main

    (tmp_path / "plugins.toml").write_text(
        "[adapters.ur10]\n"
        'urdf = "example-robot-data:ur_description/urdf/ur10_robot.urdf"\n'
        'base_frame = "base_link"\ntool_frame = "tool0"\n'
        f"home = {UR5_HOME}\n\n"
        '[robots.ur5]\nadapter = "ur5"\n'
    )
    monkeypatch.chdir(tmp_path)
    assert main(["robots"]) == 0
    out = capsys.readouterr().out
    assert (
        "NOT CONFIGURED ur10 (from plugins.toml [adapters]): loaded, but no [robots] table in "
        'plugins.toml uses it; to use it, add:\n  [robots.ur10]\n  adapter = "ur10"\n'
    ) in out
    assert "\n  pybullet: The physics executor at the robot's base pose; options: time_step" in out


FRAME_ONLY = """<robot name="frames">
  <link name="base"/>
  <link name="arm"/>
  <link name="tool0"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
  <joint name="tool0_joint" type="fixed"><parent link="arm"/><child link="tool0"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/></joint>
</robot>"""


def test_frame_only_links_get_a_negligible_inertial_for_pybullet(tmp_path: Path) -> None:
    """pybullet's own loader is the oracle: links without <inertial> get 1 kg and a
    b3Warning each; after robobasis's edit they weigh 1e-6 kg, and it warns about none."""
    script = (
        "import sys, pybullet as p\n"
        "p.connect(p.DIRECT)\n"
        "body = p.loadURDF(sys.argv[1], useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE)\n"
        "print('masses', [p.getDynamicsInfo(body, i)[0] for i in range(p.getNumJoints(body))])\n"
    )
    outputs = []
    for name, text in (("raw", FRAME_ONLY), ("edited", with_negligible_inertials(FRAME_ONLY))):
        path = tmp_path / f"{name}.urdf"
        path.write_text(text)
        done = subprocess.run(
            [sys.executable, "-c", script, str(path)], capture_output=True, text=True, timeout=120
        )
        assert done.returncode == 0, done.stderr
        outputs.append(done.stdout + done.stderr)
    assert outputs[0].count("No inertial data for link") == 3 and "masses [1.0, 1.0]" in outputs[0]
    assert "No inertial data" not in outputs[1] and "masses [1e-06, 1e-06]" in outputs[1]


def test_contract_of_an_unknown_adapter_is_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """`robobasis contract nosuch`: one error naming the adapters and the plugin that did not
    load, not a traceback per clause."""
    from robobasis.cli import main

    _plugin_file(tmp_path, "raise ImportError('no driver')\n")
    (tmp_path / "plugins.toml").write_text('[plugins]\nfiles = ["arm.py"]\n')
    assert main(["contract", "nosuch", "--plugins", str(tmp_path / "plugins.toml")]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("robobasis contract: error: unknown adapter 'nosuch'; available: ")
    assert "; plugins that did not load: arm.py (import failed: ImportError: no driver" in line


def test_a_failing_behavior_plugin_is_reported_once_behaviors_are_collected(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Behaviors are collected on first use (a command about robots imports none); a plugin
    whose robobasis_behaviors raises is then a failure, and `robobasis robots` lists it."""
    from robobasis.core.framework.registry import RobotRegistry

    from robobasis.cli import main

    _plugin_file(
        tmp_path, "@hookimpl\ndef robobasis_behaviors():\n    raise RuntimeError('no gripper')\n"
    )
    config = tmp_path / "plugins.toml"
    config.write_text('[plugins]\nfiles = ["arm.py"]\n\n[robots.ur5]\nadapter = "ur5"\n')
    registry = RobotRegistry.load(config)
    registry.robot("ur5")
    plugin = f"file:{tmp_path / 'arm.py'}"
    assert [f for f in registry.failures if f.name == plugin] == []
    assert "reach" in registry.behaviors.names
    (failure,) = [f for f in registry.failures if f.name == plugin]
    assert failure.reason.startswith("robobasis_behaviors() raised RuntimeError: no gripper")
    monkeypatch.chdir(tmp_path)
    assert main(["robots"]) == 0
    listed = f"FAILED {plugin} (plugins.toml file {tmp_path / 'arm.py'}): robobasis_behaviors()"
    assert f"{listed} raised RuntimeError: no gripper" in capsys.readouterr().out
