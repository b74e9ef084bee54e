"""A warning, not silence, when a road or speed is far outside what the model is meant for (issue 11 friction)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from crane_model.roads.limits import operating_range_problems
from crane_model.roads.spec import make_road

ROOT = Path(__file__).resolve().parents[2]


def _problems(spec, speed=20.0):
    return operating_range_problems(make_road(spec, speed=speed, duration=3.0, seed=1), speed)


@pytest.mark.parametrize("spec", ["good", "average", "poor", "iso:A", "iso:C", "iso:E", "iso:E:spectral", "sine:2,0.1", "6.4e-5"])
def test_inside_the_range_no_warning(spec):
    assert _problems(spec) == []
    assert _problems(spec, speed=40.0) == []  # the limit itself is inside


@pytest.mark.parametrize("spec, cls", [("iso:F", "F"), ("iso:H", "H"), ("iso:G:spectral", "G"), ("0.0166", "H")])
def test_rougher_than_class_e(spec, cls):
    [msg] = _problems(spec)
    assert f"class {cls}" in msg and "rougher than class E" in msg


def test_sine_amplitude_and_speed():
    [msg] = _problems("sine:2,0.15")
    assert "amplitude 0.15 m is above 0.1 m" in msg
    msgs = _problems("iso:H", speed=1000.0)
    assert len(msgs) == 2 and msgs[0].startswith("speed = 1000 m/s is above 40 m/s")


def test_console_script_warns_on_one_line_and_runs_on(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.run([sys.executable, "-m", "crane_model.cli", "simulate", "truck-semi", "--road", "iso:H", "--speed", "45",
                           "--duration", "1.6", "--out", str(tmp_path / "r")], capture_output=True, text=True, env=env, check=False)
    assert proc.returncode == 0, proc.stderr
    warns = [ln for ln in proc.stderr.splitlines() if ln.startswith("warning:")]
    assert len(warns) == 2, proc.stderr
    assert "speed = 45 m/s is above 40 m/s" in warns[0] and "ISO 8608 class H" in warns[1]
    assert (tmp_path / "r" / "summary.json").is_file()
