"""One axle per run, side by side, across vehicles with different axle layouts (report 7.6, Figure 7.30).

:func:`crane_model.plots.compare.compare_runs` refuses runs whose axle
layouts differ, by design: axle 4 of a lattice crane and axle 4 of a truck are
not the same thing. The report compares six vehicles (cases 1-6: four cranes,
two truck and semi-trailer combinations) at one *chosen* axle each, the last
axle of the carrier or truck. :func:`rear_axle_comparison` does that: the
caller names the axle of every run (default :func:`rear_carrier_axle`), and
the figure shows, one bar per case, the static load with the peak force, the
standard deviation and the DLC of that axle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError
from ..results.rundir import as_run
from .common import KN, colours, finish, pyplot

#: Vehicle parts whose last axle is "the rear carrier axle" (report 7.6: "the last axle on the carrier (or truck)").
FRONT_PARTS = ("carrier", "truck")


def rear_carrier_axle(run) -> int:
    """1-based number of the last axle of the carrier (crane) or truck (truck and semi-trailer) of ``run``."""
    run = as_run(run)
    rows = [a.index for a in run.axles if a.group in FRONT_PARTS]
    if not rows:
        raise InputError("axle", run.name, f"a run with a {' or '.join(FRONT_PARTS)} axle (name the axle explicitly)")
    return max(rows)


@dataclass(frozen=True)
class AxleCase:
    """The compared statistics of one run's chosen axle (forces in N)."""

    label: str
    run_name: str
    axle: int
    static_N: float
    mean_N: float
    std_N: float
    max_N: float

    @property
    def dlc(self) -> float:
        return self.std_N / self.mean_N if self.mean_N > 0 else float("nan")

    @property
    def peak_factor(self) -> float:
        """Peak tire force over the static load (-)."""
        return self.max_N / self.static_N if self.static_N > 0 else float("nan")


def axle_cases(runs, axles=None, labels=None) -> list[AxleCase]:
    """The statistics of axle ``axles[k]`` (1-based; default the rear carrier axle) of every run ``runs[k]``."""
    runs = [as_run(r) for r in runs]
    if not runs:
        raise InputError("runs", 0, "at least one run")
    axles = [rear_carrier_axle(r) for r in runs] if axles is None else [int(a) for a in axles]
    labels = [r.name for r in runs] if labels is None else list(labels)
    if len(axles) != len(runs) or len(labels) != len(runs):
        raise InputError("axles/labels", f"{len(axles)}/{len(labels)}", f"one axle number and one label per run ({len(runs)})")
    out = []
    for r, a, lab in zip(runs, axles, labels):
        [i] = r.select([a])
        s = r.statistics[i]
        out.append(AxleCase(lab, r.name, a, float(r.axles[i].static_N), s.mean_N, s.std_N, s.max_N))
    return out


def format_axle_cases(cases: list[AxleCase]) -> str:
    """Text table of :func:`axle_cases`: one row per case (kN)."""
    w = max(8, *(len(c.label) for c in cases)) + 1
    head = f"{'case':<{w}} {'axle':>4} {'static kN':>10} {'mean kN':>9} {'std kN':>8} {'DLC':>7} {'peak kN':>9} {'peak/static':>11}"
    rows = [head, "-" * len(head)]
    for c in cases:
        rows.append(f"{c.label:<{w}} {c.axle:>4} {c.static_N / KN:10.2f} {c.mean_N / KN:9.2f} {c.std_N / KN:8.3f} "
                    f"{c.dlc:7.4f} {c.max_N / KN:9.2f} {c.peak_factor:11.3f}")
    return "\n".join(rows) + "\n"


def rear_axle_comparison(runs, axles=None, labels=None, *, title: str | None = None):
    """Figure 7.30: one chosen axle per run (default its rear carrier / truck axle), one bar per case.

    Panels, top to bottom: static load (bars, kN) with the peak tire force
    (one marker per case) and static +- 2 std whiskers; standard deviation of
    the tire force (bars, kN); DLC = std / mean (bars). The x tick of a case
    names its label and axle. The runs may have any axle layouts.
    """
    cases = axle_cases(runs, axles, labels)
    plt = pyplot()
    n = len(cases)
    fig, (ax1, ax2, ax3) = plt.subplots(3, 1, figsize=(max(6.5, 1.3 * n + 2.5), 9.0), sharex=True)
    x = np.arange(n)
    cs = colours(n)
    static = np.array([c.static_N for c in cases]) / KN
    std = np.array([c.std_N for c in cases]) / KN
    peak = np.array([c.max_N for c in cases]) / KN
    dlc = np.array([c.dlc for c in cases])
    ax1.bar(x, static, width=0.6, color=cs, alpha=0.75, label="static load")
    ax1.errorbar(x, static, yerr=2 * std, fmt="none", ecolor="k", elinewidth=1.0, capsize=6, label="± 2 std")
    ax1.plot(x, peak, "v", color="k", ms=7, ls="none", label="peak tire force")
    ax1.set_ylabel("tire force (kN)")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3, axis="y")
    _labelled_bars(ax2, x, std, cs, "standard deviation", "std of tire force (kN)", "{:.1f}")
    _labelled_bars(ax3, x, dlc, cs, "DLC = std / mean", "dynamic load coefficient (-)", "{:.3f}")
    ax3.set_xticks(x, [f"{c.label}\naxle {c.axle}" for c in cases], rotation=20, ha="right", fontsize=8)
    ax3.set_xlabel("case (compared axle)")
    return finish(fig, title or "rear carrier (truck drive) axle of each case: static load, peak, std and DLC")


__all__ = ["AxleCase", "axle_cases", "format_axle_cases", "rear_axle_comparison", "rear_carrier_axle"]


def _labelled_bars(ax, x: np.ndarray, values: np.ndarray, colors, label: str, ylabel: str, fmt: str) -> None:
    """One bar per case with its value written on top."""
    ax.bar(x, values, width=0.6, color=colors, label=label)
    for xi, v in zip(x, values):
        ax.annotate(fmt.format(v), (xi, v), ha="center", va="bottom", fontsize=8)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
