"""CORA: every component on analytic cases whose expected values are derived by hand here."""
from __future__ import annotations

import numpy as np
import pytest

import naive as R  # tests/naive.py: the plain versions of the kernels
from thor_twin.errors import InputDataError, UnknownNameError
from thor_twin.rating import CORAParams, cora
from thor_twin.rating import _kernels as K
from thor_twin.rating.cora import evaluation_interval

DT = 1e-4
T = np.arange(1001) * DT  # 0 .. 100 ms


def _triangle(t, t0, tp, t1, peak):
    return np.interp(t, [t0, tp, t1], [0.0, peak, 0.0], left=0.0, right=0.0)


def test_interval_thresholds_by_hand():
    # triangle 10 -> 30 -> 60 ms, peak 10. |x| >= 3 % of peak first at 10 + 0.03*20 = 10.6 ms;
    # |x| >= 7.5 % last at 60 - 0.075*30 = 57.75 ms -> sample 57.7 ms (577).
    # span 47.1 ms; start 10.6 - 0.01*47.1 = 10.129 -> first sample >= it: 10.2 ms (102);
    # end 57.7 + 0.2*47.1 = 67.12 -> last sample <= it: 67.1 ms (671).
    x = _triangle(T, 0.010, 0.030, 0.060, 10.0)
    i0, i1 = evaluation_interval(T, x, CORAParams())
    assert (i0, i1) == (102, 671)
    i0, i1 = evaluation_interval(T, x, CORAParams(t_min=0.02, t_max=0.05))
    assert (i0, i1) == (200, 500)


def test_corridor_by_hand():
    # constant offset d = 2.75 on a reference with max 10: inner 0.5, outer 5 ->
    # every sample scores ((5 - 2.75) / 4.5)^2 = 0.25; with K = 1: 0.5.
    x = _triangle(T, 0.0, 0.05, 0.1, 10.0) + 0.0
    p = CORAParams(t_min=0.0, t_max=0.1)
    r = cora(T, x, x + 2.75, p)
    assert r.corridor == pytest.approx(0.25)
    assert cora(T, x, x + 2.75, CORAParams(t_min=0.0, t_max=0.1, k=1.0)).corridor == pytest.approx(0.5)
    # inside the inner corridor: 1; outside the outer: 0
    assert cora(T, x, x + 0.4, p).corridor == 1.0
    assert cora(T, x, x + 5.1, p).corridor == 0.0
    np.testing.assert_allclose(r.outer_upper - r.reference, 5.0)


def test_size_by_hand():
    # y = 0.5 x: K(0) = 1 (best shift 0), energies 0.25 : 1 -> E_G = 0.25, E_V = 1, E_P = 1
    x = np.exp(-((T - 0.05) / 0.008) ** 2)
    r = cora(T, x, 0.5 * x, CORAParams(t_min=0.0, t_max=0.1))
    assert r.shift_samples == 0
    assert r.size == pytest.approx(0.25)
    assert r.progression == pytest.approx(1.0)
    assert r.phase == 1.0
    assert cora(T, x, 0.5 * x, CORAParams(t_min=0.0, t_max=0.1, k_g=2)).size == pytest.approx(0.0625)


def test_phase_by_hand():
    # a Gaussian 4 ms late on a 100 ms interval: delta = 4 ms, D_MIN T = 1 ms, D_MAX T = 12 ms
    # -> E_P = (12 - 4) / (12 - 1) = 8/11; the shifted curves coincide: E_V = E_G = 1.
    x = np.exp(-((T - 0.04) / 0.005) ** 2)
    y = np.exp(-((T - 0.044) / 0.005) ** 2)
    p = CORAParams(t_min=0.0, t_max=0.1)
    r = cora(T, x, y, p)
    assert r.shift_samples == 40
    assert r.phase == pytest.approx(8 / 11)
    assert r.progression == pytest.approx(1.0, abs=1e-9)
    assert r.size == pytest.approx(1.0, abs=1e-6)
    # 0.5 ms is inside D_MIN: 1; 15 ms beyond D_MAX: 0
    assert cora(T, x, np.exp(-((T - 0.0405) / 0.005) ** 2), p).phase == 1.0
    assert cora(T, x, np.exp(-((T - 0.055) / 0.005) ** 2), p).phase == 0.0
    assert cora(T, x, y, CORAParams(t_min=0.0, t_max=0.1, k_p=2)).phase == pytest.approx((8 / 11) ** 2)


def test_progression_by_hand():
    # y = cos(a) x + sin(a) z with x, z orthogonal and of equal energy on the interval and no
    # shift allowed (INT_MIN = 1): K = cos(a), E_G = 1, E_V = ((1 + cos a) / 2) ** K_V.
    t = np.arange(1000) * DT
    x = np.sin(2 * np.pi * 10 * t)
    z = np.cos(2 * np.pi * 10 * t)
    a = 0.6
    y = np.cos(a) * x + np.sin(a) * z
    p = CORAParams(t_min=0.0, t_max=t[-1], int_min=1.0)
    r = cora(t, x, y, p)
    assert r.k_max == pytest.approx(np.cos(a), abs=1e-9)
    assert r.progression == pytest.approx(((1 + np.cos(a)) / 2) ** 10, rel=1e-6)
    assert r.size == pytest.approx(1.0, abs=1e-9)
    assert cora(t, x, y, CORAParams(t_min=0.0, t_max=t[-1], int_min=1.0, k_v=1)).progression == \
        pytest.approx((1 + np.cos(a)) / 2, rel=1e-6)


def test_total_weights_by_hand():
    x = np.exp(-((T - 0.05) / 0.008) ** 2)
    r = cora(T, x, 0.5 * x, CORAParams(t_min=0.0, t_max=0.1))
    cc = (0.5 * r.progression + 0.25 * r.size + 0.25 * r.phase) / 1.0
    assert r.cross_correlation == pytest.approx(cc)
    assert r.total == pytest.approx(0.5 * r.corridor + 0.5 * cc)
    r2 = cora(T, x, 0.5 * x, {"t_min": 0.0, "t_max": 0.1, "g_1": 3, "g_2": 1})
    assert r2.total == pytest.approx((3 * r.corridor + cc) / 4)


def test_identical_is_one_and_releases():
    x = _triangle(T, 0.01, 0.03, 0.06, 10.0)
    assert cora(T, x, x).total == pytest.approx(1.0)
    assert CORAParams.for_release("3.6").release == "3.6"
    with pytest.raises(UnknownNameError, match="release"):
        CORAParams.for_release("9.9")
    with pytest.raises(UnknownNameError, match="k_q"):
        cora(T, x, x, {"k_q": 1})
    with pytest.raises(InputDataError, match="a_0 < b_0"):
        CORAParams(a_0=0.6)
    with pytest.raises(InputDataError, match="all zero"):
        cora(T, np.zeros_like(T), x)


def test_cross_correlation_kernel_matches_plain_python():
    rng = np.random.default_rng(3)
    x, y = rng.normal(size=80), rng.normal(size=80)
    a = K.cora_cross_correlation(x, y, 15)
    b = R.cora_cross_correlation(x, y, 15)
    assert a[0] == b[0] and a[1] == pytest.approx(b[1])
    np.testing.assert_allclose(a[2], b[2], rtol=1e-12)
