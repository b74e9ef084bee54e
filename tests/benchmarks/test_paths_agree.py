"""The benchmark compares equal answers: every path agrees with the reference (not timed).

benchmarks/run.py times the compiled, interpreter and scipy paths at the
tolerances of benchmarks.workloads.TOLERANCES and claims each is within
ACCURACY (1e-3 of the static tire load) of the reference run. Here, on short
runs of the same workloads (same road, grid, equilibrium):

* the reference (compiled CVODES, rtol 1e-10) agrees with an independent
  integrator (scipy Radau, analytic Jacobian) far below ACCURACY;
* every path at its stated tolerances is within ACCURACY of the reference, on
  a steady-state window (every axle on the road) started from the reference
  state, where a too-loose tolerance shows first (scipy BDF at rtol 1e-4 misses
  by 1.4e-3 there while it passes from rest), and the compiled path also over
  the whole run.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.paths import REFERENCE_TOL, max_rel_error, run_cvodes, run_scipy
from benchmarks.workloads import ACCURACY, TOLERANCES, _problem
from codegen import compile_system


def quarter_truck():
    from crane_model.studies.quarter_truck import (
        QuarterTruckCase,
        build_quarter_truck,
        case_overrides,
    )

    s = build_quarter_truck("hydro-pneumatic")
    return s, s.parameter_vector(case_overrides(s, QuarterTruckCase("hydro-pneumatic")))


def gmk6250():
    vehicles = pytest.importorskip("crane_model.vehicles")
    v = vehicles.build_vehicle(vehicles.load_config("telescoping-gmk6250"))
    return v.system, v.parameter_vector()


def window_error(system, eq, t, u, ref, path, tol, k, n, model=None):
    """Max tire-force error of ``path`` over intervals k..k+n, started from the reference state at t_k."""
    tt, uu, x0 = t[k : k + n + 1], u[:, k : k + n], ref.x[:, k]
    if path == "scipy":
        run = run_scipy(system, tt, uu, x0, eq.p, *tol)
    else:
        m = model if path == "compiled" else compile_system(system, backend="interpreter")
        run = run_cvodes(m, tt, uu, x0, eq.p, *tol, path)
    # the last sample of a window uses the window's last input (the next one in the long run)
    return max_rel_error(run.tire_forces[:, :n], ref.tire_forces[:, k : k + n], eq.tire_forces)


@pytest.fixture(scope="module")
def qt_problem():
    s, p = quarter_truck()
    eq, t, u = _problem(s, p, 0.4)
    model = compile_system(s)
    ref = run_cvodes(model, t, u, eq.x, eq.p, *REFERENCE_TOL, "reference")
    return s, model, eq, t, u, ref


def test_reference_agrees_with_independent_radau(qt_problem):
    s, model, eq, t, u, ref = qt_problem
    n = 60  # first 60 ms: Radau at rtol 1e-9 is slow in Python
    rad = run_scipy(s, t[: n + 1], u[:, :n], eq.x, eq.p, 1e-9, 1e-12, method="Radau")
    err = max_rel_error(rad.tire_forces[:, :n], ref.tire_forces[:, :n], eq.tire_forces)
    assert err < 1e-6, err
    assert np.ptp(ref.tire_forces[0]) > 0.01 * eq.tire_forces[0]  # the road really excites it


def test_quarter_truck_compiled_whole_run_within_accuracy(qt_problem):
    s, model, eq, t, u, ref = qt_problem
    run = run_cvodes(model, t, u, eq.x, eq.p, *TOLERANCES["a"]["compiled"], "compiled")
    assert max_rel_error(run.tire_forces, ref.tire_forces, eq.tire_forces) <= ACCURACY


@pytest.mark.parametrize("path", ["compiled", "interpreter", "scipy"])
def test_quarter_truck_paths_within_accuracy(qt_problem, path):
    # steady state (both axles on the road since 0.076 s), where loose tolerances fail first
    s, model, eq, t, u, ref = qt_problem
    err = window_error(s, eq, t, u, ref, path, TOLERANCES["a"][path], 300, 80, model)
    assert err <= ACCURACY, (path, err)


def test_gmk6250_paths_within_accuracy():
    s, p = gmk6250()
    eq, t, u = _problem(s, p, 0.95)  # every axle is on the road after 17.3 m / 20 m/s = 0.86 s
    model = compile_system(s)
    ref = run_cvodes(model, t, u, eq.x, eq.p, *REFERENCE_TOL, "reference")
    for path in ("compiled", "interpreter", "scipy"):
        err = window_error(s, eq, t, u, ref, path, TOLERANCES["b"][path], 900, 40, model)
        assert err <= ACCURACY, (path, err)
    assert np.ptp(ref.tire_forces[-1, 900:]) > 0.001 * eq.tire_forces[-1]


def test_gmk6250_exact_joints_path_within_accuracy_of_its_reference():
    import dataclasses

    vehicles = pytest.importorskip("crane_model.vehicles")
    v = vehicles.build_vehicle(dataclasses.replace(vehicles.load_config("telescoping-gmk6250"), joints="exact"))
    s, p = v.system, v.parameter_vector()
    eq, t, u = _problem(s, p, 1.5)
    model = compile_system(s)
    ref = run_cvodes(model, t, u, eq.x, eq.p, *REFERENCE_TOL, "reference")
    run = run_cvodes(model, t, u, eq.x, eq.p, *TOLERANCES["b"]["compiled_exact"], "compiled_exact")
    assert max_rel_error(run.tire_forces, ref.tire_forces, eq.tire_forces) <= ACCURACY
    assert np.ptp(ref.tire_forces[-1, 900:]) > 0.01 * eq.tire_forces[-1]


def test_quarter_truck_exact_joints_path_within_accuracy_of_its_reference():
    from crane_model.studies.quarter_truck import (
        QuarterTruckCase,
        build_quarter_truck,
        case_overrides,
    )

    s = build_quarter_truck("hydro-pneumatic", "exact")
    eq, t, u = _problem(s, s.parameter_vector(case_overrides(s, QuarterTruckCase("hydro-pneumatic"))), 2.0)
    model = compile_system(s)
    ref = run_cvodes(model, t, u, eq.x, eq.p, *REFERENCE_TOL, "reference")
    run = run_cvodes(model, t, u, eq.x, eq.p, *TOLERANCES["a"]["compiled_exact"], "compiled_exact")
    assert max_rel_error(run.tire_forces, ref.tire_forces, eq.tire_forces) <= ACCURACY
