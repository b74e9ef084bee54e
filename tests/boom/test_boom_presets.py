"""Shipped presets and user boom files: masses, geometry, error reporting."""

import tomllib

import numpy as np
import pytest

from crane_model.boom.fe_model import BeamElement, BoomFE
from crane_model.boom.presets import (
    PRESET_DIR,
    BoomDataError,
    boom_from_dict,
    boom_preset_names,
    load_boom,
)
from crane_model.boom.telescoping import Sleeve, telescoping_boom
from crane_model.core.errors import InputError


def doc(name):
    with (PRESET_DIR / f"{name}.toml").open("rb") as fh:
        return tomllib.load(fh)


def test_preset_names():
    assert boom_preset_names() == ["lattice-8470", "telescoping-gmk6250", "telescoping-tm9120", "telescoping-tm9120-hg"]


@pytest.mark.parametrize("name", ["lattice-8470", "telescoping-tm9120", "telescoping-tm9120-hg", "telescoping-gmk6250"])
def test_every_preset_has_the_schema_header(name):
    d = doc(name)
    assert d["kind"] == "boom" and d["schema_version"] == 1 and d["type"] in ("lattice", "telescoping")


@pytest.mark.parametrize("name,anchor,tol", [
    ("lattice-8470", 3200.0, 0.03), ("telescoping-tm9120", 13000.0, 0.01), ("telescoping-gmk6250", 22000.0, 0.01),
])
def test_masses_match_report_anchors(name, anchor, tol, preset):
    boom = preset(name)
    assert boom.mass_kg == pytest.approx(anchor, rel=tol)
    assert boom.tip_mass_kg == 2080.0
    assert boom.total_mass_kg == pytest.approx(boom.mass_kg + 2080.0)


def test_mass_matrix_carries_the_integral_of_rho_a_and_the_tip_mass(preset):
    boom = preset("lattice-8470")
    heave = np.zeros(boom.n_dof)
    heave[[boom.dof(n, "w") for n in range(boom.n_nodes)]] = 1.0
    integral = 0.0273 * 15.2 * 7850.0  # uniform area over the whole boom
    assert boom.mass_kg == pytest.approx(integral, rel=1e-12)
    assert heave @ boom.M @ heave == pytest.approx(integral + 2080.0, rel=1e-12)
    assert heave @ boom.F_g == pytest.approx(-(integral + 2080.0) * boom.g, rel=1e-12)


def test_lattice_geometry_reading(preset):
    boom = preset("lattice-8470")
    x = boom.nodes_m
    assert x[boom.carrier_node] == 0.0 and boom.carrier_node == 0
    assert x[boom.dolly_node] == pytest.approx(6.93)
    assert x[boom.tip_node] == pytest.approx(15.2) and boom.tip_node == boom.n_nodes - 1
    # deepest section where the tapers meet, 6.1 m from the pin
    joint = [e for e in boom.elements if x[e.j] == pytest.approx(6.1)][0]
    assert joint.I1 + joint.I2 == pytest.approx(0.0109)
    assert boom.elements[0].I1 == pytest.approx(3.28e-4)
    assert boom.elements[-1].I1 + boom.elements[-1].I2 == pytest.approx(3.28e-4)


def test_tm9120_variants_share_the_boom():
    a, b = load_boom("telescoping-tm9120"), load_boom("telescoping-tm9120-hg")
    assert a.nodes_m == b.nodes_m and a.elements == b.elements and a.pins == b.pins


def test_telescoping_layout(preset):
    boom = preset("telescoping-gmk6250")
    x = boom.nodes_m
    assert x[boom.tip_node] == pytest.approx(10.52 + 3.93 + 5 * 0.3)
    assert len(boom.pins) == 2 * 5
    # dolly about 1/3 of the length from the tip (report 7.4)
    assert (x[boom.tip_node] - x[boom.dolly_node]) / x[boom.tip_node] == pytest.approx(1 / 3, abs=0.02)
    for a, b in boom.pins:
        assert boom.dof(a, "w") == boom.dof(b, "w") and boom.dof(a, "theta") != boom.dof(b, "theta")


def test_elements_override():
    assert len(load_boom("lattice-8470", elements=90).elements) > len(load_boom("lattice-8470").elements)


def problems(d):
    with pytest.raises(BoomDataError) as err:
        boom_from_dict(d, "test.toml")
    return {f for f, _, _ in err.value.problems}, str(err.value)


def test_negative_area_names_the_field():
    d = doc("lattice-8470")
    d["sections"]["middle"]["area_m2"] = -0.01
    fields, text = problems(d)
    assert fields == {"sections.middle.area_m2"} and "sections.middle.area_m2" in text


def test_dolly_beyond_tip_names_the_field():
    d = doc("lattice-8470")
    d["geometry"]["dolly_m"] = 16.0
    assert problems(d)[0] == {"geometry.dolly_m"}
    d = doc("telescoping-tm9120")
    d["geometry"]["cantilever_m"] = -1.0
    assert problems(d)[0] == {"geometry.cantilever_m"}


def test_zero_sections():
    d = doc("telescoping-tm9120")
    d["sleeves"] = []
    assert problems(d)[0] == {"sleeves"}
    with pytest.raises(InputError) as err:
        BoomFE(nodes_m=[0.0, 1.0], elements=[], tip_mass_kg=0, tip_node=1, carrier_node=0, dolly_node=1)
    assert err.value.field == "elements"


def test_sleeves_that_do_not_overlap():
    d = doc("telescoping-tm9120")
    d["sleeves"][2]["length_m"] = 0.4  # shorter than its extension: never inside sleeve 1
    fields, text = problems(d)
    assert fields == {"sleeves[2].length_m"} and "overlap" in text
    with pytest.raises(InputError) as err:
        telescoping_boom(span_m=5, cantilever_m=1, extension_m=0.5, sleeves=[Sleeve(0.02, 1e-3), Sleeve(0.02, 1e-3, 9.0)])
    assert err.value.field == "sleeves[1].length_m"  # would stick out of the base sleeve's heel


def test_every_problem_is_reported():
    d = doc("telescoping-tm9120")
    d["sleeves"][1]["inertia_m4"] = 0.0
    d["geometry"]["span_m"] = "ten"
    d["material"]["E_pa"] = 2e11  # misspelt key
    del d["geometry"]["extension_m"]
    fields, _ = problems(d)
    assert fields == {"sleeves[1].inertia_m4", "geometry.span_m", "material.E_pa", "geometry.extension_m"}


def test_bad_header_and_unknown_preset(tmp_path):
    d = doc("lattice-8470")
    d["kind"], d["schema_version"] = "carrier", 2
    assert {"kind", "schema_version"} <= problems(d)[0]
    with pytest.raises(InputError) as err:
        load_boom("no-such-boom")
    assert err.value.field == "boom"
    bad = tmp_path / "bad.toml"
    bad.write_text("kind = boom\n")
    with pytest.raises(BoomDataError):
        load_boom(bad)


def test_user_file_roundtrip(tmp_path):
    text = (PRESET_DIR / "lattice-8470.toml").read_text().replace("dolly_m = 6.93", "dolly_m = 8.0")
    path = tmp_path / "my-boom.toml"
    path.write_text(text)
    boom = load_boom(path)
    assert boom.nodes_m[boom.dolly_node] == pytest.approx(8.0)


def test_stiffness_target_in_file():
    d = doc("telescoping-tm9120")
    d["stiffness"] = {"target_hz": 2.7}
    from crane_model.boom.scaling import first_bending_hz

    assert first_bending_hz(boom_from_dict(d)) == pytest.approx(2.7, rel=1e-7)


def test_fe_model_validation_names_fields():
    good = dict(nodes_m=[0.0, 1.0, 2.0], tip_mass_kg=0.0, tip_node=2, carrier_node=0, dolly_node=1)
    el = [BeamElement(0, 1, 0.01, 0.0, 1e-3, 0.0, 2e11, 7850.0), BeamElement(1, 2, 0.01, -0.02, 1e-3, 0.0, 2e11, 7850.0)]
    with pytest.raises(InputError) as err:
        BoomFE(elements=el, **good)
    assert err.value.field == "elements[1].A2"
    el[1] = BeamElement(1, 2, 0.01, 0.0, -1e-3, 0.0, 2e11, 7850.0)
    with pytest.raises(InputError) as err:
        BoomFE(elements=el, **good)
    assert err.value.field == "elements[1].I1"
    el[1] = BeamElement(1, 2, 0.01, 0.0, 1e-3, 0.0, 2e11, 7850.0)
    with pytest.raises(InputError) as err:
        BoomFE(elements=el, **{**good, "dolly_node": 2, "tip_node": 1})
    assert err.value.field == "dolly_node"
    with pytest.raises(InputError) as err:
        BoomFE(elements=el, **good, pins=[(0, 2)])
    assert err.value.field == "pins[0]"
    with pytest.raises(InputError) as err:
        BoomFE(elements=el, **good).with_lumped_mass(1, -5.0)
    assert err.value.field == "lumped[0].mass_kg"


def test_tapered_boom_mass_is_the_integral_of_rho_a():
    from crane_model.boom.lattice import Section, lattice_boom

    boom = lattice_boom(
        front_taper_m=4.0, middle_m=2.0, rear_taper_m=6.0, dolly_m=5.0,
        front=Section(0.01, 1e-4), middle=Section(0.03, 1e-2), rear=Section(0.005, 5e-5), tip_mass_kg=1000.0, elements=17,
    )
    rho = boom.elements[0].rho
    integral = rho * (4.0 * (0.01 + 0.03) / 2 + 2.0 * 0.03 + 6.0 * (0.03 + 0.005) / 2)
    assert boom.mass_kg == pytest.approx(integral, rel=1e-12)
    heave = np.zeros(boom.n_dof)
    heave[[boom.dof(n, "w") for n in range(boom.n_nodes)]] = 1.0
    assert heave @ boom.M @ heave == pytest.approx(integral + 1000.0, rel=1e-12)
    lumped = boom.with_lumped_mass(boom.dolly_node, 500.0, 800.0)
    assert heave @ lumped.M @ heave == pytest.approx(integral + 1500.0, rel=1e-12)
    assert lumped.M[lumped.dof(boom.dolly_node, "theta"), lumped.dof(boom.dolly_node, "theta")] == pytest.approx(
        boom.M[boom.dof(boom.dolly_node, "theta"), boom.dof(boom.dolly_node, "theta")] + 800.0
    )
