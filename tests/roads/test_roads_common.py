"""The road contract: delays, interval-mean velocities, breakpoints, sine, parsing."""

from __future__ import annotations

import numpy as np
import pytest

from crane_model.core.errors import InputError
from crane_model.roads import (
    ProfileRoad,
    Road,
    SineRoad,
    interval_mean_velocities,
    make_road,
    max_delay,
    tire_breakpoints,
    tire_elevations,
    tire_velocities,
)

SPEED, DURATION = 20.0, 8.0


def _profile_file(tmp_path):
    x = np.arange(0.0, 200.0, 0.064)
    p = tmp_path / "p.txt"
    p.write_text("\n".join(f"{v:.8f}" for v in 0.01 * np.sin(0.7 * x) + 0.004 * np.sin(3.3 * x)))
    return str(p)


@pytest.fixture(params=["average", "iso:D", "iso:B:spectral", "sine:3,0.01,5", "profile"])
def road(request, tmp_path) -> Road:
    spec = _profile_file(tmp_path) if request.param == "profile" else request.param
    return make_road(spec, speed=SPEED, duration=DURATION, seed=4, start_time=1.0)


def test_protocol_and_zero_before_start(road):
    assert isinstance(road, Road)
    assert isinstance(road.name, str) and road.name
    t = np.linspace(-2.0, 1.0, 301)
    assert np.all(road.elevation(t) == 0.0)
    assert np.all(road.velocity(t[:-1]) == 0.0)
    assert np.abs(road.elevation(np.linspace(1.0, DURATION, 2000))).max() > 1e-4


def test_second_tire_is_first_shifted_by_spacing_over_speed(road):
    spacing = 4.57  # m behind the front axle
    delays = [0.0, spacing / SPEED]
    t = np.linspace(0.0, DURATION, 1601)
    y = tire_elevations(road, t, delays)
    assert y.shape == (2, t.size)
    np.testing.assert_array_equal(y[1], road.elevation(t - spacing / SPEED))
    # on the shifted grid the rear tire repeats the front tire sample by sample
    t_front = t[t <= DURATION - spacing / SPEED]
    rear = tire_elevations(road, t_front + spacing / SPEED, delays)[1]
    np.testing.assert_allclose(rear, y[0, : t_front.size], rtol=0, atol=1e-12)
    assert np.all(y[1][t <= 1.0 + spacing / SPEED] == 0.0)
    v = tire_velocities(road, t, delays)
    np.testing.assert_array_equal(v[1], road.velocity(t - spacing / SPEED))


def test_interval_mean_velocities_integrate_back_to_exact_elevations(road):
    rng = np.random.default_rng(0)
    t = np.concatenate(([0.0], np.sort(rng.uniform(0.0, DURATION, 700)), [DURATION]))
    delays = np.array([0.0, 0.1, 0.2957, 1.3])
    u = interval_mean_velocities(road, t, delays)
    assert u.shape == (4, t.size - 1)
    y = np.concatenate((np.zeros((4, 1)), np.cumsum(u * np.diff(t), axis=1)), axis=1)
    np.testing.assert_allclose(y, tire_elevations(road, t, delays), rtol=0, atol=1e-12)


def test_velocity_matches_elevation_difference(road):
    t = np.linspace(1.05, DURATION - 0.05, 501)
    h = 1e-7
    bp = road.breakpoints(1.0, DURATION)
    near = np.array([np.min(np.abs(bp - ti)) < 2 * h if bp.size else False for ti in t])
    fd = (road.elevation(t + h) - road.elevation(t)) / h
    v = road.velocity(t)
    scale = np.abs(v).max()
    assert np.abs((fd - v)[~near]).max() < 1e-4 * scale


def test_tire_breakpoints_are_shifted_road_breakpoints():
    r = make_road("good", speed=SPEED, duration=3.0, seed=1, start_time=1.0)
    bp = tire_breakpoints(r, 0.0, 3.0, [0.0, 0.0123])
    expected = np.unique(np.concatenate((r.breakpoints(0, 3), r.breakpoints(0, 3) + 0.0123)))
    np.testing.assert_allclose(bp, expected[expected <= 3.0])
    assert max_delay([0.0, 1.5, 12.2], 20.0) == pytest.approx(0.61)


def test_sine_road_runs_to_zero_crossing_after_stop():
    s = make_road("sine:2,0.01,2.3", speed=SPEED, duration=10, seed=None, start_time=1.0)
    assert isinstance(s, SineRoad)
    assert s.end_time == pytest.approx(1.5 + 1.0)  # next half-cycle end after 2.3 s
    t = np.linspace(1.0, 2.5, 601)
    np.testing.assert_allclose(s.elevation(t[1:-1]), 0.01 * np.sin(4 * np.pi * (t[1:-1] - 1.0)), atol=1e-15)
    after = np.linspace(2.5, 10.0, 100)
    assert np.all(s.elevation(after) == 0.0) and np.all(s.velocity(after) == 0.0)
    assert abs(s.elevation(np.array([2.5 - 1e-9]))[0]) < 1e-9  # no elevation step
    np.testing.assert_allclose(s.breakpoints(0, 10), [1.0, 2.5])
    assert s.velocity(np.array([1.0]))[0] == pytest.approx(0.01 * 4 * np.pi)
    forever = make_road({"type": "sine", "frequency_hz": 1.5, "amplitude_m": 0.02}, speed=5, duration=4, seed=None)
    assert forever.stop_s is None and forever.elevation(np.array([1.0 + 1 / 6]))[0] == pytest.approx(0.02)


@pytest.mark.parametrize("kwargs, field", [
    (dict(speed=0.0, duration=5.0), "speed"),
    (dict(speed=-3.0, duration=5.0), "speed"),
    (dict(speed=float("nan"), duration=5.0), "speed"),
    (dict(speed=10.0, duration=0.0), "duration"),
    (dict(speed=10.0, duration=5.0, start_time=-1.0), "start_time"),
    (dict(speed=10.0, duration=5.0, seed=-2), "seed"),
    (dict(speed=10.0, duration=5.0, seed=1.5), "seed"),
])
def test_bad_run_arguments(kwargs, field):
    kwargs.setdefault("seed", None)
    with pytest.raises(InputError) as e:
        make_road("average", **kwargs)
    assert str(e.value).startswith(field)


@pytest.mark.parametrize("spec, field", [
    ("bumpy", "road"),
    ("sine:2", "road"),
    ("sine:0,0.01", "road.frequency_hz"),
    ("sine:2,-0.01", "road.amplitude_m"),
    ("sine:2,0.01,0.5", "road.stop_s"),
    ("sine:x,0.01", "road.frequency_hz"),
    ({"type": "bumpy"}, "road.type"),
    ({"roughness": "good"}, "road.type"),
    ({"type": "random"}, "road (random)"),
    ({"type": "random", "roughness": "good", "colour": "red"}, "road (random)"),
    ({"type": "random", "roughness": "good", "f_max": 0}, "road.f_max"),
    ({"type": "sine", "frequency_hz": 1.0}, "road (sine)"),
    (42, "road"),
])
def test_bad_road_specs_name_the_field(spec, field):
    with pytest.raises(InputError) as e:
        make_road(spec, speed=10.0, duration=5.0, seed=None)
    assert str(e.value).startswith(field), str(e.value)
    assert "allowed" in str(e.value)


def test_table_seed_and_argument_seed():
    t = np.linspace(0, 3, 301)
    a = make_road({"type": "random", "roughness": "average", "seed": 9}, speed=10, duration=3, seed=None)
    b = make_road("average", speed=10, duration=3, seed=9)
    c = make_road({"type": "random", "roughness": "average", "seed": 9}, speed=10, duration=3, seed=10)
    np.testing.assert_array_equal(a.elevation(t), b.elevation(t))
    assert c.seed == 10


def test_bad_delays_and_grid():
    r = make_road("average", speed=10, duration=3, seed=1)
    with pytest.raises(InputError, match="delays"):
        tire_elevations(r, np.linspace(0, 1, 5), [0.0, -0.1])
    with pytest.raises(InputError, match="t_grid"):
        interval_mean_velocities(r, np.array([0.0, 0.5, 0.5, 1.0]), [0.0])


def test_profile_road_direct_construction_errors():
    with pytest.raises(InputError, match=">= 4"):
        ProfileRoad(np.zeros(3), 0.1, 10.0)
    with pytest.raises(InputError, match="finite"):
        ProfileRoad(np.array([0, 1, np.nan, 2, 3.0]), 0.1, 10.0)
