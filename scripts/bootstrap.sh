#!/usr/bin/env bash
# Creates .venv and installs robobasis (strict editable mode) with its dev extras.
# Re-installs only when pyproject.toml or the set of package modules changed: strict
# editable installs are trees of file links, so a module added later is invisible
# until the install is re-run (see README, "Development").
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=.venv
PYTHON=${PYTHON:-python3}
if [ ! -x "$VENV/bin/python" ]; then
    "$PYTHON" -m venv "$VENV"
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
fi
fingerprint=$( { cat pyproject.toml; find robobasis core behaviors adapters schemas benchmarks sequences \
    -name '*.py' -o -name '*.toml' -o -name '*.json' -o -name '*.yaml' -o -name 'py.typed' | LC_ALL=C sort; } | sha256sum | cut -c1-16)
stamp="$VENV/.robobasis-install-$fingerprint"
if [ ! -f "$stamp" ]; then
    log="$VENV/bootstrap.log"
    echo "bootstrap: installing robobasis into $VENV (pip's output: $log)" >&2
    # setuptools' notices about strict editable installs would land in the middle of the
    # commands' own output: they go to the log, which is shown only if the install fails
    if ! "$VENV/bin/python" -m pip install --disable-pip-version-check \
        -e ".[dev]" --config-settings editable_mode=strict > "$log" 2>&1; then
        tail -n 40 "$log" >&2
        exit 1
    fi
    # byte-compiled as pip compiles a normal install: an editable one is compiled at import,
    # on every command where PYTHONDONTWRITEBYTECODE is set (0.1 s of each CLI call)
    "$VENV/bin/python" -I -m compileall -q "$("$VENV/bin/python" -I -c \
        'import pathlib, robobasis; print(pathlib.Path(robobasis.__file__).parent)')" > /dev/null
    rm -f "$VENV"/.robobasis-install-*
    touch "$stamp"
fi
