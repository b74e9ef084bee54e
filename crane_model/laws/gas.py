"""Adiabatic gas spring (accumulator, air bag): p V^gamma = C (report 3.19, 3.25)."""

from __future__ import annotations

from collections.abc import Mapping

import casadi as ca

from ..core.errors import InputError
from ..core.variables import Parameter

#: The gas charges a gas spring may have (``gas_charge``, :func:`charge_parameters`), the default first.
GAS_CHARGES = ("level", "fixed")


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


def check_gas_charge(mode: object, field: str) -> str:
    """``mode`` if it is one of :data:`GAS_CHARGES`; InputError naming ``field`` otherwise."""
    if mode not in GAS_CHARGES:
        raise InputError(field, mode, f"one of {sorted(GAS_CHARGES)}")
    return str(mode)


def charge_constant(mode: str, parameters: Mapping[str, Parameter], static_volume: ca.SX, gamma: ca.SX, p_atm: ca.SX) -> ca.SX:
    """The charge C = p V^gamma (Pa m^(3 gamma)) of a gas spring built with ``mode`` (:func:`charge_parameters`).

    ``level``: the derived parameter ``C``; ``fixed``: from the gauge pressure
    ``p_s`` (Pa) at ``static_volume`` (m^3), (p_s + p_atm) V_s^gamma, with
    ``p_atm`` the atmospheric pressure (Pa).
    """
    if mode == "level":
        return parameters["C"].sym
    return (parameters["p_s"].sym + p_atm) * static_volume**gamma
