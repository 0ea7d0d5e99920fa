"""Shared fixtures: the built-in robots' real models, loaded once per test session."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator

import numpy as np
import pytest
from robobasis.adapters import baxter, hp3jc, ur5
from robobasis.core.framework.adapter import RobotAdapter
from robobasis.core.framework.config import load_embedded_config
from robobasis.core.framework.plugins import load_plugins
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.model import RobotModel

BUILTIN = ("hp3jc", "ur5", "baxter")


def pytest_configure(config: pytest.Config) -> None:
    """The suite's cache folder (robobasis.core.fileio.cache, the log file) fresh for the
    session: tests neither read the user's entries nor leave their own behind."""
    os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="robobasis-test-cache-")


def _adapter(name: str) -> RobotAdapter:
    return {"hp3jc": hp3jc.make_adapter, "ur5": ur5.UR5Adapter, "baxter": baxter.make_adapter}[
        name
    ]()


@pytest.fixture(scope="session")
def adapters() -> dict[str, RobotAdapter]:
    return {name: _adapter(name) for name in BUILTIN}


@pytest.fixture(scope="session", params=BUILTIN)
def adapter(request: pytest.FixtureRequest, adapters: dict[str, RobotAdapter]) -> RobotAdapter:
    return adapters[request.param]


@pytest.fixture(scope="session")
def model(adapter: RobotAdapter) -> RobotModel:
    return adapter.model()


@pytest.fixture(scope="session")
def hp3jc_model(adapters: dict[str, RobotAdapter]) -> RobotModel:
    return adapters["hp3jc"].model()


@pytest.fixture(scope="session")
def ur5_model(adapters: dict[str, RobotAdapter]) -> RobotModel:
    return adapters["ur5"].model()


@pytest.fixture(scope="session")
def baxter_model(adapters: dict[str, RobotAdapter]) -> RobotModel:
    return adapters["baxter"].model()


@pytest.fixture(scope="session")
def ur5_in_scene(registry: RobotRegistry) -> Iterator[Robot]:
    """The UR5 on pybullet in the main job's scene (tests/_scene.py), connected at home; a
    test that moves it or the cube puts them back."""
    from ._scene import SCENE

    robot = registry.robot("ur5").reconfigured(executor="pybullet").in_scene(SCENE)
    robot.connect()
    yield robot
    robot.executor.disconnect()


@pytest.fixture(scope="session")
def registry() -> RobotRegistry:
    """The robots of the embedded default configuration."""
    config = load_embedded_config()
    return RobotRegistry(config, load_plugins(config.plugins), "embedded")


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


def _executor_settings(robot: Robot) -> dict[str, object]:
    """The public settings of a robot's executor (real_time, period_deadline, ...)."""
    return {
        key: value
        for key, value in vars(robot.executor).items()
        if not key.startswith("_") and isinstance(value, bool | int | float | str)
    }


@pytest.fixture
def connected(registry: RobotRegistry):  # type: ignore[no-untyped-def]
    """A factory: the named robot of the default configuration, reconnected at home (or q).
    The robots are the session's, so their executors' settings go back to what they were
    after the test, however it changed them and however it ended (a real_time left on by
    one test made every later UR5 motion of the suite play on the wall clock)."""
    handed: list[tuple[Robot, dict[str, object]]] = []

    def make(name: str, joints=None):  # type: ignore[no-untyped-def]
        robot = registry.robot(name)
        robot.executor.disconnect()
        robot.connect(joints)
        handed.append((robot, _executor_settings(robot)))
        return robot

    yield make
    for robot, before in reversed(handed):
        for key, value in before.items():
            setattr(robot.executor, key, value)
