"""`robobasis sweep`: a behavior over robots and a grid of values, with its report."""

from __future__ import annotations

import argparse
import sys

from robobasis.cli._common import EXIT_INTERRUPTED


def cmd_sweep(args: argparse.Namespace) -> int:
    from robobasis.core.tasks import sweep_report
    from robobasis.core.tasks.sweep import read_results, run_sweep
    from robobasis.core.tasks.sweep_points import load_spec, points

    out = args.out or args.spec.with_suffix(".results.jsonl")
    try:
        run_sweep(
            args.spec,
            out,
            config=args.plugins,
            workers=args.workers,
            resume=args.resume,
            overwrite=args.overwrite,
            on_crash=args.on_crash,
            ray_address=args.ray,
        )
    except KeyboardInterrupt:
        kept = len(read_results(out)) if out.is_file() else 0
        sys.stderr.write(
            f"robobasis sweep: interrupted; {kept} results kept in {out}; --resume runs the rest\n"
        )
        return EXIT_INTERRUPTED
    records = read_results(out, {p.key for p in points(load_spec(args.spec))})
    print(sweep_report.format_summary(records))
    plots = sweep_report.write_plots(records, out.parent)
    print(f"results: {out} ({len(records)} points); plots: {', '.join(str(p) for p in plots)}")
    return 0 if all(r["status"] == "succeeded" for r in records) else 1
