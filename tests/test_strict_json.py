"""Strict JSON: non-finite numbers become null, and the data says where they were."""

from __future__ import annotations

import json

from robobasis.core.fileio.strict_json import strict_json


def test_nan_and_infinity_become_null_with_their_paths() -> None:
    """A NaN in a list and an infinity in a nested dict are null; non_finite lists both."""
    data = {"joints": [0.1, float("nan")], "errors": {"position": float("-inf")}, "ok": True}
    clean = strict_json(data)
    assert clean == {
        "joints": [0.1, None],
        "errors": {"position": None},
        "ok": True,
        "non_finite": ["joints[1]", "errors.position"],
    }
    assert json.loads(json.dumps(clean, allow_nan=False)) == clean


def test_finite_data_is_unchanged() -> None:
    """Without a non-finite number the data comes back equal, without non_finite."""
    data = {"a": [1.0, 2], "b": {"c": "x"}}
    assert strict_json(data) == data
