"""Static equilibrium of an assembled system, solved from its own equations.

Unknowns: every state plus the *derived* parameters (e.g. accumulator gas
charges). Equations: dx/dt = 0 with zero road input for every state, except
states whose static value is prescribed (the road under each tire is at 0),
plus each component's static residuals (e.g. gas volume = static volume).
The square system is solved by damped Newton on the exact CasADi Jacobian.
Tires are treated as linear while solving (``lift_off = 0``, the law is then
smooth); afterwards every tire must push (force > 0), otherwise the vehicle
cannot stand and :class:`SolverError` says which tire would pull.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .assembly import System
from .core.constants import LIFT_OFF
from .core.errors import ModelError, SolverError


@dataclass(frozen=True)
class Equilibrium:
    """A static equilibrium.

    Attributes:
        x: state vector (SI).
        p: full runtime parameter vector, derived parameters filled in.
        tire_forces: static tire forces (N), order of ``system.tire_names``.
        residual: max |residual| of the static equations at the solution.
        iterations: Newton iterations used.
    """

    x: np.ndarray
    p: np.ndarray
    tire_forces: np.ndarray
    residual: float
    iterations: int


@functools.cache
def _static_functions(system: System) -> tuple[ca.Function, ca.Function, int, ca.Function]:
    x, p = system.x, system.p
    derived = list(system.derived_parameters)
    pd = ca.SX.sym("pd", len(derived))
    p_full = ca.SX(p)
    for k, i in enumerate(derived):
        p_full[i] = pd[k]
    rows = []
    ode0 = ca.substitute(system.ode, system.u, ca.DM.zeros(system.nu)) if system.nu else system.ode
    fixed = dict(system.static_fixed)
    for i in range(system.nx):
        rows.append(x[i] - fixed[i] if i in fixed else ode0[i])
    g = ca.vertcat(*rows, system.static_residuals)
    g = ca.substitute(g, p, p_full)
    w = ca.vertcat(x, pd)
    if g.numel() != w.numel():
        raise ModelError(f"static equilibrium of {system.name}: {g.numel()} equations for {w.numel()} unknowns")
    G = ca.Function("static", [w, p], [g])
    J = ca.Function("static_jac", [w, p], [ca.jacobian(g, w)])
    return G, J, len(derived), system.output_function()


def static_equations(system: System) -> tuple[ca.Function, int]:
    """The static equations ``g(w, p) = 0`` of ``system`` and the number of derived parameters.

    ``w`` = (every state, then the derived parameters in ``system.derived_parameters``
    order), ``p`` the full runtime parameter vector (its derived entries are
    ignored: ``w`` carries them). The equations :func:`solve_equilibrium`
    solves, for implicit differentiation of the equilibrium (dw/dp).
    """
    G, _, n_derived, _ = _static_functions(system)
    return G, n_derived


def static_jacobian(system: System) -> ca.Function:
    """``(w, p) -> dg/dw``, the Jacobian of :func:`static_equations` (the one Newton's method in
    :func:`solve_equilibrium` uses; the C export's generated solver ``<model>_equilibrium`` is CasADi's Newton
    rootfinder on :func:`static_equations`, with this exact Jacobian)."""
    return _static_functions(system)[1]


def solve_equilibrium(
    system: System, p: np.ndarray | None = None, *, tol: float = 1e-9, max_iter: int = 60
) -> Equilibrium:
    """Solve the static equilibrium of ``system`` for parameters ``p`` (defaults if None)."""
    G, J, _, out = _static_functions(system)
    p = system.default_parameters() if p is None else np.array(p, dtype=float)
    if not np.all(np.isfinite(p)):
        bad = [system.parameter_names[i] for i in np.flatnonzero(~np.isfinite(p))]
        raise SolverError(f"parameters are not finite: {bad}")
    p_lin = p.copy()
    p_lin[system.parameter_index(LIFT_OFF.name)] = 0.0
    derived = list(system.derived_parameters)
    w = np.concatenate([np.zeros(system.nx), p[derived]])
    scale = np.concatenate([[s.nominal for s in system.states], np.maximum(np.abs(p[derived]), 1e-300)])

    r = np.asarray(G(w, p_lin)).ravel()
    norm = np.max(np.abs(r)) if r.size else 0.0
    it = 0
    for it in range(1, max_iter + 1):
        Jw = np.asarray(J(w, p_lin))
        try:
            step = np.linalg.solve(Jw, -r)
        except np.linalg.LinAlgError:
            raise SolverError(f"static equilibrium of {system.name}: singular Jacobian (a mechanism without support?)") from None
        lam = 1.0
        while True:
            w_new = w + lam * step
            r_new = np.asarray(G(w_new, p_lin)).ravel()
            n_new = np.max(np.abs(r_new))
            if np.isfinite(n_new) and (n_new < norm or n_new <= tol):
                break
            lam *= 0.5
            if lam < 1e-8:
                break
        converged_step = np.max(np.abs(lam * step) / scale) < 1e-13
        w, r, norm = w_new, r_new, n_new
        if norm <= tol * 1e-3 or (norm <= tol and converged_step):
            break
    if not np.isfinite(norm) or norm > tol:
        raise SolverError(f"static equilibrium of {system.name} did not converge: residual {norm:.3g} after {it} iterations")
    x = w[: system.nx].copy()
    for i, value in system.static_fixed:
        x[i] = value  # exact (Newton leaves round-off in these decoupled rows)
    p_out = p.copy()
    p_out[derived] = w[system.nx :]
    y = np.asarray(out(x, np.zeros(system.nu), p_out)).ravel()
    tires = y[list(system.tire_outputs)]
    p_check = p_out.copy()
    p_check[system.parameter_index(LIFT_OFF.name)] = 0.0
    y_lin = np.asarray(out(x, np.zeros(system.nu), p_check)).ravel()[list(system.tire_outputs)]
    pulling = [n for n, f in zip(system.tire_names, y_lin) if f <= 0]
    if pulling:
        raise SolverError(f"{system.name} cannot stand: tire(s) {pulling} would have to pull the road (static force <= 0)")
    return Equilibrium(x=x, p=p_out, tire_forces=tires, residual=float(norm), iterations=it)
