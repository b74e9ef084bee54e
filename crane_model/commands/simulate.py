"""``crane-sim simulate``: a configured vehicle on a road, per-axle loads, run directory."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from ..core.errors import InputError
from ..progress import ProgressBar
from ..results.run_files import write_run_dir
from ..results.units_out import json_in_units, output_units
from ..roads.base import tire_elevations
from ..run import RunResult, run
from ..vehicles.gas_springs import gas_spring_states


def parse_set(items: list[str] | None) -> dict[str, float]:
    """``NAME=VALUE`` overrides of runtime parameters (SI values)."""
    out: dict[str, float] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise InputError("--set", item, "NAME=VALUE with a runtime parameter name")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise InputError(f"--set {name}", value, "a number in SI units") from None
    return out


def load_vehicle(target: str, joints: str | None = None):
    """Vehicle of a preset name or a configuration file, plus its config.

    ``joints`` (``"stiff"`` or ``"exact"``) overrides the configuration's joint mode.
    """
    import dataclasses

    from ..laws.joint import check_joints
    from ..vehicles import build_vehicle, load_config

    config = load_config(target)
    if joints is not None:
        config = dataclasses.replace(config, joints=check_joints(joints, "--joints"))
    return config, build_vehicle(config)


def simulate_vehicle(vehicle, config, *, road=None, speed=None, duration=None, seed=None, overrides=None, dt=1e-3, settle=0.0,
                     progress=True) -> RunResult:
    """Run a vehicle with the config's road/speed/duration unless given."""
    road = config.road if road is None else road
    speed = config.speed_m_s if speed is None else speed
    duration = config.duration_s if duration is None else duration
    seed = config.seed if seed is None else seed
    if not (np.isfinite(speed) and speed > 0):
        raise InputError("speed", speed, "a finite speed > 0 m/s")
    p = vehicle.system.parameter_vector({**vehicle.parameters, **(overrides or {})})
    bar = ProgressBar(f"{vehicle.name} {duration:g} s") if progress else None
    return run(
        vehicle.system, p, road, speed=speed, duration=duration, seed=seed, start_time=config.start_time_s, settle=settle, dt=dt,
        groups=[a.group for a in vehicle.axles], suspension_groups=[a.suspension for a in vehicle.axles], progress=bar,
    )


def vehicle_summary(vehicle, res: RunResult) -> dict:
    out = res.summary()
    out["name"] = vehicle.name
    out["carrier"], out["dolly"], out["boom"] = vehicle.carrier, vehicle.dolly, vehicle.boom
    out["total_weight_N"] = float(vehicle.total_weight_N(res.simulation.p))
    out["sum_static_N"] = float(sum(a["static_N"] for a in out["axles"]))
    out["gas_springs"] = gas_spring_states(vehicle.system, res.simulation.equilibrium.x, res.simulation.equilibrium.p)
    for a, axle in zip(out["axles"], vehicle.axles):
        a["index"], a["x_m"] = axle.index, axle.x_m
    return out


def write_outputs(vehicle, config, res: RunResult, out_dir: str, summary: dict) -> Path:
    sim = res.simulation
    labels = [f"axle_{a.index}" for a in vehicle.axles]
    conn = [n for n in vehicle.connection_outputs]
    conn_f = np.array([sim.output(n) for n in conn]) if conn else np.zeros((0, sim.t.size))
    delays = np.asarray(vehicle.system.tire_x) / res.speed_m_s
    road = tire_elevations(res.road, sim.t, delays)
    try:
        from ..vehicles import config_text

        text = config_text(config)
    except ImportError:
        text = None
    return write_run_dir(
        out_dir, t=sim.t, axle_labels=labels, tire_forces=sim.tire_forces, connection_labels=conn,
        connection_forces=conn_f, road_elevations=road, summary=summary, config_text=text,
    )


def command(args: argparse.Namespace) -> int:
    config, vehicle = load_vehicle(args.target, args.joints)
    res = simulate_vehicle(
        vehicle, config, road=args.road, speed=args.speed, duration=args.duration, seed=args.seed,
        overrides=parse_set(args.set), dt=args.dt, settle=args.settle, progress=not args.json,
    )
    summary = vehicle_summary(vehicle, res)
    out_dir = args.out or str(Path("runs") / vehicle.name)
    write_outputs(vehicle, config, res, out_dir, summary)
    u = output_units(getattr(args, "units", None))  # --units: printed output only; the run directory stays SI
    if args.json:
        print(json.dumps(json_in_units(summary, u), indent=2))
        return 0
    print(f"{vehicle.name}: carrier {vehicle.carrier}, dolly {vehicle.dolly}, boom {vehicle.boom}")
    print(f"road {res.road.name}, {res.speed_m_s:g} m/s, {res.simulation.t[-1]:g} s, {vehicle.system.nx} states, {res.wall_s:.2f} s wall")
    print(res.table(u.system))
    ps = summary["power_share"]
    parts = [k for k in ("carrier", "dolly", "truck", "trailer") if k in ps]
    print("share of dynamic road power: " + ", ".join(f"{k} {100 * ps[k]:.0f} %" for k in parts))
    print(f"total weight {u.force(summary['total_weight_N']):.{2 if u.system == 'si' else 0}f} {u.force.name}; run directory {out_dir}")
    return 0


def simulate_preset(name: str, *, duration: float = 60.0, road: str = "average", speed: float = 20.0, seed: int = 1, out_dir: str | None = None, verbose: bool = True) -> dict:
    """Run a preset (or configuration file) and write its run directory; returns the summary.

    The one-call API behind ``crane-sim simulate`` and the example scripts.
    """
    config, vehicle = load_vehicle(name)
    res = simulate_vehicle(vehicle, config, road=road, speed=speed, duration=duration, seed=seed, progress=verbose)
    summary = vehicle_summary(vehicle, res)
    write_outputs(vehicle, config, res, out_dir or str(Path("runs") / vehicle.name), summary)
    if verbose:
        print(res.table())
        parts = {k: v for k, v in summary["power_share"].items() if k in ("carrier", "dolly", "truck", "trailer")}
        print("share of road power: " + ", ".join(f"{k} {100 * v:.0f} %" for k, v in parts.items()))
    return summary
