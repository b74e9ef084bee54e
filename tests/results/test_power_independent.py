"""Power shares of a run (report Tables 7.1-7.5) recomputed independently from its tire-force histories.

docs/outputs.md: the power of an axle is the area under the Welch PSD of its
dynamic tire force (8 s Hann segments, half overlap) over its statistics
window (from when its tire meets the road), i.e. its variance. By
Parseval that area is, per segment, the window-weighted mean square of the
force in the time domain, sum (w F')^2 / sum w^2, averaged over the segments:
computed here without any FFT. The share below 5 Hz is recomputed with a
direct (matrix) DFT of the same windowed segments. Both must equal the run's
``power_share`` to round-off; the plain variance of the whole record must
give the same shares up to the estimator's own scatter.
"""

from __future__ import annotations

import numpy as np
import pytest

from crane_model.run import run
from crane_model.vehicles import build_vehicle, load_config

SEGMENT_S, SKIP_S, SPLIT_HZ, DURATION_S, SPEED = 8.0, 1.0, 5.0, 20.0, 20.0


@pytest.fixture(scope="module")
def truck_run():
    v = build_vehicle(load_config("truck-semi"))
    return v, run(v.system, v.parameter_vector(), "average", speed=SPEED, duration=DURATION_S, seed=3,
                  groups=[a.group for a in v.axles], suspension_groups=[a.suspension for a in v.axles])


def window_starts_from_layout() -> np.ndarray:
    """Each truck-semi tire's window start (s): when it meets the road, from the configuration's layout alone."""
    cfg = load_config("truck-semi")
    truck = np.concatenate([[0.0], np.cumsum(cfg.carrier_params["axle_spacing"])])
    centre = float(cfg.carrier_params["pin"]) + float(cfg.boom_params["suspension_position"])
    half = float(cfg.dolly_params["axle_spacing"][0]) / 2
    return SKIP_S + np.concatenate([truck, [centre - half, centre + half]]) / SPEED


def segments(r) -> tuple[list[np.ndarray], np.ndarray, float]:
    """Per axle: its dynamic force over its window (mean removed) cut into half-overlapping Hann segments.

    Every axle uses the same segment length, 8 s (the shortest window is longer). Returns
    ([segments (n_seg, n) per axle], window (n), sample rate Hz).
    """
    t, F = r.simulation.t, r.simulation.tire_forces
    starts = window_starts_from_layout()
    np.testing.assert_allclose(r.window_start_s, starts, rtol=1e-12)
    fs = 1.0 / (t[1] - t[0])
    n = int(SEGMENT_S * fs + 0.5)
    step = n - n // 2
    w = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / n)  # periodic Hann
    out = []
    for row, t0 in zip(F, starts):
        f = row[t >= t0 - 1e-9]
        assert f.size >= n + step  # at least two segments
        f = f - f.mean()
        out.append(np.array([f[s : s + n] for s in range(0, f.size - n + 1, step)]))
    return out, w, fs


def windowed_power(seg: list[np.ndarray], w: np.ndarray) -> np.ndarray:
    """Per axle: mean over its segments of sum (w F')^2 / sum w^2 (N^2): the Welch PSD's area, by Parseval."""
    return np.array([np.mean(np.sum((s * w) ** 2, axis=1)) for s in seg]) / np.sum(w**2)


def test_axle_and_group_shares_equal_the_time_domain_windowed_power(truck_run):
    v, r = truck_run
    seg, w, _fs = segments(r)
    power = windowed_power(seg, w)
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
    # the windowed power is the variance, up to the estimator's scatter (three 8 s segments here)
    var = np.array([s.std_N**2 for s in r.statistics])
    np.testing.assert_allclose(r.power_share["axles"], var / var.sum(), atol=0.03)


def test_share_below_5hz_equals_a_direct_dft(truck_run):
    _v, r = truck_run
    seg, w, fs = segments(r)
    n = len(w)
    k = np.arange(n // 2 + 1)
    freq = k * fs / n
    # one-sided periodogram by a direct DFT (no FFT): |sum_j x_j e^{-2 pi i k j / n}|^2, doubled except DC and Nyquist
    j = np.arange(n)
    low = k[freq < SPLIT_HZ]
    basis = np.exp(-2j * np.pi * np.outer(low, j) / n)
    low_power = []
    for sg in seg:
        P_low = np.abs((sg * w) @ basis.T) ** 2
        P_low[:, 1:] *= 2.0
        low_power.append(P_low.sum(axis=1).mean() / n)  # Parseval: the full sum would be n sum (w x)^2
    total = windowed_power(seg, w) * np.sum(w**2)
    np.testing.assert_allclose(r.power_share["below_5hz"], np.array(low_power) / total, rtol=1e-8)
    # a walking-beam tandem's power is mostly sprung-mass bounce below 5 Hz and some beam pitch above
    assert all(0.2 < b < 0.95 for b in r.power_share["below_5hz"])


def test_mean_load_within_1_percent_of_static_over_19_s(truck_run):
    """docs/validation.md's claim, where it is made: a run long enough for it (19 s after the rest).

    Over T seconds a mode of frequency f oscillating with the axle's std
    shifts the mean by at most about std / (2 pi f T): for the 1.5-2 Hz body
    modes and DLC 0.5-0.65 that is ~0.3 % here, far below 1 %, while 2 s runs
    (tests/vehicles/test_run.py) can be a few per cent off. The total of the
    mean tire loads is the weight to the change of momentum over T (~1e-4).
    """
    v, r = truck_run
    stats = r.statistics
    dev = np.array([s.mean_N / s.static_N - 1 for s in stats])
    assert np.all(np.abs(dev) < 0.01), dev
    total = sum(s.mean_N for s in stats) / sum(s.static_N for s in stats) - 1
    assert abs(total) < 1e-3, total
    assert all(s.dlc > 0.2 for s in stats)  # the road did load every axle
