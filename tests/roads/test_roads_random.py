"""Random white-noise-slope road (report Ch. 4.3): spectrum, seeds, exactness."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import welch

from crane_model.core.errors import InputError
from crane_model.roads import (
    ROUGHNESS_A,
    RandomRoad,
    make_road,
    roughness_to_A,
    slope_bound,
)

F_MAX = 150.0


def _welch_psd(speed: float, A: float, seeds: range, T: float = 400.0):
    """One-sided-over-f displacement PSD (m^2/Hz) of the road, averaged over seeds."""
    fs = 4.0 * F_MAX  # elevation is exact (piecewise linear): no integration error
    t = np.arange(0.0, T, 1.0 / fs)
    psds = []
    for seed in seeds:
        road = RandomRoad(A, speed, seed=seed, f_max=F_MAX, start_time=0.0, end_time=T)
        f, g = welch(road.elevation(t), fs=fs, nperseg=2**14, detrend="linear")
        psds.append(g)
    return f, np.mean(psds, axis=0)


@pytest.mark.parametrize("speed, roughness, seeds", [(20.0, "average", range(4)), (8.0, "poor", range(4, 8))])
def test_displacement_psd_matches_report_eq_4_3(speed, roughness, seeds):
    """S(w) = A V / (2 w^2), two-sided over w  <=>  G(f) = A V / (2 pi f^2), one-sided over f.

    Band 0.5 Hz .. f_max / 10 (where the hold's sinc^2 is > 0.97). The mean
    over the band must be within 5 %, every log-spaced sub-band within 15 %.
    Reading S as one-sided over w (factor 1/2), or dropping the pi of Eq. 4.16
    (factor 1/pi), fails this.
    """
    A = ROUGHNESS_A[roughness]
    f, g = _welch_psd(speed, A, seeds)
    band = (f >= 0.5) & (f <= F_MAX / 10)
    w = 2 * np.pi * f[band]
    S_two_sided_w = g[band] / (4 * np.pi)  # G(f) df = 2 S(w) dw, dw = 2 pi df
    ratio = S_two_sided_w / (A * speed / (2 * w**2))
    assert abs(ratio.mean() - 1.0) < 0.05, ratio.mean()
    edges = np.geomspace(0.5, F_MAX / 10, 7)
    for lo, hi in zip(edges[:-1], edges[1:]):
        sub = ratio[(f[band] >= lo) & (f[band] < hi)]
        assert abs(sub.mean() - 1.0) < 0.15, (lo, hi, sub.mean())


def test_psd_follows_exact_held_spectrum_up_to_f_max_over_3():
    """Closer to f_max the hold's sinc^2 roll-off shows; the exact formula holds to 10 %."""
    A, speed = ROUGHNESS_A["good"], 15.0
    f, g = _welch_psd(speed, A, range(3), T=200.0)
    road = RandomRoad(A, speed, seed=0, f_max=F_MAX, end_time=1.0)
    band = (f >= 15.0) & (f <= F_MAX / 3)
    exact = road.exact_psd(2 * np.pi * f[band]) * 4 * np.pi
    assert abs(np.mean(g[band] / exact) - 1.0) < 0.10
    # and the report's straight line is visibly above it there (sinc^2(1/3) = 0.83)
    target = road.target_psd(2 * np.pi * f[band]) * 4 * np.pi
    assert np.mean(g[band] / target) < 0.93


def test_slope_bound_eq_4_16_and_variance():
    A, speed, dt = 1.6e-5, 20.0, 1 / F_MAX
    B = slope_bound(A, speed, dt)
    assert B == pytest.approx(math.sqrt(3 * math.pi * A * speed / dt))
    road = RandomRoad(A, speed, seed=7, f_max=F_MAX, end_time=400.0)
    v = road.velocities
    assert np.all(np.abs(v) <= B)
    assert v.var() == pytest.approx(math.pi * A * speed / dt, rel=0.02)  # Eq. 4.9
    assert abs(v.mean()) < 0.02 * B


def test_same_seed_identical_different_seed_differs():
    t = np.linspace(0.0, 20.0, 4001)
    a = make_road("average", speed=20, duration=20, seed=11).elevation(t)
    b = make_road("average", speed=20, duration=20, seed=11).elevation(t)
    c = make_road("average", speed=20, duration=20, seed=12).elevation(t)
    np.testing.assert_array_equal(a, b)
    assert np.abs(a - c).max() > 1e-3


def test_longer_run_extends_the_same_road():
    t = np.linspace(0.0, 10.0, 2001)
    short = make_road("good", speed=15, duration=10, seed=3)
    long = make_road("good", speed=15, duration=60, seed=3)
    np.testing.assert_array_equal(short.elevation(t), long.elevation(t))


def test_seed_none_is_recorded_and_reproducible():
    r = make_road("poor", speed=10, duration=5, seed=None)
    again = make_road("poor", speed=10, duration=5, seed=r.seed)
    t = np.linspace(0, 5, 501)
    np.testing.assert_array_equal(r.elevation(t), again.elevation(t))
    assert f"seed={r.seed}" in r.name


def test_zero_before_start_and_piecewise_linear_exact():
    road = RandomRoad(1.6e-5, 20.0, seed=1, f_max=F_MAX, start_time=1.0, end_time=5.0)
    t = np.linspace(-1.0, 1.0, 101)
    assert np.all(road.elevation(t) == 0.0)
    assert np.all(road.velocity(t[t < 1.0]) == 0.0)
    # at the knots the elevation is the cumulative sum of held velocity * dt
    k = road.knots[:50]
    expected = np.concatenate(([0], np.cumsum(road.velocities[:49] / F_MAX)))
    np.testing.assert_allclose(road.elevation(k), expected, atol=1e-15)
    # between knots it is linear with the held slope
    mid = 0.5 * (road.knots[:-1] + road.knots[1:])
    np.testing.assert_allclose(
        road.elevation(mid), road.knot_elevations[:-1] + 0.5 * road.velocities / F_MAX, atol=1e-14
    )


def test_velocity_right_continuous_at_breakpoints():
    road = RandomRoad(1.6e-5, 20.0, seed=2, f_max=10.0, start_time=1.0, end_time=3.0)
    bp = road.breakpoints(0.0, 3.0)
    np.testing.assert_allclose(bp, 1.0 + 0.1 * np.arange(21))
    np.testing.assert_array_equal(road.velocity(bp[:-1]), road.velocities)
    eps = 1e-9
    np.testing.assert_array_equal(road.velocity(bp[1:-1] - eps), road.velocities[:-1])


def test_named_and_numeric_roughness():
    assert roughness_to_A("Average") == 1.6e-5
    assert roughness_to_A(2e-5) == 2e-5
    assert make_road("3e-5", speed=10, duration=2, seed=0).A == 3e-5
    table = {"type": "random", "roughness": "good", "f_max": 50}
    assert make_road(table, speed=10, duration=2, seed=0).dt == 0.02
    for bad in ("smooth", -1e-5, 0.0, 1.0, float("nan")):
        with pytest.raises(InputError, match="roughness"):
            roughness_to_A(bad)


def test_road_too_short_in_time_is_an_input_error():
    road = RandomRoad(1.6e-5, 20.0, seed=2, start_time=1.0, end_time=3.0)
    road.check_covers(3.0, 0.5)
    with pytest.raises(InputError, match="duration"):
        road.check_covers(4.0, 0.5)
    with pytest.raises(InputError, match="generated up to"):
        road.elevation(np.array([10.0]))
