"""Time-domain simulation of a compiled system with SUNDIALS CVODES (BDF, Newton).

The road enters as the vertical road velocity under each tire. On the output
grid ``t_k`` every tire gets, for each interval [t_k, t_k+1], the *interval
mean* of its road velocity, (y_i(t_k+1) - y_i(t_k)) / dt, so the integrated
road elevation under every tire is exact at every sample (and the report's
random road, whose slope is held piecewise constant, is reproduced exactly
when its hold times fall on the grid). Tire i sees the front axle's profile
delayed by its distance behind the front axle over the speed (report Eq. 4.2).

CVODES integrates the compiled right-hand side with its compiled sparse
Jacobian and is restarted at every grid point, where the input may jump (a
jump of road velocity is a jump of tire damper force: stepping over it would
cost CVODES many failed steps).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from codegen.model import CompiledModel

from .assembly import System
from .core.errors import InputError, SolverError
from .equilibrium import Equilibrium, solve_equilibrium
from .roads.base import Road, interval_mean_velocities


@dataclass(frozen=True)
class SimulationResult:
    """Sampled states and outputs of one run.

    Attributes:
        t: sample times (s).
        x: states, shape (nx, len(t)).
        y: outputs, shape (ny, len(t)); y at t_k uses the input of the interval
           starting at t_k (the last sample uses the last interval's input).
        u: road velocity per tire and interval, shape (nu, len(t) - 1).
        p: runtime parameter vector used.
        equilibrium: the static equilibrium the run started from.
        stats: solver statistics (steps, function and Jacobian evaluations, ...).
        wall_s: wall time of the integration (s).
        backend: "compiled" or "interpreter".
    """

    system: System
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    p: np.ndarray
    equilibrium: Equilibrium
    stats: dict = field(default_factory=dict)
    wall_s: float = 0.0
    backend: str = "compiled"

    @property
    def tire_forces(self) -> np.ndarray:
        """Tire forces (N), shape (n_tires, len(t))."""
        return self.y[list(self.system.tire_outputs)]

    def output(self, name: str) -> np.ndarray:
        return self.y[self.system.output_index(name)]

    def state(self, name: str) -> np.ndarray:
        return self.x[self.system.state_index(name)]


def road_inputs(system: System, road: Road | Callable[[np.ndarray], np.ndarray], t: np.ndarray, speed: float) -> np.ndarray:
    """Interval-mean road velocity under every tire, shape (nu, len(t) - 1).

    ``road`` is a :class:`~crane_model.roads.base.Road` or any function
    ``elevation(t)`` giving the road under the front axle at times t (m).
    """
    if not (np.isfinite(speed) and speed > 0):
        raise InputError("speed", speed, "a finite speed > 0 m/s")
    if not hasattr(road, "elevation"):
        road = _ElevationFunction(road)
    u = interval_mean_velocities(road, t, np.asarray(system.tire_x, dtype=float) / speed)
    if not np.all(np.isfinite(u)):
        raise InputError("road", "elevation", "finite elevations for every sample time")
    return u


@dataclass(frozen=True)
class _ElevationFunction:
    elevation: Callable[[np.ndarray], np.ndarray]


def time_grid(duration: float, dt: float) -> np.ndarray:
    """Sample times 0, dt, ..., duration (s)."""
    if not (np.isfinite(duration) and duration > 0):
        raise InputError("duration", duration, "a finite duration > 0 s")
    if not (np.isfinite(dt) and 0 < dt <= duration):
        raise InputError("dt", dt, f"a sample interval in (0, {duration}] s")
    n = int(round(duration / dt))
    return np.linspace(0.0, n * dt, n + 1)


#: Intervals integrated per call into CasADi (one progress update each).
CHUNK = 2000


def _chunk_function(model: CompiledModel, n: int, dt: float, rtol: float, atol: float, max_step: float | None) -> ca.Function:
    """``n`` chained one-interval CVODES solves (cached on the model)."""
    key = (n, dt, rtol, atol, max_step)
    F = model._integrators.get(key)
    if F is None:
        system = model.system
        X = ca.MX.sym("x", system.nx)
        U = ca.MX.sym("u", system.nu)
        P = ca.MX.sym("p", system.np)
        dae = {"x": X, "u": U, "p": P, "ode": model.ode(X, U, P)}
        opts = {"abstol": atol, "reltol": rtol, "max_num_steps": 100000}
        if max_step:
            opts["max_step_size"] = max_step
        # One interval per CVODES solve, chained by mapaccum: the solver starts
        # afresh at every input change instead of stepping over a discontinuity.
        step = ca.integrator(f"{system.name}_step", "cvodes", dae, 0.0, dt, opts)
        F = step.mapaccum(f"{system.name}_sim{n}", n, ["x0"], ["xf"])
        model._integrators[key] = F
    return F


def integrate(
    model: CompiledModel,
    t: np.ndarray,
    u: np.ndarray,
    x0: np.ndarray,
    p: np.ndarray,
    *,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    max_step: float | None = None,
    progress: Callable[[float], None] | None = None,
) -> tuple[np.ndarray, np.ndarray, dict, float]:
    """Integrate from x0 at t[0] over grid ``t`` with interval inputs ``u``.

    ``progress(fraction)`` is called after every chunk of :data:`CHUNK`
    intervals. Returns (x samples, y samples, solver stats, wall seconds).
    """
    system = model.system
    n = len(t) - 1
    dt = float(t[1] - t[0])
    if not np.allclose(np.diff(t), dt, rtol=1e-9, atol=0):
        raise InputError("t", "grid", "an evenly spaced time grid")
    xs = np.empty((system.nx, n + 1))
    xs[:, 0] = x0
    p_col = np.reshape(p, (-1, 1))
    t0 = time.perf_counter()
    k = 0
    while k < n:
        m = min(CHUNK, n - k)
        F = _chunk_function(model, m, dt, rtol, atol, max_step)
        try:
            r = F(x0=xs[:, k], p=np.tile(p_col, (1, m)), u=u[:, k : k + m])
        except RuntimeError as e:
            raise SolverError(f"CVODES failed on {system.name} after t = {t[k]:.3f} s: {str(e).splitlines()[-1][:300]}") from None
        xs[:, k + 1 : k + m + 1] = np.asarray(r["xf"])
        k += m
        if progress:
            progress(k / n)
    wall = time.perf_counter() - t0
    u_out = np.hstack([u, u[:, -1:]]) if n else np.zeros((system.nu, 1))
    ys = np.asarray(model.out.map(n + 1)(xs, u_out, np.tile(p_col, (1, n + 1))))
    return xs, ys, {"intervals": n, "solver": "cvodes (BDF, Newton, restarted per interval)"}, wall


def simulate(
    model: CompiledModel,
    road: Road | Callable[[np.ndarray], np.ndarray],
    *,
    speed: float,
    duration: float,
    dt: float = 1e-3,
    p: np.ndarray | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    progress: Callable[[float], None] | None = None,
) -> SimulationResult:
    """Drive ``model`` at ``speed`` (m/s) for ``duration`` (s) over a road.

    Starts at rest in static equilibrium for parameters ``p`` (defaults if
    None). ``road`` (a Road, or a function elevation(t) under the front axle,
    m) must be 0 while the vehicle stands still.
    """
    system = model.system
    eq = solve_equilibrium(system, p)
    t = time_grid(duration, dt)
    u = road_inputs(system, road, t, speed)
    x, y, stats, wall = integrate(model, t, u, eq.x, eq.p, rtol=rtol, atol=atol, progress=progress)
    return SimulationResult(system, t, x, y, u, eq.p, eq, stats, wall, model.backend)
