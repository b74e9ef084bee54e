"""``crane-sim compare RUN_DIR ...``: several runs side by side after checking their axle layouts."""

from __future__ import annotations

import argparse


def command(args: argparse.Namespace) -> int:
    from ..plots.compare import compare_runs
    from ..results.files import check_output_dir

    out = check_output_dir(args.out if args.out else "comparison")
    res = compare_runs(args.run_dirs, args.labels, axles=args.axles, what=args.what, out_dir=out, svg=args.svg,
                       strict=args.strict, units=args.units, title=getattr(args, "title", None))
    print(f"compared {len(res['runs'])} runs with the same axle layout ({res['runs'][0].n_axles} axles)")
    for note in res["notes"]:
        print(f"note: {note}")
    print(res["table"], end="")
    print(f"files in {out}: " + ", ".join(f.name for f in res["files"]))
    return 0
