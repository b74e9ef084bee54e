"""Report Chapter 7 studies of one preset: PSD and power shares (Tables 7.1-7.5) and its parameter sweeps.

Run:  python examples/chapter7_studies.py PRESET [--out DIR] [--duration S] [--points N] [--lean] [--dpi DPI] [--only PARTS]

PRESET is a preset name or its study slug:
  lattice-8470 (lattice, 7.2: Table 7.1; boom frequency, load block, dolly position: Figures 7.6-7.8)
  telescoping-tm9120 (tm9120, 7.3: Table 7.2; Figures 7.14-7.16)
  telescoping-tm9120-hg (tm9120_hg, 7.4.1: Table 7.3; hydraulic line diameter)
  telescoping-gmk6250 (gmk6250, 7.4.2: Table 7.4; hydraulic line diameter)
  truck-semi-wbm (truck, 7.5: Table 7.5)

Every run is on the preset's seeded average road at 20 m/s. What each study
sweeps, and the report's statements, are data in
crane_model/studies/chapter7.py (one code path for every preset): the boom
frequency is boom.frequency_hz (the report's definition, first free-free
bending with the load block), mapped exactly onto the runtime factor
boom.stiffness_scale (one compilation); the hydraulic line diameters are
runtime parameters, load block and dolly position rebuild the vehicle per point.
--only power,boom_frequency (comma list of "power" and sweep names) re-runs only
those parts; their sections replace the old ones in chapter7_<slug>.txt.
Writes into DIR (default chapter7_<slug>): run/ (run directory of the base
case with figures), one folder per sweep (sweep.txt, sweep.csv, sweep.json,
std_per_axle.png) and chapter7_<slug>.txt (the report's statements next to
what this project finds). --lean drops the time-history CSVs afterwards.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from crane_model.studies.chapter7 import run_power, run_sweeps, study


def _sections(text: str, names: list[str]) -> dict[str, str]:
    """Split a chapter7_<slug>.txt into its power section and one section per sweep name."""
    cuts = sorted((text.find(f"\n\n{n}: "), n) for n in names if f"\n\n{n}: " in text)
    out, start, key = {}, 0, "power"
    for pos, name in cuts:
        out[key] = text[start:pos]
        start, key = pos, name
    out[key] = text[start:].rstrip("\n")
    return out


def main(preset: str = "lattice-8470", out_dir: str | None = None, duration: float = 20.0, points: int = 6,
         lean: bool = False, dpi: float | None = None, only: list[str] | None = None) -> dict:
    s = study(preset)
    out = Path(out_dir or f"chapter7_{s.slug}")
    names = [sp.name for sp in s.sweeps]
    parts = ["power", *names] if only is None else list(only)
    unknown = [p for p in parts if p not in ("power", *names)]
    if unknown:
        raise SystemExit(f"error: --only = {unknown[0]!r} is invalid: allowed power or a sweep of {s.slug}: {', '.join(names)}")
    base = run_power(s, out, duration=duration, lean=lean, dpi=dpi) if "power" in parts else None
    chosen = dataclasses.replace(s, sweeps=tuple(sp for sp in s.sweeps if sp.name in parts))
    sweeps, lines = run_sweeps(chosen, out, duration=duration, points=points, vehicle=base and base["vehicle"],
                               config=base and base["config"], dpi=dpi)
    path = out / f"chapter7_{s.slug}.txt"
    old = _sections(path.read_text(), names) if only is not None and path.exists() else {}
    new = _sections(("" if base else "\n") + "\n".join((base["lines"] if base else []) + lines), names)
    if base is None:
        new.pop("power", None)
    merged = {**old, **new}
    text = "".join(merged[k] for k in ["power", *names] if k in merged).strip("\n") + "\n"
    path.write_text(text)
    print(text)
    return {"study": s, "run": base and base["run"], "tables": base and base["tables"], **sweeps}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("preset")
    ap.add_argument("--out", default=None)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--points", type=int, default=6)
    ap.add_argument("--lean", action="store_true", help="delete the time-history CSVs of the run directory afterwards")
    ap.add_argument("--dpi", type=float, default=None)
    ap.add_argument("--only", default=None, help="comma list: power and/or sweep names (default: everything)")
    a = ap.parse_args()
    main(a.preset, a.out, a.duration, a.points, a.lean, a.dpi, a.only.split(",") if a.only else None)
