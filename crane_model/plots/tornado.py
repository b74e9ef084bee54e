"""Tornado plot of ranked elasticities (d ln metric / d ln parameter)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..results.files import atomic_savefig
from .common import finish, pyplot


def tornado(labels: Sequence[str], elasticities: Sequence[float], path: str | Path, *, title: str = "", top: int = 20) -> Path:
    """Horizontal bars of the ``top`` largest |elasticity|, largest on top, written atomically to ``path`` (PNG/SVG)."""
    plt = pyplot()
    order = sorted(range(len(labels)), key=lambda i: -abs(elasticities[i]))[:top]
    lab = [labels[i] for i in order][::-1]
    val = [elasticities[i] for i in order][::-1]
    fig, ax = plt.subplots(figsize=(8.0, 0.32 * len(lab) + 1.4))
    ax.barh(range(len(lab)), val, color=["tab:red" if v > 0 else "tab:blue" for v in val])
    ax.set_yticks(range(len(lab)), lab, fontsize=8)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("elasticity d ln(metric) / d ln(parameter)")
    ax.grid(axis="x", alpha=0.3)
    finish(fig, title)
    try:
        return atomic_savefig(fig, path)
    finally:
        plt.close(fig)
