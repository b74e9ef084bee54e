"""Road strings come from one registry (crane_model.roads.spec.STRING_ROADS): a new road type is one parser + one registration."""

from __future__ import annotations

import numpy as np
import pytest

from crane_model.core.errors import InputError
from crane_model.roads import spec
from crane_model.roads.sine_road import SineRoad


def test_a_registered_prefix_is_a_road_string(monkeypatch):
    """A new prefix reaches make_road; the road it builds is the one the parser made (here a sine at twice the frequency)."""
    monkeypatch.setattr(spec, "STRING_ROADS", dict(spec.STRING_ROADS))
    spec.register_road("double", lambda given, s, v, dur, seed, t0: SineRoad(2 * float(s.split(":")[1]), 0.01, v, start_time=t0))
    road = spec.make_road("double:1.5", speed=10.0, duration=5.0, seed=None)
    ref = spec.make_road("sine:3.0,0.01", speed=10.0, duration=5.0, seed=None)
    t = np.linspace(0.0, 5.0, 201)
    assert np.allclose(road.elevation(t), ref.elevation(t), rtol=0, atol=1e-15) and np.ptp(ref.elevation(t)) > 0.01


def test_unregistered_prefix_is_bad_input_and_bad_prefix_refused():
    with pytest.raises(InputError, match="road"):
        spec.make_road("triangle:2,0.01", speed=10.0, duration=5.0, seed=None)
    with pytest.raises(InputError, match="road prefix"):
        spec.register_road("Tri:x", lambda *a: None)


def test_a_registered_table_type_is_a_road_table(monkeypatch):
    """A new ``[road]`` table type is one registration: its keys are checked and its builder's road is the one used."""
    monkeypatch.setattr(spec, "ROAD_TABLES", dict(spec.ROAD_TABLES))
    spec.register_road_table("double", ("f_hz", "seed"), ("f_hz",),
                             lambda table, v, dur, seed, t0, base: SineRoad(2 * table["f_hz"], 0.01, v, start_time=t0))
    road = spec.make_road({"type": "double", "f_hz": 1.5}, speed=10.0, duration=5.0, seed=None)
    ref = spec.make_road({"type": "sine", "frequency_hz": 3.0, "amplitude_m": 0.01}, speed=10.0, duration=5.0, seed=None)
    t = np.linspace(0.0, 5.0, 201)
    assert np.allclose(road.elevation(t), ref.elevation(t), rtol=0, atol=1e-15) and np.ptp(ref.elevation(t)) > 0.01
    with pytest.raises(InputError, match=r"missing key\(s\) \['f_hz'\]"):
        spec.make_road({"type": "double"}, speed=10.0, duration=5.0, seed=None)
    with pytest.raises(InputError, match=r"unknown key\(s\) \['amplitude_m'\]"):
        spec.make_road({"type": "double", "f_hz": 1.0, "amplitude_m": 0.1}, speed=10.0, duration=5.0, seed=None)


def test_unregistered_table_type_names_the_registered_ones():
    with pytest.raises(InputError, match=r"road.type = 'triangle' is invalid: allowed random \| iso8608 \| sine \| profile"):
        spec.make_road({"type": "triangle"}, speed=10.0, duration=5.0, seed=None)
    with pytest.raises(InputError, match="road table type"):
        spec.register_road_table("tri", ("a",), ("b",), lambda *a: None)
