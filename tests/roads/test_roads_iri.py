"""IRI of the generated roads (SPEC.md: report good / average / poor about 4, 9, 17 m/km)."""

from __future__ import annotations

import numpy as np
import pytest

from crane_model.core.errors import InputError
from crane_model.roads import (
    elevation_at_distance,
    golden_car_gain,
    international_roughness_index,
    make_road,
)
from crane_model.roads.iri import IRI_SPEED


@pytest.mark.parametrize("wavelength", [1.0, 2.4, 15.4])
def test_iri_of_a_sine_equals_golden_car_frequency_response(wavelength):
    """Steady state: IRI = (2/pi) * amplitude * |H| * MA-gain / V (independent of lsim)."""
    dx, a = 0.05, 0.002
    x = np.arange(0.0, 2000.0, dx)
    m = 5  # 250 mm moving average
    ma = abs(np.sin(np.pi * m * dx / wavelength) / (m * np.sin(np.pi * dx / wavelength)))
    expected = 2 / np.pi * a * ma * golden_car_gain(np.array([wavelength]))[0] / IRI_SPEED * 1000
    iri = international_roughness_index(a * np.sin(2 * np.pi * x / wavelength), dx)
    assert iri == pytest.approx(expected, rel=0.015)


@pytest.mark.parametrize("roughness, lo, hi", [("good", 3.6, 5.0), ("average", 7.8, 10.0), ("poor", 15.5, 19.5)])
def test_report_roads_iri(roughness, lo, hi):
    speed, length, dx = 20.0, 2000.0, 0.05
    road = make_road(roughness, speed=speed, duration=length / speed + 1.0, seed=1, start_time=0.0)
    iri = international_roughness_index(elevation_at_distance(road, np.arange(0.0, length, dx)), dx)
    assert lo < iri < hi, iri


def test_iri_input_errors():
    with pytest.raises(InputError, match="spacing"):
        international_roughness_index(np.zeros(1000), 0.5)
    with pytest.raises(InputError, match="11 m"):
        international_roughness_index(np.zeros(100), 0.05)
