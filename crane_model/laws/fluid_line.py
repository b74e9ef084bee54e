"""Hydraulic line: fluid inertia and laminar (Hagen-Poiseuille) resistance (report 3.7).

For a line of length L (m) and inner diameter D (m) carrying fluid of density
rho (kg/m^3) and dynamic viscosity mu (Pa s):

* inertia  I_f = rho L / A,  A = pi D^2 / 4           (kg/m^4; dp = I_f dQ/dt)
* resistance R_f = 128 mu L / (pi D^4)                (Pa s/m^3; dp = R_f Q)

With the report's values (mu = 0.29, L = 1.22 m, D = 0.0127 m) R_f is about
5.5e8 Pa s/m^3; Table F prints 5.54e7 (SPEC erratum 11). The original program
recomputed R_f from L and D unless overridden, and so does this one.
"""

from __future__ import annotations

import math

import casadi as ca


def line_inertance(length: ca.SX | float, diameter: ca.SX | float, density: ca.SX | float):
    """Fluid inertance I_f = rho L / A (kg/m^4)."""
    area = math.pi * diameter**2 / 4
    return density * length / area


def line_resistance(length: ca.SX | float, diameter: ca.SX | float, viscosity: ca.SX | float):
    """Laminar resistance R_f = 128 mu L / (pi D^4) (Pa s/m^3)."""
    return 128 * viscosity * length / (math.pi * diameter**4)
