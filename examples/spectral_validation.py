"""Spectral std per tire against the nonlinear time-domain model, every preset (issue 17's validation table).

    python examples/spectral_validation.py [--seeds 10] [--duration 60] [--flagged-seeds N] [--engine auto]
        [--rtol 1e-6] [--atol 1e-8] [--joints stiff|exact] [--only a,b] [--road-scale S]
        [--out FILE.md] [--json FILE.json]

Default targets: the 5 quarter trucks and the 6 presets. Each on its
configuration's road and speed; the time-domain std per tire is the mean over
seeded runs (each tire from its road arrival on), with its standard error.
Targets whose tires lift off more than 1 % of the time (Gaussian P(F < 0) of
the spectral answer, known before any run) are flagged: the linear answer does
not hold there, and ``--flagged-seeds`` may run fewer seeds on them (the table's
"run" column says how many ran). Progress and each target's rows go to stderr
as it finishes; the table goes to stdout once, at the end (and to --out);
--json also writes every seed's time-domain std per tire (N), for paired
comparisons on the same seeds (examples/spectral_linearity.py). --road-scale
runs every target on its road with the amplitude times S (roughness A times
S^2, the same seeded draws; a linear vehicle's std scales by S exactly).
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
from crane_model.core.errors import InputError
from crane_model.results.files import atomic_write_json, atomic_write_text
from crane_model.spectral import spectral_statistics
from crane_model.spectral.road import scaled_road
from crane_model.spectral.validation import Comparison, compare_time_domain

PRESETS = ("telescoping-gmk6250", "telescoping-tm9120-hg", "telescoping-tm9120", "lattice-8470", "truck-semi", "truck-semi-wbm")
QUARTER_TRUCKS = tuple(f"quarter-truck:{s}" for s in ("leaf-spring", "walking-beam", "spring-mount-walking-beam",
                                                        "hydro-pneumatic", "air-ride"))

#: Gaussian lift-off probability above which a target is flagged (the issue's 1 %).
LIFTOFF_FLAG = 0.01

HEADER = ("| target | run (seeds x road) | tire | spectral std kN | time std kN (+- s.e.) | ratio | P(F<0) | |",
          "|---|---|---|---:|---:|---:|---:|---|")


def tolerance(name: str) -> float:
    """The issue's target: quarter trucks within 2 %, whole vehicles within 5 % (where they do not lift off)."""
    return 0.02 if name.startswith("quarter-truck:") else 0.05


def target_rows(name: str, run: str, c: Comparison) -> list[str]:
    """The table rows of one target: one per tire, marked "lift-off" (flagged) or "> tol" (outside the target)."""
    flag = c.liftoff_probability.max() > LIFTOFF_FLAG
    tol = tolerance(name)
    rows = []
    for i, tire in enumerate(c.names):
        mark = "lift-off" if flag else (f"> {100 * tol:.0f} %" if abs(c.ratio[i] - 1) > tol else "")
        rows.append(f"| {name} | {run} | {tire} | {c.spectral_std_N[i] / 1e3:.3f} | {c.time_mean_N[i] / 1e3:.3f} +- "
                    f"{c.time_sem_N[i] / 1e3:.3f} | {c.ratio[i]:.3f} | {c.liftoff_probability[i]:.2e} | {mark} |")
    return rows


def main(argv: list[str] | None = None) -> int:
    try:
        return validate(argv)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


def validate(argv: list[str] | None) -> int:
    """The validation table (see the module docstring); InputError on a bad road scale."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--flagged-seeds", type=int, default=None, help="seeds on flagged targets (default --seeds)")
    ap.add_argument("--duration", type=float, default=60.0, help="s on the road (after the 1 s at rest)")
    ap.add_argument("--engine", choices=("casadi", "c", "auto"), default="auto", help="integration engine (default auto)")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, default=1e-8)
    ap.add_argument("--joints", choices=("stiff", "exact"), default=None, help="default: each configuration's")
    ap.add_argument("--road-scale", type=float, default=None, help="road amplitude factor (default: the road as configured)")
    ap.add_argument("--only", default=None, help="comma-separated targets (default all)")
    ap.add_argument("--out", default=None, help="also write the Markdown table to this file")
    ap.add_argument("--json", default=None, help="also write per-seed stds (N) per target to this JSON file")
    args = ap.parse_args(argv)
    for field, value in (("--seeds", args.seeds), ("--flagged-seeds", args.flagged_seeds)):
        if value is not None and value < 2:
            print(f"error: {field}={value}: at least 2 seeds (the standard error needs their scatter)", file=sys.stderr)
            return 2
    names = args.only.split(",") if args.only else list(QUARTER_TRUCKS + PRESETS)
    flagged_seeds = args.flagged_seeds or args.seeds
    lines, walls, per_target = list(HEADER), [], {}
    t_all = time.perf_counter()

    def write(final: bool) -> str:
        """The table (and JSON) so far; --out/--json rewritten after every target, so an interrupted run keeps its finished targets."""
        scale = "" if args.road_scale is None else f"every road's amplitude x {args.road_scale:g}; "
        head = (f"{scale}Engine {args.engine}, rtol {args.rtol:g}, atol {args.atol:g}, joints {args.joints or 'of the configuration'}; "
                f"{args.seeds} seeds x {args.duration:g} s per target ({flagged_seeds} where flagged: Gaussian P(F<0) > 1 %); "
                "time-domain std from each tire's road arrival; ratio = spectral / time mean; "
                "target: within 2 % (quarter trucks), 5 % (vehicles).")
        done = "" if final else f" (partial: {len(walls)} of {len(names)} targets)"
        foot = f"Wall time {time.perf_counter() - t_all:.0f} s in all{done}: " + ", ".join(walls) + "."
        text = "\n".join([head, ""] + lines + ["", foot]) + "\n"
        if args.out:
            atomic_write_text(args.out, text)
        if args.json:
            atomic_write_json(args.json, {"settings": {"engine": args.engine, "rtol": args.rtol, "atol": args.atol,
                                                       "joints": args.joints, "road_scale": args.road_scale}, "targets": per_target})
        return text

    for name in names:
        t0 = time.perf_counter()
        tgt = load_target(name, joints=args.joints)
        road = tgt.road if args.road_scale is None else scaled_road(tgt.road, tgt.speed, args.road_scale)
        spec = spectral_statistics(tgt.system, tgt.p, road, speed=tgt.speed, suspension_groups=tgt.suspension_groups)
        n = flagged_seeds if spec.liftoff_probability.max() > LIFTOFF_FLAG else args.seeds
        c = compare_time_domain(tgt.system, tgt.p, road, speed=tgt.speed, seeds=range(1, n + 1),
                                duration=args.duration, rtol=args.rtol, atol=args.atol, engine=args.engine,
                                suspension_groups=tgt.suspension_groups,
                                progress=lambda m, name=name: print(f"  {name} {m}", file=sys.stderr, flush=True))
        rows = target_rows(name, f"{n} x {args.duration:g} s", c)
        lines += rows
        per_target[name] = {"road": road, "tires": list(c.names), "seeds": list(range(1, n + 1)), "duration_s": args.duration,
                            "spectral_std_N": c.spectral_std_N.tolist(), "time_std_N": c.time_std_N.tolist(),
                            "liftoff_probability": c.liftoff_probability.tolist(), "wall_s": time.perf_counter() - t0}
        walls.append(f"{name} {time.perf_counter() - t0:.0f} s")
        print(walls[-1] + "\n" + "\n".join(rows), file=sys.stderr, flush=True)
        write(final=False)
    text = write(final=True)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
