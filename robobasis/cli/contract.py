"""`robobasis contract`: the adapter contract suite on an installed adapter."""

from __future__ import annotations

import argparse
from typing import Any

from robobasis.cli import _common
from robobasis.cli._common import CommandError


class _ClauseResults:
    """pytest plugin object collecting each clause's result for the summary."""

    def __init__(self) -> None:
        self.rows: list[tuple[str, str, str]] = []

    def pytest_runtest_logreport(self, report: Any) -> None:
        if report.when == "call" or (report.when == "setup" and report.outcome != "passed"):
            clause = report.nodeid.rsplit("::", 1)[-1].removeprefix("test_").replace("_", " ")
            detail = ""
            if report.outcome == "failed":
                detail = (
                    str(report.longrepr.reprcrash.message)
                    if hasattr(report.longrepr, "reprcrash")
                    else ""
                )
            elif report.outcome == "skipped" and isinstance(report.longrepr, tuple):
                detail = str(report.longrepr[2])
            self.rows.append((report.outcome.upper(), clause, detail))


def cmd_contract(args: argparse.Namespace) -> int:
    import pytest

    from robobasis.core.errors import PluginError, UnknownNameError
    from robobasis.core.framework.config import config_path

    registry = _common.registry(args)  # the same plugin sources as every other command
    if args.adapter not in registry.plugins.adapters:
        failed = [f for f in registry.failures if f.name == args.adapter]
        if failed:
            raise PluginError(f"adapter '{args.adapter}' did not load: {failed[0].reason}")
        unknown = str(UnknownNameError("adapter", args.adapter, registry.plugins.adapters))
        plugins = [f"{f.name} ({f.reason})" for f in registry.failures]
        raise CommandError(
            unknown + (f"; plugins that did not load: {'; '.join(plugins)}" if plugins else "")
        )
    registry.adapter(args.adapter)  # its registration checks: PluginError if they fail
    path = config_path(args.plugins)
    results = _ClauseResults()
    # pytest without the environment's entry-point plugins, only robobasis's own: a clause's
    # verdict must not depend on which pytest plugins are installed (the dev extra's
    # hypothesis plugin also cost 2 s of a 7 s run, its modules rewritten on import)
    with pytest.MonkeyPatch.context() as environment:
        environment.setenv("PYTEST_DISABLE_PLUGIN_AUTOLOAD", "1")
        code = pytest.main(
            [
                "-p",
                "robobasis.testing.pytest_plugin",
                "--robobasis-adapter",
                args.adapter,
                *(["--robobasis-plugins", str(path.resolve())] if path is not None else []),
                "--pyargs",
                "robobasis.testing.suite",
                "-o",
                "python_files=suite.py",
                "-q",
                "-p",
                "no:cacheprovider",
                "--no-header",
                "-o",
                "addopts=",
            ],
            plugins=[results],
        )
    print(f"\ncontract of adapter '{args.adapter}':")
    for outcome, clause, detail in results.rows:
        line = f"  {outcome:<7} {clause}"
        print(line + (f"\n          {detail}" if detail and outcome != "PASSED" else ""))
    return int(code)
