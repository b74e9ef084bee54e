"""Every road class checks its speed and start time the same way (roads.base.check_motion)."""

from __future__ import annotations

import numpy as np
import pytest

from crane_model.core.errors import InputError
from crane_model.roads.iso8608 import SpectralRoad
from crane_model.roads.profile_road import ProfileRoad
from crane_model.roads.random_road import RandomRoad
from crane_model.roads.sine_road import SineRoad

BUILDERS = {
    "sine": lambda speed, t0: SineRoad(2.0, 0.01, speed, start_time=t0),
    "random": lambda speed, t0: RandomRoad(1.6e-5, speed, seed=1, start_time=t0, end_time=2.0),
    "iso8608": lambda speed, t0: SpectralRoad(64e-6, speed, seed=1, start_time=t0, end_time=2.0),
    "profile": lambda speed, t0: ProfileRoad(np.zeros(64), 0.064, speed, start_time=t0),
}


@pytest.mark.parametrize("kind", sorted(BUILDERS))
@pytest.mark.parametrize(("speed", "t0", "field"), [(0.0, 1.0, "speed"), (float("nan"), 1.0, "speed"), (10.0, -0.5, "start_time")])
def test_bad_speed_or_start_time_names_the_field(kind, speed, t0, field):
    with pytest.raises(InputError) as info:
        BUILDERS[kind](speed, t0)
    assert info.value.field == field


@pytest.mark.parametrize("kind", sorted(BUILDERS))
def test_good_speed_and_start_time_are_kept_as_floats(kind):
    road = BUILDERS[kind](12, 0)
    assert (road.speed, road.start_time) == (12.0, 0.0)
    assert isinstance(road.speed, float) and isinstance(road.start_time, float)
