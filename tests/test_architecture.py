"""The architecture's rules that import-linter cannot state: the thesis application on the
public API only, and behaviors built only by their plugin registration."""

from __future__ import annotations

import ast
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PACKAGE_FOLDERS = ("robobasis", "core", "behaviors", "adapters", "schemas", "benchmarks")
BEHAVIOR_CLASSES = {"Reach", "Align", "Home", "Calibrate", "FindColoredObject"}


def _modules(*folders: str) -> list[Path]:
    return sorted(p for folder in folders for p in (REPO / folder).rglob("*.py"))


def test_the_thesis_application_imports_only_the_public_api() -> None:
    """robobasis/thesis imports `robobasis` itself, its own modules and the schemas (plain
    data), never a core, behavior or adapter module."""
    offenders = []
    for path in _modules("robobasis/thesis"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = (
                [node.module or ""]
                if isinstance(node, ast.ImportFrom)
                else [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else []
            )
            for name in names:
                if name.startswith("robobasis") and not (
                    name == "robobasis"
                    or name.startswith(("robobasis.thesis", "robobasis.schemas"))
                ):
                    offenders.append(
                        f"{path.relative_to(REPO)}:{getattr(node, 'lineno', 0)}: {name}"
                    )
    assert offenders == []


def test_behaviors_are_built_only_where_they_are_registered() -> None:
    """No module outside behaviors/ instantiates a built-in behavior: everyone else asks the
    registry (registry.behaviors.for_robot), so an adapter's override is never bypassed."""
    offenders = []
    for path in _modules(*PACKAGE_FOLDERS):
        if path.is_relative_to(REPO / "behaviors"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id in BEHAVIOR_CLASSES
            ):
                offenders.append(f"{path.relative_to(REPO)}:{node.lineno}: {node.func.id}()")
    assert offenders == []


def test_heavy_modules_wait_until_they_are_used() -> None:
    """Answering `robobasis fk` leaves out what only some commands need: scipy.signal (DMP
    rollouts), MeshCat and its IPython (the live view), fast-simplification (replays).
    (scipy.sparse and .spatial come in with yourdfpy's trimesh, for the HP3JC's DH model.)"""
    import subprocess
    import sys

    probe = (
        "import sys; from robobasis.cli import main; main(['fk', 'ur5', '0', '0', '0', '0', "
        "'0', '0']); print(sorted(m for m in ('scipy.signal', 'meshcat', 'IPython', "
        "'fast_simplification') if m in sys.modules))"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "[]"
