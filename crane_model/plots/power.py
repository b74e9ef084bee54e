"""Power-share tables of one run (report Tables 7.1-7.5) as data, text, HTML and a figure.

Upper section: share of the total dynamic road power per axle, per
suspension group (tandem pairs) and per vehicle part (carrier vs dolly,
truck vs trailer). Lower section: per axle, the share of its own power in
0-5 Hz (sprung-mass bounce and pitch) and above 5 Hz (wheel hop). Power is
the area under the Welch PSD of the dynamic tire force
(:mod:`crane_model.results.power`).
"""

from __future__ import annotations

import html
from dataclasses import dataclass

import numpy as np

from ..results.rundir import as_run
from .common import colours, finish, pyplot


@dataclass(frozen=True)
class PowerTables:
    """Shares as fractions 0-1. ``groups``/``parts``: (label, 0-based axle rows, share) in axle order."""

    axle_labels: tuple[str, ...]
    single: tuple[float, ...]
    groups: tuple[tuple[str, tuple[int, ...], float], ...]
    parts: tuple[tuple[str, tuple[int, ...], float], ...]
    below_5hz: tuple[float, ...]

    @property
    def above_5hz(self) -> tuple[float, ...]:
        return tuple(1.0 - b for b in self.below_5hz)

    def to_json(self) -> dict:
        return {
            "axles": list(self.single),
            "groups": [{"label": g, "axles": [i + 1 for i in ix], "share": s} for g, ix, s in self.groups],
            "parts": [{"label": g, "axles": [i + 1 for i in ix], "share": s} for g, ix, s in self.parts],
            "below_5hz": list(self.below_5hz),
            "above_5hz": list(self.above_5hz),
        }


def _grouped(labels: list[str], share: np.ndarray) -> tuple[tuple[str, tuple[int, ...], float], ...]:
    order: dict[str, list[int]] = {}
    for i, g in enumerate(labels):
        order.setdefault(g, []).append(i)
    return tuple((g, tuple(ix), float(share[ix].sum())) for g, ix in order.items())


def power_tables(run) -> PowerTables:
    """The Table 7.1-7.5 content of ``run`` (recomputed from the force histories)."""
    run = as_run(run)
    ps = run.power_share
    share = np.asarray(ps["axles"], dtype=float)
    return PowerTables(
        tuple(f"Axle {a.index}" for a in run.axles), tuple(float(s) for s in share),
        _grouped(run.suspensions, share), _grouped(run.groups, share), tuple(float(b) for b in ps["below_5hz"]),
    )


def _pc(x: float) -> str:
    return f"{100 * x:.0f} %" if np.isfinite(x) else "-"


def _span_text(rows, n: int, cw: int) -> str | None:
    """Shares centred over the columns of their axles (None if a group is not contiguous)."""
    cells = [" " * cw] * n
    out, col = "", 0
    for g, ix, s in sorted(rows, key=lambda r: min(r[1])):
        lo, hi = min(ix), max(ix)
        if list(ix) != list(range(lo, hi + 1)) or lo < col:
            return None
        out += "".join(cells[col:lo])
        out += f"{_pc(s)}".center(cw * (hi - lo + 1))
        col = hi + 1
    return out + "".join(cells[col:])


def format_power_tables(tables: PowerTables, part_title: str = "parts") -> str:
    """Plain-text tables in the layout of report Table 7.1 (group and part shares centred over their axles)."""
    n, cw = len(tables.axle_labels), 10
    w = 18
    head = f"{'':<{w}}" + "".join(f"{a:^{cw}}" for a in tables.axle_labels)
    lines = ["Power percentage for axle groups (share of the total dynamic road power)", head]
    lines.append(f"{'single axle':<{w}}" + "".join(f"{_pc(s):^{cw}}" for s in tables.single))
    for title, rows in (("suspension groups", tables.groups), (part_title, tables.parts)):
        spans = _span_text(rows, n, cw)
        if spans is not None:
            lines.append(f"{title:<{w}}" + spans)
    lines.append("")
    for title, rows in (("suspension group", tables.groups), ("part", tables.parts)):
        for g, ix, s in rows:
            lines.append(f"  {title} {g!r}: axles {', '.join(str(i + 1) for i in ix)}: {_pc(s)}")
    lines.append("")
    lines.append("Power percentage for each axle (share of that axle's power)")
    lines.append(head)
    lines.append(f"{'0 to 5 Hz':<{w}}" + "".join(f"{_pc(s):^{cw}}" for s in tables.below_5hz))
    lines.append(f"{'above 5 Hz':<{w}}" + "".join(f"{_pc(s):^{cw}}" for s in tables.above_5hz))
    return "\n".join(line.rstrip() for line in lines) + "\n"


def power_tables_csv(tables: PowerTables) -> str:
    """CSV: one row per axle: index, share, group, group share, part, part share, below 5 Hz, above 5 Hz."""
    rows = ["axle,share,group,group_share,part,part_share,below_5hz,above_5hz"]
    gof = {i: (g, s) for g, ix, s in tables.groups for i in ix}
    pof = {i: (g, s) for g, ix, s in tables.parts for i in ix}
    for i, a in enumerate(tables.axle_labels):
        g, gs = gof[i]
        p, pshare = pof[i]
        rows.append(f"{i + 1},{tables.single[i]:.6g},\"{g}\",{gs:.6g},\"{p}\",{pshare:.6g},{tables.below_5hz[i]:.6g},{tables.above_5hz[i]:.6g}")
    return "\n".join(rows) + "\n"


def _span_row(title: str, rows, n: int) -> str:
    cells, col = [], 0
    for g, ix, s in rows:
        lo, hi = min(ix), max(ix)
        if lo > col:
            cells.append(f'<td colspan="{lo - col}"></td>')
        contiguous = list(ix) == list(range(lo, hi + 1))
        label = html.escape(g) if contiguous else html.escape(f"{g} (axles {', '.join(str(i + 1) for i in ix)})")
        cells.append(f'<td colspan="{hi - lo + 1}" class="span">{_pc(s)}<br><small>{label}</small></td>')
        col = hi + 1
    if col < n:
        cells.append(f'<td colspan="{n - col}"></td>')
    return f"<tr><th>{html.escape(title)}</th>{''.join(cells)}</tr>"


def power_tables_html(tables: PowerTables, part_title: str = "Parts") -> str:
    """The two tables as HTML in the layout of report Table 7.1 (groups span their axles)."""
    n = len(tables.axle_labels)
    head = "<tr><th></th>" + "".join(f"<th>{html.escape(a)}</th>" for a in tables.axle_labels) + "</tr>"
    upper = [
        '<table class="power"><caption>Power percentage for axle groups</caption>', head,
        "<tr><th>Single axle</th>" + "".join(f"<td>{_pc(s)}</td>" for s in tables.single) + "</tr>",
        _span_row("Suspension groups", tables.groups, n), _span_row(part_title, tables.parts, n), "</table>",
    ]
    lower = [
        '<table class="power"><caption>Power percentage for each axle</caption>', head,
        "<tr><th>0 to 5 Hz</th>" + "".join(f"<td>{_pc(s)}</td>" for s in tables.below_5hz) + "</tr>",
        "<tr><th>Above 5 Hz</th>" + "".join(f"<td>{_pc(s)}</td>" for s in tables.above_5hz) + "</tr>", "</table>",
    ]
    return "\n".join(upper + lower)


def power_share_plot(run, *, title: str | None = None, units: str = "si"):
    """Figure of the power tables: (top) share of total power per axle, group and part; (bottom) per axle 0-5 Hz vs above.

    Top axes: one bar per axle (container label "single axle"), one per group
    ("group") and one per part ("part"), in %. Bottom: stacked bars per axle
    ("0 to 5 Hz" and "above 5 Hz"), in %.
    """
    run = as_run(run)
    t = power_tables(run)
    plt = pyplot()
    n = len(t.axle_labels)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(max(7.0, 0.9 * (n + len(t.groups) + len(t.parts)) + 3), 7.5))
    cs = colours(n)
    x_ax = np.arange(n)
    x_gr = n + 0.5 + np.arange(len(t.groups))
    x_pt = x_gr[-1] + 1.5 + np.arange(len(t.parts)) if len(t.groups) else n + 1.0 + np.arange(len(t.parts))
    ax1.bar(x_ax, 100 * np.array(t.single), color=cs, label="single axle")
    ax1.bar(x_gr, [100 * s for _, _, s in t.groups], color="0.55", label="group")
    ax1.bar(x_pt, [100 * s for _, _, s in t.parts], color="0.3", label="part")
    ticks = list(x_ax) + list(x_gr) + list(x_pt)
    names = list(t.axle_labels) + [g for g, _, _ in t.groups] + [p for p, _, _ in t.parts]
    ax1.set_xticks(ticks, names, rotation=35, ha="right", fontsize=8)
    for xx, v in zip(ticks, [*t.single, *[s for _, _, s in t.groups], *[s for _, _, s in t.parts]]):
        ax1.annotate(_pc(v), (xx, 100 * v), ha="center", va="bottom", fontsize=7)
    ax1.set_ylabel("share of total road power (%)")
    ax1.set_xlabel("axle / suspension group / vehicle part")
    # legends above the axes, never over a bar (the tallest or the last axle's)
    ax1.legend(fontsize=8, ncol=3, loc="lower right", bbox_to_anchor=(1.0, 1.0), borderaxespad=0.2)
    ax1.grid(alpha=0.3, axis="y")
    below = 100 * np.array(t.below_5hz)
    ax2.bar(x_ax, below, color="C0", label="0 to 5 Hz")
    ax2.bar(x_ax, 100 - below, bottom=below, color="C1", label="above 5 Hz")
    ax2.set_xticks(x_ax, t.axle_labels)
    ax2.set_xlabel("axle")
    ax2.set_ylabel("share of the axle's power (%)")
    ax2.set_ylim(0, 100)
    ax2.legend(fontsize=8, ncol=2, loc="lower right", bbox_to_anchor=(1.0, 1.0), borderaxespad=0.2)
    return finish(fig, title or f"{run.name}: share of dynamic road power")


__all__ = ["PowerTables", "format_power_tables", "power_share_plot", "power_tables", "power_tables_csv", "power_tables_html"]
