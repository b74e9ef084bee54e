"""Energy shares per part for every mode of the linearised vehicle (crane-sim modes)."""

import functools
import json
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from crane_model.linear import energy_partition, linearize, mode_energy_shares, modes
from crane_model.vehicles import build_vehicle, load_config

ROOT = Path(__file__).resolve().parents[2]


@functools.cache
def lattice():
    v = build_vehicle(load_config("lattice-8470"))
    lin = linearize(v.system, p=v.parameter_vector())
    return v, lin, energy_partition(lin)


def test_partition_is_the_whole_linearised_energy():
    """The part blocks add up to the Hessian of the system's total energy at equilibrium (nothing lost or counted twice)."""
    v, lin, part = lattice()
    s = v.system
    H = np.asarray(ca.Function("h", [s.x, s.u, s.p], [ca.hessian(s.energy, s.x)[0]])(lin.equilibrium.x, np.zeros(s.nu), lin.equilibrium.p))
    H = H[np.ix_(lin.vehicle, lin.vehicle)]
    np.testing.assert_allclose((part.kinetic + part.potential).sum(axis=0), H, rtol=0, atol=1e-9 * np.abs(H).max())
    assert {"carrier", "dolly", "boom", "carrier_1", "carrier_1.tires", "dolly_3.tires", "carrier_pin"} <= set(part.parts)


def test_every_mode_shares_sum_to_one_and_kinetic_equals_potential():
    """Shares add to 1; for each oscillatory mode the kinetic total equals the potential total
    (lambda^2 m + lambda c + k = 0 with real m, c, k gives |lambda|^2 m = k): fails if a part's block is wrong."""
    _, lin, part = lattice()
    ms = [m for m in modes(lin) if m.freq_hz > 1e-6]
    assert len(ms) == 15
    for m in ms:
        sh = mode_energy_shares(part, m.shape)
        kin, pot = sum(sh["kinetic"].values()), sum(sh["potential"].values())
        assert kin + pot == pytest.approx(1.0, abs=1e-12)
        if abs(m.eigenvalue.imag) > 1e-6:
            assert kin == pytest.approx(0.5, abs=1e-6)
        assert min(sh["kinetic"].values()) >= -1e-9 and min(sh["potential"].values()) >= -1e-6


def test_the_995_hz_mode_is_front_walking_beam_pitch():
    """Closed form: beam pitch on its tires sqrt(2 k_t (L/2)^2 / I_b) = 9.95 Hz (Table F.1, k_t per axle); its energy is
    the front beam's kinetic and its tires' strain, no boom."""
    k_t, L, I_b = 2.45e6, 1.52, 724.0
    f_closed = np.sqrt(2 * k_t * (L / 2) ** 2 / I_b) / (2 * np.pi)
    assert f_closed == pytest.approx(9.95, abs=0.01)
    _, lin, part = lattice()
    m = min((m for m in modes(lin) if m.freq_hz > 1e-6), key=lambda m: abs(m.freq_hz - f_closed))
    assert m.freq_hz == pytest.approx(f_closed, rel=0.005)
    sh = mode_energy_shares(part, m.shape)
    assert max(sh["kinetic"], key=sh["kinetic"].get) == "carrier_1"
    assert sh["kinetic"]["carrier_1"] + sh["potential"]["carrier_1.tires"] > 0.95
    assert sh["kinetic"]["boom"] + sh["potential"]["boom"] < 0.01


def test_console_modes_json_and_freq_file(tmp_path):
    freq = tmp_path / "modes.tsv"
    out = subprocess.run([sys.executable, "-m", "crane_model.cli", "modes", "lattice-8470", "--json", "--freq-file", str(freq)],
                         capture_output=True, text=True, cwd=ROOT, check=False)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert len(data["modes"]) == 15 and "carrier_1" in data["energy_parts"]
    for m in data["modes"]:
        assert sum(m["kinetic"].values()) + sum(m["potential"].values()) == pytest.approx(1.0, abs=1e-9)
    beam = min(data["modes"], key=lambda m: abs(m["freq_hz"] - 9.95))
    assert beam["part"] == "carrier_1" and beam["freq_hz"] == pytest.approx(9.95, abs=0.01)
    bending = [m for m in data["modes"] if m["potential"]["boom"] > 0.4]  # boom bending strain dominates
    assert bending and all(m["freq_hz"] > 12 for m in bending)
    rows = [r.split("\t") for r in freq.read_text().splitlines()]
    head = rows[0]
    assert head[:4] == ["mode", "freq_hz", "damping_ratio", "part"] and len(rows) == 16
    share_cols = [i for i, h in enumerate(head) if h.startswith(("kinetic:", "potential:"))]
    for r in rows[1:]:
        assert sum(float(r[i]) for i in share_cols) == pytest.approx(1.0, abs=1e-5)
