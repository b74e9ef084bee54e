"""Every preset for 60 s on the seeded average road at 20 m/s (report Chapter 7 anchors).

Run:  python examples/presets_on_average_road.py [DURATION_S]

Prints, per preset: the sum of static tire loads against the total weight,
the largest |mean - static| / static over the axles, the drift during the
first second at rest, the carrier (truck) share of the dynamic road power
and the mean DLC per vehicle part. These are the rows of docs/validation.md.
"""

from __future__ import annotations

import sys

import numpy as np

from crane_model.api import simulate_vehicle, vehicle_summary
from crane_model.vehicles import build_vehicle, load_config, preset_names

#: Report Chapter 7: share of road power from the carrier (truck).
REPORT_CARRIER_SHARE = {
    "lattice-8470": 0.93,
    "telescoping-tm9120": 0.96,
    "telescoping-tm9120-hg": 0.60,
    "telescoping-gmk6250": 0.61,
    "truck-semi": 0.52,
}


def main(duration: float = 60.0, names: list[str] | None = None, seed: int = 1) -> list[dict]:
    rows = []
    for name in names or preset_names():
        config = load_config(name)
        vehicle = build_vehicle(config)
        res = simulate_vehicle(vehicle, config, road="average", speed=20.0, duration=duration, seed=seed, progress=False)
        s = vehicle_summary(vehicle, res)
        static = np.array([a["static_N"] for a in s["axles"]])
        mean = np.array([a["mean_N"] for a in s["axles"]])
        rest = res.simulation.t < config.start_time_s
        pos = [i for i, v in enumerate(vehicle.system.states) if v.kind == "position"]
        drift = float(np.max(np.abs(res.simulation.x[pos][:, rest] - res.simulation.x[pos, :1])))
        first = "truck" if "truck" in s["power_share"] else "carrier"
        second = "trailer" if first == "truck" else "dolly"
        dlc = {g: float(np.mean([a["dlc"] for a in s["axles"] if a["group"] == g])) for g in (first, second) if any(a["group"] == g for a in s["axles"])}
        rows.append({
            "name": name,
            "weight_error": abs(static.sum() / s["total_weight_N"] - 1),
            "max_mean_error": float(np.max(np.abs(mean / static - 1))),
            "rest_drift_m": drift,
            "carrier_share": s["power_share"].get(first, float("nan")),
            "report_carrier_share": REPORT_CARRIER_SHARE.get(name),
            "dlc": dlc,
            "wall_s": s["wall_s"],
            "states": s["states"],
        })
    print(f"{'preset':<24} {'states':>6} {'sum static/weight-1':>20} {'max |mean/static-1|':>20} {'rest drift m':>13} {'carrier share':>13} {'report':>7}  DLC by part")
    for r in rows:
        rep = f"{100 * r['report_carrier_share']:.0f} %" if r["report_carrier_share"] else "-"
        dl = ", ".join(f"{k} {v:.3f}" for k, v in r["dlc"].items())
        print(f"{r['name']:<24} {r['states']:>6} {r['weight_error']:20.2e} {r['max_mean_error']:20.2e} {r['rest_drift_m']:13.1e} {100 * r['carrier_share']:12.0f} % {rep:>7}  {dl}   ({r['wall_s']:.1f} s)")
    return rows


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
