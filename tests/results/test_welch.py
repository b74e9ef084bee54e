"""The NumPy Welch estimate: scipy.signal.welch's numbers, and Parseval on a known signal."""

import numpy as np
import pytest
from scipy.signal import welch

from crane_model.results.welch import hann_periodic, welch_psd


@pytest.mark.parametrize("n,nperseg", [(20000, 8000), (20001, 8000), (4097, 4097), (3000, 257), (100, 16), (9999, 1001)])
def test_matches_scipy_welch(n, nperseg):
    rng = np.random.default_rng(n + nperseg)
    x = np.cumsum(rng.normal(size=n)) + 3.0 * np.sin(0.05 * np.arange(n))
    x -= x.mean()
    f_ref, p_ref = welch(x, fs=1000.0, nperseg=nperseg, detrend=False)
    f, p = welch_psd(x, 1000.0, nperseg)
    np.testing.assert_array_equal(f, f_ref)
    np.testing.assert_allclose(p, p_ref, rtol=1e-12, atol=1e-14 * p_ref.max())


def test_window_is_scipy_periodic_hann():
    from scipy.signal import get_window

    for n in (16, 17, 8000):
        np.testing.assert_allclose(hann_periodic(n), get_window("hann", n), rtol=0, atol=1e-15)


def test_sine_on_a_bin_has_its_mean_square():
    """A sine of amplitude a at a bin frequency: the density integrates to a^2/2, all of it within one bin of f0."""
    fs, nper, a = 1000.0, 1000, 0.7
    t = np.arange(20 * nper) / fs
    f0 = 37.0
    f, p = welch_psd(a * np.sin(2 * np.pi * f0 * t), fs, nper)
    df = fs / nper
    assert p.sum() * df == pytest.approx(a**2 / 2, rel=1e-12)
    near = np.abs(f - f0) <= df
    assert p[near].sum() * df == pytest.approx(a**2 / 2, rel=1e-12)


def test_too_long_a_segment_is_refused():
    with pytest.raises(ValueError, match="nperseg"):
        welch_psd(np.zeros(10), 1.0, 11)
