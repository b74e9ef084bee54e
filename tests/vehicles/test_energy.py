"""Energy of the assembled vehicle is conserved without damping: carrier, pins, boom, dolly and suspensions couple consistently."""

from __future__ import annotations

import numpy as np
import pytest
from vehicle_fixtures import preset

from codegen.model import compile_system
from crane_model.equilibrium import solve_equilibrium
from crane_model.linear import linearize, modes
from crane_model.simulate import integrate, time_grid

#: Damping parameters (local names) set to zero; fluid viscosity 0 makes R_f = 0.
DAMPING = ("b_t", "b_s", "b_m", "b_ab", "mu", "zeta")


@pytest.mark.parametrize("name", ["lattice-8470", "telescoping-gmk6250", "truck-semi-wbm"])
def test_energy_conserved_without_damping(name):
    v = preset(name)
    s = v.system
    over = {n: 0.0 for n in s.parameter_names if n.split(".")[-1] in DAMPING}
    p = s.parameter_vector({**v.parameters, **over})
    eq = solve_equilibrium(s, p)
    lin = linearize(s, eq)
    sprung = sorted((m for m in modes(lin) if 0.5 < m.freq_hz < 5.0), key=lambda m: m.freq_hz)
    pos = [i for i, st in enumerate(s.states) if st.unit == "m" and st.kind == "position"]
    full = np.zeros(s.nx, dtype=complex)
    full[lin.vehicle] = sprung[0].shape
    k = pos[int(np.argmax(np.abs(full[pos])))]
    shape = np.real(full * np.conj(full[k]) / abs(full[k]))  # phase: positions at their extreme, velocities ~ 0
    x0 = eq.x + 1e-3 * shape / np.max(np.abs(shape[pos]))  # 1 mm of the first sprung mode
    t = time_grid(0.5, 5e-3)
    x = integrate(compile_system(s), t, np.zeros((s.nu, len(t) - 1)), x0, eq.p, rtol=1e-9, atol=1e-12).x
    E = s.energy_function()
    e = np.array([float(E(x[:, k], np.zeros(s.nu), eq.p)) for k in range(0, len(t), 20)])
    e_eq = float(E(eq.x, np.zeros(s.nu), eq.p))
    excess = e[0] - e_eq
    assert excess > 0
    assert np.max(np.abs(e - e[0])) < 1e-5 * excess
    # and it did move: the mode oscillates
    assert np.ptp(x[pos[0]]) > 1e-6


@pytest.mark.parametrize("name", ["lattice-8470", "truck-semi"])
def test_energy_conserved_with_walking_beam_pitch_excited(name):
    """Undamped vehicle, every walking beam pitched 2 mrad (alternate signs): energy stays to 1e-6 of the excess.

    The beams' pitch modes (about 10 Hz, the tires their only springs) hold the
    energy put in; the pin springs do not see a pure pitch, so the start is
    consistent. Energy and dynamics must use the same pitch inertia.
    """
    v = preset(name)
    s = v.system
    over = {n: 0.0 for n in s.parameter_names if n.split(".")[-1] in DAMPING}
    eq = solve_equilibrium(s, s.parameter_vector({**v.parameters, **over}))
    beams = [c.name for c in s.components if "walking-beam" in c.kind]
    assert len(beams) == 2
    x0 = eq.x.copy()
    for j, b in enumerate(beams):
        x0[s.state_index(f"{b}.theta")] += 2e-3 * (-1) ** j
    t = time_grid(0.3, 1e-3)
    run = integrate(compile_system(s), t, np.zeros((s.nu, len(t) - 1)), x0, eq.p, rtol=1e-11, atol=1e-13)
    x, y = run.x, run.y
    E = s.energy_function()
    e = np.array([float(E(x[:, k], np.zeros(s.nu), eq.p)) for k in range(0, len(t), 5)])
    excess = e[0] - float(E(eq.x, np.zeros(s.nu), eq.p))
    # closed form of what was put in: sum over beams of 2 k_t (L/2)^2 theta^2 / 2 (k_t per axle, both tires)
    put_in = sum(eq.p[s.parameter_index(f"{b}.k_t")] * (eq.p[s.parameter_index(f"{b}.L")] / 2) ** 2 * 4e-6 for b in beams)
    np.testing.assert_allclose(excess, put_in, rtol=1e-6)
    assert y[list(s.tire_outputs)].min() > 0
    assert np.max(np.abs(e - e[0])) < 1e-6 * excess
    for b in beams:
        assert np.ptp(x[s.state_index(f"{b}.theta")]) > 3.9e-3
