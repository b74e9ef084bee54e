"""Per-axle load and DLC bar plots (report 'plot Load', 'plot DLC')."""

from __future__ import annotations

import numpy as np

from ..results.rundir import as_run
from .common import colours, finish, pyplot
from .common import units as _units


def load_plot(run, axles=None, *, title: str | None = None, units: str = "si"):
    """Static load per axle (bars, kN; lbf with ``units="us"``) with the static +- 1 and +- 2 standard-deviation bands.

    The thick bar through each axle is static +- 1 sigma, the thin one static +- 2 sigma.
    """
    run = as_run(run)
    idx = run.select(axles)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(idx) + 3), 4.2))
    x = np.arange(len(idx))
    f = _units(units).force
    static = f(np.array([run.axles[i].static_N for i in idx]))
    std = f(np.array([run.statistics[i].std_N for i in idx]))
    cs = colours(run.n_axles)
    ax.bar(x, static, width=0.6, color=[cs[i] for i in idx], alpha=0.7, label="static load")
    ax.errorbar(x, static, yerr=2 * std, fmt="none", ecolor="k", elinewidth=1.0, capsize=8, label="± 2 std")
    ax.errorbar(x, static, yerr=std, fmt="none", ecolor="r", elinewidth=3.0, capsize=5, label="± 1 std")
    ax.set_xticks(x, [run.axles[i].label for i in idx], rotation=30, ha="right")
    ax.set_xlabel("axle")
    ax.set_ylabel(f"tire force ({f.name})")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    return finish(fig, title or f"{run.name}: static load with 1 and 2 standard deviations")


def dlc_plot(run, axles=None, *, title: str | None = None, units: str = "si"):
    """Dynamic load coefficient (std / mean, eq. 5.1) per axle, bars."""
    run = as_run(run)
    idx = run.select(axles)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(idx) + 3), 4.0))
    x = np.arange(len(idx))
    dlc = np.array([run.statistics[i].dlc for i in idx])
    cs = colours(run.n_axles)
    ax.bar(x, dlc, width=0.6, color=[cs[i] for i in idx], label="DLC = std / mean")
    for xi, d in zip(x, dlc):
        ax.annotate(f"{d:.3f}", (xi, d), ha="center", va="bottom", fontsize=8)
    ax.set_xticks(x, [run.axles[i].label for i in idx], rotation=30, ha="right")
    ax.set_xlabel("axle")
    ax.set_ylabel("dynamic load coefficient (-)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    return finish(fig, title or f"{run.name}: dynamic load coefficient")
