"""Preset `lattice-8470`: Lattice boom crane (American 8470 type): 4-axle walking-beam carrier, 3-axle leaf-spring dolly, lattice boom (Table F.1)

Run:  python examples/presets/lattice_8470.py [DURATION_S]

Drives the preset over the seeded average road at 20 m/s, prints the
per-axle table and the share of road power per vehicle part, and writes the
run directory runs/lattice-8470 (open it with `crane-sim report runs/lattice-8470`).
"""

from __future__ import annotations

import sys

from crane_model.api import simulate_preset

PRESET = "lattice-8470"


def main(duration: float = 60.0, out_dir: str = f"runs/{PRESET}") -> dict:
    return simulate_preset(PRESET, duration=duration, road="average", speed=20.0, seed=1, out_dir=out_dir)


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
