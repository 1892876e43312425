"""Channel codes, channel map, units, test records, pulses and the test matrix."""
import math

import numpy as np
import pytest

from thor_twin.channels import ChannelCode, load_channel_map
from thor_twin.errors import ChannelError, ConfigError, InputDataError, OutputError, SampleRateError, UnitError, UnknownNameError
from thor_twin.io.atomic import atomic_dir
from thor_twin.pulses import SLED_X, SLED_Z, PulseSpec, get_test, load_test_matrix, sled_input, spec_of_record
from thor_twin.rig_inputs import T1_MOTION, T1_MOTION_KEYS, t1_motion_codes
from thor_twin.testdata import TestRecord
from thor_twin.units import G0, from_si, to_si


def test_code_parsing():
    c = ChannelCode.parse("11NECKUP00THFOZA")
    assert (c.main_location, c.fine_location_1, c.fine_location_3, c.dimension, c.direction) == ("NECK", "UP", "TH", "FO", "Z")
    assert c.cfc == 1000 and c.si_unit == "N" and c.region == "neck"
    assert ChannelCode.parse("11SPIN0100THACXC").region == "thorax"
    assert ChannelCode.parse("11SPIN1200THACX0").region == "lumbar"
    assert c.match_key == ChannelCode.parse("11NECKUP00HMFOZ0").match_key
    for bad in ("11NECKUP00THFOZ", "11neckup00thfoza", "11NECKUP00THFOQA", "11NECKUP00THFOZK"):
        with pytest.raises(ChannelError):
            ChannelCode.parse(bad)


def test_channel_map_is_consistent():
    cm = load_channel_map()
    assert len(cm) >= 30
    topics = cm.topics()
    assert "/sled/accel" in topics and "/thor/lumbar/wrench" in topics
    daq = cm.group("daq")
    assert len(daq) >= 10
    for spec in cm:
        assert spec.parsed.filter_class == "0"  # topics carry raw values


def test_channel_map_find_by_exact_code_then_match_key():
    cm = load_channel_map()
    lap = "11SEBE0000B6FO00"
    assert cm.find(lap).code == lap  # exact code first, although B3 / B6 / B7 share a match key
    assert cm.find("11HEAD0000HMACXA").code == "11HEAD0000THACX0"  # volunteer code, filtered
    assert cm.find("11FEMRRI00THMOZ0") is None
    with pytest.raises(ChannelError):
        cm.find("bad")
    # entries sharing a match key agree on what a lookup by key is used for (group, unit, CFC)
    by_key = {}
    for spec in cm:
        by_key.setdefault(spec.parsed.match_key, []).append(spec)
    for key, specs in by_key.items():
        assert len({(s.group, s.unit, s.cfc) for s in specs}) == 1, key
        assert cm.find(key[:10] + "XX" + key[12:15] + "0") is specs[0]


def test_rig_input_table():
    assert [ChannelCode.parse(c).match_key for c in T1_MOTION] == list(T1_MOTION_KEYS)
    assert [ChannelCode.parse(c).match_key for c in t1_motion_codes("HM")] == list(T1_MOTION_KEYS)
    assert t1_motion_codes("HM")[2] == "11SPIN0100HMANY0" and T1_MOTION[0] == "11SPIN0100THDSX0"
    cm = load_channel_map()
    assert all(cm.get(c).group == "input" for c in (SLED_X, SLED_Z))


def test_spec_of_record_precedence_and_error():
    t = np.arange(50) * 1e-4
    hia = get_test("hia_6g_40ms")
    named = TestRecord("run 7", t, metadata={"test": "hia_6g_40ms"})
    assert spec_of_record(named) == hia
    assert spec_of_record(named, "vdt_10g_40ms").name == "vdt_10g_40ms"  # explicit test first
    custom = hia.to_dict()
    custom.pop("name")
    custom["harness_pretension_n"] = 120.0
    rec = TestRecord("run 8", t, metadata={"test": "hia_6g_40ms", "test_spec": custom})
    spec = spec_of_record(rec)
    assert spec.harness_pretension_n == 120.0 and spec.name == "hia_6g_40ms"
    assert spec.duration_s == hia.duration_s  # the spec's own; a replay runs rec.duration_s
    assert spec_of_record(TestRecord("r", t, metadata={"test_spec": hia})) is hia
    with pytest.raises(InputDataError, match="test run 9: its metadata names no test spec"):
        spec_of_record(TestRecord("run 9", t, metadata={"rig": "hia"}))


def test_units_roundtrip():
    v, si = to_si([1.0, 2.0], "g")
    assert si == "m/s^2" and v[1] == pytest.approx(2 * G0)
    assert from_si(v, "g")[1] == pytest.approx(2.0)
    with pytest.raises(UnitError):
        to_si([1.0], "furlong")


def test_record_validation():
    t = np.arange(100) * 1e-4
    rec = TestRecord("x", t)
    rec.add("11HEAD0000THACX0", np.zeros(100), "m/s^2")
    assert rec.rate_hz == pytest.approx(10_000)
    assert rec.duration_s == pytest.approx(0.01)  # 100 samples of 0.1 ms
    assert TestRecord("late", t + 0.25).duration_s == pytest.approx(0.01)
    with pytest.raises(InputDataError):
        rec.add("11HEAD0000THACZ0", np.zeros(99), "m/s^2")
    t2 = t.copy()
    t2[50:] += 0.5e-4
    with pytest.raises(SampleRateError, match="non-uniform"):
        TestRecord("y", t2)
    rec.channels["11HEAD0000THACX0"].values[3] = np.nan
    with pytest.raises(InputDataError, match="sample 3"):
        rec.check_finite()


def test_matrix_names_and_pulses():
    m = load_test_matrix()
    for fac in ("hia", "vdt"):
        for g in (6, 8, 10, 12):
            for r in (40, 70, 100):
                spec = m[f"{fac}_{g}g_{r}ms"]
                t, ch = sled_input(spec)
                axis = SLED_X if fac == "hia" else SLED_Z
                assert ch[axis].min() == pytest.approx(-g * G0, rel=1e-3)
                assert t.size == round(spec.duration_s * 1e4)
    for name in ("drop_trapezoid_a", "drop_trapezoid_b", "drop_halfsine_orion", "cfr25_562_down",
                 "cfr25_562_forward", "cfr27_562_down", "cfr27_562_forward"):
        assert name in m
    # 14 CFR 25.562(b)(2): 44 ft/s = 13.41 m/s from the triangle's area
    t, ch = sled_input(m["cfr25_562_forward"])
    assert -np.trapezoid(ch[SLED_X], t) == pytest.approx(13.411, rel=2e-3)
    with pytest.raises(UnknownNameError, match="did you mean"):
        get_test("vdt_10g_41ms")


def test_absurd_pulses_refused():
    with pytest.raises(InputDataError, match="absurd"):
        PulseSpec("half_sine", peak_g=5000, rise_s=0.04)
    with pytest.raises(InputDataError):
        PulseSpec("half_sine", peak_g=float("nan"), rise_s=0.04)
    with pytest.raises(ConfigError):
        PulseSpec("square", peak_g=5, rise_s=0.04)


def test_half_sine_closed_form():
    p = PulseSpec("half_sine", peak_g=10, rise_s=0.04)
    t = np.linspace(0, 0.1, 100001)
    dv = np.trapezoid(p.magnitude(t), t)
    assert dv == pytest.approx(2 * 10 * G0 * 0.08 / math.pi, rel=1e-6)


def test_atomic_dir_refuses_overwrite_and_cleans_up(tmp_path):
    target = tmp_path / "out"
    with atomic_dir(target) as d:
        (d / "a").write_text("1")
    assert (target / "a").read_text() == "1"
    with pytest.raises(OutputError, match="exists"):
        with atomic_dir(target):
            pass
    with pytest.raises(RuntimeError):
        with atomic_dir(tmp_path / "other") as d:
            (d / "a").write_text("x")
            raise RuntimeError("boom")
    assert not (tmp_path / "other").exists()
    assert not [p for p in tmp_path.iterdir() if "partial" in p.name]
