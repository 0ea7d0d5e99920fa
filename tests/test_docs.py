"""The README's and docs/adding-a-robot.md's snippets, run as written: Python executed, TOML
and YAML validated, each `robobasis` command run (the long jobs, demo, experiments, sweeps
and benchmarks, are parsed and their files checked: `make demo` and CI run those)."""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.tasks.validation import load_and_validate
from robobasis.schemas.plugins_config import PluginsConfig

from robobasis.cli import build_parser

REPO = Path(__file__).resolve().parent.parent
README = REPO / "README.md"
GUIDE = REPO / "docs" / "adding-a-robot.md"
ROBOBASIS = str(Path(sys.executable).parent / "robobasis")
FENCE = re.compile(r"^```(\w+)\n(.*?)^```", re.MULTILINE | re.DOTALL)
LONG_JOBS = {"demo", "experiments", "sweep", "bench", "view"}
"""Subcommands that run for minutes (or serve until Ctrl-C: view): parsed here, run by
`make demo`, CI and their tests (tests/test_live.py runs view)."""


def _blocks(path: Path, language: str) -> list[str]:
    return [text for lang, text in FENCE.findall(path.read_text()) if lang == language]


def _commands(path: Path) -> list[list[str]]:
    """The `.venv/bin/robobasis ...` lines of the file's sh blocks, as argument lists."""
    found = []
    for block in _blocks(path, "sh"):
        for line in block.splitlines():
            if line.startswith(".venv/bin/robobasis "):
                found.append(shlex.split(line, comments=True)[1:])
    return found


def _run(argv: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    done = subprocess.run([ROBOBASIS, *argv], capture_output=True, text=True, timeout=600, cwd=cwd)
    assert done.returncode == 0, (argv, done.stdout[-3000:], done.stderr[-2000:])
    return done


@pytest.mark.parametrize("index", range(len(_blocks(README, "python"))))
def test_readme_python_runs(index: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Each Python snippet of the README runs in a fresh namespace (embedded defaults)."""
    monkeypatch.chdir(tmp_path)
    exec(compile(_blocks(README, "python")[index], f"README.md python #{index + 1}", "exec"), {})


def test_readme_task_file_validates(tmp_path: Path, registry: RobotRegistry) -> None:
    """The README's YAML task file is valid, next to the data it names."""
    (yaml_block,) = _blocks(README, "yaml")
    (tmp_path / "data").symlink_to(REPO / "sequences" / "data")
    path = tmp_path / "task.yaml"
    path.write_text(yaml_block)
    load_and_validate(path, registry, None)


def test_readme_commands_run_as_written(tmp_path: Path) -> None:
    """Every `robobasis` line of the README: the short ones run (exit 0) in a copy of the
    repository's example files; the long jobs parse and name files that exist."""
    for folder in ("sequences", "sweeps"):
        shutil.copytree(REPO / folder, tmp_path / folder)
    commands = _commands(README)
    assert len(commands) >= 15
    for argv in commands:
        if argv[0] in LONG_JOBS:
            args = build_parser().parse_args(argv)
            for value in vars(args).values():
                if isinstance(value, Path):
                    assert (tmp_path / value).exists() or value.suffix == ".json", (argv, value)
            continue
        _run(argv, tmp_path)


def test_guide_routes_run_as_written(tmp_path: Path) -> None:
    """Routes 1 and 2 of the guide: its [adapters] and [plugins] tables in cell/plugins.toml,
    its module as cell/my_ur3.py, its DH file beside them, and its contract commands pass
    every clause (from the folder above cell/: modules resolve from plugins.toml's folder)."""
    cell = tmp_path / "cell"
    cell.mkdir()
    tables = [b for b in _blocks(GUIDE, "toml") if "[adapters." in b or "[plugins]" in b]
    (cell / "plugins.toml").write_text("\n".join(tables))
    (module,) = [b for b in _blocks(GUIDE, "python") if "def robobasis_adapters" in b]
    (cell / "my_ur3.py").write_text(module)
    shutil.copy(REPO / "docs" / "puma560.dh.toml", cell)
    commands = [c for c in _commands(GUIDE) if "cell/plugins.toml" in c]
    assert {c[1] for c in commands} == {"ur10", "puma560", "ur3"}
    for argv in commands:
        out = _run(argv, tmp_path).stdout
        assert out.count("  PASSED ") == 14, out


def test_guide_toml_is_valid_plugins_toml() -> None:
    """Every TOML snippet parses; those of plugins.toml validate (a pyproject fragment is
    the other kind)."""
    for block in _blocks(GUIDE, "toml"):
        data = tomllib.loads(block)
        if "project" not in data:
            PluginsConfig.model_validate(data)


def test_guide_route_3_is_what_make_test_runs() -> None:
    """The installed-distribution commands are the Makefile's, verbatim: `make test` runs
    them (installing the example before the suite, so its snippet imports)."""
    recipes = [
        line.lstrip("\t@").split(">")[0].split()
        for line in (REPO / "Makefile").read_text().splitlines()
        if line.startswith("\t")
    ]
    block = next(b for b in _blocks(GUIDE, "sh") if "pip install -e" in b)
    for line in block.strip().splitlines():  # the Makefile may add quiet flags, no others
        words = shlex.split(line)
        assert any(
            set(words) <= set(r) and all(w.startswith("-") for w in set(r) - set(words))
            for r in recipes
        ), line


def test_guide_contract_subclass_runs() -> None:
    """The guide's AdapterContract subclass imports and defines its fixture."""
    (snippet,) = [b for b in _blocks(GUIDE, "python") if "AdapterContract" in b]
    namespace: dict[str, object] = {}
    exec(compile(snippet, "adding-a-robot.md contract", "exec"), namespace)
    assert "TestPandaContract" in namespace
