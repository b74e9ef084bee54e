"""Adiabatic gas spring (accumulator, air bag): p V^gamma = C (report 3.19, 3.25)."""

from __future__ import annotations

import casadi as ca


def gas_pressure(volume: ca.SX, charge: ca.SX, gamma: ca.SX) -> ca.SX:
    """Absolute gas pressure (Pa) at ``volume`` (m^3) for charge C = p V^gamma (Pa m^(3 gamma))."""
    return charge / volume**gamma


def gas_energy(volume: ca.SX, charge: ca.SX, gamma: ca.SX, p_atm: ca.SX) -> ca.SX:
    """Energy (J) stored in the gas against the atmosphere, U(V) = C V^(1-g)/(g-1) + p_atm V.

    dU/dV = -(p - p_atm): compressing the gas stores the work of the gauge pressure.
    """
    return charge * volume ** (1 - gamma) / (gamma - 1) + p_atm * volume


def charge_parameters(static_pressure: float, static_volume: float, what: str) -> dict[str, dict[str, dict]]:
    """Parameter declarations of a gas charge, by mode (``"level"`` or ``"fixed"``).

    * ``level``: the charge C = p V^gamma is *derived*: solved at static
      equilibrium so the gas volume equals its static volume V_s (a leveled
      suspension); the default is the charge at ``static_pressure`` (gauge, Pa)
      and ``static_volume`` (m^3), used as the solver's start.
    * ``fixed``: the charge follows from the gauge pressure ``p_s`` at V_s and
      the static volume follows from the load.

    ``what`` names the gas space in the descriptions ("air bag", "accumulator").
    """
    return {
        "level": {
            "C": dict(
                unit="Pa*m^4.2",
                default=(static_pressure + 101325.0) * static_volume**1.4,
                description=f"{what} gas charge p V^gamma (solved at static equilibrium: V = V_s)",
                positive=True,
                derived=True,
            ),
        },
        "fixed": {
            "p_s": dict(unit="Pa", default=static_pressure, description=f"{what} gauge pressure at gas volume V_s", positive=True),
        },
    }
