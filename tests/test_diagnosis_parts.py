"""Diagnosis building blocks that need no solver: localisation, noise floor, input checks."""
from __future__ import annotations

import numpy as np
import pytest

from thor_twin.diagnosis import inputs, noise, where
from thor_twin.diagnosis.result import shrink_of
from thor_twin.errors import ChannelError, ConfigError, InputDataError
from thor_twin.pulses import SLED_X, SLED_Z
from thor_twin.testdata import TestRecord

RATE = 10_000.0


def _record(name, extra=0.0, codes=("11HEAD0000THACX0", "11CHST0000THACX0"), inputs_=True, meta=None):
    t = np.arange(2000) / RATE
    pulse = -60.0 * np.sin(np.pi * np.clip(t - 0.005, 0, 0.08) / 0.08)
    rec = TestRecord(name, t, metadata=dict(meta or {"test": "hia_6g_40ms", "rig": "hia"}))
    if inputs_:
        rec.add(SLED_X, pulse, "m/s^2")
        rec.add(SLED_Z, np.zeros_like(t), "m/s^2")
    for i, c in enumerate(codes):
        rec.add(c, (i + 1) * 3.0 * pulse + extra * np.cos(400 * t), "m/s^2")
    return rec


# ---------------------------------------------------------------------------- localisation

def test_shortest_span_matches_brute_force():
    rng = np.random.default_rng(3)
    for _ in range(200):
        e = rng.exponential(size=rng.integers(1, 15))
        e[rng.random(e.size) < 0.3] = 0.0
        i, j = where.shortest_span(e, 0.5)
        total = e.sum()
        if total == 0:
            assert (i, j) == (0, e.size - 1)
            continue
        assert e[i:j + 1].sum() >= 0.5 * total * (1 - 1e-9)
        best = min(b - a for a in range(e.size) for b in range(a, e.size)
                   if e[a:b + 1].sum() >= 0.5 * total * (1 - 1e-9))
        assert j - i == best


def test_localise_finds_the_window_and_band_of_a_burst():
    t = np.arange(3000) / RATE
    ref = np.sin(2 * np.pi * 5 * t)
    burst = 0.2 * np.sin(2 * np.pi * 300 * t) * ((t > 0.12) & (t < 0.14))
    loc = where.localise(t, ref, ref + burst)
    a, b = loc.window_s
    assert 0.11 <= a and b <= 0.15
    lo, hi = loc.band_hz
    assert lo <= 300 <= hi and hi / lo <= 4.0
    # Parseval: band energies and window energies are the same residual energy
    assert np.isclose(loc.band_energy.sum(), loc.window_energy.sum(), rtol=1e-9)
    gw = loc.gap_by_window(0.3)
    assert np.isclose(gw.sum(), 0.3) and np.argmax(gw) in (12, 13)


def test_localise_rejects_bad_input():
    t = np.arange(100) / RATE
    with pytest.raises(InputDataError):
        where.localise(t, np.zeros(100), np.zeros(99))
    bad = np.zeros(100)
    bad[5] = np.nan
    with pytest.raises(InputDataError, match="NaN"):
        where.localise(t, bad, np.zeros(100))


def test_component_gaps_sum_to_channel_gap():
    comps = {"corridor": 0.7, "phase": 0.9, "magnitude": 0.8, "slope": 0.75}
    w = {"corridor": 0.4, "phase": 0.2, "magnitude": 0.2, "slope": 0.2}
    g = where.component_gaps(comps, w)
    total = sum(w[k] * comps[k] for k in w)
    assert np.isclose(sum(g.values()), 1 - total)
    assert where.dominant(g) == "corridor"
    with pytest.raises(InputDataError, match="lack"):
        where.component_gaps({"corridor": 1.0}, w)


def test_metric_weights_are_the_results_own_and_rebuild_the_total():
    """Both metrics' results state their component weights; the diagnosis takes them from
    there (they rebuild each total, so the component gaps add up to the channel gap) and refuses
    any other result instead of falling back to equal weights."""
    from thor_twin.diagnosis.core import metric_weights
    from thor_twin.rating import CORAParams, cora, iso18571

    t = np.arange(1500) / 10_000.0
    ref = np.sin(2 * np.pi * 8 * t) * np.exp(-20 * t)
    cmp_ = 0.8 * np.sin(2 * np.pi * 8 * (t - 0.002)) * np.exp(-18 * t)
    for res in (iso18571(t, ref, cmp_), cora(t, ref, cmp_, CORAParams(g_1=0.4, g_2=0.6, g_v=0.2))):
        w = metric_weights(res)
        assert list(w) == list(res.components)
        assert np.isclose(sum(w.values()), 1.0)
        assert np.isclose(sum(w[k] * res.components[k] for k in w), res.total, atol=1e-9)
        gaps = where.component_gaps(res.components, w)
        assert np.isclose(sum(gaps.values()), 1.0 - res.total, atol=1e-9)
    with pytest.raises(ConfigError, match="no component weights for a SimpleNamespace"):
        from types import SimpleNamespace

        metric_weights(SimpleNamespace(components={"corridor": 1.0}, params=None))


# ---------------------------------------------------------------------------- noise floor

def test_pooled_std_and_floor():
    assert noise.pooled_std([[1.0]]) is None
    s = noise.pooled_std([[1.0, 3.0], [10.0, 10.0, 13.0]])
    # (2 + 6) / (1 + 2)
    assert np.isclose(s, np.sqrt(8.0 / 3.0))
    assert noise.floor_from_scatter(0.0, 2) == noise.MIN_FLOOR
    assert np.isclose(noise.floor_from_scatter(0.01, 4), noise.Z_FLOOR * 0.01 / 2)


def test_bootstrap_improvement_sees_sign():
    rng = np.random.default_rng(0)
    before = 0.1 + 0.01 * rng.random(50)
    good = noise.bootstrap_improvement(before, before - 0.02)
    assert good["p_improve"] == 1.0 and np.isclose(good["mean"], 0.02)
    null = noise.bootstrap_improvement(before, before + rng.normal(0, 0.01, 50))
    assert 0.0 < null["p_improve"] < 1.0
    assert null["lo"] < 0 < null["hi"] or abs(null["mean"]) > 0.002


def test_repeat_groups_by_condition():
    a = _record("a", meta={"condition": "c1"})
    b = _record("b", meta={"condition": "c1"})
    c = _record("c", meta={"condition": "c2"})
    assert noise.repeat_groups([a, b, c]) == [["a", "b"]]


def test_shrink_of():
    assert shrink_of(0.2, 0.05) == pytest.approx(0.75)
    assert shrink_of(0.0, 0.0) == 0.0


# ---------------------------------------------------------------------------- input checks

def test_split_overlap_by_name_and_by_content():
    a, b = _record("a"), _record("b", extra=1.0)
    inputs.check_split([a], [b])
    with pytest.raises(InputDataError, match="overlap: a in both"):
        inputs.check_split([a], [_record("a")])
    with pytest.raises(InputDataError, match="same data as calibration test a"):
        inputs.check_split([a], [_record("a_copy")])
    with pytest.raises(InputDataError, match="at least one validation"):
        inputs.check_split([a], [])


def test_different_channel_sets_is_an_error():
    a = _record("a")
    b = _record("b", codes=("11HEAD0000THACX0", "11PELV0000THACZ0"))
    with pytest.raises(ChannelError, match="different channel sets: b lacks 11CHST0000THACX0 that a has; has 11PELV0000THACZ0"):
        inputs.common_channels([a, b])
    assert inputs.common_channels([a, _record("c", extra=2.0)]) == ["11HEAD0000THACX0", "11CHST0000THACX0"]


def test_no_input_channel_is_an_error():
    with pytest.raises(ChannelError, match="no input channel"):
        inputs.input_keys(_record("x", inputs_=False))
    nb = _record("n", inputs_=False, meta={"rig": "nbdl"})
    with pytest.raises(ChannelError, match="T1 motion"):
        inputs.input_keys(nb)
