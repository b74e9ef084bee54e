"""Each tire's statistics window starts when it meets the road (issue 11, item 3)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from crane_model.results.power import force_psd, power_shares
from crane_model.results.rundir import AxleInfo, RunData, load_run, save_run
from crane_model.results.statistics import axle_statistics, window_starts

F0, A = 50e3, 10e3  # static load and amplitude, N
DT = 1e-3


def _synthetic():
    """Three tires 0, 10 and 20 m behind the front axle at 20 m/s, road from t = 1 s.

    Each rests at F0 until its window start, then alternates: tires 1 and 2
    between F0 + A and F0 - A (mean F0, std A, DLC A / F0 = 0.2), tire 3 between
    2 F0 and 0 (mean F0, std F0, DLC 1, off the road half of the time).
    Every window holds an even number of samples (2000, 1500, 1000).
    """
    t = np.arange(3000) * DT
    starts = window_starts([0.0, 10.0, 20.0], 20.0, 1.0)
    forces = np.full((3, t.size), F0)
    for row, (k0, lo, hi) in enumerate([(1000, F0 - A, F0 + A), (1500, F0 - A, F0 + A), (2000, 0.0, 2 * F0)]):
        forces[row, k0::2], forces[row, k0 + 1 :: 2] = hi, lo
    return t, starts, forces


def test_window_start_is_start_time_plus_distance_over_speed():
    assert window_starts([0.0, 10.0, 20.0], 20.0, 1.0).tolist() == [1.0, 1.5, 2.0]
    assert window_starts([0.0, 3.0], 15.0, 0.5, settle_s=0.25).tolist() == [0.5 + 0.0 / 15.0 + 0.25, 0.5 + 3.0 / 15.0 + 0.25]


def test_samples_at_rest_are_left_out():
    t, starts, forces = _synthetic()
    s = axle_statistics(["a", "b", "c"], t, forces, np.full(3, F0), start_s=starts)
    assert [x.window_start_s for x in s] == [1.0, 1.5, 2.0]
    for x in s[:2]:  # by hand: mean F0, std A
        assert x.mean_N == pytest.approx(F0, rel=1e-12) and x.std_N == pytest.approx(A, rel=1e-12)
        assert x.dlc == pytest.approx(0.2, rel=1e-12) and x.liftoff_fraction == 0.0
    assert s[2].dlc == pytest.approx(1.0, rel=1e-12) and s[2].liftoff_fraction == 0.5
    # one common start (the defect) counts tire 2's 500 samples at rest: std A sqrt(1500/2000)
    old = axle_statistics(["a", "b", "c"], t, forces, np.full(3, F0), start_s=1.0)
    assert old[1].dlc == pytest.approx(0.2 * np.sqrt(0.75), rel=1e-12)
    assert old[2].liftoff_fraction == pytest.approx(1000 / 2000 / 2)


def test_psd_and_power_shares_over_each_window():
    """Power = area under the PSD = variance over the window: A^2, A^2, F0^2 (|force - mean| is constant)."""
    t, starts, forces = _synthetic()
    psd = force_psd(t, forces, start_s=starts)
    power = (psd.psd * np.gradient(psd.freq_hz)).sum(axis=1)
    np.testing.assert_allclose(power, [A**2, A**2, F0**2], rtol=1e-9)
    shares = power_shares(psd, ["x", "x", "y"], ["a", "b", "c"])
    total = 2 * A**2 + F0**2
    assert shares["axles"] == pytest.approx([A**2 / total, A**2 / total, F0**2 / total], rel=1e-9)


def test_reader_uses_the_stored_windows(tmp_path):
    t, starts, forces = _synthetic()
    axles = tuple(AxleInfo(i + 1, n, "g", n, F0, x) for i, (n, x) in enumerate(zip("abc", (0.0, 10.0, 20.0))))
    run = RunData("syn", t, axles, forces, summary={"speed_m_s": 20.0}, start_time_s=1.0, window_start_s=tuple(starts))
    back = load_run(save_run(run, tmp_path / "r"))
    assert back.window_starts == (1.0, 1.5, 2.0)
    assert [s.dlc for s in back.statistics] == pytest.approx([0.2, 0.2, 1.0], rel=1e-12)
    assert back.power_share["axles"] == pytest.approx(run.power_share["axles"], rel=1e-12)
    assert int(back.axle_keep(1).sum()) == 1500


def test_simulate_console_script_windows_and_reader(tmp_path):
    """Through `crane-sim simulate`: every axle's window in the JSON and the table, the reader agrees with the run."""
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "crane_model.cli", "simulate", "lattice-8470", "--duration", "2.5",
                           "--settle", "0.1", "--out", str(out), "--json"], check=False, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    s = json.loads(proc.stdout)
    assert [a["window_start_s"] for a in s["axles"]] == [1.0 + a["x_m"] / 20.0 + 0.1 for a in s["axles"]]
    assert s["statistics_window"]["settle_s"] == 0.1
    assert s["axles"][-1]["window_start_s"] > 1.9  # the last dolly axle, 17.7 m behind the front axle
    back = load_run(out)
    for mine, stored in zip(back.statistics, s["axles"]):
        assert mine.window_start_s == stored["window_start_s"]
        assert mine.std_N == pytest.approx(stored["std_N"], rel=1e-7) and mine.dlc == pytest.approx(stored["dlc"], rel=1e-7)
    assert back.power_share["axles"] == pytest.approx(s["power_share"]["axles"], rel=1e-6)
