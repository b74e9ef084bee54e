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
