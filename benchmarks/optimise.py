"""Wall time of issue 17's study (b) (target: under 2 minutes), against one time-domain run of the same vehicle.

    python benchmarks/optimise.py [--seeds 10] [--duration 10]

Runs examples/optimise_lattice_dolly.py's ``crane-sim optimize`` end to end
in this process (vehicle build, spectral optimisation, 2 x seeds
time-domain runs, files written to a temporary folder) and, as the
baseline in the same run, one time-domain run of the lattice-8470 of the
same length. Prints both, their ratio and the target.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
for p in (ROOT, ROOT / "examples"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

from optimise_lattice_dolly import arguments

from crane_model.cli import main as cli
from crane_model.commands.spectral import load_target
from crane_model.run import run

TARGET_S = 120.0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--engine", choices=("auto", "c", "casadi"), default="auto", help="engine of the time-domain runs")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        rc = cli(arguments(str(Path(tmp) / "out"), a.seeds, a.duration, a.engine))
        study = time.perf_counter() - t0
    if rc:
        return rc
    tgt = load_target("lattice-8470")
    t0 = time.perf_counter()
    run(tgt.system, tgt.p, tgt.road, speed=tgt.speed, duration=1.0 + a.duration, seed=1, rtol=1e-6, atol=1e-8, engine=a.engine)
    one = time.perf_counter() - t0
    print(f"study (b) end to end: {study:.1f} s (target < {TARGET_S:.0f} s: {'met' if study < TARGET_S else 'NOT met'})")
    print(f"one {a.duration:g} s time-domain run (warm, engine {a.engine}): {one:.2f} s; ratio study / run = {study / one:.1f} "
          f"(the study does {2 * a.seeds} such runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
