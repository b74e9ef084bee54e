"""Where a spectral / time-domain gap comes from: the spectral integral, or the model's nonlinearity (issue 17).

    python examples/spectral_linearity.py TARGET [--seeds 10] [--small-seeds 10] [--duration 60] [--linear-seeds 40] [--scale 0.1]
        [--engine auto] [--rtol 1e-6] [--atol 1e-8] [--nonlinear FILE.json] [--small FILE.json] [--out FILE.md]

Per tire of TARGET (on its configuration's road and speed), four stds:

* S, the spectral answer (the linearised vehicle, integrated over frequency);
* L, the same linearised vehicle stepped exactly through time on the same
  seeded roads as the nonlinear runs (:mod:`crane_model.spectral.linear_time`),
  on ``--linear-seeds`` seeds (cheap): S / L tests the spectral integral and its
  delays, with nothing nonlinear in between; S / L_late takes each record from
  ``--settle`` s after the tire's road arrival (the vehicle starts at rest: a
  lightly damped mode needs a few of its decay times to reach its stationary
  level, which lowers the std of a record that starts at the arrival);
* N, the nonlinear compiled model on seeds 1..``--seeds`` (read from a
  ``spectral_validation.py --json`` file with ``--nonlinear``, or run here)
  L / N per seed, paired on the same road, isolates the nonlinearity;
* N_s, the nonlinear model on the same roads scaled by ``--scale`` in
  amplitude (roughness A times scale^2, the same random draws), seeds
  1..``--small-seeds`` (read from ``spectral_validation.py --road-scale S
  --json`` with ``--small``, or run here): a linear
  system's std scales by exactly ``scale``, so ``scale L / N_s`` -> 1 says the
  gap of L / N is a nonlinearity of the model at full amplitude.

Ratios are the seed means of per-seed ratios, +- their standard error.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from crane_model.commands.spectral import load_target
from crane_model.core.errors import InputError
from crane_model.linear import linearize
from crane_model.results.files import atomic_write_text
from crane_model.roads.spec import make_road
from crane_model.run import run
from crane_model.simulate import time_grid
from crane_model.spectral import spectral_statistics
from crane_model.spectral.linear_time import linear_tire_forces_on_roads
from crane_model.spectral.road import scaled_road
from crane_model.spectral.validation import window_std

START_S = 1.0
DT_S = 1e-3
#: Seeds of the linear model stepped together (memory ~ 20 MB per seed and minute of road).
LINEAR_BATCH = 20


def mean_sem(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Seed mean and its standard error along axis 0."""
    return x.mean(axis=0), x.std(axis=0, ddof=1) / math.sqrt(x.shape[0])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("target")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--small-seeds", type=int, default=None, help="seeds of the small-amplitude runs (default --seeds)")
    ap.add_argument("--linear-seeds", type=int, default=40)
    ap.add_argument("--duration", type=float, default=60.0, help="s on the road (after the 1 s at rest)")
    ap.add_argument("--settle", type=float, default=20.0, help="s after the road arrival where L_late starts")
    ap.add_argument("--scale", type=float, default=0.1, help="road amplitude factor of the small-amplitude runs")
    ap.add_argument("--engine", choices=("casadi", "c", "auto"), default="auto")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, default=1e-8)
    ap.add_argument("--nonlinear", default=None, help="spectral_validation.py --json file with this target's full-amplitude runs")
    ap.add_argument("--small", default=None, help="spectral_validation.py --road-scale --json file with this target's small-amplitude runs")
    ap.add_argument("--out", default=None, help="also write the Markdown table here")
    args = ap.parse_args(argv)
    small_seeds = args.small_seeds or args.seeds
    if min(args.seeds, small_seeds) < 2 or args.linear_seeds < max(args.seeds, small_seeds):
        print(f"error: --seeds={args.seeds} --small-seeds={small_seeds} --linear-seeds={args.linear_seeds}: "
              "need 2 <= seeds, small-seeds <= linear-seeds", file=sys.stderr)
        return 2
    if not 0 < args.scale < 1:
        print(f"error: --scale={args.scale}: a factor in (0, 1)", file=sys.stderr)
        return 2
    t_all = time.perf_counter()
    tgt = load_target(args.target)
    system, p, speed = tgt.system, tgt.p, tgt.speed
    try:
        small_road = scaled_road(tgt.road, speed, args.scale)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    spec = spectral_statistics(system, p, tgt.road, speed=speed)
    spec_small = spectral_statistics(system, p, small_road, speed=speed)
    lin = linearize(system, p=p)
    delays = np.asarray(system.tire_x, float) / speed
    t = time_grid(START_S + args.duration, DT_S)
    log = lambda m: print(f"  {args.target} {m}", file=sys.stderr, flush=True)

    if not 0 < args.settle < args.duration - 10:
        print(f"error: --settle={args.settle}: between 0 and duration - 10 s", file=sys.stderr)
        return 2
    L, L_late = [], []
    for first in range(1, args.linear_seeds + 1, LINEAR_BATCH):
        roads = [make_road(tgt.road, speed=speed, duration=START_S + args.duration, seed=seed, start_time=START_S)
                 for seed in range(first, min(first + LINEAR_BATCH, args.linear_seeds + 1))]
        for f in linear_tire_forces_on_roads(lin, roads, t, speed):
            L.append(window_std(t, f, delays, START_S))
            L_late.append(window_std(t, f, delays, START_S + args.settle))
    L, L_late = np.array(L), np.array(L_late)
    log(f"linear: {args.linear_seeds} seeds")

    def nonlinear(road_spec, n_seeds: int) -> np.ndarray:
        out = []
        for seed in range(1, n_seeds + 1):
            sim = run(system, p, road_spec, speed=speed, duration=START_S + args.duration, seed=seed, start_time=START_S,
                      rtol=args.rtol, atol=args.atol, engine=args.engine).simulation
            if not np.allclose(sim.t, t):
                raise RuntimeError("the run's output grid is not the linear one")
            out.append(window_std(sim.t, sim.tire_forces, delays, START_S))
            log(f"nonlinear road {road_spec} seed {seed}: {sim.wall_s:.1f} s wall")
        return np.array(out)

    def saved(path: str, n_seeds: int, road) -> np.ndarray | None:
        """Per-seed stds of seeds 1..n_seeds from a spectral_validation.py --json file (None: it has fewer/other runs)."""
        d = json.loads(Path(path).read_text())["targets"][args.target]
        if d["duration_s"] != args.duration or d["seeds"][:n_seeds] != list(range(1, n_seeds + 1)) or d["road"] != road:
            print(f"error: {path}: {args.target} not run on seeds 1..{n_seeds} x {args.duration:g} s on road {road}", file=sys.stderr)
            return None
        return np.array(d["time_std_N"])[:n_seeds]

    N = saved(args.nonlinear, args.seeds, tgt.road) if args.nonlinear else nonlinear(tgt.road, args.seeds)
    if N is None:
        return 2
    Ns = saved(args.small, small_seeds, small_road) if args.small else nonlinear(small_road, small_seeds)
    if Ns is None:
        return 2

    n = args.seeds
    S_L, S_L_se = mean_sem(spec.std_N[None, :] / L)
    S_Ll, S_Ll_se = mean_sem(spec.std_N[None, :] / L_late)
    L_N, L_N_se = mean_sem(L[:n] / N)
    sL_Ns, sL_Ns_se = mean_sem(args.scale * L[:small_seeds] / Ns)
    S_N, S_N_se = spec.std_N / N.mean(axis=0), spec.std_N * N.std(axis=0, ddof=1) / math.sqrt(n) / N.mean(axis=0) ** 2
    Ss_Ns = spec_small.std_N / Ns.mean(axis=0)
    lines = [
        (f"{args.target} on {tgt.road} at {speed:g} m/s; nonlinear: {n} seeds x {args.duration:g} s (engine {args.engine}, "
         f"rtol {args.rtol:g}); linear in time: {args.linear_seeds} seeds; small amplitude: {small_seeds} seeds, road x {args.scale:g} "
         f"(A = {small_road['roughness']:.3g} m); ratios: seed mean +- s.e."),
        "",
        (f"| tire | S kN | S / N (full) | S / L (spectral integral) | S / L_late (from {args.settle:g} s) | L / N (nonlinearity, paired) | "
         f"{args.scale:g} L / N_s (paired) | S_s / N_s | P(F<0) |"),
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for i, tire in enumerate(spec.names):
        lines.append(f"| {tire} | {spec.std_N[i] / 1e3:.3f} | {S_N[i]:.4f} +- {S_N_se[i]:.4f} | {S_L[i]:.4f} +- {S_L_se[i]:.4f} | "
                     f"{S_Ll[i]:.4f} +- {S_Ll_se[i]:.4f} | "
                     f"{L_N[i]:.4f} +- {L_N_se[i]:.4f} | {sL_Ns[i]:.4f} +- {sL_Ns_se[i]:.4f} | {Ss_Ns[i]:.4f} | "
                     f"{spec.liftoff_probability[i]:.1e} |")
    lines += ["", f"Wall time {time.perf_counter() - t_all:.0f} s."]
    text = "\n".join(lines) + "\n"
    if args.out:
        atomic_write_text(args.out, text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
