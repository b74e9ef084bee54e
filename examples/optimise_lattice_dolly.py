"""Issue 17 study (b): the lattice-8470's dolly suspension (stiffness, damping) for the least fourth-power road damage.

    python examples/optimise_lattice_dolly.py [--out DIR] [--seeds 10] [--duration 10]

One leaf-spring stiffness and one damping for all three dolly axles (tied:
the same suspension on every axle, so the static load sharing stays the
preset's), bounds 0.25x-4x the preset's; objective: the dolly group's
fourth-power damage sum E[F^4] / sum P0^4 (spectral, exact gradients);
constraint: every dolly spring's static deflection within 20-80 mm. Then
the optimum against the baseline in the time domain on 10 seeded roads
(paired per seed, 95 % interval). Prints the report and the wall time
(the issue's target: under 2 minutes).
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

AXLES = ("dolly_1", "dolly_2", "dolly_3")


def arguments(out: str, seeds: int, duration: float, engine: str = "auto") -> list[str]:
    """The ``crane-sim optimize`` command line of the study (``engine``: of the time-domain check)."""
    args = ["optimize", "lattice-8470", "--vary", ",".join(f"{a}.k_s" for a in AXLES), "--vary", ",".join(f"{a}.b_s" for a in AXLES),
            "--objective", "damage:dolly"]
    for a in AXLES:
        args += ["--constraint", f"deflection:{a}=0.02:0.08"]
    return args + ["--seeds", str(seeds), "--duration", str(duration), "--engine", engine, "--out", out]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="out/optimise_lattice_dolly")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--duration", type=float, default=10.0, help="s of road per time-domain run")
    ap.add_argument("--engine", choices=("auto", "c", "casadi"), default="auto",
                    help="engine of the time-domain runs (default auto: the C engine where it can be built)")
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    rc = cli(arguments(a.out, a.seeds, a.duration, a.engine))
    print(f"study (b) wall time: {time.perf_counter() - t0:.1f} s (vehicle build, optimisation and {2 * a.seeds} time-domain runs)")
    return rc


if __name__ == "__main__":
    sys.exit(main())
