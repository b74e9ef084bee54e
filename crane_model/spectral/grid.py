"""Frequency grid and quadrature weights for the variance integrals.

The integrand G_v(f) |H(f)|^2 has sharp peaks at lightly damped modes
(half-power width 2 zeta f_n, down to ~5 Hz at 1.2 kHz with the stiff pins)
and, for the held road, the sinc^2 lobes of width f_max. The grid is the
union of

* a log-spaced base grid from ``f_lo`` to ``f_hi`` (``per_decade`` points);
* around each mode, points f_n (1 + zeta tan theta), theta uniform in
  [-1.5, 1.5] (``per_mode`` points: 14 half-bandwidths each side, denser at
  the peak, which makes the trapezoid rule accurate for a Lorentzian);
* the road PSD's kinks and edges (the sinc^2 zeros k f_max, the cosine
  road's band edges, taken from both sides).

Weights are the trapezoid rule's, plus the strip [0, f_lo] taken at the
integrand's first value. ``f_hi`` defaults to max(40 f_road, 3 f_mode,max):
the held road's PSD falls as f^-2 and the tire force's response to road
velocity as f^-1 above wheel hop, so the integrand falls as f^-4 and the
part above f_hi (estimated per output in :class:`~crane_model.spectral.stats.SpectralResult`)
is about 1e-6 of the variance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .road import RoadSpectrum

F_LO_HZ = 1e-3
PER_DECADE = 300
PER_MODE = 41
F_HI_ROAD = 40.0
F_HI_MODE = 3.0


@dataclass(frozen=True)
class FrequencyGrid:
    """Frequencies (Hz) and trapezoid weights (Hz) of the variance quadrature."""

    freq_hz: np.ndarray
    weights_hz: np.ndarray

    @property
    def f_hi(self) -> float:
        return float(self.freq_hz[-1])


def trapezoid_weights(f: np.ndarray) -> np.ndarray:
    """Trapezoid weights on increasing ``f``, with the strip [0, f[0]] added to the first point."""
    df = np.diff(f)
    w = np.zeros_like(f)
    w[:-1] += df / 2
    w[1:] += df / 2
    w[0] += f[0]
    return w


def frequency_grid(
    modes: list[tuple[float, float]],
    road: RoadSpectrum,
    *,
    per_decade: int = PER_DECADE,
    per_mode: int = PER_MODE,
    f_lo: float = F_LO_HZ,
    f_hi: float | None = None,
) -> FrequencyGrid:
    """Grid resolving the modes ``[(f_n Hz, zeta), ...]`` and the road PSD ``road``.

    Args:
        modes: undamped frequency (Hz) and damping ratio of each vehicle mode.
        road: the road spectrum (its f_road and kinks).
        per_decade: base points per decade; per_mode: points across each mode's peak.
        f_lo, f_hi: grid ends, Hz (f_hi default: max(40 f_road, 3 f_mode,max)).
    """
    osc = [(fn, z) for fn, z in modes if fn > 0 and z < 1.0]
    if f_hi is None:
        f_hi = max(F_HI_ROAD * road.f_road_hz, F_HI_MODE * max((fn for fn, _ in osc), default=0.0))
    n = max(2, int(np.ceil(per_decade * np.log10(f_hi / f_lo))) + 1)
    parts = [np.geomspace(f_lo, f_hi, n)]
    theta = np.tan(np.linspace(-1.5, 1.5, per_mode))
    for fn, z in osc:
        fd = fn * np.sqrt(max(1.0 - z * z, 0.0))  # peak of the response near the damped frequency
        parts.append(fd * (1.0 + max(z, 1e-5) * theta))
    for e in road.edges_hz:
        parts.append(np.array([e * (1 - 1e-9), e * (1 + 1e-9)]))
    f = np.concatenate(parts)
    f = np.unique(f[(f >= f_lo) & (f <= f_hi)])
    f = f[np.concatenate(([True], np.diff(f) > 1e-12 * f[1:]))]
    return FrequencyGrid(f, trapezoid_weights(f))
