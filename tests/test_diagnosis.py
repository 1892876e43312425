"""The gap diagnosis end to end: bad input, a reduced self-check, the JSON schema, the report, the CLI."""
from __future__ import annotations

import json

import numpy as np
import pytest

from thor_twin.cli import main as cli_main
from thor_twin.errors import ChannelError, ConfigError, InputDataError, UnknownNameError
from thor_twin.pulses import SLED_X, SLED_Z
from thor_twin.testdata import TestRecord

RATE = 10_000.0


def _record(name, scale=1.0, codes=("11HEAD0000THACX0", "11CHST0000THACX0"), with_input=True):
    t = np.arange(2000) / RATE
    pulse = -60.0 * np.sin(np.pi * np.clip(t - 0.005, 0, 0.08) / 0.08)
    rec = TestRecord(name, t, metadata={"test": "hia_6g_40ms", "rig": "hia"})
    if with_input:
        rec.add(SLED_X, pulse, "m/s^2")
        rec.add(SLED_Z, np.zeros_like(t), "m/s^2")
    for i, c in enumerate(codes):
        rec.add(c, scale * (i + 1) * 3.0 * pulse, "m/s^2")
    return rec


# ---------------------------------------------------------------------------- bad input

def test_overlapping_split_is_an_error():
    from thor_twin.diagnosis import diagnose

    a, b = _record("a"), _record("b", 1.1)
    with pytest.raises(InputDataError, match="overlap: a in both"):
        diagnose([a, b], [_record("a", 1.2)])
    with pytest.raises(InputDataError, match="same data as calibration test b"):
        diagnose([a, b], [_record("b_again", 1.1)])


def test_different_channel_sets_are_an_error():
    from thor_twin.diagnosis import diagnose

    other = _record("c", 1.3, codes=("11HEAD0000THACX0",))
    with pytest.raises(ChannelError, match="different channel sets: c lacks 11CHST0000THACX0"):
        diagnose([_record("a"), _record("b", 1.1)], [other])


def test_test_without_input_channel_is_an_error():
    from thor_twin.diagnosis import diagnose

    with pytest.raises(ChannelError, match="test v has no input channel"):
        diagnose([_record("a")], [_record("v", 1.2, with_input=False)])


def test_unknown_candidate_is_an_error():
    from thor_twin.diagnosis import diagnose

    with pytest.raises(UnknownNameError, match="unknown candidate 'neck_dampng'.*neck_damping"):
        diagnose([_record("a")], [_record("v", 1.2)], candidates=["neck_dampng"])
    with pytest.raises(UnknownNameError, match="calibration:<parameter>"):
        diagnose([_record("a")], [_record("v", 1.2)], candidates=["calibration:no.such"])


def test_cli_reports_bad_input(tmp_path, capsys):
    from thor_twin.io.bag import write_test_bag

    bag = tmp_path / "a_bag"
    write_test_bag(bag, _record("a"))
    rc = cli_main(["diagnose", "--calibration", str(bag), "--validation", str(bag)])
    err = capsys.readouterr().err
    assert rc == 2 and "thor-twin diagnose: error:" in err and "overlap" in err
    rc = cli_main(["diagnose", "--calibration", str(bag), "--validation", str(bag), "--candidates", "bogus"])
    assert rc == 2 and "unknown candidate 'bogus'" in capsys.readouterr().err
    rc = cli_main(["diagnose", "--self-check", "--effects", "bogus"])
    assert rc == 2 and "unknown candidate 'bogus'" in capsys.readouterr().err
    rc = cli_main(["diagnose", "--calibration", str(bag), "--validation", str(tmp_path / "other"),
                   "--min-signature-gap", "0.02"])
    assert rc == 2 and "--min-signature-gap belongs to --self-check" in capsys.readouterr().err


# ---------------------------------------------------------------------------- end to end

@pytest.fixture(scope="module")
def helmet_case():
    """A reduced self-check case: helmet_mass withheld (synthetic lab data), few candidates."""
    from thor_twin.diagnosis import diagnose
    from thor_twin.diagnosis.selfcheck import make_case

    cal, val, params, _, _ = make_case("helmet_mass", 1)
    d = diagnose(cal, val, candidates=["helmet_mass", "channel_gain", "calibration:oc_joint.stiffness_scale"],
                 workers=1, refine_top=2, max_steps=2)
    return d, params


@pytest.mark.slow
def test_diagnosis_names_the_withheld_effect(helmet_case):
    d, params = helmet_case
    assert d.verdict.explained and d.verdict.name == "helmet_mass", d.summary()
    assert d.verdict.shrink > 0.5
    assert d.verdict.gap_after < d.verdict.gap_before
    assert d.candidates[0].fitted and d.candidates[0].name == "helmet_mass"
    # the shrink is measured on validation tests the fit did not see
    assert set(d.calibration_tests).isdisjoint(d.validation_tests)


@pytest.mark.slow
def test_json_schema(helmet_case):
    d, _ = helmet_case
    j = json.loads(d.dumps())
    assert set(j) >= {"metric", "calibration_tests", "validation_tests", "noise_floor", "baseline",
                      "candidates", "verdict"}
    assert j["metric"] == "iso18571" and isinstance(j["noise_floor"], float)
    assert j["synthetic"] is True  # from the lab records' metadata, not from their names
    base = j["baseline"]
    assert base["gap_validation"] == pytest.approx(d.verdict.gap_before)
    for ch in base["channels"]:
        assert set(ch) >= {"channel", "region", "gap", "components", "window_s", "band_hz"}
        assert sum(ch["components"].values()) == pytest.approx(ch["gap"], abs=1e-9)
        assert ch["window_s"][0] < ch["window_s"][1] and ch["band_hz"][0] < ch["band_hz"][1]
    shrinks = [c["shrink"] for c in j["candidates"] if c["validated"]]
    assert shrinks == sorted(shrinks, reverse=True)
    for c in j["candidates"]:
        assert c["kind"] in ("effect", "calibration", "model")
        assert isinstance(c["parts"], list) and c["parts"] and isinstance(c["at_bound"], list)
        if c["validated"]:
            assert c["shrink"] == pytest.approx((base["gap_validation"] - c["gap_validation"]) / base["gap_validation"])
    v = j["verdict"]
    assert set(v) >= {"name", "explained", "gap_before", "gap_after", "shrink", "steps", "kind",
                      "explained_fraction", "residual"}
    # issue 11: the steps in order, the first one is the verdict's name, the shrinks add up
    step = v["steps"][0]
    assert step["name"] == v["name"] == "helmet_mass" and step["kind"] == v["kind"] == "effect"
    assert step["parts"] == ["head"] and step["explained"] and set(step["params"]) == {"mass", "cg_dx", "cg_dz", "inertia"}
    # the paired step floor (from the lab-nuisance replicas) is part of the step's floor
    assert isinstance(step["paired_floor"], float) and 0.003 <= step["paired_floor"] <= step["noise_floor"]
    assert sum(st["shrink"] for st in v["steps"]) == pytest.approx(v["shrink"])
    assert v["steps"][-1]["gap_after"] == pytest.approx(v["gap_after"])
    frac = (v["gap_before"] - v["gap_after"]) / (v["gap_before"] - j["nuisance_gap"])
    assert v["explained_fraction"] == pytest.approx(frac)
    assert v["residual"] and {"channel", "gap", "window_s", "band_hz", "component"} <= set(v["residual"][0])


@pytest.mark.slow
def test_report_is_written(helmet_case, tmp_path):
    from thor_twin.diagnosis import write_report
    from thor_twin.errors import OutputError

    d, _ = helmet_case
    out = write_report(d, tmp_path / "rep")
    names = {p.name for p in out.iterdir()}
    assert {"index.html", "diagnosis.json", "gap_map.png", "candidates.png"} <= names
    assert any(n.startswith("overlay_") for n in names)
    html = (out / "index.html").read_text()
    assert "helmet_mass" in html and "Synthetic lab data" in html
    with pytest.raises(OutputError):
        write_report(d, tmp_path / "rep")


@pytest.mark.slow
def test_null_case_is_unexplained():
    """No effect in the lab: the diagnosis must not name one."""
    from thor_twin.diagnosis import diagnose
    from thor_twin.diagnosis.selfcheck import make_case

    cal, val, *_ = make_case(None, 2)
    d = diagnose(cal, val, candidates=["channel_gain", "time_zero_offset"], workers=1, refine_top=2,
                 keep_overlays=False)
    assert not d.verdict.explained and d.verdict.name is None, d.summary()
    assert d.verdict.shrink == 0.0 and d.verdict.gap_after == d.verdict.gap_before


@pytest.mark.slow
def test_self_check_redraws_an_effect_the_rated_channels_cannot_see():
    """A mount resonance at 3 kHz lies above every rated band: its own signature gap (ideal twin
    with vs without it) is below the visibility limit, while one at 150 Hz is plainly visible;
    draw_visible skips invisible draws and says how many it took."""
    from thor_twin.diagnosis.selfcheck import MIN_SIGNATURE_GAP, draw_visible, signature_gap

    pulses = ["hia_12g_40ms"]
    hidden = signature_gap("sensor_mount_resonance", {"f0_hz": 3000.0, "zeta": 0.1}, pulses)
    seen = signature_gap("sensor_mount_resonance", {"f0_hz": 150.0, "zeta": 0.1}, pulses)
    assert hidden < MIN_SIGNATURE_GAP < seen, (hidden, seen)
    params, draws, sig = draw_visible("sensor_mount_resonance", 1, pulses)
    assert sig >= MIN_SIGNATURE_GAP and draws >= 1
    assert sig == pytest.approx(signature_gap("sensor_mount_resonance", params, pulses))
    # with the limit off, the first draw is kept whatever it is
    assert draw_visible("sensor_mount_resonance", 1, pulses, min_gap=0.0)[1] == 1
    with pytest.raises(ConfigError, match="min_signature_gap"):
        from thor_twin.diagnosis.selfcheck import self_check
        self_check(effects=["channel_gain"], seeds=1, null_cases=0, min_signature_gap=1.5)
