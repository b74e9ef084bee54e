"""Load distributions of one run (report Appendix D): histogram, Gaussian, histogram + Gaussian, normalised Gaussian.

Each axle's distribution uses the samples of its statistics window, from when
its tire meets the road (``RunData.axle_keep``): the samples at rest before it
would put a spike at the static load into the histogram.

* Histogram: occurrences per interval of width Delta = (F_max - F_min) / n_int (D.1).
* Rescaled histogram: occurrences divided by A_total = Delta * sum(occurrences)
  (D.2), so the area is 1, in 1/kN.
* Gaussian: f(x) = exp(-(x - m)^2 / (2 s^2)) / (s sqrt(2 pi)) (D.3) with the
  mean m and standard deviation s of the force, in 1/kN.
* Normalised Gaussian: the same curve against F / F_static (the force as a
  fraction of the axle's static load), so axles and runs with different
  static loads are compared on one scale: centred near 1 with a width equal
  to std / static (about the DLC).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..results.rundir import RunData, as_run
from .common import KN, colours, finish, pyplot, subplots
from .common import units as _units


def gaussian(x: np.ndarray, mean: float, std: float) -> np.ndarray:
    """Gaussian probability density (D.3)."""
    return np.exp(-((x - mean) ** 2) / (2.0 * std**2)) / (std * np.sqrt(2.0 * np.pi))


@dataclass(frozen=True)
class Histogram:
    """Histogram of one axle's force: bin edges (kN), occurrences, interval width, rescaled density (1/kN)."""

    edges_kN: np.ndarray
    counts: np.ndarray
    delta_kN: float
    density: np.ndarray

    @property
    def centres_kN(self) -> np.ndarray:
        return 0.5 * (self.edges_kN[1:] + self.edges_kN[:-1])


def histogram_data(run: RunData, i: int, bins: int = 50) -> Histogram:
    """Appendix D histogram of axle row ``i`` (over its statistics window), with the D.2 rescaling."""
    f = run.forces[i, run.axle_keep(i)] / KN
    lo, hi = float(f.min()), float(f.max())
    if hi <= lo:
        lo, hi = lo - 0.5, hi + 0.5
    counts, edges = np.histogram(f, bins=bins, range=(lo, hi))
    delta = (hi - lo) / bins  # D.1
    area = delta * counts.sum()  # D.2
    return Histogram(edges, counts, delta, counts / area)


def gaussian_curve(run: RunData, i: int, n: int = 400, width: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
    """The Gaussian of axle ``i``'s tire force (its mean and std): ``n`` forces (kN) over mean +- ``width`` std, density (1/kN)."""
    s = run.statistics[i]
    m, sd = s.mean_N / KN, max(s.std_N / KN, 1e-12)
    x = np.linspace(m - width * sd, m + width * sd, n)
    return x, gaussian(x, m, sd)


def _per_kN(units: str) -> tuple[float, str]:
    """(display force units per kN, their name): the histograms and curves are computed in kN."""
    f = _units(units).force
    return KN / f.per, f.name


def _axle_panels(run, axles):
    """(run as RunData, the selected axle indices, figure, one axes per selected axle, a colour per axle)."""
    run = as_run(run)
    idx = run.select(axles)
    fig, axs = subplots(len(idx), sharex=False)
    return run, idx, fig, axs, colours(run.n_axles)


def _one_axes(run, axles):
    """(run as RunData, the selected axle indices, figure, its one axes, a colour per axle)."""
    run = as_run(run)
    idx = run.select(axles)
    fig, ax = pyplot().subplots(figsize=(10, 4.2))
    return run, idx, fig, ax, colours(run.n_axles)


def histogram_plot(run, axles=None, *, bins: int = 50, title: str | None = None, units: str = "si"):
    """Histogram of the tire force (occurrences per interval) per selected axle, one panel each."""
    c, name = _per_kN(units)
    run, idx, fig, axs, cs = _axle_panels(run, axles)
    for ax, i in zip(axs, idx):
        h = histogram_data(run, i, bins)
        ax.bar(c * h.edges_kN[:-1], h.counts, width=c * h.delta_kN, align="edge", color=cs[i], alpha=0.8, label=run.axles[i].label)
        ax.set_xlabel(f"tire force ({name})")
        ax.set_ylabel("occurrences (samples)")
        ax.legend(loc="upper right", fontsize=8)
    return finish(fig, title or f"{run.name}: histogram of tire force (each tire from its arrival on the road)")


def gaussian_plot(run, axles=None, *, title: str | None = None, units: str = "si"):
    """Gaussian curve (mean, std of the force) of every selected axle on one axes, one line per axle."""
    c, name = _per_kN(units)
    run, idx, fig, ax, cs = _one_axes(run, axles)
    for i in idx:
        x, y = gaussian_curve(run, i)
        s = run.statistics[i]
        ax.plot(c * x, y / c, color=cs[i], label=f"{run.axles[i].label}: {c * s.mean_N / KN:.1f} ± {c * s.std_N / KN:.2f} {name}")
    ax.set_xlabel(f"tire force ({name})")
    ax.set_ylabel(f"probability density (1/{name})")
    ax.legend(fontsize=8, ncol=2)
    ax.grid(alpha=0.3)
    return finish(fig, title or f"{run.name}: Gaussian distribution of tire force")


def histogram_gaussian_plot(run, axles=None, *, bins: int = 100, title: str | None = None, units: str = "si"):
    """Rescaled histogram (area 1, D.1-D.2) with the Gaussian (D.3) superimposed, one panel per axle (Fig. D.4)."""
    c, name = _per_kN(units)
    run, idx, fig, axs, cs = _axle_panels(run, axles)
    for ax, i in zip(axs, idx):
        h = histogram_data(run, i, bins)
        ax.bar(c * h.edges_kN[:-1], h.density / c, width=c * h.delta_kN, align="edge", color=cs[i], alpha=0.5,
               label=f"{run.axles[i].label} rescaled histogram")
        x, y = gaussian_curve(run, i)
        ax.plot(c * x, y / c, color="k", lw=1.2, label="Gaussian")
        ax.set_xlabel(f"tire force ({name})")
        ax.set_ylabel(f"probability density (1/{name})")
        ax.legend(loc="upper right", fontsize=8)
    return finish(fig, title or f"{run.name}: Gaussian vs rescaled histogram (each tire from its arrival on the road)")


def normalised_gaussian_data(run: RunData, i: int, n: int = 400, width: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
    """x = F / F_static and the Gaussian density in that variable (area 1)."""
    s = run.statistics[i]
    static = run.axles[i].static_N if np.isfinite(run.axles[i].static_N) and run.axles[i].static_N > 0 else s.mean_N
    m, sd = s.mean_N / static, max(s.std_N / static, 1e-12)
    x = np.linspace(m - width * sd, m + width * sd, n)
    return x, gaussian(x, m, sd)


def normalised_gaussian_plot(run, axles=None, *, title: str | None = None, units: str = "si"):
    """Gaussian of F / F_static per selected axle on one axes (see the module note)."""
    run, idx, fig, ax, cs = _one_axes(run, axles)
    for i in idx:
        x, y = normalised_gaussian_data(run, i)
        ax.plot(x, y, color=cs[i], label=run.axles[i].label)
    ax.axvline(1.0, color="0.6", ls=":", lw=1)
    ax.set_xlabel("tire force / static load (-)")
    ax.set_ylabel("probability density (-)")
    ax.legend(fontsize=8, ncol=2)
    ax.grid(alpha=0.3)
    return finish(fig, title or f"{run.name}: normalised Gaussian distribution")
