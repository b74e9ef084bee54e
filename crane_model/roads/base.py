"""The road contract shared by every road type, and the per-tire helpers.

A road is a function of *time* under the **front axle**: the vehicle stands
at rest in equilibrium until ``start_time`` (elevation 0), then drives at the
constant speed ``speed`` over the profile. Tire ``i`` sits ``d_i`` metres
behind the front axle and sees the same profile ``tau_i = d_i / speed``
seconds later (report Eq. 4.2)::

    y_i(t) = road.elevation(t - tau_i)

The simulator integrates on a time grid and feeds each tire the
interval-mean road velocity ``(y_i(t_k+1) - y_i(t_k)) / (t_k+1 - t_k)``, so
the integrated road elevation is exact at the grid points
(:func:`interval_mean_velocities`).

Units: time s, elevation m, velocity m/s, distance m, speed m/s.
"""

from __future__ import annotations

import math
from typing import Protocol, runtime_checkable

import numpy as np

from crane_model.core.errors import InputError


@runtime_checkable
class Road(Protocol):
    """What the simulator needs from a road (all SI, time under the front axle)."""

    name: str
    speed: float
    start_time: float

    def elevation(self, t: np.ndarray) -> np.ndarray:
        """Elevation under the front axle at times ``t`` (s), m; 0 for t <= start_time."""
        ...

    def velocity(self, t: np.ndarray) -> np.ndarray:
        """Time derivative of the elevation at ``t`` (s), m/s; right-continuous."""
        ...

    def breakpoints(self, t0: float, t1: float) -> np.ndarray:
        """Times in [t0, t1] (s) where the velocity jumps; may be empty."""
        ...

    def check_covers(self, duration: float, max_delay: float) -> None:
        """Raise InputError if the road cannot feed a run of ``duration`` s."""
        ...


# --------------------------------------------------------------------------
# validation helpers (used by every road module)
# --------------------------------------------------------------------------

def check_finite(field: str, value: object, allowed: str) -> float:
    """Return ``value`` as float or raise InputError if it is not a finite number."""
    if isinstance(value, bool):
        raise InputError(field, value, allowed)
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InputError(field, value, allowed) from None
    if not math.isfinite(v):
        raise InputError(field, value, allowed)
    return v


def check_positive(field: str, value: object, unit: str) -> float:
    """Return ``value`` as a finite float > 0 or raise InputError."""
    allowed = f"a finite number > 0 {unit}".rstrip()
    v = check_finite(field, value, allowed)
    if v <= 0.0:
        raise InputError(field, value, allowed)
    return v


def check_nonnegative(field: str, value: object, unit: str) -> float:
    """Return ``value`` as a finite float >= 0 or raise InputError."""
    allowed = f"a finite number >= 0 {unit}".rstrip()
    v = check_finite(field, value, allowed)
    if v < 0.0:
        raise InputError(field, value, allowed)
    return v


def check_motion(speed: object, start_time: object) -> tuple[float, float]:
    """The forward ``speed`` (m/s, > 0) and ``start_time`` (s, >= 0) every road takes, as floats.

    Raises:
        InputError: naming ``speed`` or ``start_time``.
    """
    return check_positive("speed", speed, "m/s"), check_nonnegative("start_time", start_time, "s")


def past_end(value: float, end_time: float) -> bool:
    """True if the time ``value`` (s) lies beyond ``end_time`` (s), past a 1e-12 relative and absolute slack."""
    return value > end_time * (1 + 1e-12) + 1e-12


def check_times_within(t: np.ndarray, end_time: float, why: str) -> None:
    """InputError on ``t`` unless every time in it (s) is at most ``end_time`` (s); ``why`` says what ends there."""
    if t.size and past_end(float(np.nanmax(t)), end_time):
        raise InputError("t", float(np.nanmax(t)), f"<= {end_time:g} s: {why}")


def check_generated_for(duration: float, max_delay: float, end_time: float, why: str) -> None:
    """A generated road's ``check_covers``: InputError unless a run of ``duration`` s ends by ``end_time`` (s).

    The front axle travels furthest; tires behind it (``max_delay`` s, checked >= 0) read road it has passed.
    """
    check_nonnegative("max_delay", max_delay, "s")
    d = check_finite("duration", duration, "a finite number of s")
    if past_end(d, end_time):
        raise InputError("duration", duration, f"<= {end_time:g} s: {why}")


def fields_repr(road: object, fields: tuple[str, ...], head: str = "") -> str:
    """``ClassName(head, field=value!r, ...)``: a road's repr from the table of its defining fields."""
    parts = ([head] if head else []) + [f"{name}={getattr(road, name)!r}" for name in fields]
    return f"{type(road).__name__}({', '.join(parts)})"


def check_delays(delays: np.ndarray | list[float] | tuple[float, ...]) -> np.ndarray:
    """Return tire delays (s) as a 1-D float array; each must be finite and >= 0."""
    d = np.atleast_1d(np.asarray(delays, dtype=float))
    if d.ndim != 1:
        raise InputError("delays", delays, "a 1-D sequence of delays in s")
    bad = ~np.isfinite(d) | (d < 0.0)
    if bad.any():
        raise InputError("delays", d[bad][0], "finite delays >= 0 s (tires behind the front axle)")
    return d


# --------------------------------------------------------------------------
# per-tire helpers
# --------------------------------------------------------------------------

def tire_elevations(road: Road, t: np.ndarray, delays: np.ndarray) -> np.ndarray:
    """Road elevation under each tire, m, shape ``(n_tires, len(t))``.

    Args:
        road: any :class:`Road`.
        t: times (s), 1-D.
        delays: per-tire delays ``tau_i = d_i / speed`` (s), front axle 0.
    """
    d = check_delays(delays)
    tt = np.asarray(t, dtype=float).ravel()
    return road.elevation(tt[None, :] - d[:, None])


def tire_velocities(road: Road, t: np.ndarray, delays: np.ndarray) -> np.ndarray:
    """Road velocity (m/s) under each tire at times ``t`` (s), shape ``(n_tires, len(t))``."""
    d = check_delays(delays)
    tt = np.asarray(t, dtype=float).ravel()
    return road.velocity(tt[None, :] - d[:, None])


def interval_mean_velocities(road: Road, t_grid: np.ndarray, delays: np.ndarray) -> np.ndarray:
    """Interval-mean road velocity per tire, m/s, shape ``(n_tires, len(t_grid) - 1)``.

    Entry ``[i, k]`` is ``(y_i(t_k+1) - y_i(t_k)) / (t_k+1 - t_k)``: fed as a
    constant over ``[t_k, t_k+1]`` it integrates to the exact elevation at
    every grid point. ``t_grid`` (s) must be strictly increasing.
    """
    tg = np.asarray(t_grid, dtype=float).ravel()
    if tg.size < 2:
        raise InputError("t_grid", tg.size, "at least 2 time points")
    dt = np.diff(tg)
    if not np.all(np.isfinite(tg)) or np.any(dt <= 0.0):
        raise InputError("t_grid", "not strictly increasing", "strictly increasing finite times in s")
    y = tire_elevations(road, tg, delays)
    return np.diff(y, axis=1) / dt[None, :]


def tire_breakpoints(road: Road, t0: float, t1: float, delays: np.ndarray) -> np.ndarray:
    """Sorted unique times in [t0, t1] (s) where any tire's road velocity jumps."""
    d = check_delays(delays)
    out = [road.breakpoints(t0 - tau, t1 - tau) + tau for tau in d]
    if not out:
        return np.empty(0)
    b = np.unique(np.concatenate(out))
    return b[(b >= t0) & (b <= t1)]


def elevation_at_distance(road: Road, x: np.ndarray) -> np.ndarray:
    """Road profile against distance travelled by the front axle since start, m.

    ``x`` (m) >= 0 maps to time ``start_time + x / speed``; useful for road plots.
    """
    xx = np.asarray(x, dtype=float)
    return road.elevation(road.start_time + xx / road.speed)


def max_delay(distances_m: np.ndarray | list[float], speed: float) -> float:
    """Largest tire delay (s) for tire distances behind the front axle (m) at ``speed`` (m/s)."""
    v = check_positive("speed", speed, "m/s")
    d = np.atleast_1d(np.asarray(distances_m, dtype=float))
    if d.size == 0:
        return 0.0
    if not np.all(np.isfinite(d)) or np.any(d < 0):
        raise InputError("tire distance", d.tolist(), "finite distances >= 0 m behind the front axle")
    return float(d.max() / v)


def check_seed(field: str, seed: object) -> int | None:
    """Return ``seed`` as an int >= 0 (or None) or raise InputError."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or int(seed) < 0:
        raise InputError(field, seed, "an integer >= 0")
    return int(seed)


class SplineRoad:
    """Common behaviour of roads given by a spline of elevation against distance.

    Subclasses set ``speed``, ``start_time``, ``_spline`` (elevation vs
    distance, m) and ``_dspline`` (its derivative), and implement ``_x(t)``:
    the distance (m) travelled by the front axle at time ``t`` (s).
    """

    speed: float
    start_time: float

    def _x(self, t: np.ndarray) -> np.ndarray:
        raise TypeError(f"{type(self).__name__} must define _x(t)")

    def elevation(self, t: np.ndarray) -> np.ndarray:
        """Elevation (m) under the front axle at ``t`` (s), any shape; 0 before start."""
        tt = np.asarray(t, dtype=float)
        return np.where(tt <= self.start_time, 0.0, self._spline(self._x(tt)))

    def velocity(self, t: np.ndarray) -> np.ndarray:
        """Road velocity (m/s): speed * spline slope; 0 before start, right-continuous."""
        tt = np.asarray(t, dtype=float)
        return np.where(tt < self.start_time, 0.0, self.speed * self._dspline(self._x(tt)))

    def breakpoints(self, t0: float, t1: float) -> np.ndarray:
        """The only velocity jump is at start_time (s); returned if in [t0, t1]."""
        s = self.start_time
        return np.array([s]) if t0 <= s <= t1 else np.empty(0)
