"""Report Chapter 7 configuration cases of one preset, compared side by side (Figures 7.4-7.5, 7.12-7.13,
7.19-7.20, 7.24-7.25, 7.29).

Run:  python examples/chapter7_cases.py PRESET [--out DIR] [--duration S] [--lean] [--dpi DPI]

The cases per preset (crane_model/studies/chapter7.py): lattice-8470 and
telescoping-tm9120: no boom, rigid boom, flexible boom (leaf-spring dolly),
walking-beam dolly; telescoping-tm9120-hg: no boom, rigid boom on the
air-ride dolly, flexible boom on a leaf-spring / the air-ride dolly, and the
walking-beam carrier with either dolly (cases 5-6); telescoping-gmk6250: no
boom, rigid boom, flexible boom on a leaf-spring / the air-ride dolly;
truck-semi-wbm: walking-beam against spring-mounted walking-beam tandems.
A swapped suspension keeps the body (mass, inertia, geometry) of the preset
and takes the suspension parameters of the preset that uses it.
Each case is a run directory under DIR/<case>; the comparison (crane-sim
compare, plus the boom connection forces) goes to DIR/compare, the table and
the report's statement to DIR/cases.txt. All cases of a preset have the same
axle layout (the dolly's suspension grouping may differ).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from crane_model.studies.chapter7 import run_cases, study


def main(preset: str = "lattice-8470", out_dir: str | None = None, duration: float = 20.0, lean: bool = False,
         dpi: float | None = None) -> dict:
    s = study(preset)
    res = run_cases(s, Path(out_dir or f"chapter7_{s.slug}/cases"), duration=duration, lean=lean, dpi=dpi)
    print(res["table"])
    print("\n".join(res["lines"]))
    return res


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("preset")
    ap.add_argument("--out", default=None)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--lean", action="store_true", help="no per-case figures; delete the time-history CSVs afterwards")
    ap.add_argument("--dpi", type=float, default=None)
    a = ap.parse_args()
    main(a.preset, a.out, a.duration, a.lean, a.dpi)
