"""The boom tool: summary contents, CLI output and errors."""

import json

import numpy as np
import pytest

from crane_model.boom.fe_model import BeamElement, BoomFE
from crane_model.boom.modal import modal_reduce
from crane_model.boom.statics import support_forces
from crane_model.commands.boom import run, summary

KEYS = {"mass_kg", "free_free_hz", "supported_hz", "support_forces_N", "nodes_m", "elements", "tip_mass_kg",
        "tip_node", "carrier_node", "dolly_node", "pins"}


@pytest.mark.parametrize("name", ["lattice-8470", "telescoping-tm9120"])
def test_json_output(name, capsys):
    assert run([name, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert KEYS <= set(data)
    assert set(data["support_forces_N"]) == {"carrier_pin", "dolly"}
    assert set(data["elements"][0]) == {"nodes", "A1", "A2", "I1", "I2", "E", "rho"}
    assert len(data["free_free_hz"]) >= 3 and data["supported_hz"][0] < data["free_free_hz"][0]


def test_summary_rebuilds_the_model(preset):
    boom = preset("telescoping-tm9120")
    data = json.loads(json.dumps(summary(boom, modal_reduce(boom))))
    rebuilt = BoomFE(
        nodes_m=data["nodes_m"],
        elements=[BeamElement(*e["nodes"], e["A1"], e["A2"], e["I1"], e["I2"], e["E"], e["rho"]) for e in data["elements"]],
        tip_mass_kg=data["tip_mass_kg"], tip_node=data["tip_node"], carrier_node=data["carrier_node"],
        dolly_node=data["dolly_node"], pins=[tuple(p) for p in data["pins"]],
    )
    np.testing.assert_allclose(rebuilt.M, boom.M)
    np.testing.assert_allclose(rebuilt.K, boom.K)
    assert data["mass_kg"] == pytest.approx(rebuilt.mass_kg)
    assert data["support_forces_N"]["dolly"] == pytest.approx(support_forces(rebuilt)["dolly"])


def test_table_and_plot(tmp_path, capsys):
    png = tmp_path / "modes.png"
    assert run(["telescoping-gmk6250", "--plot", str(png), "--cutoff", "30", "--elements", "30"]) == 0
    out = capsys.readouterr().out
    assert "supported bending" in out and "support force dolly" in out
    assert png.stat().st_size > 10_000


def test_rigid_flag(capsys):
    assert run(["lattice-8470", "--json", "--rigid"]) == 0
    assert json.loads(capsys.readouterr().out)["modal"]["n_modes"] == 2


@pytest.mark.parametrize("argv", [["no-such-boom"], ["lattice-8470", "--cutoff", "x"], ["lattice-8470", "--elements", "0"], []])
def test_bad_input_is_one_error_line(argv, capsys):
    assert run(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1


def test_bad_file_names_the_field(tmp_path, capsys):
    path = tmp_path / "b.toml"
    path.write_text(
        'kind = "boom"\nschema_version = 1\ntype = "lattice"\n[geometry]\nfront_taper_m = 6.1\nrear_taper_m = 9.1\n'
        'dolly_m = 30.0\n[sections.front]\narea_m2 = -1\ninertia_m4 = 1e-3\n[sections.middle]\narea_m2 = 0.02\n'
        'inertia_m4 = 1e-2\n[sections.rear]\narea_m2 = 0.02\ninertia_m4 = 1e-3\n'
    )
    assert run([str(path)]) == 2
    assert "sections.front.area_m2" in capsys.readouterr().err
