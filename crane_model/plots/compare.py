"""Comparison figures of several runs (the report's data manager, 5.4.3), without its six-run limit.

The runs are checked by :func:`crane_model.results.compare.check_comparable`
(the same axle layout), then put side by side, one colour and one user label
per run: Gaussian and normalised Gaussian (one panel per axle, one line per
run), load (grouped bars: static with 1 and 2 standard deviations) and DLC
(grouped bars); the boom connection forces for the Chapter 7 studies.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..core.errors import InputError
from ..results.compare import (
    check_comparable,
    comparison_csv,
    comparison_table,
    load_runs,
)
from ..results.files import atomic_write_text
from ..results.units_out import output_units
from .common import KN, colours, finish, pyplot, save, subplots
from .distributions import gaussian_curve, normalised_gaussian_data


def _axes_grid(n: int):
    return subplots(n, sharex=False, row_height=2.6)


def compare_gaussian_plot(runs, labels, axles=None, *, normalised: bool = False, title: str | None = None, units: str = "si"):
    """One panel per selected axle, one Gaussian line per run (normalised: against F / F_static); ``units`` "si" kN, "us" lbf."""
    fu = output_units(units).force
    c_ = KN / fu.per  # display units per kN

    idx = runs[0].select(axles)
    fig, axs = _axes_grid(len(idx))
    cs = colours(len(runs))
    for ax, i in zip(axs, idx):
        for r, lab, c in zip(runs, labels, cs):
            x, y = normalised_gaussian_data(r, i) if normalised else gaussian_curve(r, i)
            if not normalised:
                x, y = c_ * x, y / c_
            ax.plot(x, y, color=c, label=lab)
        ax.set_title(runs[0].axles[i].label, fontsize=9)
        if normalised:
            ax.axvline(1.0, color="0.6", ls=":", lw=1)
            ax.set_xlabel("tire force / static load (-)")
            ax.set_ylabel("probability density (-)")
        else:
            ax.set_xlabel(f"tire force ({fu.name})")
            ax.set_ylabel(f"probability density (1/{fu.name})")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    what = "normalised Gaussian" if normalised else "Gaussian"
    return finish(fig, title or f"comparison of {len(runs)} runs: {what} distribution of tire force")


def _grouped_bars(ax, runs, labels, idx, values, *, errors=None):
    n = len(runs)
    width = 0.8 / n
    cs = colours(n)
    x = np.arange(len(idx))
    for k, (lab, c) in enumerate(zip(labels, cs)):
        xs = x - 0.4 + width * (k + 0.5)
        ax.bar(xs, values[k], width=width * 0.95, color=c, alpha=0.75, label=lab)
        if errors is not None:
            ax.errorbar(xs, values[k], yerr=2 * errors[k], fmt="none", ecolor="k", elinewidth=0.8, capsize=max(1.5, 6 / n))
            ax.errorbar(xs, values[k], yerr=errors[k], fmt="none", ecolor="r", elinewidth=2.0, capsize=max(1.0, 4 / n))
    ax.set_xticks(x, [runs[0].axles[i].label for i in idx], rotation=30, ha="right")
    ax.set_xlabel("axle")


def compare_load_plot(runs, labels, axles=None, *, title: str | None = None, units: str = "si"):
    """Grouped bars per axle, one per run: static load (kN; lbf for ``units="us"``) with +-1 std (red) and +-2 std (black) bars."""
    fu = output_units(units).force

    idx = runs[0].select(axles)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(max(7.0, 0.9 * len(idx) * max(1, len(runs) / 2) + 3), 4.5))
    static = [fu(np.array([r.axles[i].static_N for i in idx])) for r in runs]
    std = [fu(np.array([r.statistics[i].std_N for i in idx])) for r in runs]
    _grouped_bars(ax, runs, labels, idx, static, errors=std)
    ax.set_ylabel(f"tire force ({fu.name})")
    ax.legend(fontsize=8, title="static load, ±1 std (red), ±2 std (black)", title_fontsize=7)
    ax.grid(alpha=0.3, axis="y")
    return finish(fig, title or f"comparison of {len(runs)} runs: static load with 1 and 2 standard deviations")


def compare_dlc_plot(runs, labels, axles=None, *, title: str | None = None, units: str = "si"):
    """Grouped bars per axle, one per run: dynamic load coefficient (std / mean)."""
    idx = runs[0].select(axles)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(max(7.0, 0.9 * len(idx) * max(1, len(runs) / 2) + 3), 4.2))
    dlc = [np.array([r.statistics[i].dlc for i in idx]) for r in runs]
    _grouped_bars(ax, runs, labels, idx, dlc)
    ax.set_ylabel("dynamic load coefficient (-)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    return finish(fig, title or f"comparison of {len(runs)} runs: dynamic load coefficient")


def compare_connection_plot(runs, labels, *, title: str | None = None):
    """Boom connection forces (report Figures 7.5, 7.13, 7.20, 7.25): grouped bars per connection, one per run.

    Bar: mean force after the start (kN, up on the boom); red / black whiskers +-1 / +-2 std. A run
    without a connection (no boom) has no bar there. Connections are matched by name.
    """
    names = list(dict.fromkeys(n for r in runs for n in r.connection_names))
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(max(7.0, 1.2 * len(names) * max(1, len(runs) / 2) + 3), 4.5))
    n = len(runs)
    width = 0.8 / max(n, 1)
    x = np.arange(len(names))
    for k, (r, lab, c) in enumerate(zip(runs, labels, colours(n))):
        mean, std = np.full(len(names), np.nan), np.full(len(names), np.nan)
        for j, name in enumerate(names):
            if name in r.connection_names and r.connection_forces is not None:
                f = r.connection_forces[r.connection_names.index(name)][r.keep]
                mean[j], std[j] = f.mean() / KN, f.std() / KN
        xs = x - 0.4 + width * (k + 0.5)
        ax.bar(xs, mean, width=width * 0.95, color=c, alpha=0.75, label=lab)
        ax.errorbar(xs, mean, yerr=2 * std, fmt="none", ecolor="k", elinewidth=0.8, capsize=max(1.5, 6 / n))
        ax.errorbar(xs, mean, yerr=std, fmt="none", ecolor="r", elinewidth=2.0, capsize=max(1.0, 4 / n))
    ax.set_xticks(x, names)
    ax.set_xlabel("boom connection")
    ax.set_ylabel("connection force on the boom (kN)")
    ax.legend(fontsize=8, title="mean, ±1 std (red), ±2 std (black)", title_fontsize=7)
    ax.grid(alpha=0.3, axis="y")
    return finish(fig, title or f"comparison of {len(runs)} runs: boom connection forces")


COMPARE_FIGURES = {
    "gaussian": lambda runs, labels, axles, units="si", title=None: compare_gaussian_plot(runs, labels, axles, units=units, title=title),
    "normalised_gaussian": lambda runs, labels, axles, units="si", title=None: compare_gaussian_plot(
        runs, labels, axles, normalised=True, title=title),
    "load": compare_load_plot,
    "dlc": compare_dlc_plot,
}
#: what each comparison figure is, for a user title (report 5.4.3: 'Load Plot of "user title"')
COMPARE_TITLES = {"gaussian": "Gaussian distribution", "normalised_gaussian": "normalised Gaussian distribution",
                  "load": "load plot", "dlc": "DLC plot"}


def compare_runs(items, labels=None, *, axles=None, what=None, out_dir: str | os.PathLike | None = None,
                 svg: bool = False, strict: bool = False, dpi: float | None = None, units: str = "si",
                 title: str | None = None) -> dict:
    """Compare runs: check their layouts, build the figures, optionally write them into ``out_dir``.

    Args:
        items: run directories, RunData or RunResults (any number >= 1).
        labels: one label per run (list or ``"a,b,c"``); default the run names.
        axles: axle selection (1-based), default all.
        what: subset of ``gaussian, normalised_gaussian, load, dlc`` (default all).
        out_dir: where to write ``compare_<name>.png`` (+ .svg), ``comparison.txt`` and ``comparison.csv``.
        strict: also require the same suspension groups (otherwise a difference is only a note).
        dpi: PNG resolution (default 120).
        units: figure units, "si" (kN) or "us" (lbf); the table and CSV stay SI.
        title: user text put in every figure title (``load plot of "TITLE"``); default the generic titles.

    Returns:
        ``{"runs", "labels", "figures": {name: Figure}, "table": str, "files": [Path], "notes": [str]}``;
        figures are closed (and absent) when written to ``out_dir``.
    """
    runs, labels = load_runs(items, labels)
    notes = check_comparable(runs, labels, strict=strict)
    runs[0].select(axles)
    if what is None:
        names = list(COMPARE_FIGURES)
    else:
        names = [w.strip().replace("-", "_") for w in (what.split(",") if isinstance(what, str) else what) if w.strip()]
        bad = [w for w in names if w not in COMPARE_FIGURES]
        if bad:
            raise InputError("--what", bad[0], f"one or more of {', '.join(COMPARE_FIGURES)}")
    figs = {n: COMPARE_FIGURES[n](runs, labels, axles, units=units, title=f"{COMPARE_TITLES[n]} of {title!r}" if title else None)
            for n in names}
    table = comparison_table(runs, labels, axles)
    files: list[Path] = []
    if out_dir is not None:
        out = Path(out_dir)
        for n, f in figs.items():
            files += save(f, out / f"compare_{n}", svg=svg, dpi=dpi)
        figs = {}
        files.append(atomic_write_text(out / "comparison.txt", table + "".join(f"note: {n}\n" for n in notes)))
        files.append(atomic_write_text(out / "comparison.csv", comparison_csv(runs, labels, axles)))
    return {"runs": runs, "labels": labels, "figures": figs, "table": table, "files": files, "notes": notes}
