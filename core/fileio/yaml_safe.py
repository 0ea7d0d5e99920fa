"""YAML for files that arrive from anywhere (task files, sweep specs): safe and bounded.

PyYAML's safe loader builds no objects, but it accepts a duplicate key (the last one wins:
`robot: ur5` then `robot: baxter` ran on the Baxter), expands aliases without limit (a
615-byte alias bomb took 79 s and 5.3 GB), builds recursive structures from an anchor used
inside itself (a RecursionError later) and recurses once per nesting level. Here a duplicate
key is an error naming both lines, the document's size with every alias expanded is bounded,
a recursive alias is refused, and so is nesting deeper than any task file needs. Errors are
yaml.MarkedYAMLError, so callers that report a YAML error's line keep doing so.
"""

from __future__ import annotations

from typing import Any

import yaml
from yaml.constructor import ConstructorError

MAX_VALUES = 100_000
"""Values (scalars, lists, mappings) in a document with every alias expanded."""
MAX_DEPTH = 64
"""Nesting levels of lists and mappings."""


class _UniqueKeyLoader(yaml.SafeLoader):
    """SafeLoader that refuses a key given twice in one mapping."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        first: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                line = first.setdefault(key, key_node.start_mark.line + 1)
            except TypeError:  # an unhashable key: the base class says so
                continue
            if line != key_node.start_mark.line + 1:
                raise ConstructorError(
                    None,
                    None,
                    f"duplicate key '{key}' (first on line {line}); give each key once",
                    key_node.start_mark,
                )
        return super().construct_mapping(node, deep)


def parse(text: str) -> tuple[yaml.Node | None, Any]:
    """The node tree (for line numbers) and the data it holds, checked before it is built."""
    loader = _UniqueKeyLoader(text)
    try:
        try:
            node = loader.get_single_node()
        except RecursionError:
            raise yaml.MarkedYAMLError(
                problem=f"nested too deeply (more than {MAX_DEPTH} levels are refused)"
            ) from None
        if node is None:
            return None, None
        _check_tree(node)
        return node, loader.construct_document(node)
    finally:
        loader.dispose()


def load(text: str) -> Any:
    """The data of one YAML document (safe, unique keys, bounded)."""
    return parse(text)[1]


def _check_tree(root: yaml.Node) -> None:
    """Refuse a recursive alias, nesting deeper than MAX_DEPTH, and more than MAX_VALUES
    values once aliases are expanded; each node is measured once, however often it is used."""
    measured: dict[int, tuple[int, int]] = {}  # id -> (values with aliases expanded, height)
    open_nodes: set[int] = set()

    def measure(node: yaml.Node, depth: int) -> tuple[int, int]:
        if id(node) in open_nodes:
            raise yaml.MarkedYAMLError(
                problem="a recursive alias (an anchor used inside itself)",
                problem_mark=node.start_mark,
            )
        if depth > MAX_DEPTH:
            raise yaml.MarkedYAMLError(
                problem=f"nested more than {MAX_DEPTH} levels deep", problem_mark=node.start_mark
            )
        if id(node) not in measured:
            if isinstance(node, yaml.MappingNode):
                children = [child for pair in node.value for child in pair]
            elif isinstance(node, yaml.SequenceNode):
                children = list(node.value)
            else:
                children = []
            open_nodes.add(id(node))
            sizes = [measure(child, depth + 1) for child in children]
            open_nodes.discard(id(node))
            total = 1 + sum(size for size, _ in sizes)
            if total > MAX_VALUES:
                raise yaml.MarkedYAMLError(
                    problem=f"its aliases expand it to more than {MAX_VALUES} values (an "
                    "alias bomb?); write the values out, or use fewer aliases",
                    problem_mark=node.start_mark,
                )
            measured[id(node)] = (total, 1 + max((h for _, h in sizes), default=0))
        size, height = measured[id(node)]
        if depth + height - 1 > MAX_DEPTH:
            raise yaml.MarkedYAMLError(
                problem=f"nested more than {MAX_DEPTH} levels deep", problem_mark=node.start_mark
            )
        return size, height

    measure(root, 1)
