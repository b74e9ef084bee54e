"""International Roughness Index (IRI) of a road profile, m/km.

The IRI is the accumulated suspension stroke of the "golden car" quarter
car (per unit sprung mass: tire k1 = 653 1/s^2, suspension k2 = 63.3 1/s^2,
damper c = 6.0 1/s, unsprung mass ratio mu = 0.15) driven at 80 km/h over
the profile, divided by the distance travelled (Sayers 1995, ASTM E1926).
The profile is first smoothed by a 250 mm moving average; the car starts
with both masses on the first point, moving with the profile's mean slope
over the first 11 m. Used here to place generated roads on the scale road
agencies use (SPEC.md: report good / average / poor about 4, 9, 17 m/km).
"""

from __future__ import annotations

import numpy as np

from crane_model.core.errors import InputError

from .base import check_positive

#: Golden-car parameters (per unit sprung mass) and speed.
GOLDEN_CAR = {"k1": 653.0, "k2": 63.3, "c": 6.0, "mu": 0.15}
IRI_SPEED = 80.0 / 3.6  # m/s


def _golden_car() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """State space of the golden car: x = [z_s, z_s', z_u, z_u'], u = road, y = z_s' - z_u'."""
    k1, k2, c, mu = (GOLDEN_CAR[k] for k in ("k1", "k2", "c", "mu"))
    a = np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-k2, -c, k2, c],
        [0.0, 0.0, 0.0, 1.0],
        [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu],
    ])
    b = np.array([[0.0], [0.0], [0.0], [k1 / mu]])
    cc = np.array([[0.0, 1.0, 0.0, -1.0]])
    return a, b, cc, np.zeros((1, 1))


def international_roughness_index(elevations: np.ndarray, spacing: float) -> float:
    """IRI (m/km) of equally spaced profile elevations (m) at ``spacing`` (m, <= 0.25 m).

    The profile must be longer than 11 m (the initialisation base).
    """
    dx = check_positive("spacing", spacing, "m")
    if dx > 0.25:
        raise InputError("spacing", spacing, "<= 0.25 m (IRI needs a fine profile)")
    y = np.asarray(elevations, dtype=float).ravel()
    if not np.all(np.isfinite(y)):
        raise InputError("elevations", "NaN or inf", "finite elevations in m")
    m = max(1, int(round(0.25 / dx)))
    ys = np.convolve(y, np.ones(m) / m, mode="valid")
    n11 = int(round(11.0 / dx))
    if ys.size <= n11 + 1:
        raise InputError("elevations", f"{y.size * dx:.1f} m of profile", "a profile longer than 11 m")
    t = np.arange(ys.size) * dx / IRI_SPEED
    slope = (ys[n11] - ys[0]) / (n11 * dx)
    x0 = np.array([ys[0], slope * IRI_SPEED, ys[0], slope * IRI_SPEED])
    from scipy import signal  # here, not at import: scipy.signal costs ~1 s of every start-up

    _, rate, _ = signal.lsim(_golden_car(), ys, t, X0=x0)
    length = (ys.size - 1) * dx
    stroke = np.trapezoid(np.abs(rate), t)
    return float(stroke / length * 1000.0)


def golden_car_gain(wavelength: np.ndarray) -> np.ndarray:
    """|stroke rate / road elevation| (1/s) of the golden car at 80 km/h for wavelengths (m)."""
    lam = np.asarray(wavelength, dtype=float)
    a, b, c, _ = _golden_car()
    w = 2.0 * np.pi * IRI_SPEED / lam
    out = np.empty_like(w)
    for i, wi in np.ndenumerate(w):
        out[i] = abs((c @ np.linalg.solve(1j * wi * np.eye(4) - a, b))[0, 0])
    return out
