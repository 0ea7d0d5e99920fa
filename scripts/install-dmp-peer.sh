#!/usr/bin/env bash
# The DMP benchmark peer, movement-primitives (with pytransform3d, which it imports), for the
# suite's peer tests. It ships only a source distribution whose Cython step needs a C
# compiler, so `make test` installs it here rather than the bootstrap that `make demo` shares:
# the main job needs no compiler. They are the bench-source extra, in pyproject.toml.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
if "$PY" -c "import movement_primitives.dmp, pytransform3d" 2>/dev/null; then
    exit 0
fi
if ! command -v "${CC:-cc}" > /dev/null; then
    echo "make: the DMP benchmark peer movement-primitives is built from source and needs a" \
        "C compiler (Debian: apt install build-essential)" >&2
    exit 1
fi
mapfile -t wanted < <("$PY" -c '
import tomllib
with open("pyproject.toml", "rb") as f:
    print("\n".join(tomllib.load(f)["project"]["optional-dependencies"]["bench-source"]))
')
log=.venv/bootstrap.log
echo "bootstrap: installing ${wanted[*]} (pip's output: $log)" >&2
if ! "$PY" -m pip install --disable-pip-version-check "${wanted[@]}" >> "$log" 2>&1; then
    tail -n 40 "$log" >&2
    exit 1
fi
