"""Plugin loading: each plugin on its own, failures reported by name, the others loaded."""

from __future__ import annotations

import importlib.metadata
import textwrap
from pathlib import Path

import pytest
from robobasis.core.framework.plugins import load_plugins
from robobasis.schemas.plugins_config import PluginSources

GOOD = """
from robobasis.core.framework.adapter import DHAdapter
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.schemas.dh import DHJoint, DHTable

@hookimpl
def robobasis_adapters():
    joint = DHJoint(name="j1", d=0.1, a=0.3, alpha=0.0, lower=-2, upper=2, velocity=1, effort=1)
    return [DHAdapter("arm1", DHTable(joints=[joint]))]
"""

BROKEN = {
    "import_error.py": "import definitely_not_installed_module\n",
    "hook_raises.py": (
        "from robobasis.core.framework.hookspecs import hookimpl\n"
        "@hookimpl\ndef robobasis_adapters():\n    raise RuntimeError('calibration file missing')\n"
    ),
    "wrong_type.py": (
        "from robobasis.core.framework.hookspecs import hookimpl\n"
        "@hookimpl\ndef robobasis_adapters():\n    return 'ur5'\n"
    ),
    "duplicate.py": GOOD.replace('"arm1"', '"ur5"'),
}


def _write(folder: Path, files: dict[str, str]) -> list[str]:
    for name, text in files.items():
        (folder / name).write_text(textwrap.dedent(text))
    return list(files)


def test_builtin_robots_register_through_the_entry_point_group() -> None:
    """hp3jc, ur5 and baxter come from the `robobasis.adapters` entry points."""
    names = {ep.name for ep in importlib.metadata.entry_points(group="robobasis.adapters")}
    assert {"hp3jc", "ur5", "baxter"} <= names
    loaded = load_plugins()
    assert loaded.failures == []
    assert {"hp3jc", "ur5", "baxter"} <= set(loaded.adapters)


def test_broken_plugins_are_reported_by_name_and_the_others_load(tmp_path: Path) -> None:
    """Import errors, raising hooks, wrong return types and duplicate names each give a
    failure naming the plugin and the reason; the built-ins and the good plugin load."""
    files = _write(tmp_path, {**BROKEN, "good.py": GOOD})
    loaded = load_plugins(PluginSources(files=files), base_dir=tmp_path)
    reasons = {f.name: f.reason for f in loaded.failures}
    assert (
        "ModuleNotFoundError: No module named 'definitely_not_installed_module'"
        in reasons["import_error.py"]
    )
    assert any("raised RuntimeError: calibration file missing" in r for r in reasons.values())
    assert any("must return a list of RobotAdapter, got str" in r for r in reasons.values())
    assert "already provided by entry point" in reasons["ur5"]
    assert {"hp3jc", "ur5", "baxter", "arm1"} <= set(loaded.adapters)
    assert type(loaded.adapters["ur5"]).__name__ == "UR5Adapter"  # the first registration wins


def test_missing_plugin_file_is_reported(tmp_path: Path) -> None:
    """A plugin file that does not exist is a failure naming the path."""
    loaded = load_plugins(PluginSources(files=["nope.py"]), base_dir=tmp_path)
    assert loaded.failures[0].name == "nope.py"
    assert loaded.failures[0].reason.startswith("file not found")


def test_broken_entry_point_does_not_stop_the_others(monkeypatch: pytest.MonkeyPatch) -> None:
    """An installed distribution whose entry point fails to import is reported; pluggy's
    own loader would stop there, ours goes on."""
    real = importlib.metadata.entry_points

    def entry_points(group: str):  # type: ignore[no-untyped-def]
        if group != "robobasis.adapters":
            return real(group=group)
        broken = importlib.metadata.EntryPoint("aaa_broken", "no_such_robot_pkg.adapter", group)
        return [broken, *real(group=group)]

    monkeypatch.setattr("importlib.metadata.entry_points", entry_points)
    loaded = load_plugins()
    assert [f.name for f in loaded.failures] == ["aaa_broken"]
    assert "entry point robobasis.adapters:aaa_broken" in loaded.failures[0].source
    assert {"hp3jc", "ur5", "baxter"} <= set(loaded.adapters)


def test_disabled_entry_points_are_skipped() -> None:
    """plugins.toml [plugins] disable leaves an entry point unloaded."""
    loaded = load_plugins(PluginSources(disable=["baxter"]))
    assert "baxter" not in loaded.adapters and "ur5" in loaded.adapters


def test_module_plugins_are_imported_by_name(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """[plugins] modules imports a module by its dotted name."""
    (tmp_path / "my_robots.py").write_text(GOOD)
    monkeypatch.syspath_prepend(str(tmp_path))
    loaded = load_plugins(PluginSources(modules=["my_robots", "not_a_module_xyz"]))
    assert "arm1" in loaded.adapters
    assert [f.name for f in loaded.failures] == ["not_a_module_xyz"]
