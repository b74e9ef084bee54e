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
