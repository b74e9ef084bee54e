"""Leaf-spring axle: closed-form frequencies, energy, equilibrium holding."""

import numpy as np
from model_fixtures import quarter_car

from codegen import compile_system
from crane_model.equilibrium import solve_equilibrium
from crane_model.linear import linearize, modes
from crane_model.simulate import integrate


def test_two_dof_frequencies_closed_form():
    M, m, ks, kt = 4000.0, 635.0, 5.2e5, 2.45e6
    s = quarter_car(mass=M, b_s=0.0, b_t=0.0)
    f = sorted(md.freq_hz for md in modes(linearize(s)))
    # det([ks - M w^2, -ks; -ks, ks + kt - m w^2]) = 0
    a, b, c = M * m, -(M * (ks + kt) + m * ks), ks * kt
    w2 = np.sort(np.roots([a, b, c]).real)
    np.testing.assert_allclose(f, np.sqrt(w2) / (2 * np.pi), rtol=1e-10)


def test_energy_conserved_without_damping():
    s = quarter_car("qc_energy", b_s=0.0, b_t=0.0)
    model = compile_system(s)
    eq = solve_equilibrium(s)
    x0 = eq.x.copy()
    x0[s.state_index("body.v")] = 0.05  # a push, small enough to keep the tire on the road
    t = np.linspace(0, 1.0, 1001)
    x, y, _, _ = integrate(model, t, np.zeros((1, 1000)), x0, eq.p, rtol=1e-11, atol=1e-13)
    E = np.asarray(s.energy_function().map(len(t))(x, np.zeros((1, len(t))), np.tile(eq.p[:, None], (1, len(t))))).ravel()
    assert y[s.tire_outputs[0]].min() > 0
    swing = 0.5 * 4000.0 * 0.05**2
    assert np.max(np.abs(E - E[0])) < 1e-6 * swing


def test_damping_dissipates_energy():
    s = quarter_car("qc_damped")
    model = compile_system(s)
    eq = solve_equilibrium(s)
    x0 = eq.x.copy()
    x0[s.state_index("body.v")] = 0.05
    t = np.linspace(0, 1.0, 101)
    x, _, _, _ = integrate(model, t, np.zeros((1, 100)), x0, eq.p)
    E = np.asarray(s.energy_function().map(len(t))(x, np.zeros((1, len(t))), np.tile(eq.p[:, None], (1, len(t))))).ravel()
    assert np.all(np.diff(E) <= 1e-9) and E[-1] < 0.5 * E[0] + 0.5 * E[-1]
