"""Injury criteria against closed forms, brute force and hand-derived values."""
from __future__ import annotations

import math

import numpy as np
import pytest

import naive as R  # tests/naive.py: the plain versions of the kernels
from thor_twin import criteria_kernels as K
from thor_twin.errors import InputDataError, UnknownNameError
from thor_twin.injury import (BC_FZC, BC_MYC, bric, brinkley, dri, hic, injury_summary, lower_neck_bc,
                              lumbar_load, nij)
from thor_twin.testdata import TestRecord
from thor_twin.units import G0

DT = 1e-4


def _half_sine(peak=60.0, dur=0.030, t0=0.010, n=1000):
    t = np.arange(n) * DT
    return t, np.where((t >= t0) & (t <= t0 + dur), peak * np.sin(np.pi * (t - t0) / dur), 0.0).clip(0)


def test_hic_half_sine():
    t, a = _half_sine()
    # closed form: centred window L, HIC = L * (2 A T / (pi L) sin(pi L / 2T))^2.5;
    # HIC15 at L = 15 ms: 321.7; HIC36 unconstrained optimum near L = 20 ms: 346.9
    assert hic(t, a, 0.015).value == pytest.approx(321.7, rel=1e-3)
    r36 = hic(t, a, 0.036)
    assert r36.value == pytest.approx(346.9, rel=1e-3)
    assert r36.duration == pytest.approx(0.0202, abs=3e-4)
    r15 = hic(t, a, 0.015)
    assert r15.duration <= 0.015 + 1e-12 and r15.t1 == pytest.approx(0.0175)


def test_hic_equals_brute_force_on_random_pulses():
    rng = np.random.default_rng(11)
    for _ in range(4):
        t = np.arange(150) * DT
        a = np.abs(rng.normal(30, 20, t.size)) * (rng.random(t.size) > 0.2)
        for w in (0.003, 0.0075):
            ours = K.hic_search(t, a, w)
            brute = R.hic_search(t, a, w)
            assert ours[0] == pytest.approx(brute[0], rel=1e-12)
            assert ours[1:] == brute[1:]


def test_hic_equals_crashmetrics():
    cm = pytest.importorskip("crashmetrics.pedestrian.hic")
    t, a = _half_sine(80, 0.012, 0.005, 400)
    assert hic(t, a, 0.015).value == pytest.approx(cm.calculate_hic(t, a, 15.0).value, rel=1e-9)


def test_dri_step_closed_form():
    t = np.arange(2000) * DT
    z = 0.224
    expected = 10 * (1 + math.exp(-z * math.pi / math.sqrt(1 - z * z)))
    assert expected == pytest.approx(14.8575, abs=1e-4)
    r = dri(t, np.full(t.size, 10.0))
    assert r.value == pytest.approx(expected, rel=1e-6)
    assert r.t_peak == pytest.approx(math.pi / (52.9 * math.sqrt(1 - z * z)), abs=DT)


def test_brinkley_single_axis_equals_dri_over_limit():
    t = np.arange(2000) * DT
    az = np.full(t.size, 10.0)
    r = brinkley(t, None, None, az)
    assert r.beta == pytest.approx(dri(t, az).value / 13.4, rel=1e-9)
    # negative x uses the negative limit: a -10 g step gives DRx min = -14.86 (zeta 0.2 differs)
    rx = brinkley(t, -az, None, None, axes={"x": (52.9, 0.224)})
    assert rx.beta == pytest.approx(dri(t, az).value / 28.0, rel=1e-6)
    with pytest.raises(UnknownNameError, match="risk level"):
        brinkley(t, az, None, None, limits="extreme")


def test_neck_and_lumbar_by_hand():
    fz = np.array([0.0, -2715.0, -5430.0, 1000.0])
    my = np.array([0.0, 70.5, 0.0, 141.0])
    r = lower_neck_bc(fz, my)
    assert BC_FZC == 5430 and BC_MYC == 141
    assert r.value == pytest.approx(1.0)  # 0.5 + 0.5 at sample 1 and 1.0 at 2 and 3
    lum = lumbar_load(np.array([100.0, -7000.0, -10.0]), t=np.array([0.0, 0.1, 0.2]))
    assert lum.value == 7000.0 and lum.exceeds and lum.t_peak == 0.1 and lum.limit == 6672.0


def test_nij_modes_and_dummies():
    fz = np.array([4200.0 / 2, -4520.0 / 2])
    my = np.array([-79.2 / 2, 60.0])
    r = nij(fz, my, dummy="THOR")
    assert r.modes["NTE"] == pytest.approx(1.0) and r.modes["NCF"] == pytest.approx(1.5)
    assert r.value == pytest.approx(1.5) and r.mode == "NCF"
    h3 = nij(np.array([6806.0, 0.0]), np.array([0.0, 0.0]), dummy="Hybrid3-50M", fx=np.array([1000.0, 0.0]))
    # M_oc = 0 - 0.01778 * 1000 = -17.78 (extension): 1 + 17.78 / 135
    assert h3.value == pytest.approx(1 + 17.78 / 135)
    alt = nij(fz, my, dummy="THOR", intercepts="thor-pyisomme")
    assert alt.intercepts == (4200.0, 6400.0, 88.1, 117.0)
    with pytest.raises(UnknownNameError, match="dummy"):
        nij(fz, my, dummy="WorldSID")


def test_bric_by_hand():
    r = bric(wy=np.array([0.0, -56.45, 10.0]))
    assert r.value == pytest.approx(1.0)
    r = bric(wx=np.array([66.25, 0]), wy=np.array([0, 56.45]), wz=np.array([-42.87, 1]))
    assert r.value == pytest.approx(math.sqrt(3))


def test_bad_input():
    t, a = _half_sine()
    with pytest.raises(InputDataError, match="non-negative"):
        hic(t, a - 1.0, 0.015)
    bad = a.copy()
    bad[5] = np.nan
    with pytest.raises(InputDataError, match="sample 5"):
        hic(t, bad, 0.015)
    with pytest.raises(InputDataError, match="time stamps"):
        hic(t[:10], a[:11], 0.015)


def test_injury_summary_on_a_record():
    t = np.arange(1500) * DT
    rec = TestRecord("synthetic", t, metadata={"synthetic": True})
    _, hx = _half_sine(60.0, 0.030, 0.010, 1500)
    rec.add("11HEAD0000THACX0", hx * G0, "m/s^2")
    rec.add("11HEAD0000THACZ0", np.zeros_like(t), "m/s^2")
    rec.add("11HEAD0000THAVY0", 20 * np.sin(40 * t), "rad/s")
    rec.add("11NECKUP00THFOZ0", -1000 * np.sin(30 * t), "N")
    rec.add("11NECKUP00THMOY0", 30 * np.sin(30 * t), "N*m")
    rec.add("11NECKLO00THFOZ0", -2000 * np.sin(30 * t), "N")
    rec.add("11NECKLO00THMOY0", 50 * np.sin(30 * t), "N*m")
    rec.add("11LUSP0000THFOZ0", -3000 * np.sin(30 * t), "N")
    rec.add("10SLED000000ACZ0", -10 * G0 * (t > 0.01), "m/s^2")
    s = injury_summary(rec)
    # CFC 1000 barely changes a 30 ms half-sine: HIC close to the unfiltered value
    assert s["HIC15"]["value"] == pytest.approx(321.7, rel=0.01)
    assert s["lumbar_load"]["value"] == pytest.approx(3000, rel=0.01)
    assert s["BC"]["value"] == pytest.approx(2000 / 5430 + 50 / 141, rel=0.02)
    assert 13 < s["DRI"]["value"] < 15.5
    assert set(s["skipped"]) == set()
    assert "BrIC" in s and "Nij" in s and "Brinkley_beta" in s
