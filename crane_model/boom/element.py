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
``(I1, dI)`` with rational coefficients times a power of ``L``, as sympy
integrates them. tests/boom/test_boom_element.py keeps that sympy derivation
and checks these entries against it (symbolically, and bit for bit against
its lambdified numbers), so no derivation runs at run time.
"""

from __future__ import annotations

import numpy as np

from .defaults import GRAVITY_M_S2, STEEL_E_PA, STEEL_RHO_KG_M3

# The entries below are the sympy derivation's expanded integrals, printed as Python in the order sympy prints
# them (the same floating-point operations as the lambdify-generated functions used before, so the same bits).
# They are plain arithmetic on their arguments: the test also calls them with sympy symbols.


def mass_entries(L, A1, dA, rho) -> list[list]:
    """``M_ij = int_0^L rho A(x) N_i N_j dx`` (4x4 nested list, kg, kg m, kg m^2), closed form."""
    return [
        [(13/35)*A1*L*rho + (3/35)*L*dA*rho, (11/210)*A1*L**2*rho + (1/60)*L**2*dA*rho,
         (9/70)*A1*L*rho + (9/140)*L*dA*rho, -13/420*A1*L**2*rho - 1/70*L**2*dA*rho],
        [(11/210)*A1*L**2*rho + (1/60)*L**2*dA*rho, (1/105)*A1*L**3*rho + (1/280)*L**3*dA*rho,
         (13/420)*A1*L**2*rho + (1/60)*L**2*dA*rho, -1/140*A1*L**3*rho - 1/280*L**3*dA*rho],
        [(9/70)*A1*L*rho + (9/140)*L*dA*rho, (13/420)*A1*L**2*rho + (1/60)*L**2*dA*rho,
         (13/35)*A1*L*rho + (2/7)*L*dA*rho, -11/210*A1*L**2*rho - 1/28*L**2*dA*rho],
        [-13/420*A1*L**2*rho - 1/70*L**2*dA*rho, -1/140*A1*L**3*rho - 1/280*L**3*dA*rho,
         -11/210*A1*L**2*rho - 1/28*L**2*dA*rho, (1/105)*A1*L**3*rho + (1/168)*L**3*dA*rho],
    ]  # fmt: skip


def stiffness_entries(L, I1, dI, E) -> list[list]:
    """``K_ij = int_0^L E I(x) N_i'' N_j'' dx`` (4x4 nested list, N/m, N, N m), closed form."""
    return [
        [12*E*I1/L**3 + 6*E*dI/L**3, 6*E*I1/L**2 + 2*E*dI/L**2, -12*E*I1/L**3 - 6*E*dI/L**3, 6*E*I1/L**2 + 4*E*dI/L**2],
        [6*E*I1/L**2 + 2*E*dI/L**2, 4*E*I1/L + E*dI/L, -6*E*I1/L**2 - 2*E*dI/L**2, 2*E*I1/L + E*dI/L],
        [-12*E*I1/L**3 - 6*E*dI/L**3, -6*E*I1/L**2 - 2*E*dI/L**2, 12*E*I1/L**3 + 6*E*dI/L**3, -6*E*I1/L**2 - 4*E*dI/L**2],
        [6*E*I1/L**2 + 4*E*dI/L**2, 2*E*I1/L + E*dI/L, -6*E*I1/L**2 - 4*E*dI/L**2, 4*E*I1/L + 3*E*dI/L],
    ]  # fmt: skip


def gravity_entries(L, A1, dA, rho) -> list:
    """``f_i = int_0^L rho A(x) N_i dx`` (4 entries, kg, kg m), closed form."""
    return [
        (1/2)*A1*L*rho + (3/20)*L*dA*rho,
        (1/12)*A1*L**2*rho + (1/30)*L**2*dA*rho,
        (1/2)*A1*L*rho + (7/20)*L*dA*rho,
        -1/12*A1*L**2*rho - 1/20*L**2*dA*rho,
    ]  # fmt: skip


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
    return np.array(mass_entries(_check_length(L), A1, dA, rho), dtype=float)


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
    return np.array(stiffness_entries(_check_length(L), I1, dI, E), dtype=float)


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
    return -g * np.array(gravity_entries(_check_length(L), A1, dA, rho), dtype=float)
