"""examples/spectral_validation.py and spectral_linearity.py: one table per run, bad input refused."""

import importlib.util
import json
from pathlib import Path

import numpy as np

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_validation_table_lists_each_tire_once(tmp_path, capsys):
    """Each target's rows went to stdout as it finished and again in the final table: the doubled rows of the docs."""
    out, js = tmp_path / "t.md", tmp_path / "t.json"
    rc = load("spectral_validation").main(["--only", "quarter-truck:air-ride", "--seeds", "2", "--duration", "2",
                                           "--out", str(out), "--json", str(js)])
    assert rc == 0
    stdout = capsys.readouterr().out
    rows = [line for line in stdout.splitlines() if line.startswith("| quarter-truck:air-ride |")]
    assert [r.split("|")[3].strip() for r in rows] == ["axle_1.tire", "axle_2.tire"]
    assert all(r.split("|")[2].strip() == "2 x 2 s" for r in rows)
    assert out.read_text() == stdout
    d = json.loads(js.read_text())["targets"]["quarter-truck:air-ride"]
    std = np.array(d["time_std_N"])
    assert std.shape == (2, 2) and np.all(std > 1e3)  # N, per seed and tire
    # the table's time mean is the seed mean of the stds written to the JSON
    assert float(rows[0].split("|")[5].split("+-")[0]) == round(std[:, 0].mean() / 1e3, 3)


def test_bad_road_scale_is_one_error_line(tmp_path, capsys):
    out = tmp_path / "t.md"
    rc = load("spectral_validation").main(["--only", "quarter-truck:air-ride", "--road-scale", "-1", "--seeds", "2",
                                           "--duration", "2", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("error: --road-scale") and not out.exists()
    rc = load("spectral_linearity").main(["quarter-truck:air-ride", "--scale", "2", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("error: --scale") and not out.exists()
