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
    """Answering `robobasis fk ur5` leaves out what only other commands need: scipy (DMPs,
    clustering, planning), yourdfpy and trimesh (the HP3JC's URDF from its DH table), pybullet
    (simulation), OpenCV (cameras), MeshCat and its IPython (the live view),
    fast-simplification (replays), PyYAML (task files), the behaviors, the simulated cell and
    the pybullet executor; and it builds no other robot's model."""
    import subprocess
    import sys

    heavy = (
        "scipy",
        "yourdfpy",
        "trimesh",
        "pybullet",
        "cv2",
        "meshcat",
        "IPython",
        "fast_simplification",
        "yaml",
        "robobasis.core.framework.behaviors_registry",
        "robobasis.core.framework.cell",
        "robobasis.core.execution.pybullet_executor",
    )
    probe = (
        "import sys; from robobasis.cli import main; main(['fk', 'ur5', '0', '0', '0', '0', "
        f"'0', '0']); print(sorted(m for m in sys.modules if m in {heavy!r} "
        "or m.startswith('robobasis.behaviors.')))\n"
        "from robobasis.core.framework.registry import RobotRegistry\n"
        "registry = RobotRegistry.load(None); registry.robot('ur5')\n"
        "print(sorted(n for n, a in registry.plugins.adapters.items() if a._model is not None))"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-2:] == ["[]", "['ur5']"]


def test_the_public_names_are_imported_when_first_used() -> None:
    """robobasis/__init__.py's lazy table and its TYPE_CHECKING imports name the same
    objects from the same modules, one per name in __all__."""
    import robobasis

    tree = ast.parse((REPO / "robobasis" / "__init__.py").read_text())
    guarded = next(
        node
        for node in tree.body
        if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING"
    )
    imported = {
        alias.asname or alias.name: f"{node.module}:{alias.name}"
        for node in guarded.body
        if isinstance(node, ast.ImportFrom)
        for alias in node.names
    }
    table = {
        name: target if ":" in target else f"{target}:{name}"
        for name, target in robobasis._LAZY.items()
    }
    assert table == imported
    assert set(table) == set(robobasis.__all__) - {"__version__"}
