"""Report Chapter 7 studies of one preset: PSD and power shares (Tables 7.1-7.5) and its parameter sweeps.

Run:  python examples/chapter7_studies.py PRESET [--out DIR] [--duration S] [--points N] [--lean] [--dpi DPI]

PRESET is a preset name or its study slug:
  lattice-8470 (lattice, 7.2: Table 7.1; boom frequency, load block, dolly position: Figures 7.6-7.8)
  telescoping-tm9120 (tm9120, 7.3: Table 7.2; Figures 7.14-7.16)
  telescoping-tm9120-hg (tm9120_hg, 7.4.1: Table 7.3; hydraulic line diameter)
  telescoping-gmk6250 (gmk6250, 7.4.2: Table 7.4; hydraulic line diameter)
  truck-semi-wbm (truck, 7.5: Table 7.5)

Every run is on the preset's seeded average road at 20 m/s. What each study
sweeps, and the report's statements, are data in
crane_model/studies/chapter7.py (one code path for every preset): the boom
frequency is the runtime factor boom.stiffness_scale (one compilation), the
hydraulic line diameters are runtime parameters, load block and dolly
position rebuild the vehicle per point.
Writes into DIR (default chapter7_<slug>): run/ (run directory of the base
case with figures), one folder per sweep (sweep.txt, sweep.csv, sweep.json,
std_per_axle.png) and chapter7_<slug>.txt (the report's statements next to
what this project finds). --lean drops the time-history CSVs afterwards.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from crane_model.studies.chapter7 import run_power, run_sweeps, study


def main(preset: str = "lattice-8470", out_dir: str | None = None, duration: float = 20.0, points: int = 6,
         lean: bool = False, dpi: float | None = None) -> dict:
    s = study(preset)
    out = Path(out_dir or f"chapter7_{s.slug}")
    base = run_power(s, out, duration=duration, lean=lean, dpi=dpi)
    sweeps, lines = run_sweeps(s, out, duration=duration, points=points, vehicle=base["vehicle"], config=base["config"], dpi=dpi)
    text = "\n".join(base["lines"] + lines) + "\n"
    (out / f"chapter7_{s.slug}.txt").write_text(text)
    print(text)
    return {"study": s, "run": base["run"], "tables": base["tables"], **sweeps}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("preset")
    ap.add_argument("--out", default=None)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--points", type=int, default=6)
    ap.add_argument("--lean", action="store_true", help="delete the time-history CSVs of the run directory afterwards")
    ap.add_argument("--dpi", type=float, default=None)
    a = ap.parse_args()
    main(a.preset, a.out, a.duration, a.points, a.lean, a.dpi)
