"""ISO 8608 classes: mapping to the report's A and the generated spatial PSD."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import welch

from crane_model.core.errors import InputError
from crane_model.roads import (
    ISO_CLASSES,
    A_to_gd,
    SpectralRoad,
    elevation_at_distance,
    gd_to_A,
    iso_class_of,
    iso_class_to_A,
    iso_gd,
    make_iso_road,
    make_road,
)


def test_class_table_geometric_means():
    expected = [16, 64, 256, 1024, 4096, 16384, 65536, 262144]
    assert list(ISO_CLASSES) == list("ABCDEFGH")
    np.testing.assert_allclose(list(ISO_CLASSES.values()), np.array(expected) * 1e-6)


def test_report_roughness_sits_on_b_c_d():
    """Two-sided over w: Gd(n0) = A / (2 pi n0^2) -> 63.7, 254.6, 1018.6 e-6 m^3."""
    for A, letter in [(4e-6, "B"), (1.6e-5, "C"), (6.4e-5, "D")]:
        assert iso_class_of(A) == letter
        assert A_to_gd(A) == pytest.approx(ISO_CLASSES[letter], rel=0.006)
        assert A_to_gd(A) == pytest.approx(A / (2 * math.pi * 0.01))
    assert iso_class_to_A("C") == pytest.approx(2 * math.pi * 0.01 * 256e-6)
    assert gd_to_A(A_to_gd(3.3e-5)) == pytest.approx(3.3e-5)
    with pytest.raises(InputError, match="A-H"):
        iso_class_to_A("J")


def _spatial_psd(road, length: float, dx: float, nperseg: int):
    x = np.arange(0.0, length, dx)
    n, g = welch(elevation_at_distance(road, x), fs=1.0 / dx, nperseg=nperseg, detrend="linear")
    return n, g


def _fit(n, g):
    """Least-squares log-log line: returns (Gd(n0) estimate, waviness)."""
    slope, icpt = np.polyfit(np.log(n / 0.1), np.log(g), 1)
    return math.exp(icpt), -slope


@pytest.mark.parametrize("letter", ["B", "D"])
def test_slope_method_spatial_psd_matches_class(letter):
    """White-noise slope road with A = 2 pi n0^2 Gd(n0): one-sided spatial PSD = Gd(n)."""
    speed, dx = 20.0, 1.0 / 30.0
    gds = []
    for seed in range(3):
        road = make_iso_road(letter, speed=speed, seed=seed, start_time=0.0, end_time=400.0)
        n, g = _spatial_psd(road, 8000.0, dx, 2**14)
        gds.append(g)
    g = np.mean(gds, axis=0)
    band = (n >= 0.02) & (n <= 0.75)  # 0.75 cycles/m = f_max / 10 / V
    ratio = g[band] / iso_gd(n[band], ISO_CLASSES[letter])
    assert abs(ratio.mean() - 1.0) < 0.05, ratio.mean()
    gd0, waviness = _fit(n[band], g[band])
    assert gd0 == pytest.approx(ISO_CLASSES[letter], rel=0.15)
    assert waviness == pytest.approx(2.0, abs=0.1)
    assert iso_class_of(gd_to_A(gd0)) == letter


def test_spectral_method_spatial_psd_matches_class():
    speed = 20.0
    road = make_iso_road("C", speed=speed, seed=5, start_time=0.0, end_time=200.0, method="spectral")
    assert road.period >= 4000.0
    dx = road.dx
    n, g = _spatial_psd(road, road.period * (1 - 1e-9), dx, 2**15)
    band = (n >= 0.05) & (n <= 0.5 * road.n_max)
    ratio = g[band] / road.target_gd(n[band])
    assert abs(ratio.mean() - 1.0) < 0.05, ratio.mean()
    edges = np.geomspace(0.05, 0.5 * road.n_max, 6)
    for lo, hi in zip(edges[:-1], edges[1:]):
        sub = ratio[(n[band] >= lo) & (n[band] < hi)]
        assert abs(sub.mean() - 1.0) < 0.15, (lo, hi, sub.mean())
    gd0, waviness = _fit(n[band], g[band])
    assert gd0 == pytest.approx(256e-6, rel=0.10)
    assert waviness == pytest.approx(2.0, abs=0.1)
    # the variance equals the integral of the target PSD over the band
    var_target = np.sum(road.amplitudes**2) / 2
    expected = ISO_CLASSES["C"] * 0.1**2 * (1 / road.n_min - 1 / road.n_max)
    assert var_target == pytest.approx(expected, rel=0.05)


def test_spectral_road_reproducible_and_starts_at_zero():
    a = SpectralRoad(64e-6, 15.0, seed=1, start_time=1.0, end_time=10.0)
    b = SpectralRoad(64e-6, 15.0, seed=1, start_time=1.0, end_time=10.0)
    c = SpectralRoad(64e-6, 15.0, seed=2, start_time=1.0, end_time=10.0)
    t = np.linspace(0.0, 10.0, 3001)
    np.testing.assert_array_equal(a.elevation(t), b.elevation(t))
    assert np.abs(a.elevation(t) - c.elevation(t)).max() > 1e-4
    assert np.all(a.elevation(t[t <= 1.0]) == 0.0)
    assert abs(a.elevation(np.array([1.0 + 1e-6]))[0]) < 1e-6  # continuous at start


def test_iso_strings_and_tables():
    r = make_road("iso:E", speed=10, duration=5, seed=0)
    assert r.A == pytest.approx(iso_class_to_A("E"))
    assert "iso8608 E" in r.name
    s = make_road("iso:c:spectral", speed=10, duration=5, seed=0)
    assert isinstance(s, SpectralRoad)
    t = make_road({"type": "iso8608", "class": "H", "method": "spectral"}, speed=10, duration=5, seed=0)
    assert t.gd_n0 == 262144e-6
    for bad in ("iso:Z", "iso:C:fft", "iso:"):
        with pytest.raises(InputError):
            make_road(bad, speed=10, duration=5, seed=0)
