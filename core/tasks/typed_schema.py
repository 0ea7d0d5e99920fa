"""JSON Schemas for editors: a task file's steps typed per behavior, with references allowed.

The sequence and sweep models keep `input` an open mapping (the runner validates it with
the behavior's own model once references are resolved). Their exported schemas go further,
so that an editor with yaml-language-server completes and checks what `robobasis validate`
checks: `behavior` is one of the registered names, and a step's `input` is that behavior's
input schema (an if/then per behavior), in which every value may also be a reference
(`${step.field}`, `${item.x}`, `${point}`) and every number a quoted number, as the models
accept them. Rules JSON Schema cannot say (quaternion norms, references to earlier steps
and their types) stay with `robobasis validate`; the descriptions say so.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable
from typing import Any

from pydantic import BaseModel
from robobasis.core.framework.behavior import Behavior
from robobasis.core.tasks import references

REFERENCE_PATTERN = references.REFERENCE.pattern
"""The runner's own rule (its regex is valid ECMA-262 too), so the editor and validate agree."""
REFERENCE_DEFS = {
    "Reference": {
        "type": "string",
        "pattern": REFERENCE_PATTERN,
        "description": "a reference: ${STEP.FIELD...}, ${world.objects.NAME...} or ${item...} "
        "(its type and target are checked by `robobasis validate`)",
    },
    "NumberText": {
        "type": "string",
        "pattern": r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$",
        "description": "a number in quotes",
    },
    "IntegerText": {
        "type": "string",
        "pattern": r"^\s*[-+]?\d+\s*$",
        "description": "a whole number in quotes",
    },
}
"""What a value may be instead of the type its field names (the models accept them too)."""
REFERENCE = {"$ref": "#/$defs/Reference"}
NUMBER_TEXT = {"$ref": "#/$defs/NumberText"}
INTEGER_TEXT = {"$ref": "#/$defs/IntegerText"}
UNCHECKED_HERE = (
    " Beyond this schema, `robobasis validate` checks quaternion and direction norms, that "
    "each reference names an earlier step (or the world, or the for_each item) and gives the "
    "right type, and each behavior's own checks on the robot."
)
_ANNOTATIONS = ("title", "description", "default", "examples")
_VALUE_KEYWORDS = ("type", "$ref", "anyOf", "oneOf", "enum", "const", "allOf")


def accepting_references(node: dict[str, Any], *, whole: bool = True) -> dict[str, Any]:
    """node (a value's schema) that also accepts a reference at every level: each property,
    each list element, and the value itself unless whole is False; numbers also as quoted
    numbers."""
    node = dict(node)
    for key in ("properties", "patternProperties", "$defs"):
        if key in node:
            node[key] = {name: accepting_references(sub) for name, sub in node[key].items()}
    if "prefixItems" in node:
        node["prefixItems"] = [accepting_references(sub) for sub in node["prefixItems"]]
    for key in ("items", "additionalProperties"):
        if isinstance(node.get(key), dict) and node[key]:
            node[key] = accepting_references(node[key])
    for key in ("anyOf", "oneOf"):
        if key in node:
            node[key] = [_inner(sub) for sub in node[key]]
    if not whole or not any(k in node for k in _VALUE_KEYWORDS):
        return node  # not itself replaceable, or any value at all (a reference is one)
    annotations = {k: node.pop(k) for k in _ANNOTATIONS if k in node}
    alternatives = node["anyOf"] if list(node) == ["anyOf"] else [node]
    extra = [REFERENCE]
    kinds = {sub.get("type") for sub in alternatives}
    if "number" in kinds:
        extra.append(NUMBER_TEXT)
    elif "integer" in kinds:
        extra.append(INTEGER_TEXT)
    return {**annotations, "anyOf": [*alternatives, *extra]}


def _inner(node: dict[str, Any]) -> dict[str, Any]:
    """A union member: its parts accept references; the union itself gets the one
    alternative."""
    wrapped = accepting_references(node)
    if "anyOf" in wrapped and "anyOf" not in node:
        members = [m for m in wrapped["anyOf"] if m not in (REFERENCE, NUMBER_TEXT, INTEGER_TEXT)]
        if len(members) == 1:
            return {**{k: v for k, v in wrapped.items() if k != "anyOf"}, **members[0]}
    return wrapped


def behavior_inputs(behaviors: Iterable[Behavior[Any, Any]]) -> tuple[list[str], dict[str, Any]]:
    """The behavior names, and $defs holding each one's input schema as `NAME.input` (its own
    definitions under `NAME.DEF`, so two behaviors' models of one name never clash), values
    accepting references."""
    names: list[str] = []
    defs: dict[str, Any] = {}
    for behavior in behaviors:
        schema = _namespaced(behavior.input_model, behavior.name)
        for name, sub in schema.pop("$defs", {}).items():
            defs[name] = accepting_references(sub)
        defs[f"{behavior.name}.input"] = accepting_references(schema, whole=False)
        names.append(behavior.name)
    return names, defs


def _namespaced(model: type[BaseModel], prefix: str) -> dict[str, Any]:
    original = model.model_json_schema(mode="validation")
    renames = {name: f"{prefix}.{name}" for name in original.get("$defs", {})}
    schema: dict[str, Any] = _rename_refs(original, renames)
    schema["$defs"] = {renames[k]: v for k, v in schema.get("$defs", {}).items()}
    return schema


def _rename_refs(node: Any, renames: dict[str, str]) -> Any:
    if isinstance(node, dict):
        out = {k: _rename_refs(v, renames) for k, v in node.items()}
        ref = node.get("$ref")
        if isinstance(ref, str) and ref.startswith("#/$defs/"):
            out["$ref"] = "#/$defs/" + renames.get(ref[len("#/$defs/") :], ref[len("#/$defs/") :])
        return out
    if isinstance(node, list):
        return [_rename_refs(v, renames) for v in node]
    return node


def type_behavior_calls(call: dict[str, Any], names: list[str]) -> None:
    """Make call (a schema with `behavior` and `input` properties, changed in place) name one
    of the behaviors and take its input: an if/then per behavior."""
    behavior = call["properties"]["behavior"]
    described = behavior.get("description", "")
    call["properties"]["behavior"] = {
        "description": described or "The behavior to run.",
        "enum": names,
        "title": behavior.get("title", "Behavior"),
    }
    call["allOf"] = [
        {
            "if": {"properties": {"behavior": {"const": name}}, "required": ["behavior"]},
            "then": {"properties": {"input": {"$ref": f"#/$defs/{name}.input"}}},
        }
        for name in names
    ]
    call["description"] = call.get("description", "") + UNCHECKED_HERE


def typed(
    schema: dict[str, Any], behaviors: Iterable[Behavior[Any, Any]], calls: Iterable[str]
) -> dict[str, Any]:
    """A copy of schema whose behavior calls (the $defs names in calls, or "" for the top
    level) are typed per behavior."""
    schema = copy.deepcopy(schema)
    names, defs = behavior_inputs(behaviors)
    schema.setdefault("$defs", {}).update({**REFERENCE_DEFS, **defs})
    for name in calls:
        target = schema if name == "" else schema["$defs"][name]
        type_behavior_calls(target, names)
    return schema


def without_null_defaults(node: Any) -> Any:
    """node without `"default": null`: an editor's completion would insert `robot: null`."""
    if isinstance(node, dict):
        return {
            k: without_null_defaults(v)
            for k, v in node.items()
            if not (k == "default" and v is None)
        }
    if isinstance(node, list):
        return [without_null_defaults(v) for v in node]
    return node
