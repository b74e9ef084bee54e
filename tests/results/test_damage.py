"""Road-damage and load-sharing metrics against hand-computed values on synthetic histories."""

import math

import numpy as np
import pytest

from crane_model.core.errors import InputError
from crane_model.results import damage as dm


def test_gaussian_moment_ratio_closed_forms():
    s = np.array([0.0, 0.1, 0.3])
    np.testing.assert_allclose(dm.gaussian_moment_ratio(s, 4), 1 + 6 * s**2 + 3 * s**4, rtol=1e-15)
    np.testing.assert_allclose(dm.gaussian_moment_ratio(s, 2), 1 + s**2, rtol=1e-15)
    # E[X^6] for X ~ N(1, s^2): 1 + 15 s^2 + 45 s^4 + 15 s^6
    np.testing.assert_allclose(dm.gaussian_moment_ratio(s, 6), 1 + 15 * s**2 + 45 * s**4 + 15 * s**6, rtol=1e-15)
    # odd n: E[X^3] = 1 + 3 s^2
    np.testing.assert_allclose(dm.gaussian_moment_ratio(s, 3), 1 + 3 * s**2, rtol=1e-15)
    h = 1e-6
    np.testing.assert_allclose(dm.gaussian_moment_ratio_ds(0.2, 4), (dm.gaussian_moment_ratio(0.2 + h) - dm.gaussian_moment_ratio(0.2 - h)) / (2 * h), rtol=1e-8)


def test_damage_of_a_gaussian_sample_within_sampling_error():
    rng = np.random.default_rng(3)
    P, s, n = 80e3, 0.25, 400_000
    f = P * (1 + s * rng.standard_normal(n))
    expected = 1 + 6 * s**2 + 3 * s**4
    got = dm.relative_damage(f[None, :], np.array([P]))[0]
    # sampling std of mean((F/P)^4): std((F/P)^4) / sqrt(n)
    se = np.std((f / P) ** 4) / math.sqrt(n)
    assert abs(got - expected) < 4 * se
    assert abs(dm.percentile_load([f])[0] - dm.gaussian_percentile_load(P, s * P)) < 0.01 * s * P


def test_exponent_must_be_an_integer():
    with pytest.raises(InputError, match="damage exponent"):
        dm.gaussian_moment_ratio(0.1, 2.5)
    with pytest.raises(InputError):
        dm.check_exponent(0)


def test_load_sharing_on_constructed_histories_is_exact():
    t = np.arange(0.0, 10.0, 0.01)
    f1 = 60e3 + 5e3 * np.sin(2 * np.pi * 3 * t)
    f2 = 40e3 - 5e3 * np.sin(2 * np.pi * 3 * t)  # sum constant: the instantaneous LSC is exact to write down
    np.testing.assert_allclose(dm.load_sharing([f1.mean(), f2.mean()]), [2 * 60 / 100, 2 * 40 / 100], rtol=1e-3)
    lsc1 = 2 * f1 / 100e3
    np.testing.assert_allclose(dm.dynamic_load_sharing_std(np.vstack([f1, f2])), [lsc1.std(), lsc1.std()], rtol=1e-12)
    assert dm.load_sharing([50.0, 50.0, 50.0]) == pytest.approx([1.0, 1.0, 1.0])


def test_weighted_stress_aligns_each_axle_at_its_delay():
    # axle 2 sees exactly axle 1's history 0.5 s later: aligned at the same road point they are equal
    dt, tau = 0.001, 0.5
    t = np.arange(0.0, 6.0 + dt / 2, dt)
    prof = lambda tt: 50e3 + 10e3 * np.sin(2 * np.pi * 1.3 * (tt - 1.0)) * (tt >= 1.0)
    forces = np.vstack([prof(t), prof(t - tau)])
    al = dm.aligned_forces(t, forces, np.array([0.0, tau]), 1.0)
    np.testing.assert_allclose(al[0], al[1], rtol=1e-12, atol=1e-6)
    ws = dm.weighted_stress(al, np.array([50e3, 50e3]), 4)
    x = (1 + 0.2 * np.sin(2 * np.pi * 1.3 * (np.arange(al.shape[1]) * dt)))  # F / P along the road
    assert ws["weighted_stress_factor"] == pytest.approx(np.mean(x**4), rel=1e-9)
    # A(x) = (2 F^4)^(1/4) = 2^(1/4) F: its 95th percentile
    assert ws["aggregate_p95_N"] == pytest.approx(2**0.25 * np.percentile(50e3 * x, 95), rel=1e-9)


def test_time_and_gaussian_summaries_agree_on_a_long_gaussian_history():
    rng = np.random.default_rng(7)
    n, dt = 400_000, 0.001
    t = np.arange(n) * dt
    P = np.array([60e3, 40e3])
    common = rng.standard_normal(n)
    z = np.vstack([common, 0.6 * common + 0.8 * rng.standard_normal(n)])  # correlation 0.6
    s = np.array([0.2, 0.3])
    forces = P[:, None] * (1 + s[:, None] * z)
    cov = np.cov(forces)
    td = dm.time_damage(t, forces, P, np.zeros(2), ["a", "b"], ["tandem", "tandem"], start_s=0.0)
    gd = dm.gaussian_damage(P, cov, ["a", "b"], ["tandem", "tandem"])
    for a, b in zip(td["axles"], gd["axles"]):
        assert a["relative_damage"] == pytest.approx(b["relative_damage"], rel=5e-3)
        assert a["p95_N"] == pytest.approx(b["p95_N"], rel=2e-3)
    (tg,), (gg,) = td["groups"], gd["groups"]
    assert tg["lsc"] == pytest.approx(gg["lsc"], rel=2e-3) and gg["lsc"] == pytest.approx([1.2, 0.8])
    assert tg["p95_N"] == pytest.approx(gg["p95_N"], rel=2e-3)
    assert td["vehicle"]["weighted_stress_factor"] == pytest.approx(gd["vehicle"]["weighted_stress_factor"], rel=5e-3)
    # the Gaussian dynamic LSC is first order in the DLC: at DLC 0.03-0.05 it agrees to ~1 %
    small = P[:, None] * (1 + np.array([[0.03], [0.05]]) * z)
    td = dm.time_damage(t, small, P, np.zeros(2), ["a", "b"], ["tandem", "tandem"], start_s=0.0)
    gd = dm.gaussian_damage(P, np.cov(small), ["a", "b"], ["tandem", "tandem"])
    assert td["groups"][0]["lsc_dynamic_std"] == pytest.approx(gd["groups"][0]["lsc_dynamic_std"], rel=0.015)


def test_each_axle_window_starts_at_its_road_arrival():
    t = np.arange(0.0, 4.0, 0.01)
    f = np.vstack([np.full_like(t, 10.0), np.where(t < 2.0, 1e9, 20.0)])  # axle 2's samples before 2 s must not count
    td = dm.time_damage(t, f, np.array([10.0, 20.0]), np.array([0.0, 1.0]), ["a", "b"], ["a", "b"], start_s=1.0)
    assert td["axles"][1]["relative_damage"] == pytest.approx(1.0)
