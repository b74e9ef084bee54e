"""The operating range the road-load model is meant for, and a warning outside it (docs/roads.md).

The model is a pitch-plane heavy vehicle on a paved road: linear tires that
may lift off, suspensions sized for highway loads, a boom reduced to its
modes up to 25 Hz. Far outside that the run still goes (the numbers are the
model's), but they no longer describe a crane or truck on a road, so
:func:`operating_range_problems` names what is out:

* speed above :data:`MAX_SPEED_M_S` (40 m/s = 144 km/h; heavy vehicles are
  limited to about 25-30 m/s);
* a random or spectral road rougher than ISO 8608 class E (classes F-H are
  unpaved or off-road tracks with Gd(n0) from 8192e-6 m^3; the report's
  poor road is class D);
* a sine road of amplitude above :data:`MAX_SINE_AMPLITUDE_M` (0.1 m: a
  0.2 m peak-to-peak wave, beyond road unevenness, in the range of the
  tires' static deflection times ten).

Measured profiles are taken as they are (no check).
"""

from __future__ import annotations

import warnings

from .base import Road
from .iso8608 import iso_class_of
from .random_road import RandomRoad
from .sine_road import SineRoad

MAX_SPEED_M_S = 40.0
MAX_ISO_CLASS = "E"
MAX_SINE_AMPLITUDE_M = 0.1


class OperatingRangeWarning(UserWarning):
    """A road or speed far outside what the model is meant for (the run continues)."""


def _roughness_class(road: Road) -> str | None:
    from .iso8608 import SpectralRoad, gd_to_A

    if isinstance(road, RandomRoad):
        return iso_class_of(road.A)
    if isinstance(road, SpectralRoad):
        return iso_class_of(gd_to_A(road.gd_n0))
    return None


def operating_range_problems(road: Road, speed_m_s: float) -> list[str]:
    """One sentence per thing outside the model's operating range (module docstring); [] when inside."""
    out = []
    if speed_m_s > MAX_SPEED_M_S:
        out.append(f"speed = {speed_m_s:g} m/s is above {MAX_SPEED_M_S:g} m/s ({3.6 * MAX_SPEED_M_S:g} km/h), "
                   "beyond what the model is meant for (heavy vehicles on roads); the run continues")
    cls = _roughness_class(road)
    if cls is not None and cls > MAX_ISO_CLASS:
        out.append(f"road {road.name} is ISO 8608 class {cls}, rougher than class {MAX_ISO_CLASS} (paved roads), "
                   "beyond what the model is meant for; the run continues")
    if isinstance(road, SineRoad) and road.amplitude > MAX_SINE_AMPLITUDE_M:
        out.append(f"road {road.name}: amplitude {road.amplitude:g} m is above {MAX_SINE_AMPLITUDE_M:g} m, "
                   "beyond what the model is meant for; the run continues")
    return out


def warn_outside_operating_range(road: Road, speed_m_s: float) -> None:
    """Issue an :class:`OperatingRangeWarning` for each problem of :func:`operating_range_problems`."""
    for msg in operating_range_problems(road, speed_m_s):
        warnings.warn(msg, OperatingRangeWarning, stacklevel=3)
