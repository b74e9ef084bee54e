"""The tight-tolerance reference run, checked by scipy's Radau over a window with every axle on the road.

The benchmarks' reference is the compiled CVODES path at rtol 1e-10 / atol
1e-12 (benchmarks/paths.py REFERENCE_TOL), started from rest at the static
equilibrium on the seeded average road. Its check from rest covers the first
60 ms only (tests/benchmarks/test_paths_agree.py), before the rear axles reach
the road. Here scipy's Radau (crane_model.reference, analytic Jacobian, an
independent integrator on the same held interval inputs) restarts from the
reference's own state once the last axle has been on the road for a while
and must reproduce the reference's tire forces to 1e-6 of each static load
over the window (they agree to ~1e-9). Radau in Python through the kHz pin
and plunger modes is slow: the windows are 20 and 10 ms.
"""

from __future__ import annotations

import numpy as np
import pytest

from codegen import compile_system
from crane_model.equilibrium import solve_equilibrium
from crane_model.reference import integrate_scipy
from crane_model.roads.spec import make_road
from crane_model.simulate import integrate, road_inputs, time_grid

REFERENCE_TOL = (1e-10, 1e-12)
DT = 1e-3


def quarter_truck():
    from crane_model.studies.quarter_truck import (
        QuarterTruckCase,
        build_quarter_truck,
        case_overrides,
    )

    s = build_quarter_truck("hydro-pneumatic")
    return s, s.parameter_vector(case_overrides(s, QuarterTruckCase("hydro-pneumatic")))


def gmk6250():
    from crane_model.vehicles import build_vehicle, load_config

    v = build_vehicle(load_config("telescoping-gmk6250"))
    return v.system, v.parameter_vector()


@pytest.mark.parametrize(
    "make,speed,window_start_s,n",
    [(quarter_truck, 20.0, 0.10, 20), (gmk6250, 40.0, 0.54, 10)],
    ids=["quarter_truck_hydro_pneumatic", "telescoping-gmk6250"],
)
def test_reference_agrees_with_radau_with_every_axle_on_the_road(make, speed, window_start_s, n):
    s, p = make()
    eq = solve_equilibrium(s, p)
    k = int(round(window_start_s / DT))
    duration = (k + n) * DT
    t = time_grid(duration, DT)
    road = make_road("average", speed=speed, duration=duration, seed=1, start_time=0.0)
    u = road_inputs(s, road, t, speed)
    last_on = max(s.tire_x) / speed
    assert t[k] > last_on + 0.01, (t[k], last_on)  # the rear axle is on the road before the window opens
    assert np.all(np.any(u[:, k : k + n] != 0, axis=1))  # every tire is fed road in the window
    sol = integrate(compile_system(s), t, u, eq.x, eq.p, rtol=REFERENCE_TOL[0], atol=REFERENCE_TOL[1])
    x, y = sol.x, sol.y
    _, yr = integrate_scipy(s, t[k : k + n + 1], u[:, k : k + n], x[:, k], eq.p, method="Radau", rtol=1e-8, atol=1e-11)
    idx = list(s.tire_outputs)
    # the last sample of a window uses the window's last input (the long run uses the next one)
    err = np.max(np.abs(yr[idx][:, :n] - y[idx][:, k : k + n]), axis=1) / eq.tire_forces
    assert np.all(err < 1e-6), err
    # the rear tire's force really moves in the window (road under it, not only body motion)
    assert np.ptp(y[idx[-1], k : k + n]) > 0.01 * eq.tire_forces[-1]
