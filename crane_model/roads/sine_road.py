"""Sine-wave road: a pure harmonic input for checking frequency response.

Elevation under the front axle (m)::

    y(t) = amplitude * sin(2 pi f (t - start_time))   for start_time < t < t_end
    y(t) = 0                                           otherwise

With a stop time ``stop_s`` (s, on the simulation clock), the wave is not cut
at ``stop_s`` but runs on to the **next zero crossing at or after stop_s**
(``t_end = start_time + ceil(2 f (stop_s - start_time)) / (2 f)``), so the
elevation comes back to the level the vehicle stood on without a step and
stays there; only the velocity jumps (to 0), as it does at the start. Without
a stop time the wave runs to the end of the run.

The report's program fed a sine *velocity* to the tires (Table 1.2); here the
amplitude is the elevation's, in m, and the velocity is its exact
derivative ``2 pi f amplitude cos(...)``.
"""

from __future__ import annotations

import math

import numpy as np

from crane_model.core.errors import InputError

from .base import check_finite, check_motion, check_nonnegative, check_positive, fields_repr


class SineRoad:
    """Sine-wave elevation road.

    Args:
        frequency: f, Hz (> 0).
        amplitude: elevation amplitude, m (> 0).
        speed: forward speed, m/s (> 0; only sets the spatial wavelength V / f).
        start_time: s (>= 0).
        stop_s: time (s, > start_time) after which the wave ends at its next
            zero crossing; None runs forever.
        name: label; default ``"sine <f> Hz <amp> m"``.
    """

    def __init__(
        self,
        frequency: float,
        amplitude: float,
        speed: float,
        *,
        start_time: float = 1.0,
        stop_s: float | None = None,
        name: str | None = None,
    ) -> None:
        self.frequency = check_positive("road.frequency_hz", frequency, "Hz")
        self.amplitude = check_positive("road.amplitude_m", amplitude, "m")
        self.speed, self.start_time = check_motion(speed, start_time)
        if stop_s is None:
            self.stop_s = None
            self.end_time = math.inf
        else:
            stop = check_finite("road.stop_s", stop_s, f"a time > start_time = {self.start_time:g} s")
            if stop <= self.start_time:
                raise InputError("road.stop_s", stop_s, f"a time > start_time = {self.start_time:g} s")
            self.stop_s = stop
            half_cycles = math.ceil(2.0 * self.frequency * (stop - self.start_time) - 1e-9)
            #: time (s) the wave ends, at a zero crossing
            self.end_time = self.start_time + half_cycles / (2.0 * self.frequency)
        stop_txt = "" if self.stop_s is None else f" stop={self.stop_s:g} s"
        self.name = name or f"sine {self.frequency:g} Hz {self.amplitude:g} m{stop_txt}"

    def __repr__(self) -> str:
        return fields_repr(self, ("frequency", "amplitude", "speed", "start_time", "stop_s"))

    @property
    def wavelength(self) -> float:
        """Spatial wavelength of the wave, m: speed / frequency."""
        return self.speed / self.frequency

    def elevation(self, t: np.ndarray) -> np.ndarray:
        """Elevation (m) under the front axle at ``t`` (s), any shape."""
        tt = np.asarray(t, dtype=float)
        on = (tt > self.start_time) & (tt < self.end_time)
        return np.where(on, self.amplitude * np.sin(2 * np.pi * self.frequency * (tt - self.start_time)), 0.0)

    def velocity(self, t: np.ndarray) -> np.ndarray:
        """Velocity (m/s) at ``t`` (s), right-continuous at start and end."""
        tt = np.asarray(t, dtype=float)
        on = (tt >= self.start_time) & (tt < self.end_time)
        w = 2 * np.pi * self.frequency
        return np.where(on, self.amplitude * w * np.cos(w * (tt - self.start_time)), 0.0)

    def breakpoints(self, t0: float, t1: float) -> np.ndarray:
        """Velocity jumps (s) in [t0, t1]: start_time and the end zero crossing."""
        b = np.array([self.start_time, self.end_time])
        return b[(b >= t0) & (b <= t1)]

    def check_covers(self, duration: float, max_delay: float) -> None:
        """A sine road never runs out; only the arguments are checked."""
        check_finite("duration", duration, "a finite number of s")
        check_nonnegative("max_delay", max_delay, "s")
