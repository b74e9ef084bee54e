"""Start-up benchmark of issue 13: a warm ``crane-sim simulate lattice-8470 --duration 20`` in under 3 s.

    python benchmarks/startup.py [--engine auto|c|casadi] [--repeats 3] [--duration 20] [--json] [--root DIR]

Runs from this checkout (its crane_model first on the path; ``--root`` another checkout of the
project instead, e.g. an unpacked ``git archive`` of an earlier commit; CRANE_SIM_CACHE as set, the
shared C build cache). One run first warms the cache (builds the library if it is missing),
then ``--repeats`` runs of each:

* the command itself, ``python -m crane_model.cli simulate lattice-8470 --duration 20 --engine E
  --json --out DIR``, timed from outside (interpreter start to exit): the figure the target is about;
* the same steps in a child process that times its parts: import (crane_model.cli and
  crane_model.api), load (``load_vehicle`` and the effective configuration), road, compile
  (finding or building the compiled library), equilibrium, integrate, statistics (as in the run's
  ``wall_parts_s``) and write (the summary and the run directory).

Medians are printed in a table with the ratio to the 3 s target, and, as the baseline measured in
the same run, the floor every run pays: the interpreter start with NumPy and CasADi imported.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET_S = 3.0
PRESET = "lattice-8470"

#: the child that times the parts of one run, the steps of crane_model/commands/simulate.py
_CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
import crane_model.cli
from crane_model import api
t1 = time.perf_counter()
preset, duration, engine, out = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4]
config, vehicle = api.load_vehicle(preset)
config = api.effective_config(config, vehicle, duration=duration)
t2 = time.perf_counter()
res = api.simulate_vehicle(vehicle, config, overrides=config.parameters, progress=False, engine=engine)
t3 = time.perf_counter()
summary = api.vehicle_summary(vehicle, res)
api.write_outputs(vehicle, config, res, out, summary)
t4 = time.perf_counter()
w = res.wall_parts_s
parts = {"import": t1 - t0, "load": t2 - t1}
parts.update({k: w.get(k, 0.0) for k in ("road", "compile", "equilibrium", "integrate", "statistics")})
parts["simulate, other"] = (t3 - t2) - sum(w.get(k, 0.0) for k in ("road", "compile", "equilibrium", "integrate", "statistics"))
parts["write"] = t4 - t3
print(json.dumps({"parts": parts, "in_process_s": t4 - t0, "engine": summary["engine"]}))
"""


def _env(root: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(root) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def _wall(cmd: list[str], root: Path) -> tuple[float, str]:
    t0 = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, env=_env(root), cwd=root)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise SystemExit(f"error: {' '.join(cmd[:6])} ... failed (exit {done.returncode}): {done.stderr.strip()[-400:]}")
    return wall, done.stdout


def cli_command(duration: float, engine: str, out: Path) -> list[str]:
    """The timed command: the CLI of this checkout."""
    return [sys.executable, "-m", "crane_model.cli", "simulate", PRESET, "--duration", f"{duration:g}", "--engine", engine,
            "--json", "--out", str(out)]


def measure(engine: str, repeats: int, duration: float, root: Path = ROOT, progress=print) -> dict:
    """Warm once, then ``repeats`` of the command, of the timed child and of the baseline floor (all s)."""
    with tempfile.TemporaryDirectory(prefix="crane-startup-") as tmp:
        out = Path(tmp) / "run"
        progress(f"warm-up run (engine {engine}) ...")
        _wall(cli_command(duration, engine, out), root)
        totals, children, floors = [], [], []
        for k in range(repeats):
            progress(f"run {k + 1}/{repeats} ...")
            wall, stdout = _wall(cli_command(duration, engine, out), root)
            totals.append(wall)
            engine_used = json.loads(stdout)["engine"]
            _, child = _wall([sys.executable, "-c", _CHILD, PRESET, f"{duration:g}", engine, str(out)], root)
            children.append(json.loads(child.strip().splitlines()[-1]))
            floors.append(_wall([sys.executable, "-c", "import numpy, casadi"], root)[0])
    names = list(children[0]["parts"])
    return {
        "root": str(root),
        "command": " ".join(["crane-sim", *cli_command(duration, engine, Path("DIR"))[3:]]),
        "engine_requested": engine,
        "engine": {k: engine_used.get(k) for k in ("name", "kernels", "integrator", "library_from_cache") if k in engine_used},
        "total_s": statistics.median(totals),
        "totals_s": totals,
        "parts_s": {n: statistics.median(c["parts"][n] for c in children) for n in names},
        "in_process_s": statistics.median(c["in_process_s"] for c in children),
        "floor_s": statistics.median(floors),
        "target_s": TARGET_S,
        "ratio_to_target": statistics.median(totals) / TARGET_S,
        "load_average": os.getloadavg()[0],
    }


def table(r: dict) -> str:
    """The result as text."""
    lines = [f"{r['root']}: {r['command']}   (engine: {r['engine'].get('name')}, {r['engine'].get('kernels', '')}, "
             f"library from cache: {r['engine'].get('library_from_cache')}; load average {r['load_average']:.1f})",
             "", f"{'part':<18} {'median s':>9}"]
    lines += [f"{name:<18} {v:>9.3f}" for name, v in r["parts_s"].items()]
    lines += [f"{'sum (in process)':<18} {r['in_process_s']:>9.3f}",
              "",
              f"{'command, total':<18} {r['total_s']:>9.3f}   (runs: {', '.join(f'{t:.2f}' for t in r['totals_s'])})",
              f"{'baseline floor':<18} {r['floor_s']:>9.3f}   (python -c 'import numpy, casadi')",
              f"target {r['target_s']:g} s: ratio total/target = {r['ratio_to_target']:.2f} "
              f"({'met' if r['ratio_to_target'] < 1.0 else 'NOT met'})"]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--engine", choices=("auto", "c", "casadi"), default="auto", help="the engine to time (default auto)")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs (median), default 3")
    ap.add_argument("--duration", type=float, default=20.0, help="simulated time, s (default 20, the issue's)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--root", type=Path, default=ROOT, help="the checkout to time (default: this one)")
    args = ap.parse_args(argv)
    if args.repeats < 1:
        ap.error(f"--repeats = {args.repeats} is invalid: allowed >= 1")
    if not (args.root / "crane_model" / "cli.py").is_file():
        ap.error(f"--root = {args.root} is invalid: allowed a checkout of crane-sim (with crane_model/cli.py)")
    r = measure(args.engine, args.repeats, args.duration, args.root.resolve(), progress=lambda s: print(s, file=sys.stderr))
    print(json.dumps(r, indent=2) if args.json else table(r))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
