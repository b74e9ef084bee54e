"""Welch power spectral density in NumPy (the estimate of ``scipy.signal.welch`` with its defaults).

One-sided density of a real signal from periodic-Hann-windowed segments of ``nperseg``
samples overlapping by half, without detrending, averaged (mean). Written out here
because importing ``scipy.signal`` costs about a second of every run's start-up;
tests/results/test_welch.py checks it against ``scipy.signal.welch``.
"""

from __future__ import annotations

import numpy as np


def hann_periodic(n: int) -> np.ndarray:
    """Periodic Hann window of ``n`` samples: ``0.5 - 0.5 cos(2 pi k / n)``, k = 0..n-1 (dimensionless)."""
    return 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(n) / n)


def welch_psd(x: np.ndarray, fs: float, nperseg: int) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD of the real samples ``x`` (unit u) taken at ``fs`` (Hz).

    Segments of ``nperseg`` samples start every ``nperseg - nperseg // 2`` samples; only whole
    segments are used (at least one: ``nperseg <= len(x)``).

    Returns:
        ``(f, p)``: frequencies (Hz, ``nperseg // 2 + 1`` of them, step ``fs / nperseg``) and the
        density (u^2/Hz), whose sum times ``fs / nperseg`` is the mean square of ``x`` (for a
        signal without content at 0 Hz or at ``fs / 2``).
    """
    x = np.asarray(x, dtype=float)
    nperseg = int(nperseg)
    if not 1 <= nperseg <= x.size:
        raise ValueError(f"nperseg must be in 1..{x.size} (the number of samples), got {nperseg}")
    noverlap = nperseg // 2
    hop = nperseg - noverlap
    segments = (x.size - noverlap) // hop
    win = hann_periodic(nperseg)
    total = np.zeros(nperseg // 2 + 1)
    for s in range(segments):
        spectrum = np.fft.rfft(x[s * hop : s * hop + nperseg] * win)
        total += spectrum.real**2 + spectrum.imag**2
    p = total / (segments * fs * np.sum(win**2))
    p[1 : -1 if nperseg % 2 == 0 else None] *= 2.0  # one-sided: the negative frequencies folded in, not 0 Hz or fs/2
    return np.fft.rfftfreq(nperseg, d=1.0 / fs), p
