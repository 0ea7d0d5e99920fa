#!/usr/bin/env bash
# Headless Chromium for the replay's browser tests (tests/test_main_job.py, tests/test_view.py):
# Debian's chromium package, installed when no Chromium is on the PATH. Needs root (CI runs
# as root); otherwise it says what to run.
set -euo pipefail
for name in chromium chromium-browser google-chrome; do
    command -v "$name" >/dev/null && exit 0
done
if [ "$(id -u)" != 0 ]; then
    echo "install-chromium: no Chromium found; run: sudo apt-get install -y chromium" >&2
    exit 1
fi
echo "install-chromium: apt-get install chromium (output: /tmp/install-chromium.log)" >&2
{ apt-get install -y --no-install-recommends chromium || { apt-get update && apt-get install -y --no-install-recommends chromium; }; } > /tmp/install-chromium.log 2>&1 \
    || { tail -n 20 /tmp/install-chromium.log >&2; exit 1; }
