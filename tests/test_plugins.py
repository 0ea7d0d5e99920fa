"""Plugin loading: each plugin on its own, failures reported by name, the others loaded."""

from __future__ import annotations

import importlib.metadata
import textwrap
import time
from pathlib import Path

import pytest
from robobasis.core.framework.plugins import ENTRY_POINT_GROUPS, load_plugins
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
    duplicate = reasons[f"file:{tmp_path / 'duplicate.py'}"]
    assert "adapter name 'ur5' is built into robobasis" in duplicate
    assert "stays the built-in; rename yours" in duplicate
    assert {"hp3jc", "ur5", "baxter", "arm1"} <= set(loaded.adapters)
    assert type(loaded.adapters["ur5"]).__name__ == "UR5Adapter"
    assert "ur5" not in reasons  # the built-in robot itself did not fail


def test_missing_plugin_file_is_reported(tmp_path: Path) -> None:
    """A plugin file that does not exist is a failure naming the path."""
    loaded = load_plugins(PluginSources(files=["nope.py"]), base_dir=tmp_path)
    assert loaded.failures[0].name == "nope.py"
    assert loaded.failures[0].reason.startswith("file not found")


def test_broken_entry_point_does_not_stop_the_others(monkeypatch: pytest.MonkeyPatch) -> None:
    """An installed distribution whose entry point fails to import is reported; pluggy's
    own loader would stop there, ours goes on."""
    real = importlib.metadata.entry_points

    def entry_points() -> importlib.metadata.EntryPoints:
        group = "robobasis.adapters"
        broken = importlib.metadata.EntryPoint("aaa_broken", "no_such_robot_pkg.adapter", group)
        ours = [ep for g in ENTRY_POINT_GROUPS for ep in real().select(group=g)]
        return importlib.metadata.EntryPoints([broken, *ours])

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


HANGS = "import time\ntime.sleep(1000)\n"
EXITS = "import sys\nsys.exit(3)\n"
INTERRUPTS = "raise KeyboardInterrupt\n"
TAKES_KINEMATIC = """
from robobasis.core.framework.hookspecs import hookimpl

@hookimpl(tryfirst=True)
def robobasis_executors():
    return {"kinematic": lambda model, context: None}
"""


def test_a_plugin_that_hangs_at_import_is_reported_and_the_rest_load(tmp_path: Path) -> None:
    """A plugin file sleeping for 1000 s at import fails after the import deadline with that
    reason; the built-ins and the good plugin load."""
    files = _write(tmp_path, {"hangs.py": HANGS, "good.py": GOOD})
    began = time.monotonic()
    loaded = load_plugins(PluginSources(files=files, import_deadline=0.5), base_dir=tmp_path)
    assert time.monotonic() - began < 30.0
    reasons = {f.name: f.reason for f in loaded.failures}
    assert "the import did not finish within 0.5 s" in reasons["hangs.py"]
    assert "import_deadline in plugins.toml" in reasons["hangs.py"]
    assert {"hp3jc", "ur5", "baxter", "arm1"} <= set(loaded.adapters)


def test_sys_exit_or_ctrl_c_at_import_is_reported_not_obeyed(tmp_path: Path) -> None:
    """sys.exit(3) and KeyboardInterrupt in a plugin's import are failures with the reason;
    loading goes on (this test would end otherwise)."""
    files = _write(tmp_path, {"exits.py": EXITS, "interrupts.py": INTERRUPTS, "good.py": GOOD})
    loaded = load_plugins(PluginSources(files=files), base_dir=tmp_path)
    reasons = {f.name: f.reason for f in loaded.failures}
    assert "called sys.exit(3) at import" in reasons["exits.py"]
    assert "robobasis did not exit" in reasons["exits.py"]
    assert "KeyboardInterrupt" in reasons["interrupts.py"]
    assert "arm1" in loaded.adapters


def test_a_plugin_cannot_replace_a_builtin_executor(tmp_path: Path) -> None:
    """An executor registered as 'kinematic' (even tryfirst) is rejected; the built-in stays."""
    from robobasis.core.framework import _builtin_executors

    files = _write(tmp_path, {"takes.py": TAKES_KINEMATIC})
    loaded = load_plugins(PluginSources(files=files), base_dir=tmp_path)
    assert loaded.executors["kinematic"] is _builtin_executors.kinematic
    (failure,) = [f for f in loaded.failures if "kinematic" in f.reason]
    assert "executor name 'kinematic' is built into robobasis" in failure.reason


WRONG_EXECUTOR = """
from robobasis.core.framework.hookspecs import hookimpl

@hookimpl
def robobasis_executors():
    return {"realtime_box": lambda model, context: "not an executor"}
"""


def test_robots_reports_an_executor_factory_of_the_wrong_type(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A factory returning a str, used by no robot yet, is listed by `robots` as a failed
    plugin naming what it returned; the robots are still listed."""
    from robobasis.cli import main

    _write(tmp_path, {"box.py": WRONG_EXECUTOR})
    config = tmp_path / "plugins.toml"
    config.write_text('[plugins]\nfiles = ["box.py"]\n\n[robots.ur5]\nadapter = "ur5"\n')
    assert main(["robots", "--plugins", str(config)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("ur5: ")
    assert "FAILED realtime_box (executor factory " in out
    assert "returned str, not an Executor (derive from robobasis.Executor)" in out
