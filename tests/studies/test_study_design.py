"""The study file: designs expand as their definitions say, every point has a stable id, bad files name the field."""

from __future__ import annotations

import numpy as np
import pytest
from study_helpers import QT_LHS, write_study

from crane_model.core.errors import InputError
from crane_model.studies.design import load_study, resolve, study_from_dict

BASE = {"kind": "study", "schema_version": 1, "name": "t", "target": "quarter-truck:leaf-spring", "duration_s": 2.0}


def study(design: dict, parameters: dict | None = None, **top):
    doc = {**BASE, **top, "design": design}
    if parameters is not None:
        doc["parameters"] = parameters
    return study_from_dict(doc)


def test_grid_is_the_full_factorial_in_order():
    s = study({"method": "grid"}, {"sprung.M": {"values": [6000.0, 8000.0]}, "axle_1.k_s": {"low": 3e5, "high": 5e5, "count": 3}},
              seeds=[1, 2], speeds_m_s=[15.0, 20.0])
    assert s.design.tolist() == [[6000.0, 3e5], [6000.0, 4e5], [6000.0, 5e5], [8000.0, 3e5], [8000.0, 4e5], [8000.0, 5e5]]
    rs = resolve(s)
    assert len(rs.points) == 6 * 2 * 2
    # each point's vector carries its own values, the rest stay the target's
    i_m, i_k = rs.model.system.parameter_index("sprung.M"), rs.model.system.parameter_index("axle_1.k_s")
    for pt, p in zip(rs.points, rs.vectors):
        assert (p[i_m], p[i_k]) == (pt.inputs["sprung.M"], pt.inputs["axle_1.k_s"])
    assert len({pt.id for pt in rs.points}) == len(rs.points)


def test_latin_hypercube_puts_one_point_in_every_stratum_of_every_input():
    n = 8
    s = study({"method": "lhs", "points": n, "seed": 5}, {"sprung.M": {"low": 6000.0, "high": 10000.0},
                                                          "axle_1.k_s": {"low": 3e5, "high": 8e5}})
    lo, hi = np.array([6000.0, 3e5]), np.array([10000.0, 8e5])
    u = (s.design - lo) / (hi - lo)
    assert np.all((u >= 0) & (u < 1))
    for j in range(2):
        assert sorted(np.floor(u[:, j] * n).astype(int).tolist()) == list(range(n))
    again = study({"method": "lhs", "points": n, "seed": 5}, {"sprung.M": {"low": 6000.0, "high": 10000.0},
                                                              "axle_1.k_s": {"low": 3e5, "high": 8e5}})
    assert np.array_equal(s.design, again.design)  # seeded


def test_sobol_design_is_the_saltelli_sample_within_bounds():
    s = study({"method": "sobol", "points": 8, "seed": 2}, {"sprung.M": {"low": 6000.0, "high": 10000.0},
                                                            "axle_1.k_s": {"low": 3e5, "high": 8e5},
                                                            "axle_1.b_s": {"low": 3e3, "high": 9e3}})
    assert s.design.shape == (8 * (3 + 2), 3)
    assert np.all(s.design >= [6000.0, 3e5, 3e3]) and np.all(s.design <= [10000.0, 8e5, 9e3])
    # Saltelli blocks: A, then A with column j from B (j = 1..D), then B
    A, B = s.design[0::5], s.design[4::5]
    for j in range(3):
        ABj = s.design[1 + j::5]
        assert np.array_equal(ABj[:, j], B[:, j]) and np.array_equal(np.delete(ABj, j, 1), np.delete(A, j, 1))


def test_ids_depend_on_what_decides_the_result_only(tmp_path):
    a = resolve(load_study(write_study(tmp_path)))
    b = resolve(load_study(write_study(tmp_path, name="again.toml")))
    assert [p.id for p in a.points] == [p.id for p in b.points]
    c = resolve(load_study(write_study(tmp_path, QT_LHS.replace("seeds = [1, 2]", "seeds = [1, 3]"), name="c.toml")))
    same = {p.id for p in a.points} & {p.id for p in c.points}
    assert same == {p.id for p in a.points if p.seed == 1}  # seed 1 points shared, seed 2 / 3 differ


def test_list_design_and_boom_frequency_maps_onto_the_stiffness_scale():
    from crane_model.boom.scaling import boom_frequency_hz, stiffness_scale_for_frequency

    s = study_from_dict({**BASE, "target": "telescoping-tm9120", "duration_s": 3.0,
                         "design": {"method": "list", "points": [{"boom.frequency_hz": 2.0}, {"boom.frequency_hz": 3.0}]}})
    rs = resolve(s)
    i = rs.model.system.parameter_index("boom.stiffness_scale")
    f0 = boom_frequency_hz(rs.model.boom.boom)
    for pt, p in zip(rs.points, rs.vectors):
        assert p[i] == stiffness_scale_for_frequency(rs.model.boom.boom, pt.inputs["boom.frequency_hz"])
        assert p[i] == pytest.approx((pt.inputs["boom.frequency_hz"] / f0) ** 2, rel=1e-9)


@pytest.mark.parametrize("change, field", [
    ({"parameters": {"sprung.Mass": {"low": 1.0, "high": 2.0}}}, "parameters.sprung.Mass"),
    ({"parameters": {"sprung.M": {"low": 9000.0, "high": 9000.0}}}, "parameters.sprung.M.low"),
    ({"design": {"method": "lhs", "points": 0}}, "design.points"),
    ({"seeds": []}, "seeds"),
    ({"metrics": ["std", "rms"]}, "metrics"),
    ({"design": {"method": "sobol", "points": 6}}, "design.points"),
    ({"speeds_m_s": [0.5]}, "duration_s"),
    ({"parameters": {"sprung.M": {"low": -9000.0, "high": -5.0}}}, "parameters (lhs point"),
])
def test_bad_study_names_the_field(change, field):
    doc = {**BASE, "design": {"method": "lhs", "points": 2}, "parameters": {"sprung.M": {"low": 6000.0, "high": 9000.0}}, **change}
    with pytest.raises(InputError) as e:
        resolve(study_from_dict(doc))
    assert str(e.value).startswith(field), str(e.value)
