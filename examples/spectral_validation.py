"""Spectral std per tire against the nonlinear time-domain model, every preset (issue 17's validation table).

    python examples/spectral_validation.py [--seeds 10] [--duration 60] [--joints stiff|exact] [--only a,b]  (default: 5 quarter trucks + 6 presets) [--out FILE.md]

Each preset on its configuration's road and speed; the time-domain std per
tire is the mean over seeded runs (each tire from its road arrival on), with
its standard error. Presets whose tires lift off more than 1 % of the time
(Gaussian P(F < 0) of the spectral answer) are flagged: the linear answer
does not hold there. Prints a Markdown table (and writes it with --out).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from crane_model.commands.spectral import load_target
from crane_model.results.files import atomic_write_text
from crane_model.spectral.validation import compare_time_domain

PRESETS = ("telescoping-gmk6250", "telescoping-tm9120-hg", "telescoping-tm9120", "lattice-8470", "truck-semi", "truck-semi-wbm")
QUARTER_TRUCKS = tuple(f"quarter-truck:{s}" for s in ("leaf-spring", "walking-beam", "spring-mount-walking-beam",
                                                        "hydro-pneumatic", "air-ride"))


def tolerance(name: str) -> float:
    """The issue's target: quarter trucks within 2 %, whole vehicles within 5 % (where they do not lift off)."""
    return 0.02 if name.startswith("quarter-truck:") else 0.05


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--duration", type=float, default=60.0, help="s on the road (after the 1 s at rest)")
    ap.add_argument("--joints", choices=("stiff", "exact"), default=None, help="default: each configuration's")
    ap.add_argument("--only", default=None, help="comma-separated presets (default all)")
    ap.add_argument("--out", default=None, help="also write the Markdown table to this file")
    args = ap.parse_args(argv)
    presets = args.only.split(",") if args.only else list(QUARTER_TRUCKS + PRESETS)
    head = (f"{args.seeds} seeds x {args.duration:g} s per preset, joints {args.joints or 'of the configuration'}; "
            "time-domain std from each tire's road arrival; ratio = spectral / time mean; flagged: Gaussian P(F<0) > 1 %; "
            "target: within 2 % (quarter trucks), 5 % (vehicles)")
    lines = [head, "",
             "| preset | tire | spectral std kN | time std kN (+- s.e.) | ratio | P(F<0) | |",
             "|---|---|---:|---:|---:|---:|---|"]
    for name in presets:
        t0 = time.perf_counter()
        tgt = load_target(name, joints=args.joints)
        c = compare_time_domain(tgt.system, tgt.p, tgt.road, speed=tgt.speed, seeds=range(1, args.seeds + 1),
                                duration=args.duration, suspension_groups=tgt.suspension_groups,
                                progress=lambda m, name=name: print(f"  {name} {m}", file=sys.stderr, flush=True))
        flag = c.liftoff_probability.max() > 0.01
        for i, tire in enumerate(c.names):
            tol = tolerance(name)
            mark = "lift-off" if flag else (f"> {100 * tol:.0f} %" if abs(c.ratio[i] - 1) > tol else "")
            lines.append(f"| {name} | {tire} | {c.spectral_std_N[i] / 1e3:.3f} | {c.time_mean_N[i] / 1e3:.3f} +- {c.time_sem_N[i] / 1e3:.3f} "
                         f"| {c.ratio[i]:.3f} | {c.liftoff_probability[i]:.2e} | {mark} |")
        print(f"{name}: {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
        print("\n".join(lines[-len(c.names):]), flush=True)
    text = "\n".join(lines) + "\n"
    if args.out:
        atomic_write_text(args.out, text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
