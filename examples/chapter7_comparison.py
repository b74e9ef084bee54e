"""Report 7.6 (Table 7.6, Figure 7.30): the rear carrier (truck drive) axle of cases 1-6 side by side.

Run:  python examples/chapter7_comparison.py [--out DIR] [--duration S] [--lean] [--dpi DPI]

Cases: 1 lattice-8470, 2 telescoping-tm9120, 3 telescoping-tm9120-hg,
4 telescoping-gmk6250, 5 truck-semi, 6 truck-semi-wbm, each on its seeded
average road at 20 m/s. The axle layouts differ, so crane-sim compare (which
refuses that by design) is not used: rear_axle_comparison
(crane_model.plots.axle_comparison) takes one axle per run, the last axle of
the carrier or truck (axles 4, 4, 4, 6, 3, 3).
Writes DIR/<preset>/ (run directories), DIR/rear_axle_comparison.png and
DIR/rear_axle_comparison.txt (static, mean, std, DLC, peak per case and the
report's statements next to the numbers).
"""

from __future__ import annotations

import argparse

from crane_model.studies.chapter7 import run_rear_axle_comparison


def main(out_dir: str = "chapter7_comparison", duration: float = 20.0, lean: bool = False, dpi: float | None = None) -> dict:
    res = run_rear_axle_comparison(out_dir, duration=duration, lean=lean, dpi=dpi)
    print("\n".join(res["lines"]))
    return res


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="chapter7_comparison")
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--lean", action="store_true", help="delete the time-history CSVs afterwards")
    ap.add_argument("--dpi", type=float, default=None)
    a = ap.parse_args()
    main(a.out, a.duration, a.lean, a.dpi)
