"""CFC filters (SAE J211-1 / ISO 6487) and resampling helpers."""
from __future__ import annotations

import numpy as np
import pytest

from thor_twin.errors import InputDataError, SampleRateError, UnknownNameError
from thor_twin.signals import cfc_coefficients, cfc_filter, overlap_grid, resample, resample_to_rate, resultant
from thor_twin.signals.cfc import cfc_filter_reference

DT = 1e-4


def _pulse(seed=0, n=2000):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * DT
    x = (40 * np.exp(-((t - 0.08) / 0.01) ** 2) + 5 * np.sin(2 * np.pi * 900 * t)
         + rng.normal(0, 2, n) + 3.0 * (t > 0.15))
    return t, x + 7.0  # non-zero start value exercises the start conditions


@pytest.mark.parametrize("cfc", [60, 180, 600, 1000])
def test_equals_crashmetrics(cfc):
    cm = pytest.importorskip("crashmetrics.signals")
    t, x = _pulse(cfc)
    ours = cfc_filter(x, DT, cfc)
    theirs = cm.cfc_filter(t, x, cfc)
    peak = np.max(np.abs(theirs))
    inner = (t > t[0] + 0.010) & (t < t[-1] - 0.010)
    assert np.max(np.abs(ours - theirs)[inner]) <= 1e-6 * peak
    assert np.max(np.abs(ours - theirs)) <= 0.01 * peak
    assert ours.shape == x.shape


def _filtfilt_oracle(x, dt, cfc, method, n_pad):
    """SAE J211-1 Appendix C as scipy states it: the 2-pole stage (b = a0, a1, a2; a = 1, -b1, -b2)
    run by scipy.signal.filtfilt. J211's inverted-mirror padding 2 x[0] - x[k] is filtfilt's
    padtype='odd' with padlen = the padding length, and filtfilt starts each pass from
    lfilter_zi times the pass's first sample, the steady state J211 asks for."""
    signal = pytest.importorskip("scipy.signal")
    a0, a1, a2, b1, b2 = cfc_coefficients(dt, cfc, method)
    if n_pad == 0:
        return signal.filtfilt([a0, a1, a2], [1.0, -b1, -b2], x, padtype=None)
    return signal.filtfilt([a0, a1, a2], [1.0, -b1, -b2], x, padtype="odd", padlen=n_pad)


@pytest.mark.parametrize("method", ["SAE-J211", "ISO-6487"])
@pytest.mark.parametrize("cfc", [60, 108, 180, 600, 1000])
def test_equals_scipy_filtfilt_of_appendix_c_filter(cfc, method):
    """Exact oracle (crashmetrics only agrees within 1 % at the ends): every sample, ends
    included, equal to filtfilt to 1e-12 relative to the signal's peak."""
    signal = pytest.importorskip("scipy.signal")
    t, x = _pulse(cfc, n=3000)
    x = x - 7.0 + 3.0 * np.sin(2 * np.pi * 5 * t)  # crosses zero; end slopes non-zero
    n_pad = 100  # the default 10 ms at 10 kHz
    ours = cfc_filter(x, DT, cfc, method)
    oracle = _filtfilt_oracle(x, DT, cfc, method, n_pad)
    peak = np.max(np.abs(oracle))
    np.testing.assert_allclose(ours, oracle, rtol=1e-12, atol=1e-12 * peak)
    # the same filter on a signal we pad ourselves, filtfilt adding no padding of its own
    a0, a1, a2, b1, b2 = cfc_coefficients(DT, cfc, method)
    padded = np.concatenate([2 * x[0] - x[n_pad:0:-1], x, 2 * x[-1] - x[-2:-n_pad - 2:-1]])
    inner = signal.filtfilt([a0, a1, a2], [1.0, -b1, -b2], padded, padtype=None)[n_pad:n_pad + x.size]
    np.testing.assert_allclose(ours, inner, rtol=1e-12, atol=1e-12 * peak)
    # the oracle can tell padding apart: filtfilt's default (padlen 6) differs at the ends
    default = signal.filtfilt([a0, a1, a2], [1.0, -b1, -b2], x)
    assert np.max(np.abs(default - ours)) > 1e-6 * peak


def test_equals_filtfilt_with_other_padding_and_short_records():
    x = _pulse(5, n=3000)[1]
    for pad_s, n_pad in ((0.0, 0), (0.003, 30), (0.05, 500)):
        oracle = _filtfilt_oracle(x, DT, 180, "SAE-J211", n_pad)
        np.testing.assert_allclose(cfc_filter(x, DT, 180, pad_s=pad_s), oracle, rtol=1e-12,
                                   atol=1e-12 * np.max(np.abs(oracle)))
    short = x[:40]  # shorter than 10 ms: padded by n - 1 samples, the most filtfilt allows
    oracle = _filtfilt_oracle(short, DT, 600, "SAE-J211", short.size - 1)
    np.testing.assert_allclose(cfc_filter(short, DT, 600), oracle, rtol=1e-12,
                               atol=1e-12 * np.max(np.abs(oracle)))


def test_kernel_equals_plain_python():
    _, x = _pulse(3, n=600)
    for method in ("SAE-J211", "ISO-6487"):
        np.testing.assert_allclose(cfc_filter(x, DT, 600, method), cfc_filter_reference(x, DT, 600, method),
                                   rtol=0, atol=1e-10)


def _gain_db(cfc, f, method="SAE-J211"):
    """Steady-state gain measured by filtering a long sinusoid (the middle part)."""
    t = np.arange(0, 1.0, DT)
    y = cfc_filter(np.sin(2 * np.pi * f * t), DT, cfc, method)
    mid = slice(t.size // 4, 3 * t.size // 4)
    amp = np.sqrt(2 * np.mean(y[mid] ** 2))
    return 20 * np.log10(amp)


@pytest.mark.parametrize("cfc", [60, 180, 600, 1000])
def test_frequency_response_in_j211_corridor(cfc):
    # SAE J211-1 Figure 1 / ISO 6487 Table: +0.5/-1 dB up to f_H = CFC, +0.5/-4 dB at
    # f_N = 1.667 CFC, then upper limit -9 dB/octave and lower -24 dB/octave from f_N.
    f_n = 1.667 * cfc
    for f in (0.1 * cfc, 0.5 * cfc, cfc):
        g = _gain_db(cfc, f)
        assert -1.0 <= g <= 0.5, (cfc, f, g)
    g = _gain_db(cfc, f_n)
    assert -4.0 <= g <= 0.5
    if 2 * f_n < 0.25 / DT:  # away from the bilinear warping near Nyquist
        g2 = _gain_db(cfc, 2 * f_n)
        assert -4.0 - 24.0 <= g2 <= 0.5 - 9.0


def test_methods_differ_only_in_constant():
    a = cfc_coefficients(DT, 1000, "SAE-J211")
    b = cfc_coefficients(DT, 1000 * 2.0775 / (25 / 12), "ISO-6487")
    np.testing.assert_allclose(a, b, rtol=1e-12)
    assert cfc_coefficients(DT, 1000, "ISO-6487") != a


def test_constant_and_any_cfc_value():
    x = np.full(500, 3.25)
    np.testing.assert_allclose(cfc_filter(x, DT, 108), x, rtol=0, atol=1e-12)
    # a short record (shorter than the 10 ms padding) keeps its length
    assert cfc_filter(np.arange(20.0), DT, 60).shape == (20,)


def test_bad_input():
    with pytest.raises(InputDataError, match="sample 2"):
        cfc_filter([0.0, 1.0, np.nan, 1.0], DT, 60, name="11HEAD0000THACX0")
    with pytest.raises(InputDataError, match="at least 3"):
        cfc_filter([1.0, 2.0], DT, 60)
    with pytest.raises(UnknownNameError, match="ISO-6487"):
        cfc_filter(np.zeros(10), DT, 60, method="butter")
    with pytest.raises(InputDataError, match="too low"):
        cfc_filter(np.zeros(10), 1e-3, 1000)
    with pytest.raises(InputDataError, match="positive"):
        cfc_filter(np.zeros(10), DT, -5)


def test_resampling_helpers():
    t = np.arange(0, 0.1, 1e-4)
    x = 3 * t + 1
    grid, y = resample_to_rate(t, x, 20_000)
    np.testing.assert_allclose(y, 3 * grid + 1)
    assert grid[-1] <= t[-1]
    with pytest.raises(SampleRateError, match="extrapolation"):
        resample(t, x, np.array([0.2]))
    ref = np.arange(0, 0.1, 1e-4)
    grid, sl = overlap_grid(ref, np.arange(0.001, 0.2, 2e-4))
    assert grid[0] == pytest.approx(0.001) and sl.stop == ref.size
    with pytest.raises(SampleRateError, match="overlap"):
        overlap_grid(ref, np.arange(0.05, 0.2, 1e-4))
    np.testing.assert_allclose(resultant([3.0], [4.0]), [5.0])
