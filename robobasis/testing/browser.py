"""Headless Chromium for tests of robobasis's pages: screenshots and the page's DOM.

Debian's `chromium` package (scripts/install-chromium.sh installs it; `.ci/run` and
`make test` call it when it is missing), started as this machine needs: no sandbox for root,
WebGL on SwiftShader (no GPU), no background networking (the network is closed), a fresh
profile per call. A page is given `VIRTUAL_TIME` of virtual time to load and draw: the replay
unpacks its scene asynchronously, then marks `<body data-replay="ready">`.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

BROWSERS = ("chromium", "chromium-browser", "google-chrome")
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
)
VIRTUAL_TIME = 15000
"""Milliseconds of virtual time a page gets before the screenshot or the DOM dump."""
TIMEOUT = 120.0
"""Wall-clock seconds one browser call may take."""


class BrowserMissing(RuntimeError):
    """No Chromium on this machine; the message says how to install it."""


def chromium() -> str:
    """The Chromium executable; BrowserMissing with the fix when there is none."""
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    raise BrowserMissing(
        "no headless Chromium found (looked for " + ", ".join(BROWSERS) + "); install "
        "Debian's: bash scripts/install-chromium.sh (apt-get install chromium)"
    )


def _run(url: str, *extra: str) -> subprocess.CompletedProcess[str]:
    with tempfile.TemporaryDirectory(prefix="robobasis-chromium-") as profile:
        command = [
            chromium(),
            *FLAGS,
            f"--user-data-dir={profile}",
            f"--virtual-time-budget={VIRTUAL_TIME}",
            *extra,
            url,
        ]
        return subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT, check=False)


def screenshot(url: str, out: Path, size: tuple[int, int] = (1000, 700)) -> np.ndarray:
    """Save a screenshot of url to out (PNG) and return its pixels (height x width x 3)."""
    import cv2

    out.unlink(missing_ok=True)
    done = _run(url, f"--window-size={size[0]},{size[1]}", f"--screenshot={out}")
    if not out.is_file():
        raise RuntimeError(
            f"chromium wrote no screenshot of {url} (exit {done.returncode}): "
            + done.stderr.strip()[-2000:]
        )
    image = cv2.imread(str(out), cv2.IMREAD_COLOR)
    if image is None:
        raise RuntimeError(f"{out}: not a readable PNG")
    return np.asarray(image[:, :, ::-1])


def changed_pixels(a: np.ndarray, b: np.ndarray, threshold: int = 60) -> int:
    """How many pixels differ between two screenshots by more than threshold (the sum of
    the three channels' differences, 0-765)."""
    if a.shape != b.shape:
        raise ValueError(f"screenshots of different sizes: {a.shape} and {b.shape}")
    return int(np.count_nonzero(np.abs(a.astype(int) - b.astype(int)).sum(axis=2) > threshold))


def dom(url: str) -> str:
    """The page's DOM after it loaded (chromium --dump-dom)."""
    done = _run(url, "--dump-dom")
    if done.returncode != 0:
        raise RuntimeError(f"chromium could not load {url}: {done.stderr.strip()[-2000:]}")
    return done.stdout


__all__ = ["BrowserMissing", "changed_pixels", "chromium", "dom", "screenshot"]
