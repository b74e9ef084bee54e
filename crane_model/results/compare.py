"""Comparison of several runs (the report's data manager, 5.4.3), without its six-run limit.

:func:`check_comparable` accepts runs whose axle layouts match: the same
number of axles and each axle in the same vehicle part (carrier / dolly /
truck / trailer). Otherwise it raises one :class:`InputError` saying which
run differs and how. A different partition into suspension groups (a
walking-beam tandem against two independent leaf springs, as in report
Figure 7.4) is reported as a note, or refused with ``strict=True``.

The figures put the runs side by side, one colour and one user label per run:
Gaussian and normalised Gaussian (one panel per axle, one line per run),
load (grouped bars: static with 1 and 2 standard deviations) and DLC
(grouped bars).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..core.errors import InputError
from .files import atomic_write_text
from .rundir import RunData, as_run


def _partition(labels: list[str]) -> list[tuple[int, ...]]:
    seen: dict[str, list[int]] = {}
    for i, g in enumerate(labels):
        seen.setdefault(g, []).append(i + 1)
    return [tuple(v) for v in seen.values()]


def _fmt_partition(p) -> str:
    return " | ".join("+".join(str(i) for i in g) for g in p)


def layout_difference(a: RunData, b: RunData, *, names: tuple[str, str] | None = None, strict: bool = False) -> str | None:
    """Why the axle layouts of ``a`` and ``b`` are not comparable, or None if they are.

    Comparable: the same number of axles and each axle in the same vehicle part
    (carrier / dolly / truck / trailer). With ``strict`` the axles must also
    form the same suspension groups (tandems).
    """
    na, nb = names or (a.name, b.name)
    if a.n_axles != b.n_axles:
        return f"{nb!r} has {b.n_axles} axles, {na!r} has {a.n_axles}"
    for x, y in zip(a.axles, b.axles):
        if x.group != y.group:
            return f"axle {x.index} belongs to the {x.group or '?'} in {na!r} but to the {y.group or '?'} in {nb!r}"
    if strict:
        return grouping_difference(a, b, names=(na, nb))
    return None


def grouping_difference(a: RunData, b: RunData, *, names: tuple[str, str] | None = None) -> str | None:
    """How the suspension groups (tandems) of ``a`` and ``b`` differ, or None."""
    na, nb = names or (a.name, b.name)
    pa, pb = _partition(a.suspensions), _partition(b.suspensions)
    if pa != pb:
        return f"suspension groups differ: {na!r} groups axles {_fmt_partition(pa)}, {nb!r} groups {_fmt_partition(pb)}"
    return None


def check_comparable(runs: list[RunData], labels: list[str] | None = None, *, strict: bool = False) -> list[str]:
    """Raise InputError unless every run has the axle layout of the first; returns notes on grouping differences."""
    if len(runs) < 1:
        raise InputError("runs", 0, "at least one run directory")
    labels = labels or [r.name for r in runs]
    notes = []
    for r, lab in zip(runs[1:], labels[1:]):
        why = layout_difference(runs[0], r, names=(labels[0], lab), strict=strict)
        if why:
            raise InputError("runs", str(r.path or r.name), f"runs with the same axle layout as {labels[0]!r} ({why})")
        note = grouping_difference(runs[0], r, names=(labels[0], lab))
        if note:
            notes.append(note)
    return notes


def load_runs(items, labels=None) -> tuple[list[RunData], list[str]]:
    """Runs (RunData, run-directory paths or RunResults) and their labels (unique; default: run names)."""
    runs = [as_run(x) for x in items]
    if labels is None or (isinstance(labels, str) and not labels.strip()):
        labels = [r.name for r in runs]
        if len(set(labels)) < len(labels):
            labels = [r.path.name if r.path is not None else f"{r.name} #{k + 1}" for k, r in enumerate(runs)]
        if len(set(labels)) < len(labels):
            labels = [f"{lab} #{k + 1}" for k, lab in enumerate(labels)]
    else:
        if isinstance(labels, str):
            labels = [s.strip() for s in labels.split(",")]
        labels = list(labels)
        if len(labels) != len(runs):
            raise InputError("--labels", ",".join(labels), f"{len(runs)} labels separated by commas, one per run")
    return runs, labels


# ---- figures ------------------------------------------------------------------------
def _axes_grid(n: int):
    from ..plots.common import subplots

    return subplots(n, sharex=False, row_height=2.6)


def compare_gaussian_plot(runs, labels, axles=None, *, normalised: bool = False, title: str | None = None, units: str = "si"):
    """One panel per selected axle, one Gaussian line per run (normalised: against F / F_static); ``units`` "si" kN, "us" lbf."""
    from ..plots.common import KN, colours, finish
    from ..plots.distributions import _curve, normalised_gaussian_data
    from .units_out import output_units

    fu = output_units(units).force
    c_ = KN / fu.per  # display units per kN

    idx = runs[0].select(axles)
    fig, axs = _axes_grid(len(idx))
    cs = colours(len(runs))
    for ax, i in zip(axs, idx):
        for r, lab, c in zip(runs, labels, cs):
            x, y = normalised_gaussian_data(r, i) if normalised else _curve(r, i)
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
    from ..plots.common import colours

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
    from ..plots.common import finish, pyplot
    from .units_out import output_units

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
    from ..plots.common import finish, pyplot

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
    from ..plots.common import KN, colours, finish, pyplot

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


def comparison_table(runs: list[RunData], labels: list[str], axles=None) -> str:
    """Text table: per axle and run, static, mean, std (kN) and DLC."""
    idx = runs[0].select(axles)
    w = max(8, *(len(lab) for lab in labels)) + 1
    wa = max(6, *(len(runs[0].axles[i].label) for i in idx)) + 1
    head = f"{'axle':<{wa}} {'run':<{w}} {'static kN':>10} {'mean kN':>10} {'std kN':>9} {'DLC':>7}"
    rows = [head, "-" * len(head)]
    for i in idx:
        for r, lab in zip(runs, labels):
            s = r.statistics[i]
            rows.append(f"{r.axles[i].label:<{wa}} {lab:<{w}} {r.axles[i].static_N / 1e3:10.2f} {s.mean_N / 1e3:10.2f} {s.std_N / 1e3:9.3f} {s.dlc:7.4f}")
    return "\n".join(rows) + "\n"


def comparison_csv(runs: list[RunData], labels: list[str], axles=None) -> str:
    idx = runs[0].select(axles)
    rows = ["axle,run,static_N,mean_N,std_N,dlc"]
    for i in idx:
        for r, lab in zip(runs, labels):
            s = r.statistics[i]
            rows.append(f"{i + 1},\"{lab}\",{r.axles[i].static_N:.8g},{s.mean_N:.8g},{s.std_N:.8g},{s.dlc:.6g}")
    return "\n".join(rows) + "\n"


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
        from ..plots.common import save

        out = Path(out_dir)
        for n, f in figs.items():
            files += save(f, out / f"compare_{n}", svg=svg, dpi=dpi)
        figs = {}
        files.append(atomic_write_text(out / "comparison.txt", table + "".join(f"note: {n}\n" for n in notes)))
        files.append(atomic_write_text(out / "comparison.csv", comparison_csv(runs, labels, axles)))
    return {"runs": runs, "labels": labels, "figures": figs, "table": table, "files": files, "notes": notes}
