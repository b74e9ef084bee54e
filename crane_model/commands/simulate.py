"""``crane-sim simulate``: a configured vehicle on a road, per-axle loads, run directory."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..api import (
    effective_config,
    load_vehicle,
    parse_set,
    simulate_vehicle,
    vehicle_summary,
    write_keeping_earlier,
    write_outputs,
)
from ..results.run_files import check_run_dir
from ..results.units_out import json_in_units, output_units


def command(args: argparse.Namespace) -> int:
    if args.out:
        check_run_dir(args.out)  # before the run, not after it
    config, vehicle = load_vehicle(args.target, args.joints)
    config = effective_config(config, vehicle, road=args.road, speed=args.speed, duration=args.duration, seed=args.seed, dt=args.dt,
                              settle=args.settle, overrides=parse_set(args.set, vehicle.system))
    res = simulate_vehicle(vehicle, config, overrides=config.parameters, progress=not args.json)
    summary = vehicle_summary(vehicle, res)
    out_dir = args.out or str(Path("runs") / vehicle.name)
    kept = write_keeping_earlier(vehicle, config, res, out_dir, summary) if args.out is None else None
    if args.out is not None:
        write_outputs(vehicle, config, res, out_dir, summary)
    u = output_units(getattr(args, "units", None))  # --units: printed output only; the run directory stays SI
    if args.json:
        print(json.dumps(json_in_units(summary, u), indent=2))
        return 0
    print(f"{vehicle.name}: carrier {vehicle.carrier}, dolly {vehicle.dolly}, boom {vehicle.boom}")
    print(f"road {res.road.name}, {res.speed_m_s:g} m/s, {res.simulation.t[-1]:g} s, {vehicle.system.nx} states, {res.wall_text()}")
    print(res.table(u.system))
    ps = summary["power_share"]
    parts = [k for k in ("carrier", "dolly", "truck", "trailer") if k in ps]
    print("share of dynamic road power: " + ", ".join(f"{k} {100 * ps[k]:.0f} %" for k in parts))
    print(f"total weight {u.force(summary['total_weight_N']):.{2 if u.system == 'si' else 0}f} {u.force.name}; run directory {out_dir}"
          + (f" (the previous run kept as {kept})" if kept else ""))
    return 0
