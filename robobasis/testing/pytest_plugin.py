"""pytest plugin: `-p robobasis.testing.pytest_plugin --robobasis-adapter NAME` provides the
`adapter` fixture for `--pyargs robobasis.testing.suite`, from the plugins every robobasis
command loads: entry points, and the plugins.toml given with --robobasis-plugins (default
./plugins.toml, else the embedded defaults), its modules, files and [adapters] tables."""

from __future__ import annotations

from pathlib import Path

import pytest

from robobasis.core.errors import PluginError, UnknownNameError
from robobasis.core.framework.adapter import RobotAdapter
from robobasis.core.framework.registry import RobotRegistry


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--robobasis-adapter",
        action="store",
        default=None,
        metavar="NAME",
        help="the robobasis adapter the contract suite checks",
    )
    parser.addoption(
        "--robobasis-plugins",
        action="store",
        default=None,
        metavar="PLUGINS_TOML",
        help="the plugins.toml to load the adapter from (default ./plugins.toml)",
    )


@pytest.fixture
def adapter(request: pytest.FixtureRequest) -> RobotAdapter:
    name = request.config.getoption("--robobasis-adapter")
    if name is None:
        pytest.fail("pass --robobasis-adapter NAME")
    config = request.config.getoption("--robobasis-plugins")
    registry = RobotRegistry.load(None if config is None else Path(config))
    loaded = registry.plugins
    if name not in loaded.adapters:
        failed = [f"{f.name}: {f.reason}" for f in loaded.failures if f.name == name]
        raise (
            UnknownNameError("adapter", name, loaded.adapters)
            if not failed
            else pytest.fail(failed[0])
        )
    try:
        return registry.adapter(name)  # its registration checks run here
    except PluginError as exc:
        pytest.fail(str(exc))
