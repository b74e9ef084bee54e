"""Per-run figures: what each must show (labels, one line/bar per requested axle, plotted values = computed ones)."""

import numpy as np
import pytest
from scipy.signal import welch

from crane_model.core.errors import InputError
from crane_model.plots import (
    connection_force_plot,
    dlc_plot,
    force_plot,
    gaussian_plot,
    histogram_gaussian_plot,
    histogram_plot,
    load_plot,
    normalised_gaussian_plot,
    power_share_plot,
    psd_plot,
    road_plot,
    write_figures,
)
from crane_model.plots.power import format_power_tables, power_tables, power_tables_html


def _raw(qt_result):
    """Independent reference values straight from the simulation, each tire from when it meets the road (1 s + x / V)."""
    sim = qt_result.simulation
    keeps = [sim.t >= 1.0 + x / qt_result.speed_m_s - 1e-9 for x in qt_result.system.tire_x]
    assert keeps[0].sum() > keeps[1].sum()  # the rear tire meets the road later
    f = [row[k] for row, k in zip(sim.tire_forces, keeps)]
    static = sim.equilibrium.tire_forces
    return sim.t, keeps, f, np.asarray(static)


def _std(f):
    return np.array([row.std() for row in f])


def _mean(f):
    return np.array([row.mean() for row in f])


def _labelled(ax, x_unit, y_unit):
    assert x_unit in ax.get_xlabel(), ax.get_xlabel()
    assert y_unit in ax.get_ylabel(), ax.get_ylabel()


def _legend_texts(ax):
    leg = ax.get_legend()
    assert leg is not None, "every figure has a legend"
    return [t.get_text() for t in leg.get_texts()]


def test_road_plot_shows_front_axle_road_in_mm(qt_run, qt_result):
    fig = road_plot(qt_run)
    [ax] = fig.axes
    _labelled(ax, "(s)", "(mm)")
    line = ax.get_lines()[0]
    from crane_model.roads.base import tire_elevations

    expect = tire_elevations(qt_result.road, qt_result.simulation.t, np.array([0.0]))[0] * 1e3
    np.testing.assert_allclose(line.get_ydata(), expect, atol=1e-9)
    assert "axle 1" in _legend_texts(ax)[0]


def test_force_plot_one_panel_per_requested_axle(qt_run, qt_result):
    fig = force_plot(qt_run, axles=[2])
    assert len(fig.axes) == 1
    ax = fig.axes[0]
    _labelled(ax, "time (s)", "(kN)")
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), qt_result.simulation.tire_forces[1] / 1e3)
    assert any("axle 2" in t for t in _legend_texts(ax))
    fig2 = force_plot(qt_run)
    assert len(fig2.axes) == 2


def test_histogram_counts_samples_after_the_equilibrium_second(qt_run, qt_result):
    _, keep, f, _ = _raw(qt_result)
    fig = histogram_plot(qt_run, axles="1", bins=40)
    [ax] = fig.axes
    _labelled(ax, "(kN)", "occurrences")
    heights = np.array([p.get_height() for p in ax.patches])
    counts, _ = np.histogram(f[0] / 1e3, bins=40)
    np.testing.assert_array_equal(heights, counts)
    assert heights.sum() == keep[0].sum()


def test_histogram_gaussian_is_rescaled_to_unit_area_and_matches_d3(qt_run, qt_result):
    _, _, f, _ = _raw(qt_result)
    fig = histogram_gaussian_plot(qt_run, axles=[1, 2], bins=60)
    assert len(fig.axes) == 2
    for i, ax in enumerate(fig.axes):
        _labelled(ax, "(kN)", "(1/kN)")
        area = sum(p.get_height() * p.get_width() for p in ax.patches)
        assert area == pytest.approx(1.0, rel=1e-12)
        [line] = ax.get_lines()
        m, s = f[i].mean() / 1e3, f[i].std() / 1e3
        x = line.get_xdata()
        np.testing.assert_allclose(line.get_ydata(), np.exp(-(x - m) ** 2 / (2 * s * s)) / (s * np.sqrt(2 * np.pi)), rtol=1e-9)
        assert {"Gaussian"} <= set(_legend_texts(ax))


def test_gaussian_one_line_per_axle_with_unit_area(qt_run, qt_result):
    _, _, f, _ = _raw(qt_result)
    fig = gaussian_plot(qt_run)
    [ax] = fig.axes
    _labelled(ax, "(kN)", "(1/kN)")
    lines = ax.get_lines()
    assert len(lines) == 2
    for i, line in enumerate(lines):
        x, y = line.get_xdata(), line.get_ydata()
        assert np.trapezoid(y, x) == pytest.approx(1.0, abs=1e-3)
        m, sd = f[i].mean() / 1e3, f[i].std() / 1e3
        np.testing.assert_allclose(y, np.exp(-(x - m) ** 2 / (2 * sd * sd)) / (sd * np.sqrt(2 * np.pi)), rtol=1e-9)
        assert abs(x[np.argmax(y)] - m) <= x[1] - x[0]
    texts = _legend_texts(ax)
    assert len(texts) == 2 and "axle 1" in texts[0] and "axle 2" in texts[1]
    assert len(gaussian_plot(qt_run, axles=[2]).axes[0].get_lines()) == 1


def test_normalised_gaussian_is_against_force_over_static(qt_run, qt_result):
    _, _, f, static = _raw(qt_result)
    fig = normalised_gaussian_plot(qt_run, axles=[1])
    ax = fig.axes[0]
    _labelled(ax, "static", "density")
    [line] = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]
    x, y = line.get_xdata(), line.get_ydata()
    assert abs(x[np.argmax(y)] - f[0].mean() / static[0]) <= x[1] - x[0]
    sd = f[0].std() / static[0]
    assert x[-1] - x[0] == pytest.approx(8 * sd, rel=1e-6)
    assert np.trapezoid(y, x) == pytest.approx(1.0, abs=1e-3)


def test_psd_per_axle_equals_welch_and_marks_the_modes(qt_run, qt_result):
    t, _, f, _ = _raw(qt_result)
    fig = psd_plot(qt_run, mode_freqs_hz=[1.6, 10.7, 99.0])
    assert len(fig.axes) == 2
    fs = 1.0 / (t[1] - t[0])
    n_seg = min(row.size for row in f)
    freq = welch(f[0], fs=fs, nperseg=n_seg, detrend=False)[0]
    pxx = np.array([welch(row - row.mean(), fs=fs, nperseg=n_seg, detrend=False)[1] for row in f])
    for i, ax in enumerate(fig.axes):
        _labelled(ax, "(Hz)", "kN²/Hz")
        data = ax.get_lines()[0]
        n = len(data.get_xdata())
        np.testing.assert_allclose(data.get_xdata(), freq[:n])
        np.testing.assert_allclose(data.get_ydata(), pxx[i, :n] / 1e6, rtol=1e-6)
        marks = [ln.get_xdata()[0] for ln in ax.get_lines()[1:] if ln.get_linestyle() == "--"]
        assert marks == [1.6, 10.7]  # 99 Hz is beyond the plotted range
        assert "sprung modes" in _legend_texts(ax)


def test_load_plot_static_bars_with_one_and_two_sigma(qt_run, qt_result):
    _, _, f, static = _raw(qt_result)
    fig = load_plot(qt_run)
    [ax] = fig.axes
    _labelled(ax, "axle", "(kN)")
    heights = [p.get_height() for p in ax.patches]
    np.testing.assert_allclose(heights, static / 1e3)
    spans = sorted({round(float(seg[1, 1] - seg[0, 1]), 6) for c in ax.collections for seg in c.get_segments()})
    expect = sorted({round(float(v), 6) for v in np.concatenate([2 * _std(f) / 1e3, 4 * _std(f) / 1e3])})
    np.testing.assert_allclose(spans, expect, rtol=1e-6)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["axle 1 (quarter truck)", "axle 2 (quarter truck)"]
    assert {"static load", "± 1 std", "± 2 std"} <= set(_legend_texts(ax))
    assert len(load_plot(qt_run, axles=[2]).axes[0].patches) == 1


def test_dlc_plot_bars_are_std_over_mean(qt_run, qt_result):
    _, _, f, _ = _raw(qt_result)
    fig = dlc_plot(qt_run, axles="1,2")
    [ax] = fig.axes
    _labelled(ax, "axle", "dynamic load coefficient")
    np.testing.assert_allclose([p.get_height() for p in ax.patches], _std(f) / _mean(f), rtol=1e-9)


def test_power_share_figure_and_tables(qt_run, qt_result):
    fig = power_share_plot(qt_run)
    top, bottom = fig.axes
    _labelled(top, "axle", "%")
    _labelled(bottom, "axle", "%")
    share = np.array(qt_result.power_share["axles"])
    bars = {c.get_label(): [p.get_height() for p in c] for c in top.containers}
    np.testing.assert_allclose(bars["single axle"], 100 * share, rtol=1e-6)
    np.testing.assert_allclose(bars["part"], [100.0])
    below = np.array(qt_result.power_share["below_5hz"])
    lower = {c.get_label(): [p.get_height() for p in c] for c in bottom.containers}
    np.testing.assert_allclose(lower["0 to 5 Hz"], 100 * below, rtol=1e-6)
    np.testing.assert_allclose(np.add(lower["0 to 5 Hz"], lower["above 5 Hz"]), 100.0)
    t = power_tables(qt_run)
    assert sum(t.single) == pytest.approx(1.0)
    assert [g for g, _, _ in t.groups] == ["front axle", "rear axle"]
    text = format_power_tables(t)
    assert "0 to 5 Hz" in text and "above 5 Hz" in text and "quarter truck" in text
    assert 'colspan="2"' in power_tables_html(t)  # the part spans both axles


def test_connection_forces_one_panel_per_connection(qt_run, qt_result):
    fig = connection_force_plot(qt_run)
    assert len(fig.axes) == 2
    for ax, name in zip(fig.axes, ["axle_1.top.force", "axle_2.top.force"]):
        _labelled(ax, "", "(kN)")
        f = qt_result.simulation.output(name)
        data, mean = ax.get_lines()[:2]
        np.testing.assert_allclose(data.get_ydata(), f / 1e3)
        np.testing.assert_allclose(mean.get_ydata(), f[qt_result.simulation.t >= 1.0].mean() / 1e3)
        lo, hi = ax.get_ylim()
        assert lo <= f.min() / 1e3 and f.max() / 1e3 <= hi
        assert name in _legend_texts(ax)
    assert fig.axes[-1].get_xlabel() == "time (s)"


def test_figures_from_run_dir_equal_figures_from_result(qt_run, qt_dir):
    a = dlc_plot(qt_run).axes[0]
    b = dlc_plot(qt_dir).axes[0]
    np.testing.assert_allclose([p.get_height() for p in a.patches], [p.get_height() for p in b.patches], rtol=1e-8)


def test_write_figures_png_and_svg(qt_dir, tmp_path):
    files = write_figures(qt_dir, tmp_path, "forces,dlc,power", axles="2", svg=True)
    names = sorted(f.name for f in files)
    assert names == sorted(["forces.png", "forces.svg", "dlc.png", "dlc.svg", "power.png", "power.svg", "power_shares.txt", "power_shares.csv"])
    assert (tmp_path / "forces.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in (tmp_path / "dlc.svg").read_bytes()[:2000]


def test_bad_selection_is_one_clear_error(qt_run):
    with pytest.raises(InputError, match=r"axles = .*1\.\.2"):
        force_plot(qt_run, axles=[3])
    with pytest.raises(InputError, match="axles"):
        force_plot(qt_run, axles="x")
    with pytest.raises(InputError, match="--what"):
        write_figures(qt_run, "/nonexistent-never-written", "psd,bogus")
    import dataclasses

    bare = dataclasses.replace(qt_run, connection_names=(), connection_forces=None)
    with pytest.raises(InputError, match="connection"):
        connection_force_plot(bare)
