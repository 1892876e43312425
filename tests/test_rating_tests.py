"""rate_tests (whole-test rating), multi-channel weights, corridors and biofidelity."""
from __future__ import annotations

import numpy as np
import pytest

import naive as R  # tests/naive.py: the plain versions of the kernels
from thor_twin.channels import load_channel_map
from thor_twin.errors import ChannelError, InputDataError, SampleRateError, UnitError, UnknownNameError
from thor_twin.rating import (biofidelity, characteristic_corridor, iso18571, rate_tests, study_weights,
                              weighted_total)
from thor_twin.rating import _kernels as K
from thor_twin.signals import cfc_filter
from thor_twin.testdata import TestRecord

DT = 1e-4


def synthetic_pair(n=2000, codes=None, seed=0, object_type="TH", letter="0", t0=0.0, dt=DT,
                   cand_dt=DT, lag=0.002, gain=1.1):
    """A synthetic reference test and a twin that is late by ``lag`` and ``gain`` too strong
    (labelled synthetic). Reference channels can carry another test-object type or filter letter."""
    cmap = load_channel_map()
    if codes is None:
        codes = [s.code for s in cmap if s.group == "daq"][:16]
    rng = np.random.default_rng(seed)
    t_ref = t0 + np.arange(n) * dt
    t_cand = np.arange(int(round((t_ref[-1] - t0) / cand_dt)) + 1) * cand_dt + t0
    ref = TestRecord("test", t_ref, metadata={"synthetic": True})
    cand = TestRecord("twin", t_cand, metadata={"synthetic": True})
    for i, code in enumerate(codes):
        spec = cmap.get(code)
        amp = 10.0 ** rng.uniform(1, 3)
        tp, w = rng.uniform(0.05, 0.12), rng.uniform(0.008, 0.02)

        def shape(t, shift=0.0):
            return amp * np.exp(-((t - t0 - tp - shift) / w) ** 2) * np.cos(60 * (t - t0 - shift))

        ref_code = code[:10] + object_type + code[12:15] + letter
        ref.add(ref_code, shape(t_ref) + rng.normal(0, 0.01 * amp, n), spec.unit)
        cand.add(code, gain * shape(t_cand, lag), spec.unit)
    return ref, cand


def test_rate_tests_sixteen_channels():
    ref, cand = synthetic_pair()
    r = rate_tests(ref, cand)
    assert len(r.channels) == 16 and r.metric == "iso18571"
    # the total is the weighted sum of the per-channel scores
    assert r.total == pytest.approx(sum(c.weight * c.score for c in r.channels.values()))
    assert sum(c.weight for c in r.channels.values()) == pytest.approx(1.0)
    # each channel equals rating the CFC-filtered pair directly
    code, cr = next(iter(r.channels.items()))
    spec = load_channel_map().get(code)
    direct = iso18571(ref.t, cfc_filter(ref.values(code), DT, spec.cfc), cfc_filter(cand.values(code), DT, spec.cfc))
    assert cr.score == pytest.approx(direct.total, abs=1e-12)
    assert cr.result.shift_s == pytest.approx(0.002, abs=2e-4)
    d = r.to_dict()
    assert set(d["channels"][code]["components"]) == {"corridor", "phase", "magnitude", "slope"}


def test_rate_tests_cora_and_reference_forms():
    # reference from a human subject (HM) and already filtered (letter A = CFC 1000)
    codes = ["11HEAD0000THACX0", "11NECKUP00THFOZ0"]
    ref, cand = synthetic_pair(codes=codes, object_type="HM", letter="A")
    r = rate_tests(ref, cand, metric="cora")
    assert set(r.channels) == {"11HEAD0000HMACXA", "11NECKUP00HMFOZA"}
    assert all(c.cfc == 1000 for c in r.channels.values())
    assert set(next(iter(r.channels.values())).components) == {"corridor", "phase", "size", "progression"}
    r2 = rate_tests(ref, cand, metric="cora", params={"release": "3.6", "k_v": 1})
    assert r2.total >= r.total  # a milder progression exponent cannot lower the score


def test_different_time_bases_are_resampled():
    codes = ["11HEAD0000THACX0", "11LUSP0000THFOZ0"]
    ref, cand_same = synthetic_pair(codes=codes)
    _, cand_20k = synthetic_pair(codes=codes, cand_dt=5e-5)
    a = rate_tests(ref, cand_same)
    b = rate_tests(ref, cand_20k)
    assert all(c.resampled for c in b.channels.values())
    assert b.total == pytest.approx(a.total, abs=0.01)
    ref, cand = synthetic_pair(codes=codes)
    short = TestRecord("short", cand.t[:1000], {c: type(ch)(c, ch.values[:1000], ch.unit)
                                                 for c, ch in cand.channels.items()})
    with pytest.raises(SampleRateError, match="overlap"):
        rate_tests(ref, short)


def test_weights():
    w = study_weights(["11HEAD0000THACX0", "11HEAD0000THACZ0", "11NECKUP00THFOZ0"])
    assert w == {"11HEAD0000THACX0": 0.25, "11HEAD0000THACZ0": 0.25, "11NECKUP00THFOZ0": 0.5}
    assert weighted_total({"11HEAD0000THACX0": 1.0, "11NECKUP00THFOZ0": 0.0}, "equal") == 0.5
    assert weighted_total({"11HEAD0000THACX0": 1.0, "11NECKUP00THFOZ0": 0.0},
                          {"11HEAD0000HMACXA": 3, "11NECKUP00THFOZ0": 1}) == 0.75
    ref, cand = synthetic_pair(codes=["11HEAD0000THACX0", "11NECKUP00THFOZ0"])
    r = rate_tests(ref, cand, weights={"11HEAD0000THACX0": 1.0, "11NECKUP00THFOZ0": 0.0})
    assert r.total == pytest.approx(r.channels["11HEAD0000THACX0"].score)


def test_bad_input():
    ref, cand = synthetic_pair(codes=["11HEAD0000THACX0"], n=500)
    with pytest.raises(UnknownNameError, match="metric"):
        rate_tests(ref, cand, metric="rmse")
    with pytest.raises(ChannelError, match="no channel 11CHST0000THACX0"):
        rate_tests(ref, cand, channels=["11CHST0000THACX0"])
    cand.channels["11HEAD0000THACX0"].values[123] = np.nan
    with pytest.raises(InputDataError, match="sample 123"):
        rate_tests(ref, cand)
    ref, cand = synthetic_pair(codes=["11HEAD0000THACX0"], n=500)
    cand.channels["11HEAD0000THACX0"].unit = "N"
    with pytest.raises(UnitError, match="11HEAD0000THACX0"):
        rate_tests(ref, cand)
    ref, cand = synthetic_pair(codes=["11HEAD0000THACX0"], n=500)
    ref.channels["11HEAD0000THACX0"].values[:] = 0.0
    with pytest.raises(InputDataError, match="all zero"):
        rate_tests(ref, cand)


def _family(n_curves=6, seed=2):
    rng = np.random.default_rng(seed)
    t = np.arange(0, 0.2, 1e-3)
    curves = []
    for _ in range(n_curves):
        a, tp, w = rng.normal(10, 1), rng.normal(0.08, 0.004), rng.normal(0.02, 0.001)
        curves.append((t, a * np.exp(-((t - tp) / w) ** 2)))
    return t, curves


def test_characteristic_corridor_of_identical_and_spread_curves():
    t = np.arange(0, 0.2, 1e-3)
    y = 10 * np.exp(-((t - 0.08) / 0.02) ** 2)
    cor = characteristic_corridor([(t, y), (t, y), (t, y)])
    # chords between arc-length points: within 0.2 % of the peak
    np.testing.assert_allclose(np.interp(t[5:-5], cor.t, cor.average), y[5:-5], atol=0.02)
    assert np.max(cor.sd_y) < 1e-9
    _, curves = _family()
    cor = characteristic_corridor(curves, k=1.0)
    assert np.all(cor.upper >= cor.lower)
    # the mean curve lies inside its own corridor; a curve 3x higher does not
    mean_curve = (cor.t, cor.average)
    res = biofidelity({"head": cor}, {"head": mean_curve})
    assert res.channels["head"].rating == 10.0 and res.acceptable
    far = (cor.t, 3 * cor.average + 5)
    assert biofidelity({"head": cor}, {"head": far}).rating == 0.0


def test_biofidelity_five_points_inside_double_width():
    t = np.linspace(0, 1, 101)
    cor_lo, cor_hi = -np.ones_like(t), np.ones_like(t)
    from thor_twin.rating.corridors import Corridor
    cor = Corridor(t=t, lower=cor_lo, upper=cor_hi, average=np.zeros_like(t), t_mean=t, y_mean=np.zeros_like(t),
                   sd_t=t * 0, sd_y=t * 0)
    ten = biofidelity({"a": cor}, {"a": (t, 0.9 * np.ones_like(t))})
    five = biofidelity({"a": cor}, {"a": (t, 1.5 * np.ones_like(t))})
    zero = biofidelity({"a": cor}, {"a": (t, 2.5 * np.ones_like(t))})
    assert (ten.rating, five.rating, zero.rating) == (10.0, 5.0, 0.0)
    both = biofidelity({"a": cor, "b": cor}, {"a": (t, 0.0 * t), "b": (t, 1.5 + 0 * t)})
    assert both.rating == 7.5 and both.classification == "good"
    # coverage: 10 % of samples outside the corridor rate 10 only with coverage <= 0.9
    y = np.where(t < 0.1, 1.5, 0.0)
    assert biofidelity({"a": cor}, {"a": (t, y)}).rating == 5.0
    assert biofidelity({"a": cor}, {"a": (t, y)}, coverage=0.85).rating == 10.0


def test_ellipse_envelope_kernel_matches_plain_python():
    rng = np.random.default_rng(5)
    cx = np.sort(rng.uniform(0, 1, 30))
    cy, rx, ry = rng.normal(size=30), rng.uniform(0.01, 0.1, 30), rng.uniform(0.1, 1, 30)
    grid = np.linspace(-0.1, 1.1, 200)
    a = K.ellipse_envelope(cx, cy, rx, ry, grid)
    b = R.ellipse_envelope(cx, cy, rx, ry, grid)
    np.testing.assert_allclose(a[0], b[0], equal_nan=True)
    np.testing.assert_allclose(a[1], b[1], equal_nan=True)


@pytest.mark.slow
def test_nbdl_volunteer_corridor_real_data():
    """Real data: the 7 NBDL 15 g frontal volunteer runs (head x acceleration and x
    displacement). The arc-length (ARCGen, registered) average follows the distributed point-wise
    average in shape, within 8 % of the range (measured 5.0 % and 5.1 %, bench_corridors.py: the
    methods differ by design), and every volunteer run lies inside twice the 1-SD corridor on
    >= 85 % of the samples. (The point-wise method reproduces the files: test_rating_corridors.)"""
    from conftest import shared_data
    import scipy.io

    base = shared_data("nbdl_15g_frontal")
    for ch, tol in (("Head_XAccel", 0.08), ("Head_XDisp", 0.08)):
        runs = scipy.io.loadmat(base / f"{ch}.mat", squeeze_me=True, struct_as_record=False)["responseCurves"]
        curves = [(r.data[:, 0] * 1e-3, r.data[:, 1]) for r in runs]
        cor = characteristic_corridor(curves)
        avg = scipy.io.loadmat(base / f"{ch}_PointWiseAvg.mat", squeeze_me=True)["pointAvg"]
        t = avg[:, 0] * 1e-3
        sel = (t >= cor.t[0]) & (t <= cor.t[-1])
        ours = np.interp(t[sel], cor.t, cor.average)
        assert np.corrcoef(ours, avg[sel, 1])[0, 1] > 0.99
        span = max(c[1].max() for c in curves) - min(c[1].min() for c in curves)
        assert np.max(np.abs(ours - avg[sel, 1])) < tol * span
        res = biofidelity({ch: cor}, {ch: (cor.t, cor.average)})
        assert res.rating == 10.0
        for c in curves:
            assert biofidelity({ch: cor}, {ch: c}).channels[ch].inside_double_fraction >= 0.85


def test_cfc_too_high_for_a_2khz_reference_falls_back_and_is_recorded():
    """A 2 kHz reference (NBDL volunteers): CFC 1000 needs > 4155 Hz, so head acceleration is
    rated with CFC 180 (the highest class possible) applied to both signals, and the result says so;
    a channel whose class fits (CFC 60) is untouched."""
    from thor_twin.signals import feasible_cfc

    codes = ["11HEAD0000THACX0", "11HEAD0000THANY0"]
    ref, cand = synthetic_pair(codes=codes, dt=5e-4, n=600, cand_dt=1e-4)
    r = rate_tests(ref, cand)
    acc, ang = r.channels["11HEAD0000THACX0"], r.channels["11HEAD0000THANY0"]
    assert acc.cfc == 180 and acc.cfc_requested == 1000 and acc.to_dict()["cfc_requested"] == 1000
    assert ang.cfc == 60 and ang.cfc_requested is None
    # the same class on both signals: equals rating the pre-filtered pair without further filtering
    expect = iso18571(ref.t, cfc_filter(ref.values("11HEAD0000THACX0"), 5e-4, 180),
                      np.interp(ref.t, cand.t, cfc_filter(cand.values("11HEAD0000THACX0"), 1e-4, 180))).total
    assert acc.score == pytest.approx(expect, abs=1e-12)
    assert feasible_cfc(1000, 1e-4) == 1000 and feasible_cfc(1000, 5e-4) == 180
    assert feasible_cfc(600, 1 / 1500) == 180 and feasible_cfc(180, 1 / 800) == 180
    with pytest.raises(InputDataError, match="every lower class"):
        feasible_cfc(1000, 1 / 200)
