"""``crane-sim report RUN_DIR``: one self-contained HTML page of a run."""

from __future__ import annotations

import argparse


def command(args: argparse.Namespace) -> int:
    from ..plots.report_html import write_report
    from ..results.rundir import load_run
    from .plot import parse_floats, run_modes

    run = load_run(args.run_dir)
    freqs = parse_floats(args.mode_freqs, "--mode-freqs")
    if args.modes:
        freqs += run_modes(run)
    path = write_report(run, args.out, axles=args.axles, mode_freqs_hz=freqs or None)
    print(f"report: {path}")
    return 0
