"""Configured robots and the registry: plugins.toml validation, world frames, failures."""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
from robobasis.core.errors import ConfigError, PluginError, UnknownNameError
from robobasis.core.framework.config import load_config, load_embedded_config
from robobasis.core.framework.registry import RobotRegistry

REPO = Path(__file__).resolve().parent.parent


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "plugins.toml"
    path.write_text(text)
    return path


def test_default_configuration_has_the_three_thesis_robots(registry: RobotRegistry) -> None:
    """The embedded defaults configure hp3jc, ur5 and baxter, and all of them build."""
    assert registry.names == ["baxter", "hp3jc", "ur5"]
    assert [r.dof for r in registry.available()] == [7, 6, 6]
    assert registry.failures == []


def test_repository_plugins_toml_matches_the_embedded_defaults() -> None:
    """The top-level plugins.toml is valid and starts as the embedded defaults."""
    config, _, _ = load_config(REPO / "plugins.toml")
    assert config == load_embedded_config()


def test_unknown_robot_lists_the_available_ones(registry: RobotRegistry) -> None:
    """Asking for an unknown robot names the configured robots."""
    with pytest.raises(
        UnknownNameError, match="unknown robot 'ur10'; available: baxter, hp3jc, ur5"
    ):
        registry.robot("ur10")


def test_world_pose_of_the_tool_uses_the_base_pose(registry: RobotRegistry) -> None:
    """fk_world = base pose * fk; to_base inverts it."""
    ur5 = registry.robot("ur5")
    q = ur5.home
    world = ur5.fk_world(q)
    base = ur5.model.fk(q)
    assert np.allclose(world.translation, ur5.world_T_base.act(base.translation))
    assert np.allclose(ur5.to_base(world).homogeneous, base.homogeneous)
    # ur5 is placed 0.8 m along x and turned by pi: its base x axis is the world's -x
    assert np.allclose(ur5.world_T_base.rotation @ [1, 0, 0], [-1, 0, 0])


def test_unknown_executor_lists_the_valid_ones(tmp_path: Path) -> None:
    """A robot configured with an unknown executor is unavailable, with the choices."""
    path = _write(tmp_path, '[robots.ur5]\nadapter = "ur5"\nexecutor = "pybulet"\n')
    registry = RobotRegistry.load(path)
    with pytest.raises(PluginError, match="unknown executor 'pybulet'; available: kinematic"):
        registry.robot("ur5")


def test_unknown_key_names_the_key_and_the_valid_keys(tmp_path: Path) -> None:
    """A misspelt key is reported with its dotted path and the valid keys."""
    path = _write(tmp_path, '[robots.ur5]\nadapter = "ur5"\nexecuter = "kinematic"\n')
    with pytest.raises(ConfigError) as info:
        load_config(path)
    assert str(info.value) == (
        f"{path}: robots.ur5.executer: unknown key; valid keys: adapter, base_pose, tool_frame, "
        "executor, executor_options, home, max_trajectory_duration, workspace, keep_out, collision"
    )


def test_bad_quaternion_names_the_key_and_value(tmp_path: Path) -> None:
    """A non-unit quaternion names robots.NAME.base_pose.quaternion_xyzw and its norm."""
    path = _write(
        tmp_path, '[robots.ur5]\nadapter = "ur5"\nbase_pose = { quaternion_xyzw = [0, 0, 2, 0] }\n'
    )
    with pytest.raises(
        ConfigError, match=r"robots\.ur5\.base_pose\.quaternion_xyzw: .*unit quaternion.*norm 2"
    ):
        load_config(path)


def test_unknown_adapter_is_reported_with_the_available_adapters(tmp_path: Path) -> None:
    """A robot naming an adapter no plugin provides is a failure listing the adapters."""
    path = _write(tmp_path, '[robots.arm]\nadapter = "kr6"\n')
    registry = RobotRegistry.load(path)
    # (installed plugins such as the Panda example add their adapters to the list)
    assert re.search(
        r"unknown adapter 'kr6'; available: baxter, hp3jc, (\w+, )*ur5", registry.failures[0].reason
    )
    with pytest.raises(PluginError, match="robot 'arm' is not available: unknown adapter 'kr6'"):
        registry.robot("arm")


def test_home_outside_the_limits_is_refused(tmp_path: Path) -> None:
    """A configured home outside the limits makes the robot unavailable, naming the joint."""
    path = _write(tmp_path, '[robots.hp3jc]\nadapter = "hp3jc"\nhome = [0, 3, 0, 0, 0, 0]\n')
    with pytest.raises(
        PluginError, match="home configuration is outside the joint limits: joint_l = 3"
    ):
        RobotRegistry.load(path).robot("hp3jc")


def test_invalid_toml_is_reported_with_the_file(tmp_path: Path) -> None:
    """A TOML syntax error names the file."""
    path = _write(tmp_path, "[robots.ur5\n")
    with pytest.raises(ConfigError, match=r"plugins\.toml: not valid TOML"):
        load_config(path)


def test_no_robots_table_makes_every_adapter_a_robot(tmp_path: Path) -> None:
    """Without [robots], each adapter is a robot of its own name at the world origin."""
    registry = RobotRegistry.load(_write(tmp_path, "[plugins]\n"))
    assert {"baxter", "hp3jc", "ur5"} <= set(registry.names)  # plus installed plugins' robots
    assert np.allclose(registry.robot("ur5").world_T_base.homogeneous, np.eye(4))


def test_tool_frame_override(tmp_path: Path) -> None:
    """tool_frame in plugins.toml moves the tool frame (and the IK with it)."""
    path = _write(tmp_path, '[robots.ur5]\nadapter = "ur5"\ntool_frame = "ee_link"\n')
    robot = RobotRegistry.load(path).robot("ur5")
    assert robot.model.tool_frame == "ee_link"
    target = robot.model.fk(robot.home)
    assert robot.ik.solve_pose(target, robot.home + 0.1).success


def test_embedded_defaults_parse() -> None:
    """The embedded default file is valid TOML with the three robots."""
    config = load_embedded_config()
    assert set(config.robots) == {"hp3jc", "ur5", "baxter"}
    assert math.isclose(sum(c * c for c in config.robots["ur5"].base_pose.quaternion_xyzw), 1.0)
    assert tomllib.loads((REPO / "robobasis" / "default_plugins.toml").read_text())


def test_executor_override_for_a_run() -> None:
    """--executor NAME (RobotRegistry.load(executor=...)) moves every robot to that executor."""
    registry = RobotRegistry.load(REPO / "plugins.toml", executor="pybullet")
    assert {registry.robot(n).executor.name for n in registry.names} == {"pybullet"}
    bad = RobotRegistry.load(REPO / "plugins.toml", executor="gazebo")
    with pytest.raises(
        PluginError, match="unknown executor 'gazebo'; available: kinematic, pybullet"
    ):
        bad.robot("ur5")


def test_executor_options_reach_the_executor_factory(tmp_path: Path) -> None:
    """[robots.NAME] executor_options are passed to the factory: pybullet gets its deadline
    and the robot's base pose, without any attribute set from outside."""
    path = _write(
        tmp_path,
        '[robots.ur5]\nadapter = "ur5"\nexecutor = "pybullet"\n'
        "executor_options = { period_deadline = 0.2, time_step = 0.002 }\n"
        "base_pose = { position = [0.8, 0.0, 0.0] }\n",
    )
    robot = RobotRegistry.load(path).robot("ur5")
    executor = robot.executor
    assert executor.period_deadline == 0.2  # type: ignore[attr-defined]
    assert executor.time_step == 0.002  # type: ignore[attr-defined]
    assert np.allclose(executor.world_T_base.translation, [0.8, 0.0, 0.0])  # type: ignore[attr-defined]


def test_unknown_executor_option_names_the_table_to_fix(tmp_path: Path) -> None:
    """An option the executor does not take is a ConfigError naming the robot's table."""
    path = _write(
        tmp_path,
        '[robots.ur5]\nadapter = "ur5"\nexecutor = "kinematic"\n'
        'executor_options = { address = "10.0.0.2" }\n',
    )
    with pytest.raises(PluginError, match=r"robots\.ur5\.executor_options in plugins\.toml"):
        RobotRegistry.load(path).robot("ur5")


def test_a_robots_home_is_read_only(registry: RobotRegistry) -> None:
    """robot.home cannot be written to: every behavior that sends the robot home shares it."""
    robot = registry.robot("ur5")
    with pytest.raises(ValueError, match="read-only"):
        robot.home[0] = 1.0


def test_an_unknown_link_in_allowed_collisions_is_reported_at_load(tmp_path: Path) -> None:
    """A misspelt link in [robots.ur5.collision] allowed makes the robot unavailable when the
    registry builds it, naming the link and the valid ones (it was found at the first motion)."""
    path = _write(
        tmp_path,
        '[robots.ur5]\nadapter = "ur5"\n\n[robots.ur5.collision]\n'
        'allowed = [["forearm_link", "wrist_9_link"]]\n',
    )
    registry = RobotRegistry.load(path)
    with pytest.raises(PluginError) as info:
        registry.robot("ur5")
    message = str(info.value)
    assert "unknown link in robots.ur5.collision.allowed 'wrist_9_link'; available:" in message
    assert "wrist_3_link" in message


def _shared_world(tmp_path: Path) -> RobotRegistry:
    """The repository's cell with other_robots on for the UR5."""
    text = (REPO / "plugins.toml").read_text() + "\n[robots.ur5.collision]\nother_robots = true\n"
    return RobotRegistry.load(_write(tmp_path, text))


OVER_THE_TABLE = {"target_position": [0.36, 0.0, 0.15], "orientation": [1.0, 0.0, 0.0, 0.0]}


def test_another_robot_is_an_obstacle_where_it_stands(tmp_path: Path) -> None:
    """other_robots on: with the HP3JC's tool over the table, the UR5's reach to the same
    point is refused naming an HP3JC link, and the UR5 has not moved; once the HP3JC has
    parked (home: park) the same reach succeeds."""
    from robobasis.behaviors.home import Home
    from robobasis.behaviors.reach import Reach

    registry = _shared_world(tmp_path)
    hp3jc, ur5 = registry.robot("hp3jc"), registry.robot("ur5")
    hp3jc.connect()
    ur5.connect()
    assert Reach().run(hp3jc, None, OVER_THE_TABLE).status == "succeeded"
    blocked = Reach().run(ur5, None, OVER_THE_TABLE)
    assert (blocked.status, blocked.reason) == ("refused", "collision")
    assert "/ hp3jc." in blocked.message
    assert np.array_equal(ur5.state().joints, ur5.home)
    assert Home().run(hp3jc, None, {"configuration": "park"}).status == "succeeded"
    reached = Reach().run(ur5, None, OVER_THE_TABLE)
    assert reached.status == "succeeded", reached.message


def test_a_robot_not_connected_stands_parked(tmp_path: Path) -> None:
    """Not connected, the HP3JC stands at its park configuration, a quarter turn off the
    table: the UR5's checker has its shapes there (its tool's link at the parked tool), and
    Baxter, which names no park, at home."""
    from robobasis.adapters.hp3jc import HP3JC_PARK

    registry = _shared_world(tmp_path)
    hp3jc, ur5, baxter = (registry.robot(n) for n in ("hp3jc", "ur5", "baxter"))
    assert np.allclose(hp3jc.standing(), HP3JC_PARK)
    assert np.allclose(baxter.standing(), baxter.home)
    tool = hp3jc.fk_world(HP3JC_PARK).translation
    assert tool[1] < -0.2 and abs(tool[0]) < 0.05
    shapes = [o for o in ur5.collision_checker().obstacles if o.name.startswith("hp3jc.")]
    assert min(np.linalg.norm(o.pose.translation - tool) for o in shapes) < 0.1
    assert any(o.name.startswith("baxter.") for o in ur5.collision_checker().obstacles)


def test_other_robots_are_not_obstacles_by_default(registry: RobotRegistry) -> None:
    """Without other_robots, no other robot's shape is among the UR5's obstacles."""
    names = {o.name.split(".")[0] for o in registry.robot("ur5").collision_checker().obstacles}
    assert not names & {"hp3jc", "baxter"}
