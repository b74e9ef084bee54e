"""Report Chapter 7.2, lattice boom crane: PSD and power shares (7.2.1, Table 7.1), boom stiffness (7.2.2.1,
Figure 7.6), load block (7.2.3, Figure 7.7) and dolly connection (7.2.4, Figure 7.8).

Run:  python examples/chapter7_lattice_studies.py [OUT_DIR] [DURATION_S] [POINTS]

Every point runs on the same seeded average road at 20 m/s. The boom
stiffness, the load block and the dolly position change the boom's finite
element model, so the vehicle is rebuilt per point (``sweep_config``); a
runtime parameter would use ``sweep_vehicle`` and compile once.
Writes into OUT_DIR: run/ (run directory of the base case with figures and
report.html), boom_frequency/, load_block/, dolly_position/ (sweep.txt,
sweep.csv, std_per_axle.png each) and chapter7_lattice.txt (the statements
of the report next to what this project finds).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from crane_model.commands.simulate import (
    simulate_vehicle,
    vehicle_summary,
    write_outputs,
)
from crane_model.plots import write_figures
from crane_model.plots.power import format_power_tables, power_tables
from crane_model.results.report_html import write_report
from crane_model.results.rundir import load_run
from crane_model.studies.sweep import sweep_config, write_sweep
from crane_model.vehicles import build_vehicle, load_config

PRESET = "lattice-8470"


def _trend(y: np.ndarray) -> float:
    """Relative change last vs first point."""
    return float((y[-1] - y[0]) / y[0])


def main(out_dir: str = "chapter7_lattice", duration: float = 20.0, points: int = 6) -> dict:
    out = Path(out_dir)
    config = load_config(PRESET)
    vehicle = build_vehicle(config)
    res = simulate_vehicle(vehicle, config, duration=duration, progress=False)
    run_dir = write_outputs(vehicle, config, res, str(out / "run"), vehicle_summary(vehicle, res))
    run = load_run(run_dir)
    write_figures(run, run_dir / "figures")
    write_report(run)
    tables = power_tables(run)
    lines = [f"{PRESET}, {duration:g} s on the average road (seed {config.seed}) at {config.speed_m_s:g} m/s", "",
             format_power_tables(tables)]
    carrier = run.power_share["carrier"]
    lines.append(f"7.2.1: report: the carrier puts 93 % of the power into the road; here {100 * carrier:.0f} %.")

    boom_len = float(vehicle.modal.boom.nodes_m[-1])
    studies = {
        "boom_frequency": ("boom_params.stiffness_target", np.linspace(4.0, 14.0, points)),
        "load_block": ("boom_params.load_block", np.linspace(0.0, 5200.0, points)),
        "dolly_position": ("boom_params.dolly_position", np.linspace(0.25 * boom_len, boom_len, points)),
    }
    results = {}
    for name, (key, values) in studies.items():
        r = sweep_config(config, key, values, duration=duration)
        write_sweep(r, out / name)
        results[name] = r
        lines += ["", f"{name}: {key}", r.table()]

    carrier_ax = [i for i, g in enumerate(run.groups) if g == "carrier"]
    dolly_ax = [i for i, g in enumerate(run.groups) if g == "dolly"]
    lb = results["load_block"]
    st_change = _trend(lb.part_static_N("carrier"))
    dyn_change = _trend(lb.std_N[:, carrier_ax].mean(axis=1))
    lines.append(
        f"7.2.3: report: a heavier load block lowers the carrier static load with little dynamic change. Here, 0 -> 5200 kg: "
        f"carrier static {100 * st_change:+.1f} %, carrier mean std {100 * dyn_change:+.1f} % -> "
        f"{'agrees' if st_change < 0 and abs(dyn_change) < abs(st_change) + 0.05 else 'does not agree'}."
    )
    bf = results["boom_frequency"]
    dolly_std = bf.std_N[:, dolly_ax].mean(axis=1)
    peak = float(bf.values[int(np.argmax(dolly_std))])
    lines.append(
        f"7.2.2.1: report: the dolly axles resonate with the boom for boom frequencies of 6-10 Hz; rear carrier loads rise as the boom softens. "
        f"Here the dolly mean std peaks at {peak:g} Hz ({'inside' if 6 <= peak <= 10 else 'outside'} 6-10 Hz); "
        f"rear carrier axle std from stiff ({bf.values[-1]:g} Hz) to soft ({bf.values[0]:g} Hz): "
        f"{100 * _trend(bf.std_N[::-1, carrier_ax[-1]]):+.1f} %."
    )
    dp = results["dolly_position"]
    lines.append(
        f"7.2.4: dolly connection {dp.values[0]:.1f} -> {dp.values[-1]:.1f} m behind the carrier pin: carrier static "
        f"{100 * _trend(dp.part_static_N('carrier')):+.1f} %, dolly mean std {100 * _trend(dp.std_N[:, dolly_ax].mean(axis=1)):+.1f} %."
    )
    text = "\n".join(lines) + "\n"
    (out / "chapter7_lattice.txt").write_text(text)
    print(text)
    return {"run": run, "tables": tables, **results}


if __name__ == "__main__":
    args = sys.argv[1:]
    main(args[0] if args else "chapter7_lattice", float(args[1]) if len(args) > 1 else 20.0, int(args[2]) if len(args) > 2 else 6)
