"""Report Figure 7.30: one chosen axle per run across different axle layouts; plotted values = computed statistics."""

import numpy as np
import pytest

from crane_model.core.errors import InputError
from crane_model.plots.axle_comparison import (
    axle_cases,
    format_axle_cases,
    rear_axle_comparison,
    rear_carrier_axle,
)
from crane_model.plots.compare import compare_connection_plot
from crane_model.results.rundir import AxleInfo, RunData


def _run(name, groups, seed, conn=False):
    """A synthetic run: static loads differ per axle, the dynamic part is seeded noise of a different size per axle."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 6.0, 1e-2)
    axles, rows = [], []
    for k, g in enumerate(groups):
        static = 60e3 + 10e3 * k + 5e3 * seed
        axles.append(AxleInfo(k + 1, f"axle_{k + 1}.F", g, f"{g} {k + 1}", static))
        f = static + (2e3 + 1e3 * k * seed) * rng.standard_normal(t.size)
        f[t < 1.0] = static
        rows.append(f)
    cf = np.vstack([rows[0] * 0.5, rows[-1] * 0.25]) if conn else None
    names = ("carrier_pin.force", "dolly_pin.force") if conn else ()
    return RunData(name, t, tuple(axles), np.array(rows), connection_names=names, connection_forces=cf)


RUNS = [
    _run("crane", ["carrier"] * 4 + ["dolly"] * 3, 1, conn=True),
    _run("six-axle crane", ["carrier"] * 6 + ["dolly"] * 3, 2, conn=True),
    _run("truck", ["truck"] * 3 + ["trailer"] * 2, 3),
]
LABELS = ["case A", "case B", "case C"]


def test_rear_carrier_axle_is_the_last_carrier_or_truck_axle():
    assert [rear_carrier_axle(r) for r in RUNS] == [4, 6, 3]
    with pytest.raises(InputError):
        rear_carrier_axle(_run("dolly only", ["dolly"] * 2, 1))


def test_bars_equal_the_statistics_one_per_case_and_labelled():
    fig = rear_axle_comparison(RUNS, labels=LABELS)
    ax1, ax2, ax3 = fig.axes
    rows = [r.statistics[a - 1] for r, a in zip(RUNS, [4, 6, 3])]
    static = [r.axles[a - 1].static_N / 1e3 for r, a in zip(RUNS, [4, 6, 3])]
    for ax, expect in ((ax1, static), (ax2, [s.std_N / 1e3 for s in rows]), (ax3, [s.dlc for s in rows])):
        bars = ax.containers[0]
        assert len(bars) == len(RUNS)  # one bar per case
        np.testing.assert_allclose([b.get_height() for b in bars], expect, rtol=1e-12)
    [peak] = [ln for ln in ax1.get_lines() if ln.get_marker() == "v"]
    np.testing.assert_allclose(peak.get_ydata(), [s.max_N / 1e3 for s in rows], rtol=1e-12)
    assert "(kN)" in ax1.get_ylabel() and "(kN)" in ax2.get_ylabel() and "(-)" in ax3.get_ylabel()
    assert "case" in ax3.get_xlabel()
    ticks = [t.get_text() for t in ax3.get_xticklabels()]
    assert all(lab in tick and f"axle {a}" in tick for lab, a, tick in zip(LABELS, [4, 6, 3], ticks))


def test_explicit_axles_and_table():
    cases = axle_cases(RUNS, axles=[1, 1, 2], labels=LABELS)
    assert [c.axle for c in cases] == [1, 1, 2]
    assert cases[2].std_N == RUNS[2].statistics[1].std_N
    assert cases[0].dlc == pytest.approx(RUNS[0].statistics[0].dlc)
    text = format_axle_cases(cases)
    assert len(text.splitlines()) == 2 + len(RUNS) and "case B" in text
    with pytest.raises(InputError):
        axle_cases(RUNS, axles=[1, 2])
    with pytest.raises(InputError):
        axle_cases(RUNS, axles=[1, 1, 9])


def test_connection_comparison_bars_are_the_mean_forces():
    fig = compare_connection_plot(RUNS, LABELS)
    [ax] = fig.axes
    assert len(ax.containers) >= len(RUNS)
    bars = [c for c in ax.containers if hasattr(c, "patches")][:3]
    for bc, r in zip(bars, RUNS):
        h = [b.get_height() for b in bc]
        if r.connection_forces is None:
            assert np.all(np.isnan(h))  # the truck run here has no connections: no bar
        else:
            np.testing.assert_allclose(h, r.connection_forces[:, r.keep].mean(axis=1) / 1e3)
    assert "(kN)" in ax.get_ylabel()
