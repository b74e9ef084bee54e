"""Figures of a study dataset: main effects of each varied input, and the scatter matrix of inputs against metrics.

Inputs are plain arrays (one entry per dataset row: point x axle), so these
plots know nothing of how the dataset was made.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from ..results.files import atomic_savefig
from .common import colours, finish, pyplot

#: at most this many distinct values: one mean per value; more: the mean in as many quantile bins
MAX_LEVELS = 8


def level_means(x: np.ndarray, y: np.ndarray, max_levels: int = MAX_LEVELS) -> tuple[np.ndarray, np.ndarray]:
    """(x, mean y) per distinct x, or per quantile bin of x when it has more than ``max_levels`` values (NaN y skipped)."""
    ok = np.isfinite(y)
    x, y = np.asarray(x, float)[ok], np.asarray(y, float)[ok]
    levels = np.unique(x)
    if len(levels) <= max_levels:
        return levels, np.array([y[x == v].mean() for v in levels])
    edges = np.quantile(x, np.linspace(0.0, 1.0, max_levels + 1))
    k = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, max_levels - 1)
    keep = [j for j in range(max_levels) if np.any(k == j)]
    return np.array([x[k == j].mean() for j in keep]), np.array([y[k == j].mean() for j in keep])


def main_effects(inputs: Mapping[str, np.ndarray], metric: np.ndarray, axle: np.ndarray, path: str | Path, *,
                 metric_label: str, axle_labels: Mapping[int, str] | None = None, title: str = "") -> Path:
    """One panel per input: the mean of ``metric`` against it, one line per axle; written atomically (PNG/SVG)."""
    plt = pyplot()
    names = list(inputs)
    axles = sorted({int(a) for a in axle})
    cs = colours(len(axles))
    fig, axs = plt.subplots(1, len(names), figsize=(3.6 * len(names) + 1.2, 3.4), squeeze=False, sharey=True)
    for ax, name in zip(axs[0], names):
        for c, a in zip(cs, axles):
            sel = axle == a
            xs, ys = level_means(inputs[name][sel], metric[sel])
            ax.plot(xs, ys, "o-", color=c, ms=3, label=(axle_labels or {}).get(a, f"axle {a}"))
        ax.set_xlabel(name)
        ax.grid(alpha=0.3)
    axs[0, 0].set_ylabel(f"mean {metric_label}")
    axs[0, -1].legend(fontsize=7, loc="best")
    finish(fig, title or f"main effects on {metric_label}")
    try:
        return atomic_savefig(fig, path)
    finally:
        plt.close(fig)


def scatter_matrix(inputs: Mapping[str, np.ndarray], metrics: Mapping[str, np.ndarray], axle: np.ndarray, path: str | Path, *,
                   title: str = "") -> Path:
    """Rows: metrics; columns: inputs; every point x axle as a dot coloured by axle; written atomically (PNG/SVG)."""
    plt = pyplot()
    axles = sorted({int(a) for a in axle})
    cs = dict(zip(axles, colours(len(axles))))
    fig, axs = plt.subplots(len(metrics), len(inputs), figsize=(2.8 * len(inputs) + 1.0, 2.4 * len(metrics) + 0.8),
                            squeeze=False, sharex="col", sharey="row")
    for i, (mname, y) in enumerate(metrics.items()):
        for j, (iname, x) in enumerate(inputs.items()):
            ax = axs[i, j]
            ax.scatter(x, y, s=6, c=[cs[int(a)] for a in axle], alpha=0.7, linewidths=0)
            ax.grid(alpha=0.3)
            if i == len(metrics) - 1:
                ax.set_xlabel(iname, fontsize=8)
            if j == 0:
                ax.set_ylabel(mname, fontsize=8)
    finish(fig, title or "inputs against metrics (one colour per axle)")
    try:
        return atomic_savefig(fig, path)
    finally:
        plt.close(fig)


def sobol_bars(names: Sequence[str], indices: Mapping[str, tuple[Sequence[float], Sequence[float]]], path: str | Path, *,
               title: str = "") -> Path:
    """First-order and total Sobol indices per input, one panel per entry of ``indices`` {label: (S1, ST)}; atomically."""
    plt = pyplot()
    x = np.arange(len(names))
    fig, axs = plt.subplots(len(indices), 1, figsize=(1.2 * len(names) + 3.0, 2.2 * len(indices) + 0.8), squeeze=False, sharex=True)
    for ax, (label, (first, total)) in zip(axs[:, 0], indices.items()):
        ax.bar(x - 0.2, first, 0.4, label="first order S1")
        ax.bar(x + 0.2, total, 0.4, label="total ST")
        ax.set_ylabel("Sobol index")
        ax.set_title(label, fontsize=9)
        ax.grid(axis="y", alpha=0.3)
    axs[0, 0].legend(fontsize=7)
    axs[-1, 0].set_xticks(x, names, fontsize=8, rotation=20)
    finish(fig, title)
    try:
        return atomic_savefig(fig, path)
    finally:
        plt.close(fig)
