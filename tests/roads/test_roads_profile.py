"""Measured profile file (report Ch. 4.4): spline accuracy, padding, file errors."""

from __future__ import annotations

import numpy as np
import pytest

from crane_model.core.errors import InputError
from crane_model.roads import ProfileRoad, load_profile, make_road

V = 10.0


def _two_tone(x, lam):
    """Report Eq. 4.20 in space: sin + 0.5 sin of a third of the frequency (with phase)."""
    k = 2 * np.pi / lam
    return np.sin(k * x + 0.3) + 0.5 * np.sin(k * x / 3 + 0.3)


def _two_tone_slope(x, lam):
    k = 2 * np.pi / lam
    return k * np.cos(k * x + 0.3) + 0.5 * k / 3 * np.cos(k * x / 3 + 0.3)


@pytest.mark.parametrize("points_per_cycle, max_err, rms_err, slope_err", [
    (3, 0.15, 0.08, 0.20),   # report: 3 points per cycle is the limit
    (4, 0.03, 0.02, 0.06),
    (6, 0.005, 0.003, 0.015),
])
def test_spline_reproduces_sampled_sine(points_per_cycle, max_err, rms_err, slope_err):
    lam = 1.0
    dx = lam / points_per_cycle
    x = np.arange(0.0, 60 * lam + dx / 2, dx)
    road = ProfileRoad(_two_tone(x, lam), dx, V, start_time=0.0)
    xs = np.linspace(5 * lam, 55 * lam, 5001)
    err = road.elevation(xs / V) + _two_tone(0.0, lam) - _two_tone(xs, lam)
    assert np.abs(err).max() < max_err
    assert np.sqrt(np.mean(err**2)) < rms_err
    slope = road.velocity(xs / V) / V
    assert np.abs(slope - _two_tone_slope(xs, lam)).max() < slope_err * 2 * np.pi / lam


def test_spline_passes_through_samples_relative_to_first():
    y = np.array([0.02, 0.03, 0.01, -0.01, 0.0, 0.015, 0.02])
    road = ProfileRoad(y, 0.5, V, start_time=1.0)
    t = 1.0 + 0.5 * np.arange(y.size) / V
    np.testing.assert_allclose(road.elevation(t), y - y[0], atol=1e-15)
    assert np.all(road.elevation(np.array([0.0, 0.5, 1.0])) == 0.0)


def test_velocity_is_derivative_of_elevation():
    x = np.arange(0, 30, 0.064)
    road = ProfileRoad(0.01 * np.sin(x) + 0.003 * np.cos(3.1 * x), 0.064, V, start_time=1.0)
    t = np.linspace(1.01, road.end_time - 0.01, 777)
    h = 1e-6
    fd = (road.elevation(t + h) - road.elevation(t - h)) / (2 * h)
    np.testing.assert_allclose(road.velocity(t), fd, atol=1e-7)


def test_end_padding_levels_the_ends_and_leaves_the_interior():
    """Report padding: one extra point at each end with its neighbour's elevation."""
    dx, lam = 0.064, 2.0
    x = np.arange(0.0, 20.0 + dx / 2, dx)
    y = np.sin(2 * np.pi * x / lam)  # starts and ends on a slope of pi
    padded = ProfileRoad(y, dx, V, start_time=0.0, padding=True)
    bare = ProfileRoad(y, dx, V, start_time=0.0, padding=False)
    s_pad = padded.velocity(np.array([0.0]))[0] / V
    s_bare = bare.velocity(np.array([0.0]))[0] / V
    assert s_bare == pytest.approx(np.pi, rel=1e-3)  # not-a-knot follows the data
    assert 0.0 < s_pad < 0.8 * s_bare  # padding pulls the end slope towards level
    # the effect is local: 12 samples in, the two splines agree to 1e-5 m
    xm = np.linspace(12 * dx, x[-1] - 12 * dx, 5001)
    assert np.abs(padded.elevation(xm / V) - bare.elevation(xm / V)).max() < 1e-5
    # both interpolate every sample
    np.testing.assert_allclose(padded.elevation(x / V), y - y[0], atol=1e-12)


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_file_round_trip_and_spacing_syntax(tmp_path):
    y = 0.01 * np.sin(np.arange(400) * 0.1)
    p = _write(tmp_path, "road.txt", "# Caltrans-like profile, m\n" + "\n".join(f"{v:.9f}" for v in y) + "\n\n")
    np.testing.assert_allclose(load_profile(p), y, atol=1e-9)
    r = make_road(str(p), speed=V, duration=3.0, seed=None)
    assert r.spacing == 0.064 and r.length == pytest.approx(399 * 0.064)
    r2 = make_road(f"{p}@0.1", speed=V, duration=3.0, seed=None)
    assert r2.spacing == 0.1
    r3 = make_road({"type": "profile", "file": "road.txt", "spacing_m": 0.2}, speed=V, duration=3.0,
                   seed=None, base_dir=tmp_path)
    assert r3.spacing == 0.2 and r3.source == str(p)


def test_too_short_file_names_needed_and_available_length(tmp_path):
    p = _write(tmp_path, "short.txt", "\n".join(["0.0", "0.001", "0.002", "0.0"] * 25))  # 100 samples
    with pytest.raises(InputError) as e:
        make_road(f"{p}@0.064", speed=20.0, duration=10.0, seed=None, start_time=1.0)
    msg = str(e.value)
    assert "short.txt" in msg
    assert "180.0 m" in msg  # needed: 20 m/s * (10 - 1) s
    assert "6.3 m" in msg  # available: 99 * 0.064 m
    road = ProfileRoad.from_file(p, 0.064, speed=20.0, start_time=1.0)
    road.check_covers(1.0 + 6.3 / 20.0, max_delay=2.0)  # rear tires need no extra road
    with pytest.raises(InputError, match="profile"):
        road.elevation(np.array([road.end_time + 0.1]))


@pytest.mark.parametrize("text, line, what", [
    ("0.0\n0.01\nabc\n0.02\n0.0\n", ":3", "number"),
    ("0.0\n0.01\n0.02\nnan\n0.0\n", ":4", "NaN"),
    ("0.0\n0.01 0.02\n0.02\n0.0\n0.0\n", ":2", "single column"),
    ("0.0\n0.01\n0.02\n", "", ">= 4"),
])
def test_malformed_file_names_file_and_line(tmp_path, text, line, what):
    p = _write(tmp_path, "bad.txt", text)
    with pytest.raises(InputError) as e:
        make_road(str(p), speed=V, duration=1.5, seed=None)
    msg = str(e.value)
    assert f"bad.txt{line}" in msg
    assert what in msg


def test_missing_file_and_bad_spacing(tmp_path):
    with pytest.raises(InputError, match="profile file"):
        make_road(str(tmp_path / "nope.txt"), speed=V, duration=2, seed=None)
    p = _write(tmp_path, "ok.txt", "0\n0\n0\n0\n0\n")
    with pytest.raises(InputError, match="spacing"):
        make_road({"type": "profile", "file": str(p), "spacing_m": -1}, speed=V, duration=1, seed=None)
