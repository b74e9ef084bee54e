"""Preset `truck-semi-wbm`: Five-axle truck and semi-trailer, spring-mounted walking-beam tandems (report 7.5-7.6 case 6, Table F.4)

Run:  python examples/presets/truck_semi_wbm.py [DURATION_S]

Drives the preset over the seeded average road at 20 m/s, prints the
per-axle table and the share of road power per vehicle part, and writes the
run directory runs/truck-semi-wbm (open it with `crane-sim report runs/truck-semi-wbm`).
"""

from __future__ import annotations

import sys

from crane_model.api import simulate_preset

PRESET = "truck-semi-wbm"


def main(duration: float = 60.0, out_dir: str = f"runs/{PRESET}") -> dict:
    return simulate_preset(PRESET, duration=duration, road="average", speed=20.0, seed=1, out_dir=out_dir)


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
