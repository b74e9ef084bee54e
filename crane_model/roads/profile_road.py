"""Measured road profile from a data file (report Chapter 4.4).

File formats (:mod:`.profile_file`): one elevation (m) per line, samples
equally spaced by ``spacing`` m along the road (Caltrans data: 0.064 m); a
``distance, elevation`` CSV with a header line (spacing from the distance
column); or an ERD file (RoadRuf / ProVAL; spacing and units from its
header, channel by number or name). A malformed file is an error naming the
file and line.

The profile is interpolated in space by a cubic spline
(``scipy.interpolate.CubicSpline``, not-a-knot) and differentiated
analytically, so elevation and velocity are consistent. As in the report,
**one extra point is added before the first sample and one after the last,
each with the same elevation as its neighbour** (at x = -spacing and
x = L + spacing). This end padding pulls the spline's slope at the two ends
towards zero; without it the free (not-a-knot) end of the spline gives a
spurious road velocity at the start (report Figs. 4.9-4.10). The padded
points are not road: the usable length is ``L = (N - 1) * spacing``.

The elevation fed to the vehicle is relative to the first sample
(``y(x) - y(0)``): the vehicle stands in equilibrium on the first sample's
level until ``start_time`` (the report integrates the road velocity from
zero, which is the same thing).

A cubic spline reproduces waves with at least 3 samples per cycle (report
Figs. 4.7-4.8), so the highest road frequency the file carries at speed V is
about ``V / (3 * spacing)`` Hz (Eq. 4.18: 78 Hz at 15 m/s for 6.4 cm).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from crane_model.core.errors import InputError

from .base import SplineRoad, check_finite, check_motion, check_nonnegative, check_positive, check_times_within, fields_repr
from .profile_file import MIN_SAMPLES, read_profile_file

#: Caltrans profile sample spacing used in the report, m (6.4 cm = 0.21 ft).
DEFAULT_SPACING = 0.064


def load_profile(path: str | Path, channel: str | None = None) -> np.ndarray:
    """Elevations (m) of a profile file in any format (:func:`read_profile_file`), as a 1-D array.

    Raises InputError naming the file and line for a malformed file.
    """
    return read_profile_file(path, channel).elevations


class ProfileRoad(SplineRoad):
    """Road from equally spaced elevation samples, cubic spline in space.

    Args:
        elevations: samples, m (>= 4, finite).
        spacing: distance between samples, m (> 0).
        speed: forward speed, m/s (> 0).
        start_time: time the front axle starts onto the first sample, s.
        padding: add the report's end points (default True); False uses the
            bare not-a-knot spline.
        name: label; default ``"profile <N> samples @ <spacing> m"``.
        source: file the samples came from (for messages), or None.
    """

    def __init__(
        self,
        elevations: np.ndarray,
        spacing: float,
        speed: float,
        *,
        start_time: float = 1.0,
        padding: bool = True,
        name: str | None = None,
        source: str | Path | None = None,
    ) -> None:
        y = np.asarray(elevations, dtype=float).ravel()
        where = f"road.file {source}" if source is not None else "road.elevations"
        if y.size < MIN_SAMPLES:
            raise InputError(where, f"{y.size} samples", f">= {MIN_SAMPLES} elevation samples")
        if not np.all(np.isfinite(y)):
            raise InputError(where, "NaN or inf", "finite elevations in m")
        self.spacing = check_positive("road.spacing_m", spacing, "m")
        self.speed, self.start_time = check_motion(speed, start_time)
        self.padding = bool(padding)
        self.source = None if source is None else str(source)
        #: how the file's samples were changed on reading (resampling), else None
        self.file_note: str | None = None
        self.samples = y.copy()
        #: usable road length, m
        self.length = (y.size - 1) * self.spacing
        x = self.spacing * np.arange(y.size)
        if self.padding:
            x = np.concatenate(([-self.spacing], x, [self.length + self.spacing]))
            y = np.concatenate(([y[0]], y, [y[-1]]))
        from scipy.interpolate import CubicSpline  # here, not at import (start-up time of every command)

        self._spline = CubicSpline(x, y - self.samples[0])
        self._dspline = self._spline.derivative()
        self.end_time = self.start_time + self.length / self.speed
        label = Path(self.source).name if self.source else "profile"
        self.name = name or f"profile {label} ({self.samples.size} samples @ {self.spacing:g} m)"

    @classmethod
    def from_file(
        cls,
        path: str | Path,
        spacing: float | None = None,
        *,
        speed: float,
        start_time: float = 1.0,
        padding: bool = True,
        channel: str | None = None,
    ) -> ProfileRoad:
        """Road from the profile file ``path`` (any format of :func:`read_profile_file`).

        Args:
            spacing: sample spacing, m, of a one-column file (None: 0.064 m);
                must be None for the formats that carry their own spacing.
            channel: ERD channel (number from 1 or SHORTNAM; None: the first).
        """
        data = read_profile_file(path, channel)
        if data.spacing is not None and spacing is not None:
            raise InputError("road.spacing_m", spacing, f"no spacing for {Path(path).name}: "
                             f"the {data.kind} file gives its own ({data.spacing:g} m)")
        step = data.spacing if data.spacing is not None else DEFAULT_SPACING if spacing is None else spacing
        road = cls(data.elevations, step, speed, start_time=start_time, padding=padding, source=path)
        if data.channel is not None:
            road.name = f"profile {Path(path).name} channel {data.channel} ({road.samples.size} samples @ {road.spacing:g} m)"
        road.file_note = data.note
        return road

    def __repr__(self) -> str:
        return fields_repr(self, ("spacing", "speed", "start_time", "padding", "source"), head=f"<{self.samples.size} samples>")

    @property
    def max_frequency(self) -> float:
        """Highest road frequency (Hz) the samples carry at this speed: V / (3 spacing)."""
        return self.speed / (3.0 * self.spacing)

    def _x(self, t: np.ndarray) -> np.ndarray:
        check_times_within(t, self.end_time, f"the profile ({self.length:g} m) ends there at {self.speed:g} m/s")
        return np.maximum(t - self.start_time, 0.0) * self.speed


    def required_length(self, duration: float) -> float:
        """Road length (m) the front axle covers in a run of ``duration`` s."""
        d = check_finite("duration", duration, "a finite number of s")
        return self.speed * max(d - self.start_time, 0.0)

    def check_covers(self, duration: float, max_delay: float) -> None:
        """Raise InputError if the profile is shorter than the front axle's travel.

        Needed length = speed * (duration - start_time). Tires behind the
        front axle (delay up to ``max_delay`` s, checked >= 0) read road the
        front axle has already passed, so they need no extra length.
        """
        check_nonnegative("max_delay", max_delay, "s")
        need = self.required_length(duration)
        if need > self.length * (1 + 1e-12) + 1e-12:
            src = self.source or "profile"
            raise InputError(
                "road.file", src,
                f"a profile of at least {need:.1f} m for {duration:g} s at {self.speed:g} m/s "
                f"from start_time {self.start_time:g} s; it has {self.length:.1f} m "
                f"({self.samples.size} samples @ {self.spacing:g} m): use a longer file, "
                f"a shorter duration (<= {self.end_time:.2f} s) or a lower speed",
            )
