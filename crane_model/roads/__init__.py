"""Road inputs (report Chapter 4): random white-noise-slope road, ISO 8608
classes, measured profile file, sine wave.

Every road is a function of time under the front axle (SI: s, m, m/s); tire
``i`` sees it delayed by ``tau_i = d_i / V`` (report Eq. 4.2). Pure
numpy/scipy. See ``docs/roads.md``.
"""

from .base import (
    Road,
    elevation_at_distance,
    interval_mean_velocities,
    max_delay,
    tire_breakpoints,
    tire_elevations,
    tire_velocities,
)
from .iso8608 import (
    ISO_CLASSES,
    N0,
    A_to_gd,
    SpectralRoad,
    gd_to_A,
    iso_class_gd,
    iso_class_of,
    iso_class_to_A,
    iso_gd,
    make_iso_road,
)
from .profile_road import DEFAULT_SPACING, ProfileRoad, load_profile
from .random_road import (
    DEFAULT_F_MAX,
    ROUGHNESS_A,
    RandomRoad,
    roughness_to_A,
    slope_bound,
)
from .sine_road import SineRoad
from .spec import ROAD_STRINGS, make_road

__all__ = [
    "DEFAULT_F_MAX",
    "DEFAULT_SPACING",
    "ISO_CLASSES",
    "N0",
    "ROAD_STRINGS",
    "ROUGHNESS_A",
    "A_to_gd",
    "ProfileRoad",
    "RandomRoad",
    "Road",
    "SineRoad",
    "SpectralRoad",
    "elevation_at_distance",
    "gd_to_A",
    "interval_mean_velocities",
    "iso_class_gd",
    "iso_class_of",
    "iso_class_to_A",
    "iso_gd",
    "load_profile",
    "make_iso_road",
    "make_road",
    "max_delay",
    "roughness_to_A",
    "slope_bound",
    "tire_breakpoints",
    "tire_elevations",
    "tire_velocities",
]

from .iri import golden_car_gain, international_roughness_index

__all__ += ["golden_car_gain", "international_roughness_index"]
