"""Preset `telescoping-gmk6250`: Six-axle hydro-pneumatic crane (Grove GMK6250 type): 6-axle hydro-pneumatic carrier, 3-axle air-ride dolly, 6-sleeve boom (Table F.3)

Run:  python examples/presets/telescoping_gmk6250.py [DURATION_S]

Drives the preset over the seeded average road at 20 m/s, prints the
per-axle table and the share of road power per vehicle part, and writes the
run directory runs/telescoping-gmk6250 (open it with `crane-sim report runs/telescoping-gmk6250`).
"""

from __future__ import annotations

import sys

from crane_model.api import simulate_preset

PRESET = "telescoping-gmk6250"


def main(duration: float = 60.0, out_dir: str = f"runs/{PRESET}") -> dict:
    return simulate_preset(PRESET, duration=duration, road="average", speed=20.0, seed=1, out_dir=out_dir)


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
