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
