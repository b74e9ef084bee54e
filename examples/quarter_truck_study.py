"""Reproduce the quarter-truck study of report Chapter 6 (Figures 6.6-6.12).

Run:  python examples/quarter_truck_study.py [OUTPUT_DIR]

Writes one PNG per figure and prints each case's bounce / wheel-hop peaks.
"""

from __future__ import annotations

import sys
from pathlib import Path

from crane_model.studies.quarter_truck import (
    SUSPENSIONS,
    VARIATIONS,
    QuarterTruckCase,
    analyse,
    plot_comparison,
    variation,
)

#: Figure number and the suspensions the report varies in it.
FIGURES = {
    "tire": ("6.7", ["walking-beam", "leaf-spring", "hydro-pneumatic", "air-ride"]),
    "unsprung": ("6.8", ["walking-beam", "leaf-spring", "hydro-pneumatic", "air-ride"]),
    "sprung": ("6.9", ["walking-beam", "leaf-spring", "hydro-pneumatic", "air-ride"]),
    "line-diameter": ("6.10", ["hydro-pneumatic"]),
    "line-length": ("6.11", ["hydro-pneumatic"]),
    "pressure": ("6.12", ["hydro-pneumatic"]),
}


def main(out_dir: str = "out/quarter_truck", show_plot: bool = False) -> dict[str, list[tuple[str, float, float]]]:
    """Write Figures 6.6-6.12 to ``out_dir``; return {figure: [(label, bounce Hz, wheel-hop Hz)]}."""
    out = Path(out_dir)
    table: dict[str, list[tuple[str, float, float]]] = {}
    base = [analyse(QuarterTruckCase(s)) for s in SUSPENSIONS]
    plot_comparison(base, out / "fig6_6_comparison.png", title="Figure 6.6: quarter-truck comparison")
    table["6.6"] = [(r.case.suspension, r.bounce_hz, r.wheel_hop_hz) for r in base]
    for name, (fig, suspensions) in FIGURES.items():
        field, values, label = VARIATIONS[name]
        rows = []
        for s in suspensions:
            runs = variation(s, name)
            labels = [f"{s}, {field} = {v}" for v in values]
            plot_comparison(runs, out / f"fig{fig.replace('.', '_')}_{name}_{s}.png", labels=labels, title=f"Figure {fig}: {label}, {s}")
            rows += [(lab, r.bounce_hz, r.wheel_hop_hz) for lab, r in zip(labels, runs)]
        table[fig] = rows
    for fig, rows in table.items():
        print(f"Figure {fig}")
        for lab, b, h in rows:
            print(f"  {lab:<60} bounce {b:5.2f} Hz   wheel hop {h:5.2f} Hz")
    if show_plot:
        import matplotlib.pyplot as plt

        plt.show()
    return table


if __name__ == "__main__":
    main(*(sys.argv[1:2] or []))
