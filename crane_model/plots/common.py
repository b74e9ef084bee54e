"""Shared helpers of the figure modules: headless matplotlib, colours, saving, units."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

KN = 1e3  # forces are plotted in kN (SI; see units())


def units(system: str | None = "si"):
    """Display units of the figures (:func:`crane_model.results.units_out.output_units`): "si" kN, mm; "us" lbf, in."""
    from ..results.units_out import output_units

    return output_units(system)


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend (no display needed)."""
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "svg", "pdf", "cairo", "module://matplotlib_inline.backend_inline"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def colours(n: int) -> list:
    """``n`` distinct colours: tab10 up to 10, tab20 up to 20, then a continuous map (no limit)."""
    import matplotlib

    if n <= 10:
        cmap = matplotlib.colormaps["tab10"]
        return [cmap(i) for i in range(n)]
    if n <= 20:
        cmap = matplotlib.colormaps["tab20"]
        return [cmap(i) for i in range(n)]
    cmap = matplotlib.colormaps["viridis"]
    return [cmap(x) for x in np.linspace(0.0, 0.95, n)]


def grid_shape(n: int, max_cols: int = 2) -> tuple[int, int]:
    cols = 1 if n <= 1 else min(max_cols, n)
    rows = int(np.ceil(n / cols))
    return rows, cols


def subplots(n: int, *, max_cols: int = 2, width: float = 10.0, row_height: float = 2.6, sharex: bool = True):
    """Figure with ``n`` axes in a grid; returns (fig, list of the n used axes). Extra cells are removed.

    With ``sharex`` only the lowest used panel of each column shows x tick
    numbers (with an odd count the last row is not full: the panel above the
    removed cell is the lowest of its column and gets its ticks). Label the
    x axis with :func:`set_xlabels`, which puts the label only under those.
    """
    plt = pyplot()
    rows, cols = grid_shape(n, max_cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width, row_height * rows + 0.9), sharex=sharex, squeeze=False)
    flat = list(axes.ravel())
    for ax in flat[n:]:
        ax.remove()
    used = flat[:n]
    if sharex:
        for ax in used:
            ax.tick_params(axis="x", labelbottom=ax in column_bottoms(used))
    return fig, used


def column_bottoms(axs) -> list:
    """The lowest of ``axs`` (grid subplots) in each column."""
    low: dict[int, object] = {}
    for ax in axs:
        ss = ax.get_subplotspec()
        col, row = ss.colspan.start, ss.rowspan.stop
        if col not in low or row > low[col].get_subplotspec().rowspan.stop:
            low[col] = ax
    return list(low.values())


def set_xlabels(axs, label: str) -> None:
    """x label ``label`` under the panels that show x tick numbers (all of them when the x axes are not shared)."""
    shared = len(axs) > 1 and len(axs[0].get_shared_x_axes().get_siblings(axs[0])) > 1
    for ax in axs:
        ax.set_xlabel(label if not shared or ax in column_bottoms(axs) else "")


def finish(fig, title: str | None = None):
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


def save(fig, path: str | os.PathLike, *, svg: bool = False, close: bool = True, dpi: float | None = None) -> list[Path]:
    """Save ``fig`` as PNG at ``path`` (suffix replaced by .png), plus .svg when ``svg``; atomically.

    ``dpi``: PNG resolution (default 120; documentation figures use about 100 to stay small).
    """
    from ..results.files import atomic_savefig

    path = Path(path)
    out = [atomic_savefig(fig, path.with_suffix(".png"), **({"dpi": dpi} if dpi else {}))]
    if svg:
        out.append(atomic_savefig(fig, path.with_suffix(".svg")))
    if close:
        pyplot().close(fig)
    return out
