"""Tapered Euler-Bernoulli beam element (report 2.4.1, Appendix A).

The element spans ``0 <= x <= L`` with two nodes; each node has the degrees of
freedom ``(w, theta)``: vertical displacement ``w`` (m, positive up) and rotation
``theta = dw/dx`` (rad). Element vectors and matrices are ordered
``[w1, theta1, w2, theta2]``.

Area and second moment of area vary linearly over the element::

    A(x) = A1 + dA * x / L          I(x) = I1 + dI * x / L

so ``dA`` and ``dI`` are the *changes* across the element (report erratum 6:
Appendix A's ``A_2``/``I_2``), not end values.

The matrices are the integrals of the Hermite cubic shape functions (report
Eq. 2.5)::

    M_ij = int_0^L rho A(x) N_i N_j dx
    K_ij = int_0^L E I(x) N_i'' N_j'' dx
    f_i  = int_0^L rho A(x) N_i dx        (gravity: F = -g f, downward)

written out here in closed form: each entry is linear in ``(A1, dA)`` or
``(I1, dI)`` with rational coefficients times a power of ``L``. The rational
coefficients were integrated symbolically; tests/boom/element_derivation.py
keeps that sympy derivation and tests/boom/test_boom_element.py checks every
coefficient here against it exactly (so no derivation runs at run time).
"""

from __future__ import annotations

import numpy as np

from .defaults import GRAVITY_M_S2, STEEL_E_PA, STEEL_RHO_KG_M3

#: power of L carried by each DOF in the mass matrix / gravity vector (rotations carry one L)
_DOF_POWER = np.array([0, 1, 0, 1])
_L_POWER_M = _DOF_POWER[:, None] + _DOF_POWER[None, :]

#: M = rho L (A1 MASS_A1 + dA MASS_DA) L^(p_i + p_j)
MASS_A1 = np.array([
    [13 / 35, 11 / 210, 9 / 70, -13 / 420],
    [11 / 210, 1 / 105, 13 / 420, -1 / 140],
    [9 / 70, 13 / 420, 13 / 35, -11 / 210],
    [-13 / 420, -1 / 140, -11 / 210, 1 / 105],
])
MASS_DA = np.array([
    [3 / 35, 1 / 60, 9 / 140, -1 / 70],
    [1 / 60, 1 / 280, 1 / 60, -1 / 280],
    [9 / 140, 1 / 60, 2 / 7, -1 / 28],
    [-1 / 70, -1 / 280, -1 / 28, 1 / 168],
])

#: K = E / L^3 (I1 STIFFNESS_I1 + dI STIFFNESS_DI) L^(p_i + p_j)
STIFFNESS_I1 = np.array([
    [12.0, 6.0, -12.0, 6.0],
    [6.0, 4.0, -6.0, 2.0],
    [-12.0, -6.0, 12.0, -6.0],
    [6.0, 2.0, -6.0, 4.0],
])
STIFFNESS_DI = np.array([
    [6.0, 2.0, -6.0, 4.0],
    [2.0, 1.0, -2.0, 1.0],
    [-6.0, -2.0, 6.0, -4.0],
    [4.0, 1.0, -4.0, 3.0],
])

#: f = rho L (A1 GRAVITY_A1 + dA GRAVITY_DA) L^p_i
GRAVITY_A1 = np.array([1 / 2, 1 / 12, 1 / 2, -1 / 12])
GRAVITY_DA = np.array([3 / 20, 1 / 30, 7 / 20, -1 / 20])


def _check_length(L: float) -> float:
    if not (np.isfinite(L) and L > 0.0):
        raise ValueError(f"element length must be > 0 m, got {L!r}")
    return float(L)


def element_mass(L: float, A1: float, dA: float = 0.0, rho: float = STEEL_RHO_KG_M3) -> np.ndarray:
    """Consistent mass matrix (4x4) of a tapered element.

    Args:
        L: element length, m.
        A1: cross-section area at the first node, m^2.
        dA: change of area across the element (A at node 2 is ``A1 + dA``), m^2.
        rho: density, kg/m^3.

    Returns:
        Mass matrix in kg (translational rows/columns), kg m (coupling) and
        kg m^2 (rotational), DOF order ``[w1, theta1, w2, theta2]``.
    """
    L = _check_length(L)
    return rho * L * (A1 * MASS_A1 + dA * MASS_DA) * L**_L_POWER_M


def element_stiffness(L: float, I1: float, dI: float = 0.0, E: float = STEEL_E_PA) -> np.ndarray:
    """Bending stiffness matrix (4x4) of a tapered element.

    Args:
        L: element length, m.
        I1: second moment of area at the first node, m^4.
        dI: change of second moment across the element, m^4.
        E: Young's modulus, Pa.

    Returns:
        Stiffness matrix in N/m, N and N m per rad, DOF order ``[w1, theta1, w2, theta2]``.
    """
    L = _check_length(L)
    return E / L**3 * (I1 * STIFFNESS_I1 + dI * STIFFNESS_DI) * L**_L_POWER_M


def element_gravity(
    L: float,
    A1: float,
    dA: float = 0.0,
    rho: float = STEEL_RHO_KG_M3,
    g: float = GRAVITY_M_S2,
) -> np.ndarray:
    """Consistent nodal gravity load (4,) of a tapered element.

    Sign: entries are generalised forces along ``+w`` (up) and ``+theta``, so
    the vertical nodal forces are negative (gravity pulls down) and sum to
    ``-g * rho * L * (A1 + dA / 2)``, the element weight.

    Args:
        L: element length, m.
        A1: area at the first node, m^2.
        dA: change of area across the element, m^2.
        rho: density, kg/m^3.
        g: gravitational acceleration, m/s^2.

    Returns:
        ``[F_w1 (N), M_1 (N m), F_w2 (N), M_2 (N m)]``.
    """
    L = _check_length(L)
    f = rho * L * (A1 * GRAVITY_A1 + dA * GRAVITY_DA) * L**_DOF_POWER
    return -g * f
