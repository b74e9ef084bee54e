"""Issue 18: a study on the local dask cluster, 1 worker against 2, and the per-point overhead.

    python benchmarks/study_scaling.py                       # 64 points x 10 s of TM9120, then 200 near-empty points
    python benchmarks/study_scaling.py --points 8 --duration 3 --overhead-points 60   # a quick version

Part 1: a 64-point Latin hypercube (boom frequency x dolly springs) of the TM9120
preset, each point 10 s on the average road, run into a fresh study folder with a
local cluster of 1 worker, then of 2 (the same as ``crane-sim study --workers N``).
Wall times exclude starting the cluster; the ratio t(1) / t(2) has the target
>= 1.7 on a 2-core machine, and the two datasets must be identical row for row.

Part 2: near-empty points (the quarter truck, just past the last tire's road
arrival, 10 ms output samples, one metric) on 1 worker: overhead per point =
the worker's time from its first point's start to its last point's end, per
point, minus the mean time inside a point (the scheduler's round trip between
two tasks, with a queue of tasks waiting); target < 50 ms. The once-per-study costs (model broadcast,
consolidation) are printed apart.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

TARGET_RATIO = 1.7
TARGET_OVERHEAD_S = 0.050


def scaling_study(points: int, duration: float):
    from crane_model.studies.design import resolve, study_from_dict

    doc = {"kind": "study", "schema_version": 1, "name": "tm9120-scaling", "target": "telescoping-tm9120", "duration_s": duration,
           "roads": ["average"], "speeds_m_s": [20.0], "seeds": [1], "metrics": ["static", "mean", "std", "dlc", "power_share"],
           "design": {"method": "lhs", "points": points, "seed": 18},
           "parameters": {"boom.frequency_hz": {"low": 2.0, "high": 3.5},
                          "dolly_k_s": {"names": ["dolly_1.k_s", "dolly_2.k_s", "dolly_3.k_s"], "low": 3e5, "high": 8e5}}}
    return resolve(study_from_dict(doc))


def overhead_study(points: int):
    from crane_model.studies.design import resolve, study_from_dict

    doc = {"kind": "study", "schema_version": 1, "name": "overhead", "target": "quarter-truck:leaf-spring", "duration_s": 1.1,
           "dt_s": 0.01, "metrics": ["static"], "seeds": {"first": 1, "count": points},
           "design": {"method": "list", "points": [{"sprung.M": 8880.0}]}}
    return resolve(study_from_dict(doc))


def timed_run(rs, workers: int, out: Path):
    """(study wall s excluding cluster start, cluster start s, outcome)."""
    from crane_model.studies.executor import Executor
    from crane_model.studies.runner import run_study

    t0 = time.perf_counter()
    with Executor(workers=workers) as ex:
        ex.client.wait_for_workers(workers)
        t1 = time.perf_counter()
        res = run_study(rs, out, ex, analyse=False)
        t2 = time.perf_counter()
    assert res.complete and res.failed == 0, (res.complete, res.failed)
    return t2 - t1, t1 - t0, res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=64, help="points of the TM9120 study (default 64)")
    ap.add_argument("--duration", type=float, default=10.0, help="simulated seconds per point (default 10)")
    ap.add_argument("--overhead-points", type=int, default=200, help="near-empty points for the overhead (default 200; 0: skip)")
    ap.add_argument("--skip-scaling", action="store_true", help="only the overhead part")
    args = ap.parse_args(argv)
    os.environ.setdefault("CRANE_SIM_CACHE", str(Path.home() / ".cache" / "crane-sim"))
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, load average "
          f"{' '.join(f'{x:.1f}' for x in os.getloadavg())} (a loaded machine gives LOADED figures)")
    ok = True
    with tempfile.TemporaryDirectory(prefix="crane-sim-study-bench-") as tmp:
        tmp = Path(tmp)
        if not args.skip_scaling:
            rs = scaling_study(args.points, args.duration)
            print(f"study: {len(rs.points)} points x {args.duration:g} s of {rs.model.name} (LHS: boom frequency, dolly springs)")
            t1, s1, r1 = timed_run(rs, 1, tmp / "one")
            print(f"  1 worker : {t1:8.1f} s wall ({t1 / len(rs.points):.2f} s per point; cluster start {s1:.1f} s, not counted)")
            t2, s2, r2 = timed_run(rs, 2, tmp / "two")
            print(f"  2 workers: {t2:8.1f} s wall ({t2 / len(rs.points):.2f} s per point; cluster start {s2:.1f} s, not counted)")
            same = r1.table.equals(r2.table)
            ratio = t1 / t2
            print(f"  speed-up 2 vs 1 workers: {ratio:.2f}x (target >= {TARGET_RATIO}x): {'met' if ratio >= TARGET_RATIO else 'NOT met'}")
            print(f"  rows identical (1 vs 2 workers, {r1.table.num_rows} rows): {'yes' if same else 'NO'}")
            ok &= same and ratio >= TARGET_RATIO
        if args.overhead_points:
            rs = overhead_study(args.overhead_points)
            t, _start, r = timed_run(rs, 1, tmp / "overhead")
            spans = sorted(r.point_spans)[1:]  # the first point also loads the model
            inside = sum(e - b for b, e in spans) / len(spans)
            per = (spans[-1][1] - spans[0][0]) / len(spans)  # one worker: its points one after the other
            over = per - inside
            fixed = t - (spans[-1][1] - spans[0][0])
            print(f"overhead: {len(rs.points)} near-empty points on 1 worker: {per * 1e3:.1f} ms per point on the worker's clock, "
                  f"of which {inside * 1e3:.1f} ms inside the point: overhead {over * 1e3:.1f} ms per point "
                  f"(target < {TARGET_OVERHEAD_S * 1e3:.0f} ms): {'met' if over < TARGET_OVERHEAD_S else 'NOT met'}")
            print(f"  once per study: {fixed:.2f} s (compile/pickle and broadcast the model, first point, manifest, consolidation); "
                  f"all in: {t / len(rs.points) * 1e3:.1f} ms per point")
            ok &= over < TARGET_OVERHEAD_S
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
