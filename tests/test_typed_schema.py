"""The exported JSON Schemas with the real clients: Ajv in strict mode compiles every one, and
yaml-language-server (an editor's YAML support, driven over LSP) flags in task files what
`robobasis validate` flags, where it stands, completes behaviors and fields, and shows
nothing on valid files with references."""

from __future__ import annotations

import json
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.tasks import schema_export
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.core.tasks.validation import load_and_validate

from tests._lsp import EDITOR_TOOLS, LanguageServer, missing_tools

REPO = Path(__file__).resolve().parent.parent
SCHEMAS = REPO / "schemas" / "json"
MODELINE = "# yaml-language-server: $schema={schema}\n"


@pytest.fixture(scope="module")
def server() -> Iterator[LanguageServer]:
    why = missing_tools()
    assert why is None, why  # the editor tests are part of the suite, not optional
    server = LanguageServer(REPO)
    yield server
    server.close()


def _compile(folder: Path) -> list[dict[str, object]]:
    done = subprocess.run(
        ["node", str(EDITOR_TOOLS / "compile_schemas.mjs"), str(folder)],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=EDITOR_TOOLS,
    )
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]


def test_every_schema_compiles_in_ajv_strict_mode() -> None:
    """Ajv --strict compiles all 16 files under draft 2020-12: standard keywords only."""
    assert missing_tools() is None, missing_tools()
    results = _compile(SCHEMAS)
    assert len(results) == len(list(SCHEMAS.glob("*.schema.json"))) >= 16
    assert [r for r in results if not r["ok"]] == []
    assert {r["draft"] for r in results} == {"https://json-schema.org/draft/2020-12/schema"}


def test_ajv_strict_mode_refuses_pydantic_keywords(tmp_path: Path) -> None:
    """The oracle bites: a schema with pydantic's 'ge' (what a Field after a validator gave)
    does not compile."""
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema", "type": "number"}
    (tmp_path / "bad.schema.json").write_text(json.dumps({**schema, "ge": 0}))
    (tmp_path / "good.schema.json").write_text(json.dumps({**schema, "minimum": 0}))
    results = {r["file"]: r for r in _compile(tmp_path)}
    assert results["good.schema.json"]["ok"] and not results["bad.schema.json"]["ok"]
    assert 'unknown keyword: "ge"' in str(results["bad.schema.json"]["error"])


EXAMPLES = sorted((REPO / "sequences").rglob("*.yaml")) + sorted((REPO / "sweeps").glob("*.yaml"))


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_files_carry_a_modeline_and_show_nothing(
    server: LanguageServer, path: Path
) -> None:
    """Every task file and sweep in the repository names its schema, and the editor finds no
    problem in it (references, for_each items and quoted values included)."""
    kind = "sweep" if path.parent.name == "sweeps" else "sequence"
    up = "../" * len(path.relative_to(REPO).parts[1:])  # from the file's folder to the root
    assert f"$schema={up}schemas/json/{kind}.schema.json" in path.read_text().splitlines()[0]
    assert server.open(path) == []


def test_plugins_toml_names_its_schema() -> None:
    """plugins.toml and the embedded defaults carry taplo's schema directive."""
    for path in (REPO / "plugins.toml", REPO / "robobasis" / "default_plugins.toml"):
        first = path.read_text().splitlines()[0]
        assert first.startswith("#:schema ") and first.endswith("plugins.schema.json"), path


HEADER = "robot: ur5\nsteps:\n  - id: start\n    behavior: home\n"
REACH = "  - behavior: reach\n    input:\n      target_position: "
BROKEN = {
    "misspelt behavior": ("  - behavior: teleport\n", [(6, "Value is not accepted")]),
    "misspelt field": (
        "  - behavior: reach\n    input:\n      target_positon: [0.3, 0.0, 0.2]\n",
        [(7, 'Missing property "target_position"'), (8, "target_positon is not allowed")],
    ),
    "NaN": (REACH + "[0.3, .nan, 0.2]\n", [(8, "")]),
    "infinity": (REACH + "[0.3, .inf, 0.2]\n", [(8, "")]),
    "a word where a number goes": (REACH + "[0.3, x, 0.2]\n", [(8, 'Expected "number"')]),
    "a number where a vector goes": (REACH + "5\n", [(8, "Incorrect type")]),
    "an unknown path": (
        REACH + "[0.3, 0.0, 0.2]\n      path: diagonal\n",
        [(9, 'Valid values: "cartesian", "joint"')],
    ),
    "speed_scale out of range": (
        REACH + "[0.3, 0.0, 0.2]\n      speed_scale: 5\n",
        [(9, "above the maximum of 1")],
    ),
    "an unknown color": (
        "  - behavior: find_colored_object\n    input:\n      cloud_file: "
        "data/red_cube_cloud.npy\n      color: purple\n",
        [(9, "Value is not accepted")],
    ),
    "empty for_each values": (
        "  - behavior: home\n    for_each: {values: []}\n",
        [(7, "too few items")],
    ),
    "for_each with values and grid": (
        "  - behavior: home\n    for_each: {values: [1], grid: {x: [1]}}\n",
        [(7, "Matches multiple schemas")],
    ),
    "a grid axis that is not a name": (
        "  - behavior: home\n    for_each:\n      grid: {1x: [1]}\n",
        [(8, "Property 1x is not allowed")],
    ),
    "retry 0": ("  - behavior: home\n    on_failure: {retry: 0}\n", [(7, "below the minimum")]),
}
"""A second step with one mistake: the 1-based lines the editor must flag, and its words."""


def _write(folder: Path, name: str, body: str) -> Path:
    (folder / "data").mkdir(exist_ok=True)
    cloud = REPO / "sequences" / "data" / "red_cube_cloud.npy"
    if not (folder / "data" / cloud.name).exists():
        (folder / "data" / cloud.name).symlink_to(cloud)
    path = folder / f"{name.replace(' ', '_')}.yaml"
    path.write_text(MODELINE.format(schema=SCHEMAS / "sequence.schema.json") + HEADER + body)
    return path


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_the_editor_flags_what_validate_flags_where_it_stands(
    case: str, server: LanguageServer, registry: RobotRegistry, tmp_path: Path
) -> None:
    """Each mistake is a diagnostic on its line, with the words of the rule; `robobasis
    validate` reports the same file on the same lines."""
    body, expected = BROKEN[case]
    path = _write(tmp_path, case, body)
    diagnostics = server.open(path)
    flagged = sorted({d["range"]["start"]["line"] + 1 for d in diagnostics})
    assert flagged == sorted({line for line, _ in expected}), diagnostics
    for line, words in expected:
        messages = [d["message"] for d in diagnostics if d["range"]["start"]["line"] + 1 == line]
        assert any(words in m for m in messages), (line, messages)
    with pytest.raises(SequenceInvalid) as caught:
        load_and_validate(path, registry, None)
    assert sorted({e.line for e in caught.value.errors}) == flagged


def test_a_sweep_is_typed_like_a_step(server: LanguageServer, tmp_path: Path) -> None:
    """A sweep's input is its behavior's (a misspelt field is flagged, ${point} is fine), its
    before_each is a typed call, and behavior and sequence exclude each other."""
    path = tmp_path / "sweep.yaml"
    path.write_text(
        MODELINE.format(schema=SCHEMAS / "sweep.schema.json")
        + "behavior: reach\nsequence: other.yaml\nrobots: [ur5]\n"
        + 'input: {target_position: "${point}", orientaton: keep}\n'
        + "before_each: {behavior: home, input: {configuration: 3}}\n"
        + "grid: {x: [0.3], y: []}\n"
    )
    flagged = {(d["range"]["start"]["line"], d["message"]) for d in server.open(path)}
    lines = {line for line, _ in flagged}
    assert lines == {1, 4, 5, 6}, flagged
    assert any("only one must validate" in m for _, m in flagged)
    assert any("orientaton is not allowed" in m for _, m in flagged)
    assert any('Expected "string"' in m for line, m in flagged if line == 5)
    assert any("too few items" in m for line, m in flagged if line == 6)


def test_the_columns_point_at_the_value(server: LanguageServer, tmp_path: Path) -> None:
    """A NaN in the middle of a vector is flagged at the NaN, not at the key."""
    path = _write(tmp_path, "nan", REACH + "[0.3, .nan, 0.2]\n")
    (diagnostic,) = server.open(path)
    assert diagnostic["range"]["start"] == {"line": 7, "character": 29}


def test_rules_beyond_json_schema_are_left_to_validate(
    server: LanguageServer, registry: RobotRegistry, tmp_path: Path
) -> None:
    """A quaternion of norm 3 is valid JSON Schema (no false error, no claim): validate
    refuses it, and the schema's description says validate checks norms."""
    path = _write(tmp_path, "norm", REACH + "[0.3, 0.0, 0.2]\n      orientation: [1, 0, 0, 3]\n")
    assert server.open(path) == []
    with pytest.raises(SequenceInvalid, match="unit quaternion"):
        load_and_validate(path, registry, None)
    step = json.loads((SCHEMAS / "sequence.schema.json").read_text())["$defs"]["Step"]
    assert "checks quaternion and direction norms" in step["description"]


def test_references_and_quoted_numbers_show_no_false_error(
    server: LanguageServer, registry: RobotRegistry, tmp_path: Path
) -> None:
    """References as whole values and as elements, ${item} in for_each, and a quoted number:
    nothing in the editor, and validate agrees."""
    body = (
        '  - behavior: reach\n    input:\n      target_position: "${start.final_pose.position}"\n'
        '      target_offset: [0.0, "${start.position_error}", "0.05"]\n'
        '      speed_scale: "0.5"\n'
        "  - behavior: reach\n    for_each: {grid: {x: [0.3, 0.35], z: [0.2]}}\n"
        '    input: {target_position: ["${item.x}", 0.0, "${item.z}"], orientation: keep}\n'
    )
    path = _write(tmp_path, "references", body)
    assert server.open(path) == []
    load_and_validate(path, registry, None)


def test_completion_offers_behaviors_and_the_behavior_s_fields(
    server: LanguageServer, tmp_path: Path
) -> None:
    """At `behavior: ` the five names; inside a reach step's input, reach's fields."""
    path = _write(tmp_path, "complete", "  - behavior: \n  - behavior: reach\n    input:\n      \n")
    server.open(path)
    assert {"reach", "align", "home", "calibrate", "find_colored_object"} <= set(
        server.completion(path, 5, 14)
    )
    fields = set(server.completion(path, 8, 6))
    assert {"target_position", "orientation", "path", "speed_scale", "avoid"} <= fields
    assert "configuration" not in fields  # home's field: the completion is reach's


def test_hover_shows_the_field_docstring(server: LanguageServer, tmp_path: Path) -> None:
    """Hovering target_position shows its docstring from the pydantic model."""
    path = _write(tmp_path, "hover", REACH + "[0.3, 0.0, 0.2]\n")
    server.open(path)
    assert "Tool position" in server.hover(path, 7, 10)


def test_completion_inserts_no_null_placeholders() -> None:
    """No property of any schema has `default: null` (completion would write `robot: null`)."""
    for path in SCHEMAS.glob("*.schema.json"):
        assert '"default": null' not in path.read_text(), path.name


PLUGIN = '''
from pydantic import Field
from robobasis import HomeInput, hookimpl
from robobasis.behaviors import Home


class WaveInput(HomeInput):
    """Go home, then wave."""

    amplitude: float = Field(0.1, gt=0, le=0.5)
    """How far the wave swings (rad)."""


class Wave(Home):
    name = "wave"
    input_model = WaveInput


@hookimpl
def robobasis_behaviors():
    return [Wave()]
'''


def test_a_plugin_behavior_is_typed_like_a_built_in(server: LanguageServer, tmp_path: Path) -> None:
    """`robobasis schema` with a plugin exports its behavior into the sequence schema: the
    editor completes its name and checks its input's ranges."""
    from robobasis.cli import main

    (tmp_path / "wave.py").write_text(PLUGIN)
    (tmp_path / "plugins.toml").write_text('[plugins]\nfiles = ["wave.py"]\n')
    out = tmp_path / "json"
    assert main(["schema", "--plugins", str(tmp_path / "plugins.toml"), "--out", str(out)]) == 0
    assert "wave.input.schema.json" in {p.name for p in out.iterdir()}
    path = tmp_path / "wave.yaml"
    path.write_text(
        MODELINE.format(schema=out / "sequence.schema.json")
        + "robot: ur5\nsteps:\n  - behavior: wave\n    input: {amplitude: 2}\n  - behavior: \n"
    )
    amplitude, empty_behavior = server.open(path)
    assert amplitude["range"]["start"] == {"line": 4, "character": 23}
    assert "above the maximum of 0.5" in amplitude["message"]
    assert '"reach", "wave"' in empty_behavior["message"]
    assert "wave" in server.completion(path, 5, 14)


def test_schema_says_when_a_plugin_s_behaviors_are_missing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A plugin that fails to import is named on stderr: its behaviors are not exported."""
    from robobasis.cli import main

    (tmp_path / "wave.py").write_text("import nosuchmodule\n")
    (tmp_path / "plugins.toml").write_text('[plugins]\nfiles = ["wave.py"]\n')
    out = tmp_path / "json"
    assert main(["schema", "--plugins", str(tmp_path / "plugins.toml"), "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert err.startswith("robobasis schema: warning: wave.py (") and "nosuchmodule" in err


def test_the_export_is_the_committed_files(registry: RobotRegistry) -> None:
    """The typed schemas are generated, never written by hand: export == committed."""
    docs = schema_export.documents([registry.behaviors.get(n) for n in registry.behaviors.names])
    assert schema_export.stale(SCHEMAS, docs) == []
