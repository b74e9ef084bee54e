"""Independent reference integration with scipy's ``solve_ivp``.

Same equations (the system's own CasADi functions, evaluated by CasADi's
interpreter), same grid, same interval inputs, but an independent integrator
(Radau or BDF from scipy, with the analytic Jacobian). Tests use it to check
the compiled CVODES path; benchmarks use it as the baseline a Python user
would write.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from .assembly import System
from .core.errors import SolverError


def integrate_scipy(
    system: System,
    t: np.ndarray,
    u: np.ndarray,
    x0: np.ndarray,
    p: np.ndarray,
    *,
    method: str = "Radau",
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> tuple[np.ndarray, np.ndarray]:
    """Integrate over grid ``t`` holding ``u[:, k]`` on [t_k, t_k+1]; returns (x, y) samples."""
    import casadi as ca

    f = system.ode_function()
    jac = ca.Function("ode_jac_x", [system.x, system.u, system.p], [ca.jacobian(system.ode, system.x)])
    out = system.output_function()
    xs = np.empty((system.nx, len(t)))
    xs[:, 0] = x0
    x = np.array(x0, dtype=float)
    for k in range(len(t) - 1):
        uk = u[:, k]
        sol = solve_ivp(
            lambda _t, xx: np.asarray(f(xx, uk, p)).ravel(),
            (t[k], t[k + 1]),
            x,
            method=method,
            jac=lambda _t, xx: np.asarray(jac(xx, uk, p)),
            rtol=rtol,
            atol=atol,
        )
        if not sol.success:
            raise SolverError(f"scipy {method} failed at t = {t[k]:.4f} s: {sol.message}")
        x = sol.y[:, -1]
        xs[:, k + 1] = x
    u_out = np.hstack([u, u[:, -1:]])
    ys = np.column_stack([np.asarray(out(xs[:, k], u_out[:, k], p)).ravel() for k in range(len(t))])
    return xs, ys
