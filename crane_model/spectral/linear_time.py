"""The linearised vehicle driven through time by the same road as the nonlinear run (a check of the spectral integral).

The linearisation (:mod:`crane_model.linear`) ``d(dx)/dt = A dx + B u``,
``dy = C dx + D u`` is the model the spectral answer integrates over
frequency. Here it is stepped through time instead, on the road under every
tire the nonlinear run sees (:func:`crane_model.simulate.road_table`: the
held road velocity delayed to each tire, knots at every hold boundary of every
tire and every output time). Between two knots every input is constant, so
each step is exact (zero-order hold of the matrix exponential): no
integrator tolerance and no delay approximation. Its std then differs from
the spectral std only by the finite record (seed scatter), and from the
nonlinear run's only by the model's nonlinearity; on the same seeds those
differences are paired, so both are measured with a small error.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from ..linear import LinearModel
from ..roads.base import Road
from ..simulate import road_table

#: Knot intervals equal to this resolution (s) share one matrix exponential.
STEP_RESOLUTION_S = 1e-11


def linear_tire_forces(lin: LinearModel, road: Road, t: np.ndarray, speed: float) -> np.ndarray:
    """Tire forces (N, static + linear response), shape (n_tires, len(t)), of ``lin`` on ``road`` at ``speed`` m/s.

    ``t``: output times (s), increasing, from 0 (the vehicle at rest at its equilibrium,
    the road still flat). The force at an output time uses the road velocity of the
    interval that starts there (right-continuous, as the road's ``velocity``).
    """
    t = np.asarray(t, dtype=float)
    table = road_table(lin.system, road, t, speed)
    T = table.T
    h = np.diff(T)
    u = np.diff(table.Y, axis=1) / h[None, :]  # (nu, n_intervals): constant on each interval
    nx, nu = lin.B.shape
    keys = np.round(h / STEP_RESOLUTION_S).astype(np.int64)
    steps: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    for k in np.unique(keys):
        M = np.zeros((nx + nu, nx + nu))
        M[:nx, :nx], M[:nx, nx:] = lin.A, lin.B
        E = expm(M * (k * STEP_RESOLUTION_S))
        steps[int(k)] = (E[:nx, :nx], E[:nx, nx:])
    X = np.zeros((len(T), nx))
    x = np.zeros(nx)
    for i, k in enumerate(keys):
        Phi, Gam = steps[int(k)]
        x = Phi @ x + Gam @ u[:, i]
        X[i + 1] = x
    at = np.minimum(np.searchsorted(T, t - 1e-9), len(T) - 1)  # the knot at each output time (road_table keeps them)
    u_out = np.concatenate([u, u[:, -1:]], axis=1)[:, at]
    tires = list(lin.system.tire_outputs)
    dy = lin.C[tires] @ X[at].T + lin.D[tires] @ u_out
    return np.asarray(lin.equilibrium.tire_forces, float)[:, None] + dy
