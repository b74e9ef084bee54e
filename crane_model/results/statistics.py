"""Axle-load statistics: static load, mean, standard deviation, dynamic load coefficient.

DLC = std / mean of the tire force (report Table 5.1, Appendix D), computed
after dropping the initial seconds in which the vehicle stands in equilibrium.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError


@dataclass(frozen=True)
class AxleStatistics:
    """Statistics of one tire-force history (N)."""

    name: str
    static_N: float
    mean_N: float
    std_N: float
    min_N: float
    max_N: float

    @property
    def dlc(self) -> float:
        return self.std_N / self.mean_N if self.mean_N > 0 else float("nan")

    def to_json(self) -> dict:
        return {
            "name": self.name, "static_N": self.static_N, "mean_N": self.mean_N, "std_N": self.std_N,
            "dlc": self.dlc, "min_N": self.min_N, "max_N": self.max_N,
        }


def axle_statistics(
    names: list[str], t: np.ndarray, forces: np.ndarray, static: np.ndarray, *, skip_s: float = 1.0
) -> list[AxleStatistics]:
    """Statistics of each row of ``forces`` over samples with t >= skip_s."""
    keep = t >= skip_s
    if keep.sum() < 2:
        raise InputError("duration", float(t[-1]), f"longer than the {skip_s} s dropped at the start")
    f = forces[:, keep]
    return [
        AxleStatistics(n, float(s), float(row.mean()), float(row.std()), float(row.min()), float(row.max()))
        for n, s, row in zip(names, static, f)
    ]


def format_table(stats: list[AxleStatistics], groups: list[str] | None = None) -> str:
    """Per-axle table in kN (static, mean, std, DLC)."""
    groups = groups or [""] * len(stats)
    wa = max([4, *(len(s.name) for s in stats)])
    wg = max([5, *(len(g) for g in groups)])
    head = f"{'axle':<{wa}} {'group':<{wg}} {'static kN':>10} {'mean kN':>10} {'std kN':>9} {'DLC':>7}"
    rows = [head, "-" * len(head)]
    for s, g in zip(stats, groups):
        rows.append(f"{s.name:<{wa}} {g:<{wg}} {s.static_N / 1e3:10.2f} {s.mean_N / 1e3:10.2f} {s.std_N / 1e3:9.3f} {s.dlc:7.4f}")
    return "\n".join(rows)
