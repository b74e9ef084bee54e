"""Linear spring and viscous damper in parallel."""

from __future__ import annotations

import casadi as ca


def spring_damper_force(deflection: ca.SX, rate: ca.SX, k: ca.SX, b: ca.SX) -> ca.SX:
    """Force (N, compression positive) of a spring k (N/m) and damper b (N s/m).

    ``deflection`` (m) and ``rate`` (m/s) are compression and its rate.
    """
    return k * deflection + b * rate


def spring_energy(deflection: ca.SX, k: ca.SX) -> ca.SX:
    """Elastic energy (J) of a linear spring."""
    return 0.5 * k * deflection**2
