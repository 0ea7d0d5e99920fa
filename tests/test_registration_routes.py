"""A new robot as an installed distribution, to a passing `robobasis contract` from the
command line: the xArm7 of example-robot-data (not built in, not the example's Panda),
pip-installed with a robobasis.adapters entry point. The other routes (a plugins.toml
[adapters] table for a URDF and for a DH file, a module beside plugins.toml) are run as
docs/adding-a-robot.md writes them, by tests/test_docs.py."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
CLAUSES = 14


def _contract(name: str, cwd: Path, *extra: str, pythonpath: Path | None = None) -> str:
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    done = subprocess.run(
        [sys.executable, "-m", "robobasis", "contract", name, *extra],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=cwd,
        env=env,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert f"contract of adapter '{name}':" in done.stdout
    assert done.stdout.count("  PASSED ") == CLAUSES, done.stdout
    return done.stdout


DISTRIBUTION = {
    "pyproject.toml": """
[build-system]
requires = ["setuptools>=77"]
build-backend = "setuptools.build_meta"

[project]
name = "robobasis-xarm7"
version = "0.1.0"
requires-python = ">=3.11"

[project.entry-points."robobasis.adapters"]
xarm7 = "robobasis_xarm7"

[tool.setuptools]
packages = ["robobasis_xarm7"]
""",
    "robobasis_xarm7/__init__.py": """
from robobasis import UrdfAdapter, hookimpl
from robobasis.core.kinematics.robot_data import example_robot_urdf


@hookimpl
def robobasis_adapters():
    return [
        UrdfAdapter(
            "xarm7",
            lambda: example_robot_urdf("xarm_description/urdf/xarm7.urdf"),
            "link_base",
            "link7",
            description="UFactory xArm7 (example-robot-data)",
        )
    ]
""",
}


def test_an_installed_distribution_passes_the_contract(tmp_path: Path) -> None:
    """A 7-DoF xArm as a pip-installed distribution with a robobasis.adapters entry point."""
    source = tmp_path / "robobasis-xarm7"
    for name, text in DISTRIBUTION.items():
        (source / name).parent.mkdir(parents=True, exist_ok=True)
        (source / name).write_text(text.lstrip())
    site = tmp_path / "site"
    pip = [sys.executable, "-m", "pip", "install", "--quiet", "--disable-pip-version-check"]
    done = subprocess.run(
        [*pip, "--no-deps", "--target", str(site), str(source)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    elsewhere = tmp_path / "work"
    elsewhere.mkdir()
    _contract("xarm7", elsewhere, pythonpath=site)
