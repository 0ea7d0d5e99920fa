"""Strict JSON out of Python values: JSON has no NaN or infinity (Python's json writes them,
and other readers reject the file), so a non-finite number becomes null and the data says
where it was."""

from __future__ import annotations

import json
import math
from typing import Any


def strict_json(data: Any) -> Any:
    """data with every NaN or infinity replaced by None; a dict at the top gains
    `non_finite`, the paths of what was replaced (when anything was)."""
    found: list[str] = []
    clean = _finite(data, "", found)
    if found and isinstance(clean, dict):
        clean["non_finite"] = found
    return clean


def dumps(data: Any, **options: Any) -> str:
    """json.dumps of strict_json(data): never a NaN or Infinity token (options: indent,
    sort_keys, ...)."""
    return json.dumps(strict_json(data), allow_nan=False, **options)


def _finite(value: Any, where: str, found: list[str]) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        found.append(where or "(value)")
        return None
    if isinstance(value, dict):
        return {k: _finite(v, f"{where}.{k}" if where else str(k), found) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v, f"{where}[{i}]", found) for i, v in enumerate(value)]
    return value
