"""benchmarks/engine_floor.py: the three runs measure what they say (a short quarter-truck case)."""

import dataclasses
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.engine_floor import measure
from benchmarks.workloads import DT, ENGINE_REALTIME_TARGETS, Settings
from codegen.engine import unavailable

pytestmark = pytest.mark.skipif(unavailable() is not None, reason=f"C engine unavailable: {unavailable()}")


def test_floor_runs_and_budget() -> None:
    key, path, target = next(t for t in ENGINE_REALTIME_TARGETS if t[0] == "a")
    s = dataclasses.replace(Settings.make(True), a_duration=0.5)
    r = measure(key, path, target, s, repeats=1)
    road, flat, out = (r["runs"][k] for k in ("road", "flat", "outputs"))
    n_intervals = round(0.5 / DT)
    # flat road, step bound = output interval: at least one step per interval, none failed
    assert flat["steps"] >= n_intervals and flat["error_test_failures"] == 0
    # no step bound: a handful of steps for the whole run
    assert out["steps"] < n_intervals / 10
    # the road needs more steps than the bound alone, and fails some
    assert road["steps"] > flat["steps"] and road["error_test_failures"] > 0
    assert r["budget_s"] == pytest.approx(0.5 / target)
    assert r["us_per_road_step_allowed"] == pytest.approx(1e6 * (r["budget_s"] - out["wall_s"]) / road["steps"])
    assert r["us_per_road_step"] == pytest.approx(1e6 * (road["wall_s"] - out["wall_s"]) / road["steps"])
