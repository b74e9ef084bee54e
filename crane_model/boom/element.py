"""Tapered Euler-Bernoulli beam element (report 2.4.1, Appendix A).

The element spans ``0 <= x <= L`` with two nodes; each node has the degrees of
freedom ``(w, theta)``: vertical displacement ``w`` (m, positive up) and rotation
``theta = dw/dx`` (rad). Element vectors and matrices are ordered
``[w1, theta1, w2, theta2]``.

Area and second moment of area vary linearly over the element::

    A(x) = A1 + dA * x / L          I(x) = I1 + dI * x / L

so ``dA`` and ``dI`` are the *changes* across the element (report erratum 6:
Appendix A's ``A_2``/``I_2``), not end values.

The matrices are derived here symbolically with sympy by integrating the
Hermite cubic shape functions (report Eq. 2.5)::

    M_ij = int_0^L rho A(x) N_i N_j dx
    K_ij = int_0^L E I(x) N_i'' N_j'' dx
    f_i  = int_0^L rho A(x) N_i dx        (gravity: F = -g f, downward)

The derivation runs once (cached) and is turned into numpy functions.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import numpy as np
import sympy as sp

from .defaults import GRAVITY_M_S2, STEEL_E_PA, STEEL_RHO_KG_M3


@cache
def symbolic_element() -> dict[str, sp.Matrix]:
    """Derive the element matrices symbolically.

    Returns:
        ``{"N": shape functions (1x4), "M": mass (4x4), "K": stiffness (4x4),
        "f": mass-weighted shape integrals (4x1, kg)}`` in the symbols
        ``x, L, A1, dA, I1, dI, rho, E``.
    """
    x, L, A1, dA, I1, dI, rho, E = sp.symbols("x L A1 dA I1 dI rho E", real=True)
    N = sp.Matrix([[
        1 - 3 * x**2 / L**2 + 2 * x**3 / L**3,
        x - 2 * x**2 / L + x**3 / L**2,
        3 * x**2 / L**2 - 2 * x**3 / L**3,
        -(x**2) / L + x**3 / L**2,
    ]])
    area = A1 + dA * x / L
    inertia = I1 + dI * x / L
    d2N = N.diff(x, 2)

    def integral(expr: sp.Expr) -> sp.Expr:
        return sp.expand(sp.integrate(sp.expand(expr), (x, 0, L)))

    M = sp.Matrix(4, 4, lambda i, j: integral(rho * area * N[i] * N[j]))
    K = sp.Matrix(4, 4, lambda i, j: integral(E * inertia * d2N[i] * d2N[j]))
    f = sp.Matrix(4, 1, lambda i, _: integral(rho * area * N[i]))
    return {"N": N, "M": M, "K": K, "f": f}


@cache
def _numeric() -> dict[str, Callable[..., list]]:
    L, A1, dA, I1, dI, rho, E = sp.symbols("L A1 dA I1 dI rho E", real=True)
    sym = symbolic_element()
    return {
        "M": sp.lambdify((L, A1, dA, rho), sym["M"], "numpy"),
        "K": sp.lambdify((L, I1, dI, E), sym["K"], "numpy"),
        "f": sp.lambdify((L, A1, dA, rho), sym["f"], "numpy"),
    }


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
    return np.asarray(_numeric()["M"](_check_length(L), A1, dA, rho), dtype=float)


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
    return np.asarray(_numeric()["K"](_check_length(L), I1, dI, E), dtype=float)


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
    f = np.asarray(_numeric()["f"](_check_length(L), A1, dA, rho), dtype=float).reshape(4)
    return -g * f
