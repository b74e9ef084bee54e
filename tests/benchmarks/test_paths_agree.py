"""The benchmark compares equal answers: every path agrees with the reference (not timed).

benchmarks/run.py times the compiled, interpreter and scipy paths at the
tolerances of benchmarks.workloads.TOLERANCES and claims each is within
ACCURACY (1e-3 of the static tire load) of the reference run. Here, on short
runs of the same workloads (same road, grid, equilibrium):

* the reference (compiled CVODES, rtol 1e-10) agrees with an independent
  integrator (scipy Radau, analytic Jacobian) far below ACCURACY;
* every path at its stated tolerances is within ACCURACY of the reference.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.paths import REFERENCE_TOL, NumpySystem, max_rel_error, run_cvodes, run_scipy  # noqa: E402
from benchmarks.workloads import ACCURACY, TOLERANCES, _problem  # noqa: E402
from codegen import compile_system  # noqa: E402


def quarter_truck():
    from crane_model.studies.quarter_truck import QuarterTruckCase, build_quarter_truck, case_overrides

    s = build_quarter_truck("hydro-pneumatic")
    return s, s.parameter_vector(case_overrides(s, QuarterTruckCase("hydro-pneumatic")))


def gmk6250():
    vehicles = pytest.importorskip("crane_model.vehicles")
    v = vehicles.build_vehicle(vehicles.load_config("telescoping-gmk6250"))
    return v.system, v.parameter_vector()


@pytest.fixture(scope="module")
def qt_problem():
    s, p = quarter_truck()
    eq, t, u = _problem(s, p, 0.12)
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


@pytest.mark.parametrize("path", ["compiled", "interpreter", "scipy"])
def test_quarter_truck_paths_within_accuracy(qt_problem, path):
    s, model, eq, t, u, ref = qt_problem
    rtol, atol = TOLERANCES["a"][path]
    if path == "scipy":
        run = run_scipy(s, t, u, eq.x, eq.p, rtol, atol)
    else:
        m = model if path == "compiled" else compile_system(s, backend="interpreter")
        run = run_cvodes(m, t, u, eq.x, eq.p, rtol, atol, path)
    err = max_rel_error(run.tire_forces, ref.tire_forces, eq.tire_forces)
    assert err <= ACCURACY, (path, err)


def test_gmk6250_paths_within_accuracy():
    s, p = gmk6250()
    eq, t, u = _problem(s, p, 0.05)
    model = compile_system(s)
    ref = run_cvodes(model, t, u, eq.x, eq.p, *REFERENCE_TOL, "reference")
    tol = TOLERANCES["b"]
    runs = {
        "compiled": run_cvodes(model, t, u, eq.x, eq.p, *tol["compiled"], "compiled"),
        "interpreter": run_cvodes(compile_system(s, backend="interpreter"), t, u, eq.x, eq.p, *tol["interpreter"], "interpreter"),
        "scipy": run_scipy(s, t, u, eq.x, eq.p, *tol["scipy"], numpy_system=NumpySystem.of(s)),
    }
    for name, run in runs.items():
        err = max_rel_error(run.tire_forces, ref.tire_forces, eq.tire_forces)
        assert err <= ACCURACY, (name, err)
    assert np.ptp(ref.tire_forces[0]) > 0.001 * eq.tire_forces[0]
