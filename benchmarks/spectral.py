"""Timing of the spectral answer and the exact sensitivities against a 10 s time-domain run (issue 17).

    python benchmarks/spectral.py [--preset telescoping-gmk6250] [--repeat 3]

Prints the warm wall time (the vehicle built, its kernels compiled and the
Python functions created once) of ``spectral_statistics`` (target < 0.5 s
on the GMK6250), of ``spectral_gradient`` over every settable parameter
(target < 5 s), and of a 10 s compiled time-domain run, and their ratios.
Also workload (e) of benchmarks/run.py (``--only e``).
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
from crane_model.run import run
from crane_model.spectral import spectral_statistics
from crane_model.spectral.sensitivity import spectral_gradient


def best_of(fn, repeat: int) -> float:
    """Smallest wall time (s) of ``repeat`` calls after one warm-up call."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


TARGET_SPECTRAL_S = 0.5
TARGET_SENSITIVITIES_S = 5.0


def measure(preset: str = "telescoping-gmk6250", repeat: int = 3) -> dict:
    """Warm wall times (s, best of ``repeat``) of the spectral answer, of every sensitivity and of a 10 s time-domain run."""
    tgt = load_target(preset)
    road, v = tgt.road, tgt.speed
    t_spec = best_of(lambda: spectral_statistics(tgt.system, tgt.p, road, speed=v, groups=tgt.groups,
                                                 suspension_groups=tgt.suspension_groups), repeat)
    t_grad = best_of(lambda: spectral_gradient(tgt.system, tgt.p, road, speed=v, suspension_groups=tgt.suspension_groups), repeat)
    t_time = best_of(lambda: run(tgt.system, tgt.p, road, speed=v, duration=11.0, seed=1), 1)
    n_par = len(spectral_gradient(tgt.system, tgt.p, road, speed=v).parameters)
    return {"label": f"{preset}: spectral statistics and sensitivities, warm", "system": tgt.system.summary(), "preset": preset,
            "road": str(road), "speed_m_s": v, "n_parameters": n_par, "spectral_s": t_spec, "sensitivities_s": t_grad,
            "time_domain_10s_s": t_time, "repeat": repeat}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--preset", default="telescoping-gmk6250")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    r = measure(args.preset, args.repeat)
    t_spec, t_grad, t_time = r["spectral_s"], r["sensitivities_s"], r["time_domain_10s_s"]
    print(f"{r['system']}; {r['n_parameters']} settable parameters, road {r['road']}, {r['speed_m_s']:g} m/s")
    print(f"  spectral statistics      {t_spec:8.3f} s  (target < {TARGET_SPECTRAL_S:g} s)   {'met' if t_spec < TARGET_SPECTRAL_S else 'NOT met'}")
    print(f"  sensitivities, all       {t_grad:8.3f} s  (target < {TARGET_SENSITIVITIES_S:g} s)     {'met' if t_grad < TARGET_SENSITIVITIES_S else 'NOT met'}")
    print(f"  time domain, 10 s road   {t_time:8.3f} s")
    print(f"  ratio time / spectral    {t_time / t_spec:8.1f}x; time / sensitivities {t_time / t_grad:.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
