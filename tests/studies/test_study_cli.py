"""``crane-sim study``: bad study files and an unreachable scheduler are one line, exit 2, and start no dataset."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from study_helpers import QT_LHS, write_study

from crane_model.cli import main

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("edit, words", [
    (("sprung.M", "sprung.Mass"), ["parameters.sprung.Mass", "runtime parameter"]),
    (("low = 6000.0", "low = 10000.0"), ["parameters.sprung.M.low", "LO < HI"]),
    (("points = {points}", "points = 0"), ["design.points", "zero points"]),
    (('metrics = ["static",', 'metrics = ["rms",'), ["metrics", "'rms'", "one of static"]),
])
def test_bad_study_file_is_one_line_and_starts_nothing(tmp_path, capsys, edit, words):
    path = write_study(tmp_path, QT_LHS.replace(*edit))
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: "), err
    for w in words:
        assert w in err, err
    assert not out.exists()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_unreachable_scheduler_is_one_line_exit_2_and_no_dataset(tmp_path):
    path = write_study(tmp_path)
    out = tmp_path / "out"
    address = f"tcp://127.0.0.1:{free_port()}"
    proc = subprocess.run([sys.executable, "-m", "crane_model.cli", "study", str(path), "--scheduler", address, "--out", str(out)],
                          capture_output=True, text=True, timeout=300, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin",
                                                                            "HOME": str(tmp_path)}, check=False)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: --scheduler = '{address}' is invalid: allowed a reachable"), proc.stderr
    assert not out.exists()


def test_study_command_writes_the_dataset_and_a_rerun_does_nothing_more(tmp_path, capsys):
    text = QT_LHS.replace('method = "lhs"\npoints = {points}', 'method = "grid"').replace("seeds = [1, 2]", "seeds = [1]")
    text = text.replace("low = 3e5\nhigh = 8e5", "values = [4e5]").replace("low = 6000.0\nhigh = 10000.0", "values = [7000.0, 9000.0]")
    path = write_study(tmp_path, text)
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out), "--workers", "2", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["points"], summary["ran"], summary["complete"], summary["rows"]) == (2, 2, True, 4)
    table = pq.read_table(out / "study.parquet")
    assert table.column("sprung.M").to_pylist() == [7000.0, 7000.0, 9000.0, 9000.0]
    # heavier sprung mass: more static load on both tires, by its weight
    s = table.column("static_N").to_pylist()
    assert (s[2] + s[3]) - (s[0] + s[1]) == pytest.approx(2000.0 * 9.81, rel=1e-6)
    assert main(["study", str(path), "--out", str(out), "--workers", "1"]) == 0
    printed = capsys.readouterr().out
    assert "0 run now, 2 already there" in printed and "complete" in printed
    assert pq.read_table(out / "study.parquet").equals(table)
