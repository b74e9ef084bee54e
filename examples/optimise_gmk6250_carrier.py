"""Issue 17 study (c): the GMK6250's hydro-pneumatic carrier (line diameter, gas volume) for the least carrier DLC.

    python examples/optimise_gmk6250_carrier.py [--out DIR] [--seeds 10] [--duration 10]

One hydraulic line diameter and one accumulator gas volume for the three
carrier groups (tied), bounds 0.25x-4x the preset's (the diameter 5-30 mm);
objective: the mean DLC of the six carrier axles (spectral, exact
gradients); constraints: each group's gauge gas pressure within 1-25 MPa
over static +- 3 std, the stroke (gas volume / piston area) beyond +-60 mm
at most 1 % of the time, and every tire's lift-off probability under 1 %.
Then the optimum against the baseline in the time domain (paired seeds).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from crane_model.cli import main as cli

GROUPS = ("carrier_1", "carrier_2", "carrier_3")


def arguments(out: str, seeds: int, duration: float) -> list[str]:
    """The ``crane-sim optimize`` command line of the study."""
    args = ["optimize", "telescoping-gmk6250", "--vary", ",".join(f"{g}.D" for g in GROUPS) + "=0.005:0.03",
            "--vary", ",".join(f"{g}.V_s" for g in GROUPS), "--objective", "dlc:carrier/axles", "--constraint", "liftoff=0.01"]
    for g in GROUPS:
        args += ["--constraint", f"pressure:{g}=1e6:2.5e7", "--constraint", f"stroke:{g}=0.06:0.01"]
    return args + ["--seeds", str(seeds), "--duration", str(duration), "--out", out]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="out/optimise_gmk6250_carrier")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--duration", type=float, default=10.0, help="s of road per time-domain run")
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    rc = cli(arguments(a.out, a.seeds, a.duration))
    print(f"study (c) wall time: {time.perf_counter() - t0:.1f} s")
    return rc


if __name__ == "__main__":
    sys.exit(main())
