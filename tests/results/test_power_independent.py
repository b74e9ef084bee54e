"""Power shares of a run (report Tables 7.1-7.5) recomputed independently from its tire-force histories.

docs/outputs.md: the power of an axle is the area under the Welch PSD of its
dynamic tire force (8 s Hann segments, half overlap), i.e. its variance. By
Parseval that area is, per segment, the window-weighted mean square of the
force in the time domain, sum (w F')^2 / sum w^2, averaged over the segments:
computed here without any FFT, for each axle over its own statistics
window (from when its tire meets the road, 1 s + x / V). The share below 5 Hz is recomputed with a
direct (matrix) DFT of the same windowed segments. Both must equal the run's
``power_share`` to round-off; the plain variance of the whole record must
give the same shares up to the estimator's own scatter.
"""

from __future__ import annotations

import numpy as np
import pytest

from crane_model.run import run
from crane_model.vehicles import build_vehicle, load_config

SEGMENT_S, START_S, SPEED, SPLIT_HZ = 8.0, 1.0, 20.0, 5.0


@pytest.fixture(scope="module")
def truck_run():
    v = build_vehicle(load_config("truck-semi"))
    return v, run(v.system, v.parameter_vector(), "average", speed=SPEED, duration=14.0, seed=3,
                  groups=[a.group for a in v.axles], suspension_groups=[a.suspension for a in v.axles])


def windows(v, r) -> list[np.ndarray]:
    """Each axle's statistics window: the samples from when its tire meets the road, t >= 1 s + x / V."""
    t = r.simulation.t
    return [t >= START_S + a.x_m / SPEED - 1e-9 for a in v.axles]


def segments(v, r) -> tuple[list[np.ndarray], np.ndarray, float]:
    """Per axle: its dynamic force (mean of its window removed) cut into half-overlapping Hann segments.

    Returns (per axle an array (n_seg, n), window (n), sample rate Hz).
    """
    t, F = r.simulation.t, r.simulation.tire_forces
    fs = 1.0 / (t[1] - t[0])
    n = int(SEGMENT_S * fs + 0.5)
    step = n - n // 2
    w = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / n)  # periodic Hann
    out = []
    for row, keep in zip(F, windows(v, r)):
        f = row[keep] - row[keep].mean()
        out.append(np.array([f[s : s + n] for s in range(0, f.size - n + 1, step)]))
    return out, w, fs


def test_axle_and_group_shares_equal_the_time_domain_windowed_power(truck_run):
    v, r = truck_run
    seg, w, _fs = segments(v, r)
    assert all(len(s) == 2 for s in seg)
    power = np.array([np.mean(np.sum((s * w) ** 2, axis=1)) for s in seg]) / np.sum(w**2)  # N^2, Parseval
    share = power / power.sum()
    np.testing.assert_allclose(r.power_share["axles"], share, rtol=1e-9, atol=1e-12)
    for part in ("truck", "trailer"):
        expected = sum(s for s, a in zip(share, v.axles) if a.group == part)
        assert r.power_share[part] == pytest.approx(expected, rel=1e-9)
    groups = {a.suspension for a in v.axles}
    assert groups == {"truck axle 1", "truck tandem 1", "trailer tandem 1"}
    for g in groups:
        expected = sum(s for s, a in zip(share, v.axles) if a.suspension == g)
        assert r.power_share["groups"][g] == pytest.approx(expected, rel=1e-9)
    # the windowed power is the variance, up to the estimator's scatter (two 8 s segments here)
    var = np.array([row[keep].var() for row, keep in zip(r.simulation.tire_forces, windows(v, r))])
    np.testing.assert_allclose(r.power_share["axles"], var / var.sum(), atol=0.03)


def test_share_below_5hz_equals_a_direct_dft(truck_run):
    v, r = truck_run
    seg, w, fs = segments(v, r)
    n = len(w)
    k = np.arange(n // 2 + 1)
    freq = k * fs / n
    # one-sided periodogram by a direct DFT (no FFT): |sum_j x_j e^{-2 pi i k j / n}|^2, doubled except DC and Nyquist
    j = np.arange(n)
    low = k[freq < SPLIT_HZ]
    basis = np.exp(-2j * np.pi * np.outer(low, j) / n)
    low_power, total = [], []
    for s in seg:
        P_low = np.abs(np.einsum("fj,sj->sf", basis, s * w)) ** 2
        P_low[:, 1:] *= 2.0
        low_power.append(P_low.sum(axis=1).mean() / n)  # Parseval: the full sum would be n sum (w x)^2
        total.append(np.mean(np.sum((s * w) ** 2, axis=1)))
    low_power, total = np.array(low_power), np.array(total)
    np.testing.assert_allclose(r.power_share["below_5hz"], low_power / total, rtol=1e-8)
    # a walking-beam tandem's power is mostly sprung-mass bounce below 5 Hz and some beam pitch above
    assert all(0.2 < b < 0.95 for b in r.power_share["below_5hz"])
