"""Spectral optimisation: exact gradients of objectives and constraints, the optimum's optimality, CRN time-domain errors."""

import numpy as np
import pytest

from crane_model.core.errors import InputError
from crane_model.spectral import spectral_statistics
from crane_model.spectral.optimize import make_problem, optimise
from crane_model.spectral.sensitivity import spectral_gradient
from crane_model.spectral.time_domain import paired_difference, time_sensitivities
from crane_model.studies.quarter_truck import (
    QuarterTruckCase,
    build_quarter_truck,
    case_overrides,
)

V = 20.0


def _qt(susp):
    system = build_quarter_truck(susp)
    return system, system.parameter_vector(case_overrides(system, QuarterTruckCase(susp)))


def _fd_check(prob, rel=1e-4):
    """Objective and every constraint's gradient against central differences (grid held fixed)."""
    x0 = np.array([v.start for v in prob.variables])
    ev = prob.evaluate(x0)
    for k, x in enumerate(x0):
        h = 1e-4 * abs(x)
        up, dn = x0.copy(), x0.copy()
        up[k] += h
        dn[k] -= h
        eu, ed = prob.evaluate(up), prob.evaluate(dn)
        fd = (eu.objective - ed.objective) / (2 * h)
        assert ev.d_objective[k] == pytest.approx(fd, rel=rel, abs=1e-6 * abs(ev.objective / x)), prob.variables[k].name
        fdc = (eu.constraints - ed.constraints) / (2 * h)
        scale = np.maximum(np.abs(fdc), 1e-6 / abs(x))
        assert np.all(np.abs(ev.d_constraints[:, k] - fdc) <= rel * scale), (prob.variables[k].name, ev.d_constraints[:, k], fdc)
    return ev


def test_gas_constraints_and_absolute_damage_gradients_match_central_differences():
    system, p = _qt("hydro-pneumatic")
    base = spectral_statistics(system, p, "average", speed=V)
    prob = make_problem(system, p, "average", speed=V, vary=["tandem.D", "tandem.V_s"], objective="damage",
                        constraints=["stroke:tandem=0.05:0.01", "pressure:tandem=1e5:2e7", "liftoff=0.01"])
    prob.grid = base.grid
    prob._cache.clear()
    ev = _fd_check(prob)
    assert ev.constraints.size == 1 + 2 + 2  # stroke; pressure low/high; lift-off per tire


def test_spring_deflection_and_tied_parameters_gradients_match_central_differences():
    system, p = _qt("leaf-spring")
    base = spectral_statistics(system, p, "average", speed=V)
    prob = make_problem(system, p, "average", speed=V, vary=["axle_1.k_s,axle_2.k_s", "axle_1.b_s"], objective="dlc:1",
                        constraints=["deflection:axle_1=0.01:0.2", "stroke:axle_2=0.04:0.05"])
    prob.grid = base.grid
    prob._cache.clear()
    _fd_check(prob)
    # a tied variable moves both parameters
    q = prob.parameters_at(np.array([1.5 * prob.variables[0].start, prob.variables[1].start]))
    assert q[system.parameter_index("axle_1.k_s")] == q[system.parameter_index("axle_2.k_s")] == 1.5 * p[system.parameter_index("axle_1.k_s")]


def test_absolute_damage_is_not_lowered_by_shifting_static_load():
    """At the baseline the absolute damage equals the relative one; its derivative keeps the baseline's sum P^n fixed."""
    system, p = _qt("leaf-spring")
    prob = make_problem(system, p, "average", speed=V, vary=["axle_1.k_s"], objective="damage")
    ev = prob.evaluate(np.array([prob.variables[0].start]))
    g = spectral_gradient(system, p, "average", speed=V, parameters=["axle_1.k_s"])
    rel, _ = g.metric("damage")
    assert ev.objective == pytest.approx(np.mean(rel[:2]), rel=1e-12)


def test_optimum_meets_first_order_conditions_and_improves():
    """Damping of the hydro-pneumatic line: the optimum is interior or at a bound with the gradient pointing out."""
    system, p = _qt("hydro-pneumatic")
    prob = make_problem(system, p, "average", speed=V, vary=["tandem.D=0.004:0.03", "tandem.V_s"], objective="dlc")
    res = optimise(prob)
    assert res.converged and res.objective_best < res.objective_start
    ev = prob.evaluate(res.best)
    span = res.upper - res.lower
    for k in range(len(res.best)):
        u = (res.best[k] - res.lower[k]) / span[k]
        gk = ev.d_objective[k] * span[k] / ev.objective
        if u < 1e-6:
            assert gk > 0
        elif u > 1 - 1e-6:
            assert gk < 0
        else:
            assert abs(gk) < 1e-3, (res.names[k], gk)


@pytest.mark.parametrize("vary, match", [
    (["tandem.no_such"], "no_such"),
    (["tandem.C"], "derived"),
    (["tandem.D=0.02:0.01"], "LO < HI"),
    (["tandem.D=0.03:0.05"], "start"),
])
def test_bad_variables_are_named(vary, match):
    system, p = _qt("hydro-pneumatic")
    with pytest.raises(InputError, match=match):
        make_problem(system, p, "average", speed=V, vary=vary, objective="dlc")


def test_infeasible_constraints_are_an_input_error():
    system, p = _qt("leaf-spring")
    prob = make_problem(system, p, "average", speed=V, vary=["axle_1.k_s"], objective="dlc", constraints=["deflection:axle_1=3:4"])
    with pytest.raises(InputError, match="feasible"):
        optimise(prob)


def test_paired_interval_covers_known_difference():
    rng = np.random.default_rng(3)
    a = rng.normal(10, 1, 12)
    pd = paired_difference(a, a - 0.5 + rng.normal(0, 0.01, 12))
    lo, hi = pd.ci95
    assert lo < -0.5 < hi and hi - lo < 0.05 and pd.summary()["significant"]


def test_time_domain_sensitivity_agrees_with_the_exact_spectral_derivative_within_its_error():
    """Air-ride quarter truck (no lift-off): CRN central differences over seeded roads against the AD derivative."""
    system = build_quarter_truck("air-ride")
    p = system.default_parameters()
    name = "sprung.M"
    td = time_sensitivities(system, p, "average", speed=V, parameters=[name], metric="dlc", rows=[0], seeds=range(1, 5),
                            duration=8.0, rel_step=0.05)[0]
    _, deriv = spectral_gradient(system, p, "average", speed=V, parameters=[name]).metric("dlc")
    assert td.stderr > 0
    assert abs(td.derivative - deriv[0, 0]) < 3.0 * td.stderr + 0.02 * abs(deriv[0, 0]), (td.derivative, td.stderr, deriv[0, 0])
    assert td.elasticity_stderr < 0.15  # common random numbers: 4 short seeds already rank the parameter


def test_iteration_limit_reports_not_converged_with_the_best_point():
    from crane_model.commands.optimize import markdown

    system, p = _qt("hydro-pneumatic")
    prob = make_problem(system, p, "average", speed=V, vary=["tandem.D=0.004:0.03", "tandem.V_s"], objective="dlc")
    res = optimise(prob, max_iter=1)
    assert not res.converged and res.feasible
    assert res.objective_best <= res.objective_start
    assert res.objective_best == pytest.approx(prob.evaluate(res.best).objective, rel=1e-12)
    report = {"target": "qt", "objective": "dlc", "road": "average", "speed_m_s": V, "optimiser": "SLSQP",
              "converged": res.converged, "message": res.message, "iterations": res.iterations, "evaluations": res.evaluations,
              "spectral_wall_s": res.wall_s, "variables": [], "constraints": [],
              "spectral": {"baseline": {"objective": res.objective_start}, "optimum": {"objective": res.objective_best},
                           "relative_change": res.objective_best / res.objective_start - 1}}
    assert "NOT converged: the best feasible point found is given" in markdown(report)
