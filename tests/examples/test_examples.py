"""Examples are importable scripts; run them and check what they must show."""

import importlib.util
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_quarter_truck_study(tmp_path):
    table = load("quarter_truck_study").main(str(tmp_path), show_plot=False)
    assert set(table) == {"6.6", "6.7", "6.8", "6.9", "6.10", "6.11", "6.12"}
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert "fig6_6_comparison.png" in pngs and len(pngs) == 1 + 3 * 4 + 3
    # Figure 6.11: a longer line lowers the hydro-pneumatic bounce frequency (more fluid inertia)
    lengths = [b for lab, b, _ in table["6.11"]]
    assert lengths[-1] < lengths[1]
    # Figure 6.9: lighter sprung mass raises the leaf-spring bounce frequency
    leaf = [b for lab, b, _ in table["6.9"] if lab.startswith("leaf-spring")]
    assert leaf[0] > leaf[1] > leaf[2]


PRESET_SCRIPTS = sorted(p.stem for p in (EXAMPLES / "presets").glob("*.py"))


def test_every_preset_has_an_example():
    from crane_model.vehicles import preset_names

    assert PRESET_SCRIPTS == sorted(n.replace("-", "_") for n in preset_names())


def test_preset_example_runs(tmp_path):
    spec = importlib.util.spec_from_file_location("ex", EXAMPLES / "presets" / "truck_semi_wbm.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    summary = mod.main(duration=2.0, out_dir=str(tmp_path / "run"))
    assert len(summary["axles"]) == 5 and (tmp_path / "run" / "summary.json").exists()
    assert abs(summary["power_share"]["truck"] + summary["power_share"]["trailer"] - 1) < 1e-9
