"""ISO 8608 road classes A-H and their mapping to the report's roughness A.

ISO 8608 gives the displacement PSD of a road as a **one-sided** spatial PSD
over the spatial frequency n (cycles/m)::

    Gd(n) = Gd(n0) * (n / n0) ** (-w),   n0 = 0.1 cycles/m,  w = 2 (waviness)

with the geometric-mean Gd(n0) of classes A..H = 16, 64, 256, 1024, 4096,
16384, 65536, 262144 e-6 m^3 (class bounds at half and twice these values).

The report's ``S(w) = A V / (2 w^2)`` is **two-sided over w** (rad/s; see
:mod:`crane_model.roads.random_road`). Converting it:

* one-sided over f (Hz): ``G(f) = 2 * 2 pi * S(2 pi f) = A V / (2 pi f^2)``;
* one-sided over n = f / V: ``Gd(n) = V G(f) = A / (2 pi n^2)``,

so ``Gd(n0) = A / (2 pi n0^2)`` and ``A = 2 pi n0^2 Gd(n0)``. The report's
good / average / poor (A = 4e-6, 1.6e-5, 6.4e-5 m) give Gd(n0) = 63.7,
254.6, 1018.6 e-6 m^3: the geometric means of classes B, C, D.

Two generators:

* ``method="slope"``: the report's white-noise slope road
  (:class:`~crane_model.roads.random_road.RandomRoad`) with the equivalent A;
  its PSD is exactly ``n^-2`` (w = 2) down to the lowest frequency of the run.
* ``method="spectral"``: :class:`SpectralRoad`, a sum of cosines with
  deterministic amplitudes ``sqrt(2 Gd(n_k) dn)`` and uniform random phases
  over ``n_min <= n <= n_max``, built by inverse FFT on a fine spatial grid
  and interpolated by a periodic cubic spline. Any waviness w works.
"""

from __future__ import annotations

import math

import numpy as np

from crane_model.core.errors import InputError

from .base import SplineRoad, check_finite, check_generated_for, check_motion, check_positive, check_seed, check_times_within, fields_repr
from .random_road import DEFAULT_F_MAX, RandomRoad, random_seed

#: ISO 8608 reference spatial frequency, cycles/m.
N0 = 0.1

#: ISO 8608 geometric-mean Gd(n0) per class, m^3 (one-sided over n).
ISO_CLASSES: dict[str, float] = {
    letter: 16e-6 * 4.0**i for i, letter in enumerate("ABCDEFGH")
}

#: ISO 8608 lower spatial frequency of the classification band, cycles/m.
ISO_N_MIN = 0.011

#: Methods of generating an ISO road.
ISO_METHODS = ("slope", "spectral")


def _letter(letter: str) -> str:
    key = str(letter).strip().upper()
    if key not in ISO_CLASSES:
        raise InputError("road.class", letter, "an ISO 8608 class letter A-H")
    return key


def iso_class_gd(letter: str) -> float:
    """Geometric-mean Gd(n0) (m^3, one-sided over n, n0 = 0.1 cycles/m) of an ISO class."""
    return ISO_CLASSES[_letter(letter)]


def gd_to_A(gd_n0: float) -> float:
    """Report roughness A (m) with the same PSD as ISO Gd(n0) (m^3): A = 2 pi n0^2 Gd(n0)."""
    g = check_positive("road.gd_n0", gd_n0, "m^3")
    return 2.0 * math.pi * N0**2 * g


def A_to_gd(A: float) -> float:
    """ISO Gd(n0) (m^3, one-sided over n) of the report's roughness A (m): A / (2 pi n0^2)."""
    a = check_positive("road.roughness", A, "m")
    return a / (2.0 * math.pi * N0**2)


def iso_class_to_A(letter: str) -> float:
    """Report roughness A (m) of an ISO 8608 class's geometric mean (e.g. 'C' -> 1.608e-5 m)."""
    return gd_to_A(iso_class_gd(letter))


def iso_class_of(A: float) -> str:
    """ISO 8608 class letter whose band [Gd/2, 2 Gd) holds the PSD of roughness A (m)."""
    gd = A_to_gd(A)
    for letter, g in ISO_CLASSES.items():
        if gd < 2.0 * g:
            return letter
    return "H"


def iso_gd(n: np.ndarray, gd_n0: float, waviness: float = 2.0) -> np.ndarray:
    """ISO 8608 one-sided spatial PSD Gd(n) (m^3) at n (cycles/m)."""
    return gd_n0 * (np.asarray(n, dtype=float) / N0) ** (-waviness)


class SpectralRoad(SplineRoad):
    """Stationary random road from a one-sided spatial PSD (sum of cosines).

    ``y(x) = sum_k sqrt(2 Gd(n_k) dn) cos(2 pi n_k x + phi_k)`` over the FFT
    bins ``n_k = k / P`` with ``n_min <= n_k <= n_max`` (P the period of the
    generated road), phases uniform on [0, 2 pi) from
    ``numpy.random.default_rng(seed)``. The road is sampled at
    ``dx = 1 / (8 n_max)`` and interpolated by a periodic cubic spline (8
    samples per shortest wave; the spline error there is about 1e-3). The
    elevation is shifted so it is 0 where the front axle starts.

    Args:
        gd_n0: Gd(n0), m^3 (one-sided over n, n0 = 0.1 cycles/m).
        speed: forward speed, m/s.
        seed: rng seed; ``None`` draws a fresh one (stored in :attr:`seed`).
        waviness: exponent w of Gd(n) ~ n^-w (ISO 8608: 2).
        n_min: lowest spatial frequency, cycles/m (default 0.011, ISO band).
        n_max: highest spatial frequency, cycles/m (default f_max / speed).
        f_max: highest road frequency of interest, Hz, used when n_max is None.
        start_time: s; end_time: last time the front axle needs road, s.
        name: label.
    """

    def __init__(
        self,
        gd_n0: float,
        speed: float,
        *,
        seed: int | None,
        waviness: float = 2.0,
        n_min: float = ISO_N_MIN,
        n_max: float | None = None,
        f_max: float = DEFAULT_F_MAX,
        start_time: float = 1.0,
        end_time: float,
        name: str | None = None,
    ) -> None:
        self.gd_n0 = check_positive("road.gd_n0", gd_n0, "m^3")
        self.speed, self.start_time = check_motion(speed, start_time)
        self.waviness = check_finite("road.waviness", waviness, "a finite number (ISO 8608: 2)")
        end = check_finite("duration", end_time, "a finite number of s")
        self.n_min = check_positive("road.n_min", n_min, "cycles/m")
        if n_max is None:
            n_max = check_positive("road.f_max", f_max, "Hz") / self.speed
        self.n_max = check_positive("road.n_max", n_max, "cycles/m")
        if self.n_max <= self.n_min:
            raise InputError("road.n_max", n_max, f"> n_min = {self.n_min:g} cycles/m")
        seed = check_seed("seed", seed)
        self.seed = random_seed() if seed is None else seed

        from scipy.fft import irfft, next_fast_len  # here, not at import (start-up time of every command)
        from scipy.interpolate import CubicSpline

        self.dx = 1.0 / (8.0 * self.n_max)
        length = self.speed * max(end - self.start_time, 0.0) + 2.0 * self.dx
        n_pts = next_fast_len(max(math.ceil(length / self.dx), math.ceil(2.0 / (self.n_min * self.dx)), 16))
        if n_pts % 2:
            n_pts = next_fast_len(n_pts + 1)
        self.period = n_pts * self.dx
        dn = 1.0 / self.period
        k = np.arange(n_pts // 2 + 1)
        n = k * dn
        band = (n >= self.n_min) & (n <= self.n_max)
        rng = np.random.default_rng(self.seed)
        phases = rng.uniform(0.0, 2.0 * np.pi, size=int(band.sum()))
        amp = np.sqrt(2.0 * iso_gd(n[band], self.gd_n0, self.waviness) * dn)
        coeff = np.zeros(k.size, dtype=complex)
        coeff[band] = 0.5 * n_pts * amp * np.exp(1j * phases)
        y = irfft(coeff, n=n_pts)
        #: frequencies (cycles/m) and amplitudes (m) of the cosines
        self.frequencies = n[band]
        self.amplitudes = amp
        x = self.dx * np.arange(n_pts + 1)
        y = np.append(y, y[0]) - y[0]
        self._spline = CubicSpline(x, y, bc_type="periodic")
        self._dspline = self._spline.derivative()
        self.end_time = self.start_time + self.period / self.speed
        self.name = name or f"spectral Gd(n0)={self.gd_n0:.3g} m^3 w={self.waviness:g} seed={self.seed}"

    def __repr__(self) -> str:
        return fields_repr(self, ("gd_n0", "speed", "seed", "waviness", "n_min", "n_max", "start_time", "end_time"))

    def _x(self, t: np.ndarray) -> np.ndarray:
        check_times_within(t, self.end_time, "the spectral road was generated up to there (raise the duration)")
        return np.maximum(t - self.start_time, 0.0) * self.speed


    def check_covers(self, duration: float, max_delay: float) -> None:
        """Raise InputError if the generated road ends before ``duration`` (s)."""
        check_generated_for(duration, max_delay, self.end_time, "the road was generated up to there")

    def target_gd(self, n: np.ndarray) -> np.ndarray:
        """Target one-sided spatial PSD (m^3) at n (cycles/m), 0 outside [n_min, n_max]."""
        nn = np.asarray(n, dtype=float)
        inside = (nn >= self.n_min) & (nn <= self.n_max)
        return np.where(inside, iso_gd(np.where(inside, nn, 1.0), self.gd_n0, self.waviness), 0.0)


def make_iso_road(
    letter: str,
    *,
    speed: float,
    seed: int | None,
    end_time: float,
    start_time: float = 1.0,
    method: str = "slope",
    f_max: float = DEFAULT_F_MAX,
) -> RandomRoad | SpectralRoad:
    """Random road of an ISO 8608 class (geometric-mean Gd(n0), w = 2).

    Args:
        letter: class A-H.
        speed: m/s. seed: rng seed or None. end_time, start_time: s.
        method: ``"slope"`` (report white-noise slope with A = 2 pi n0^2 Gd(n0))
            or ``"spectral"`` (:class:`SpectralRoad`, n in [0.011, f_max / V]).
        f_max: highest road frequency of interest, Hz.
    """
    key = _letter(letter)
    m = str(method).strip().lower()
    if m not in ISO_METHODS:
        raise InputError("road.method", method, " | ".join(ISO_METHODS))
    gd = ISO_CLASSES[key]
    if m == "slope":
        road = RandomRoad(
            gd_to_A(gd), speed, seed=seed, f_max=f_max, start_time=start_time, end_time=end_time
        )
        road.name = f"iso8608 {key} (slope, A={road.A:.3g} m) seed={road.seed}"
        return road
    road = SpectralRoad(gd, speed, seed=seed, f_max=f_max, start_time=start_time, end_time=end_time)
    road.name = f"iso8608 {key} (spectral) seed={road.seed}"
    return road
