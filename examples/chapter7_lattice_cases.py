"""Report 7.2.2 (Figures 7.4-7.5), lattice boom crane configuration cases, compared side by side:
no boom, rigid boom on the leaf-spring dolly, flexible boom on the leaf-spring dolly, flexible boom on
a walking-beam tandem + independent rear dolly.

Run:  python examples/chapter7_lattice_cases.py [OUT_DIR] [DURATION_S]

Each case is a run directory (crane-sim simulate) under OUT_DIR/<case>; the
comparison (crane-sim compare) goes to OUT_DIR/compare: Gaussian,
normalised Gaussian, load and DLC plots with one label per case, and
comparison.txt. The four cases have the same axle layout (4 carrier + 3
dolly axles; the dolly grouping differs by suspension only).
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from crane_model.commands.simulate import (
    simulate_vehicle,
    vehicle_summary,
    write_outputs,
)
from crane_model.plots import write_figures
from crane_model.results.compare import compare_runs
from crane_model.results.rundir import load_run
from crane_model.vehicles import build_vehicle, load_config

CASES = {
    "no boom": {"boom": "none"},
    "rigid boom": {"boom": "rigid:lattice"},
    "flexible boom": {},
    "walking-beam dolly": {"dolly": "3-AD-WB-IR"},
}


def main(out_dir: str = "chapter7_lattice_cases", duration: float = 20.0) -> dict:
    out = Path(out_dir)
    base = load_config("lattice-8470")
    dirs, labels = [], []
    for label, change in CASES.items():
        config = dataclasses.replace(base, **change)
        if "dolly" in change:  # the walking-beam dolly brings its own default suspension parameters
            config = dataclasses.replace(config, dolly_params={k: v for k, v in base.dolly_params.items() if k != "suspension"})
        vehicle = build_vehicle(config)
        res = simulate_vehicle(vehicle, config, duration=duration, progress=False)
        d = write_outputs(vehicle, config, res, str(out / label.replace(" ", "_")), vehicle_summary(vehicle, res))
        if vehicle.connection_outputs:
            write_figures(load_run(d), d / "figures", what="connections")  # Figure 7.5
        dirs.append(d)
        labels.append(label)
    res = compare_runs(dirs, labels, out_dir=out / "compare")
    print(res["table"])
    return res


if __name__ == "__main__":
    args = sys.argv[1:]
    main(args[0] if args else "chapter7_lattice_cases", float(args[1]) if len(args) > 1 else 20.0)
