"""pytest plugin: `-p robobasis.testing.pytest_plugin --robobasis-adapter NAME` provides the
`adapter` fixture from the installed plugins, for `--pyargs robobasis.testing.suite`."""

from __future__ import annotations

import pytest

from robobasis.core.errors import UnknownNameError
from robobasis.core.framework.adapter import RobotAdapter
from robobasis.core.framework.plugins import load_plugins


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--robobasis-adapter",
        action="store",
        default=None,
        metavar="NAME",
        help="the robobasis adapter the contract suite checks",
    )


@pytest.fixture
def adapter(request: pytest.FixtureRequest) -> RobotAdapter:
    name = request.config.getoption("--robobasis-adapter")
    if name is None:
        pytest.fail("pass --robobasis-adapter NAME")
    loaded = load_plugins()
    if name not in loaded.adapters:
        failed = [f"{f.name}: {f.reason}" for f in loaded.failures if f.name == name]
        raise (
            UnknownNameError("adapter", name, loaded.adapters)
            if not failed
            else pytest.fail(failed[0])
        )
    return loaded.adapters[name]
