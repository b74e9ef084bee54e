"""Preset `telescoping-tm9120-hg`: Hydro-pneumatic telescoping crane, 4 axles (TM9120 type): 4-axle hydro-pneumatic carrier, 3-axle air-ride dolly, 4-sleeve boom (Table F.2)

Run:  python examples/presets/telescoping_tm9120_hg.py [DURATION_S]

Drives the preset over the seeded average road at 20 m/s, prints the
per-axle table and the share of road power per vehicle part, and writes the
run directory runs/telescoping-tm9120-hg (open it with `crane-sim report runs/telescoping-tm9120-hg`).
"""

from __future__ import annotations

import sys

from crane_model.api import simulate_preset

PRESET = "telescoping-tm9120-hg"


def main(duration: float = 60.0, out_dir: str = f"runs/{PRESET}") -> dict:
    return simulate_preset(PRESET, duration=duration, road="average", speed=20.0, seed=1, out_dir=out_dir)


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
