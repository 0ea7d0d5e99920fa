"""A sweep's summary: a table per robot, PNG plots (error histogram, error over the grid)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from robobasis.core.tasks.sweep import summarise


def format_summary(records: list[dict[str, Any]]) -> str:
    """A fixed-width table per robot."""
    lines = [
        f"{'robot':<8} {'points':>7} {'success':>8} {'p50 mm':>10} {'p95 mm':>10} {'max mm':>10}"
    ]

    def mm(v: float | None) -> str:
        return "-" if v is None else f"{v:.2e}"

    for robot, s in summarise(records).items():
        lines.append(
            f"{robot:<8} {s['points']:>7} {s['success_rate']:>7.1%} {mm(s['error_p50_mm']):>10} "
            f"{mm(s['error_p95_mm']):>10} {mm(s['error_max_mm']):>10}"
        )
    return "\n".join(lines)


def write_plots(records: list[dict[str, Any]], folder: Path) -> list[Path]:
    """errors_histogram.png and errors_grid.png in folder."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    robots = sorted({r["robot"] for r in records})
    fig, ax = plt.subplots(figsize=(8, 4))
    for robot in robots:
        errors = [
            r["position_error"] * 1e3
            for r in records
            if r["robot"] == robot
            and r.get("position_error") is not None
            and r["status"] == "succeeded"
        ]
        if errors:
            ax.hist(np.log10(np.maximum(errors, 1e-12)), bins=30, alpha=0.6, label=robot)
    ax.set_xlabel("log10 final position error (mm)")
    ax.set_ylabel("points")
    ax.legend()
    ax.set_title("Final position error per robot")
    # Fixed margins: tight_layout measured every tick label and took 40 % of the plotting.
    fig.subplots_adjust(left=0.09, right=0.97, bottom=0.13, top=0.9)
    histogram = folder / "errors_histogram.png"
    fig.savefig(histogram, dpi=110)
    plt.close(fig)
    axes = list(records[0]["values"]) if records else []
    fig, panels = plt.subplots(
        1, max(1, len(robots)), figsize=(4.5 * max(1, len(robots)), 4), squeeze=False
    )
    for ax, robot in zip(panels[0], robots, strict=False):
        rows = [r for r in records if r["robot"] == robot]
        if len(axes) >= 2:
            x = [float(np.ravel(r["values"][axes[0]])[0]) for r in rows]
            y = [float(np.ravel(r["values"][axes[1]])[0]) for r in rows]
        else:
            x = list(range(len(rows)))
            y = [0.0] * len(rows)
        err = [
            np.nan if r.get("position_error") is None else r["position_error"] * 1e3 for r in rows
        ]
        failed = [r["status"] != "succeeded" for r in rows]
        points = ax.scatter(x, y, c=err, cmap="viridis")
        ax.scatter(
            [a for a, f in zip(x, failed, strict=True) if f],
            [b for b, f in zip(y, failed, strict=True) if f],
            marker="x",
            color="red",
            label="failed",
        )
        ax.set_title(robot)
        ax.set_xlabel(axes[0] if axes else "point")
        ax.set_ylabel(axes[1] if len(axes) > 1 else "")
        fig.colorbar(points, ax=ax, label="error (mm)")
    fig.subplots_adjust(left=0.08, right=0.97, bottom=0.13, top=0.9, wspace=0.45)
    grid = folder / "errors_grid.png"
    fig.savefig(grid, dpi=110)
    plt.close(fig)
    return [histogram, grid]
