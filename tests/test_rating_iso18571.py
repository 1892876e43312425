"""ISO/TS 18571: agreement with objective_rating_metrics 1.3, the published case, kernels vs
plain Python, and bad input."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

import naive as R  # tests/naive.py: the plain versions of the kernels
from thor_twin.errors import InputDataError, SampleRateError
from thor_twin.rating import _kernels as K
from thor_twin.rating import iso18571

DT = 1e-4


def _shape(kind, t, rng):
    T = t[-1]
    if kind == "halfsine":
        d = rng.uniform(0.3, 0.6) * T
        t0 = rng.uniform(0.1, 0.3) * T
        return np.where((t > t0) & (t < t0 + d), np.sin(np.pi * (t - t0) / d), 0.0)
    if kind == "gauss":
        return np.exp(-((t - rng.uniform(0.3, 0.6) * T) / (rng.uniform(0.05, 0.15) * T)) ** 2)
    if kind == "ringing":
        t0 = rng.uniform(0.1, 0.3) * T
        f = rng.uniform(3, 9) / T
        return np.where(t > t0, np.exp(-(t - t0) / (0.2 * T)) * np.sin(2 * np.pi * f * (t - t0)), 0.0)
    if kind == "trapezoid":
        a, b, c, d = np.sort(rng.uniform(0.1, 0.9, 4)) * T
        return np.interp(t, [0, a, b, c, d, T], [0, 0, 1, 1, 0, 0])
    return np.sin(2 * np.pi * rng.uniform(1, 4) / T * t + rng.uniform(0, 3))


KINDS = ("halfsine", "gauss", "ringing", "trapezoid", "sine")
MODS = ("scale", "noise", "shift", "offset", "flip", "other", "shift_big", "mixed")


def _pairs():
    rng = np.random.default_rng(18571)
    out = []
    for k in range(60):
        n = int(rng.integers(400, 1100))
        t = np.arange(n) * DT
        kind = KINDS[k % len(KINDS)]
        mod = MODS[(k // len(KINDS) + k) % len(MODS)]
        amp = rng.uniform(0.5, 500)
        ref = amp * _shape(kind, t, rng)
        if not np.any(ref):
            ref[n // 2] = amp
        cmp_ = ref.copy()
        if mod == "scale":
            cmp_ = ref * rng.uniform(0.5, 1.6)
        elif mod == "noise":
            cmp_ = ref + rng.normal(0, 0.1 * amp, n)
        elif mod in ("shift", "shift_big"):
            frac = rng.uniform(0.02, 0.19) if mod == "shift" else rng.uniform(0.2, 0.35)
            s = int(frac * n) * (1 if rng.random() < 0.5 else -1)
            cmp_ = np.roll(ref, s)
            if s > 0:
                cmp_[:s] = ref[0]
            else:
                cmp_[s:] = ref[-1]
        elif mod == "offset":
            cmp_ = ref + rng.uniform(-0.3, 0.3) * amp
        elif mod == "flip":
            # noise breaks the exact left/right tie of a pure negated copy (see the tie test)
            cmp_ = -ref * rng.uniform(0.8, 1.2) + rng.normal(0, 0.03 * amp, n)
        elif mod == "other":
            cmp_ = amp * _shape(KINDS[(k + 2) % len(KINDS)], t, rng)
        else:
            cmp_ = 1.2 * np.roll(ref, n // 20) + rng.normal(0, 0.05 * amp, n) + 0.05 * amp
        out.append((f"{kind}-{mod}-{k}", t, ref, cmp_))
    return out


def _orm(t, ref, cmp_):
    orm = pytest.importorskip("objective_rating_metrics.rating")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        o = orm.ISO18571(np.c_[t, ref], np.c_[t, cmp_])
        return (o.overall_rating(-1), o.corridor_rating(-1), o.phase_rating(-1),
                o.magnitude_rating(-1), o.slope_rating(-1))


@pytest.mark.slow
def test_agrees_with_objective_rating_metrics_on_60_pairs():
    pairs = _pairs()
    assert len(pairs) >= 50
    worst = 0.0
    mods = set()
    for label, t, ref, cmp_ in pairs:
        r = iso18571(t, ref, cmp_)
        ours = (r.total, r.corridor, r.phase, r.magnitude, r.slope)
        theirs = _orm(t, ref, cmp_)
        diff = max(abs(a - b) for a, b in zip(ours, theirs))
        worst = max(worst, diff)
        assert diff <= 1e-3, (label, ours, theirs)
        mods.add(label.split("-")[1])
    assert mods == set(MODS)
    assert worst < 1e-3


def test_published_case_sin_vs_1p3_sin():
    t = np.arange(0, 0.150 + DT / 2, DT)
    r = iso18571(t, np.sin(20 * t), 1.3 * np.sin(20 * t))
    assert round(r.total, 3) == 0.713
    assert r.shift_samples == 0 and r.phase == 1.0


def test_identical_curves_score_one_and_internals():
    t = np.arange(1000) * DT
    ref = np.sin(40 * t) * np.exp(-5 * t)
    r = iso18571(t, ref, ref)
    assert r.total == pytest.approx(1.0)
    assert r.grade == "excellent"
    np.testing.assert_allclose(r.outer_upper - r.reference, 0.5 * np.max(np.abs(ref)))
    assert r.corridor_scores.shape == ref.shape and r.warp_ref_index.size >= ref.size


def test_shift_sign_and_size():
    t = np.arange(1000) * DT
    ref = np.exp(-((t - 0.04) / 0.005) ** 2)
    late = np.exp(-((t - 0.045) / 0.005) ** 2)
    r = iso18571(t, ref, late)
    assert r.shift_samples == 50 and r.shift_s == pytest.approx(0.005)
    assert r.phase == pytest.approx((200 - 50) / 200)
    assert iso18571(t, late, ref).shift_samples == -50


def test_negated_copy_tie_prefers_the_lagging_shift():
    # comparison = -2 reference: corr(ref[:-s], cmp[s:]) == corr(ref[s:], cmp[:-s]) exactly in
    # exact arithmetic, so the choice is a tie; ours keeps the lagging shift (rho_L first).
    t = np.arange(800) * DT
    ref = np.exp(-((t - 0.04) / 0.006) ** 2) * np.sin(400 * t)
    r = iso18571(t, ref, -2.0 * ref)
    assert r.shift_samples > 0
    assert r.rho > 0


def test_other_sample_rate_is_resampled_to_10khz():
    t = np.arange(0, 0.1, 5e-5)  # 20 kHz
    ref = np.sin(30 * t)
    r = iso18571(t, ref, 1.1 * ref)
    assert r.resampled and r.t[1] - r.t[0] == pytest.approx(1e-4)
    t10 = np.arange(0, r.t[-1] + 1e-9, 1e-4)
    assert r.total == pytest.approx(iso18571(t10, np.sin(30 * t10), 1.1 * np.sin(30 * t10)).total, abs=1e-3)


def test_kernels_match_plain_python():
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.normal(size=120))
    y = np.cumsum(rng.normal(size=120))
    y[:10] = 0.0
    x[:10] = 0.0  # flat parts create ties in the DTW
    for band in (0, 5, 11, 119):
        a = K.dtw_band_path(x, y, band)
        b = R.dtw_band_path(x, y, band)
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])
    s1, r1 = K.iso_phase_shift(x, y, 25)
    s2, r2 = R.iso_phase_shift(x, y, 25)
    assert s1 == s2 and r1 == pytest.approx(r2, abs=1e-12)
    np.testing.assert_allclose(K.iso_slope(x, DT), R.iso_slope(x, DT), rtol=1e-12)
    np.testing.assert_allclose(K.corridor_scores(x, y, 0.5, 5.0, 2.0), R.corridor_scores(x, y, 0.5, 5.0, 2.0))


def test_bad_input():
    t = np.arange(100) * DT
    ref = np.sin(t * 100)
    with pytest.raises(InputDataError, match="lengths differ"):
        iso18571(t, ref, ref[:-1])
    bad = ref.copy()
    bad[17] = np.nan
    with pytest.raises(InputDataError, match="comparison has NaN/Inf at sample 17"):
        iso18571(t, ref, bad)
    bad[17] = np.inf
    with pytest.raises(InputDataError, match="reference has NaN/Inf at sample 17"):
        iso18571(t, bad, ref)
    with pytest.raises(InputDataError, match="all zero"):
        iso18571(t, np.zeros(100), ref)
    with pytest.raises(InputDataError, match="at least 20"):
        iso18571(t[:10], ref[:10], ref[:10])
    t_bad = t.copy()
    t_bad[50:] += 3e-5
    with pytest.raises(SampleRateError, match="non-uniform"):
        iso18571(t_bad, ref, ref)
