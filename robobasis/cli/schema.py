"""`robobasis schema`: the JSON Schema files editors read."""

from __future__ import annotations

import argparse
import sys

from robobasis.cli import _common
from robobasis.core.errors import RobobasisError


def cmd_schema(args: argparse.Namespace) -> int:
    from robobasis.core.tasks import schema_export

    registry = _common.registry(args)
    for failure in registry.plugins.failures:  # its behaviors would be missing without a word
        sys.stderr.write(
            f"robobasis schema: warning: {failure.name} ({failure.source}) did not load, so "
            f"its behaviors are not in the schemas: {failure.reason}\n"
        )
    behaviors = [registry.behaviors.get(name) for name in registry.behaviors.names]
    docs = schema_export.documents(behaviors)
    folder = args.out or schema_export.DEFAULT_FOLDER
    if args.check:
        stale = schema_export.stale(folder, docs)
        if stale:
            raise RobobasisError(
                f"JSON schemas in {folder} are out of date: {', '.join(stale)}; "
                "run `robobasis schema`"
            )
        print(f"{len(docs)} JSON schemas in {folder} are current")
        return 0
    changed = schema_export.write(folder, docs)
    print(f"wrote {len(docs)} JSON schemas to {folder} ({len(changed)} changed)")
    return 0
