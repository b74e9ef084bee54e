"""Linear analysis at static equilibrium: eigenmodes and frequency responses.

The system is linearised at its static equilibrium (tires in contact, so the
lift-off law and the linear tire agree there):

    d(dx)/dt = A dx + B du,    dy = C dx + D du.

The road states (road elevation under each tire, dr/dt = u) are input
integrators, not vehicle modes; they are eliminated analytically, so with
v the vehicle states

    G(s) = C_v (sI - A_vv)^-1 (B_v + A_vr / s) + D + C_r / s

is the exact transfer from each tire's road *velocity* to every output.
A single road seen by all tires with delays tau_j gives
H(s) = sum_j G(s)[:, j] exp(-s tau_j); the report used a Pade approximant
of the delay instead, available here for comparison.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .assembly import System
from .core.constants import JOINT_RATE
from .equilibrium import Equilibrium, solve_equilibrium


@dataclass(frozen=True)
class LinearModel:
    """Linearisation of a system at an equilibrium, road states split off."""

    system: System
    equilibrium: Equilibrium
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    vehicle: np.ndarray  # indices of vehicle (non-road) states
    road: np.ndarray  # indices of road states

    @property
    def A_vv(self) -> np.ndarray:
        return self.A[np.ix_(self.vehicle, self.vehicle)]


@dataclass(frozen=True)
class Mode:
    """One eigenmode: undamped natural frequency |lambda|/2pi (Hz), damping ratio, eigenvalue, shape."""

    freq_hz: float
    damping_ratio: float
    eigenvalue: complex
    shape: np.ndarray  # eigenvector over the vehicle states


def linearize(system: System, eq: Equilibrium | None = None, p: np.ndarray | None = None) -> LinearModel:
    """Jacobians of the system at its static equilibrium (solved if not given)."""
    eq = eq or solve_equilibrium(system, p)
    A, B, C, D = (np.asarray(m) for m in _jacobians(system)(eq.x, np.zeros(system.nu), eq.p))
    kinds = np.array([s.kind for s in system.states])
    return LinearModel(system, eq, A, B, C, D, np.flatnonzero(kinds != "road"), np.flatnonzero(kinds == "road"))


@functools.cache
def _jacobians(system: System) -> ca.Function:
    """(x, u, p) -> (df/dx, df/du, dy/dx, dy/du), built once per system."""
    x, u, p_sym = system.x, system.u, system.p
    return ca.Function("lin", [x, u, p_sym], [ca.jacobian(system.ode, x), ca.jacobian(system.ode, u), ca.jacobian(system.y, x), ca.jacobian(system.y, u)])


def modes(lin: LinearModel) -> list[Mode]:
    """Oscillatory and real modes of the vehicle states, sorted by frequency.

    Each complex-conjugate pair is reported once (positive imaginary part).
    With exact joints, the decay of a joint's gap error (real eigenvalues
    -a and -2a, a = ``joint_rate``; no motion of the vehicle) is left out.
    """
    lam, vec = np.linalg.eig(lin.A_vv)
    names = list(lin.system.parameter_names)
    rate = float(lin.equilibrium.p[names.index(JOINT_RATE.name)]) if JOINT_RATE.name in names else None
    out = []
    for k, l in enumerate(lam):
        if l.imag < -1e-9 * max(1.0, abs(l)):
            continue
        if rate and abs(l.imag) < 1e-6 * rate and min(abs(l.real + rate), abs(l.real + 2 * rate)) < 1e-4 * rate:
            continue
        wn = abs(l)
        zeta = -l.real / wn if wn > 0 else 1.0
        out.append(Mode(wn / (2 * np.pi), float(zeta), complex(l), vec[:, k]))
    return sorted(out, key=lambda m: m.freq_hz)


def transfer(lin: LinearModel, freqs_hz: np.ndarray) -> np.ndarray:
    """G(j w): every output per road-velocity input, shape (n_freq, ny, nu)."""
    v, r = lin.vehicle, lin.road
    A_vv = lin.A[np.ix_(v, v)]
    A_vr = lin.A[np.ix_(v, r)]
    B_v = lin.B[v]
    C_v, C_r = lin.C[:, v], lin.C[:, r]
    # Road state r_j integrates input u_j: map each road state to its input.
    R = lin.B[r]  # (n_road, nu), rows are unit vectors
    lam, V = np.linalg.eig(A_vv)
    Vinv = np.linalg.inv(V)
    CV = C_v @ V
    s = 2j * np.pi * np.asarray(freqs_hz, dtype=float)
    ny, nu, nv = lin.C.shape[0], lin.B.shape[1], len(lam)
    VB = Vinv @ B_v
    VAR = Vinv @ (A_vr @ R)
    CR = C_r @ R
    # G(s) = sum_v CV[:, v] (VB[v] + VAR[v] / s) / (s - lam_v) + D + CR / s is linear in
    # the row [1/(s - lam), 1/(s (s - lam)), 1, 1/s]: all frequencies in one matrix
    # product with K = [CV[:, v] x VB[v]; CV[:, v] x VAR[v]; D; CR] (rows flattened).
    K = np.vstack([
        (CV.T[:, :, None] * VB[:, None, :]).reshape(nv, ny * nu),
        (CV.T[:, :, None] * VAR[:, None, :]).reshape(nv, ny * nu),
        lin.D.reshape(1, ny * nu),
        CR.reshape(1, ny * nu),
    ])
    d = 1.0 / (s[:, None] - lam[None, :])
    S = np.hstack([d, d / s[:, None], np.ones((len(s), 1)), 1.0 / s[:, None]])
    out = (S @ K).reshape(len(s), ny, nu)
    return out


def pade(tau: float, order: int, s: np.ndarray) -> np.ndarray:
    """Pade approximant of exp(-s tau) of the given order, evaluated at s."""
    from math import factorial

    n = order
    c = [factorial(2 * n - k) * factorial(n) / (factorial(2 * n) * factorial(k) * factorial(n - k)) for k in range(n + 1)]
    num = sum(ck * (-s * tau) ** k for k, ck in enumerate(c))
    den = sum(ck * (s * tau) ** k for k, ck in enumerate(c))
    return num / den


def road_response(
    lin: LinearModel, freqs_hz: np.ndarray, speed: float, *, delay: str = "exact", pade_order: int = 2
) -> np.ndarray:
    """Response of every output to the road velocity under the front axle, shape (n_freq, ny).

    Tire j sees the road delayed by tau_j = x_j / speed: ``delay="exact"``
    uses exp(-j w tau_j), ``delay="pade"`` a Pade approximant of that order.
    """
    G = transfer(lin, freqs_hz)
    s = 2j * np.pi * np.asarray(freqs_hz, dtype=float)
    taus = np.asarray(lin.system.tire_x, dtype=float) / speed
    if delay == "exact":
        E = np.exp(-np.outer(s, taus))
    elif delay == "pade":
        E = np.stack([pade(t, pade_order, s) if t > 0 else np.ones_like(s) for t in taus], axis=1)
    else:
        raise ValueError(f"delay must be 'exact' or 'pade', not {delay!r}")
    return np.einsum("fyu,fu->fy", G, E)




__all__ = ["LinearModel", "Mode", "linearize", "modes", "pade", "road_response", "transfer"]
