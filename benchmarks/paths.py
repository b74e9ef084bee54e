"""The simulation paths compared by the benchmark: same equations, road and output times.

Every path integrates the same assembled system ``dx/dt = f(x, u, p)`` from the
same static equilibrium over the same output grid, holding the same
interval-mean road velocities ``u[:, k]`` on ``[t_k, t_k+1]``, and returns the
tire forces at every grid point.

* ``compiled``    generated C kernels (right-hand side, sparse Jacobian,
                  outputs) loaded into CasADi + SUNDIALS CVODES (BDF, Newton),
                  via :func:`crane_model.simulate.integrate`.
* ``interpreter`` the same CVODES set-up on CasADi's SX virtual machine (no
                  code generation): ``compile_system(backend="interpreter")``.
* ``scipy``       ``scipy.integrate.solve_ivp(method="BDF")`` with the analytic
                  Jacobian, restarted at every output interval (where the road
                  input may jump), on a NumPy right-hand side: the system's
                  CasADi SX functions for f and df/dx evaluated from Python with
                  NumPy arrays in and out (``np.asarray(f(x, u, p))``), i.e. what
                  a Python user gets from ``sympy.lambdify`` or a hand-written
                  NumPy function. Outputs are evaluated the same way per sample.
* ``reference``   the compiled path at tight tolerances (rtol 1e-10, atol
                  1e-12); ``tests/benchmarks/test_paths_agree.py`` checks it
                  against scipy Radau at rtol 1e-10 on a short run.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from codegen.model import CompiledModel
from crane_model.assembly import System
from crane_model.simulate import integrate

#: Tight tolerances of the reference run.
REFERENCE_TOL = (1e-10, 1e-12)


@dataclass
class PathRun:
    """One run of one path: tire forces on the grid plus what it cost."""

    name: str
    tire_forces: np.ndarray  # (n_tires, len(t))
    wall_s: float
    stats: dict = field(default_factory=dict)
    x: np.ndarray | None = field(default=None, repr=False)  # states on the grid, when kept


def run_cvodes(model: CompiledModel, t: np.ndarray, u: np.ndarray, x0: np.ndarray, p: np.ndarray, rtol: float, atol: float, name: str) -> PathRun:
    """Compiled or interpreter path (the backend is the model's)."""
    t0 = time.perf_counter()
    x, y, stats, _ = integrate(model, t, u, x0, p, rtol=rtol, atol=atol)
    wall = time.perf_counter() - t0
    return PathRun(name, y[list(model.system.tire_outputs)], wall, dict(stats), x)


@dataclass
class NumpySystem:
    """f, df/dx and the tire outputs of a system as Python functions of NumPy arrays."""

    f: ca.Function
    jac: ca.Function
    out: ca.Function

    @classmethod
    def of(cls, system: System) -> NumpySystem:
        x, u, p = system.x, system.u, system.p
        f = ca.Function("ode_f", [x, u, p], [system.ode])
        jac = ca.Function("ode_jac_x", [x, u, p], [ca.densify(ca.jacobian(system.ode, x))])
        tires = ca.vertcat(*[system.y[i] for i in system.tire_outputs])
        out = ca.Function("tires", [x, u, p], [tires])
        return cls(f, jac, out)


def run_scipy(system: System, t: np.ndarray, u: np.ndarray, x0: np.ndarray, p: np.ndarray, rtol: float, atol: float, method: str = "BDF", numpy_system: NumpySystem | None = None) -> PathRun:
    """scipy ``solve_ivp`` restarted per output interval; analytic Jacobian."""
    ns = numpy_system or NumpySystem.of(system)
    f, jac, out = ns.f, ns.jac, ns.out
    n = len(t) - 1
    xs = np.empty((system.nx, n + 1))
    xs[:, 0] = x0
    x = np.array(x0, dtype=float)
    nfev = njev = nlu = nsteps_est = 0
    t0 = time.perf_counter()
    for k in range(n):
        uk = u[:, k]
        sol = solve_ivp(
            lambda _t, xx, uk=uk: np.asarray(f(xx, uk, p)).ravel(),
            (t[k], t[k + 1]),
            x,
            method=method,
            jac=lambda _t, xx, uk=uk: np.asarray(jac(xx, uk, p)),
            rtol=rtol,
            atol=atol,
        )
        if not sol.success:
            raise RuntimeError(f"scipy {method} failed at t = {t[k]:.4f} s: {sol.message}")
        x = sol.y[:, -1]
        xs[:, k + 1] = x
        nfev += sol.nfev
        njev += sol.njev
        nlu += sol.nlu
        nsteps_est += sol.t.size - 1
    u_out = np.hstack([u, u[:, -1:]])
    F = np.column_stack([np.asarray(out(xs[:, k], u_out[:, k], p)).ravel() for k in range(n + 1)])
    wall = time.perf_counter() - t0
    stats = {"solver": f"scipy solve_ivp {method} (restarted per interval)", "intervals": n, "nsteps": nsteps_est, "nfevals": nfev, "njevals": njev, "nlinsetups": nlu}
    return PathRun(f"scipy-{method.lower()}", F, wall, stats)


def max_rel_error(F: np.ndarray, F_ref: np.ndarray, static: np.ndarray) -> float:
    """max over tires and samples of |F - F_ref| / static load of that tire."""
    return float(np.max(np.abs(F - F_ref) / np.asarray(static)[:, None]))
