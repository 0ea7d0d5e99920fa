# The README's two commands: `make demo` and `make test`. Both bootstrap .venv first.
PY := .venv/bin/python

.PHONY: bootstrap editor-tools browser-tools dmp-peer demo test example-install example-plugin lint typecheck schema bench clean

bootstrap:
	@bash scripts/bootstrap.sh

demo: bootstrap
	$(PY) -m robobasis demo

# mypy runs from .venv/: in the repository root it would resolve `robobasis` to the bare
# robobasis/ folder instead of the strict editable install's link tree (README, Development).
MYPY := cd .venv && bin/python -m mypy -p robobasis --config-file ../pyproject.toml && bin/python -m mypy ../tests --config-file ../pyproject.toml
# import-linter, for the same reason from .venv/: the layer contracts in pyproject.toml
LINT_IMPORTS := cd .venv && bin/lint-imports ../pyproject.toml --no-logo --no-cache

test: bootstrap editor-tools browser-tools example-install dmp-peer
	$(PY) -m ruff check .
	$(LINT_IMPORTS)
	$(MYPY)
	$(PY) -m pytest
	@$(MAKE) --no-print-directory example-plugin

# The real editor clients the schema tests drive (yaml-language-server, Ajv), pinned in
# tests/editor/package-lock.json; npm's output goes to the bootstrap log
editor-tools:
	@command -v npm >/dev/null || { echo "make: the editor tests need node and npm (Debian: apt install nodejs npm)" >&2; exit 1; }
	@if [ ! tests/editor/node_modules/.package-lock.json -nt tests/editor/package-lock.json ]; then \
		echo "bootstrap: npm ci in tests/editor (npm's output: .venv/bootstrap.log)" >&2; \
		npm ci --prefix tests/editor --no-audit --no-fund >> .venv/bootstrap.log 2>&1 || { tail -n 20 .venv/bootstrap.log >&2; exit 1; }; \
	fi

# Headless Chromium for the replay's browser tests (Debian's chromium; README, Development)
browser-tools:
	@bash scripts/install-chromium.sh

# The DMP benchmark peer, compiled from source: the suite's peer tests need it, the demo not
dmp-peer: bootstrap
	@bash scripts/install-dmp-peer.sh

# docs/adding-a-robot.md, route 3, as written (tests/test_docs.py checks): the example plugin
# installs (before the suite, whose docs test imports it; pip's output to a log) and passes
# the contract
example-install: bootstrap
	@.venv/bin/pip install --quiet --disable-pip-version-check -e examples/robobasis-panda > .venv/example-install.log 2>&1 || { cat .venv/example-install.log >&2; exit 1; }

example-plugin: example-install
	.venv/bin/robobasis contract panda
	.venv/bin/python -m pytest examples/robobasis-panda/tests

lint: bootstrap
	$(PY) -m ruff check .
	$(LINT_IMPORTS)
	$(PY) -m ruff format --check .

typecheck: bootstrap
	$(MYPY)

schema: bootstrap
	$(PY) -m robobasis schema

bench: bootstrap
	$(PY) -m robobasis bench ik --json

clean:
	rm -rf .venv build *.egg-info .pytest_cache .mypy_cache .ruff_cache
