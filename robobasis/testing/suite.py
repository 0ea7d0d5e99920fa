"""The contract suite as a test module, for `--pyargs robobasis.testing.suite` with the plugin.

pytest collects modules named test_*.py by default; `robobasis contract` passes
`-o python_files=suite.py` so this module is collected."""

from __future__ import annotations

from .contract import AdapterContract


class TestAdapterContract(AdapterContract):
    """Runs every clause on the adapter the plugin provides (its `adapter` fixture wins)."""

    adapter = None  # type: ignore[assignment]  # the pytest plugin's fixture is used instead
