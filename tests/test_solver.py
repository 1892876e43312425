"""Solver API and acceptance tests of issue 7 (simulate, SolverSession, simulate_many, effects,
lab, rigs, errors). Kernel-level checks are in test_solver_kernels.py."""
from pathlib import Path

import numpy as np
import pytest

from conftest import shared_data
from thor_twin.errors import (ConfigError, InputDataError, InstabilityError, SimulationError,
                              UnknownNameError)
from thor_twin.pulses import SLED_X, SLED_Z, get_test, sled_input
from thor_twin.solver import (EFFECTS, SolverSession, calibration_parameters, load_model, simulate,
                              simulate_many)
from thor_twin.units import G0

CALIBRATED = {"pelvis_flesh.qs_scale", "pelvis_flesh.rate_scale", "pelvis_flesh.hu",
              "pelvis_flesh.shape", "ufj.loading_scale", "ufj.unloading_scale", "lfj.loading_scale",
              "lfj.unloading_scale", "neck.puck_stiffness_scale", "neck.cable_friction",
              "oc_joint.stiffness_scale"}
DAQ = ("11HEAD0000THACX0", "11HEAD0000THACZ0", "11NECKUP00THFOZ0", "11NECKLO00THMOY0",
       "11SPIN0100THACZ0", "11CHST0000THDSX0", "11LUSP0000THFOZ0", "11PELV0000THACZ0")


@pytest.fixture(scope="module")
def vdt():
    return simulate("vdt_10g_40ms")


@pytest.fixture(scope="module")
def hia():
    return simulate("hia_8g_100ms")


def test_channels_units_and_metadata(vdt):
    assert vdt.t.size == 2000 and vdt.t[1] == pytest.approx(1e-4)
    for code in ("11HEAD0000THACX0", "11HEAD0000THAVY0", "11NECKUP00THMOY0", "11NECKLO00THFOZ0",
                 "11SPIN0100THACZ0", "11SPIN1200THACX0", "11CHST0000THDSX0", "11LUSP0000THMOY0",
                 "11PELV0000THACZ0", "11NECKUP00THANY0", "11NECKSF00THFOZ0", "11SEBE0000B3FO00",
                 SLED_X, SLED_Z):
        assert code in vdt.channels and np.all(np.isfinite(vdt.channels[code]))
    assert vdt.units["11LUSP0000THFOZ0"] == "N" and vdt.units["11HEAD0000THACZ0"] == "m/s^2"
    m = vdt.metadata
    assert m["test"] == "vdt_10g_40ms" and m["rig"] == "vdt" and m["source"] == "twin"
    assert m["synthetic"] is False and m["test_spec"]["rig"] == "vdt"
    rec = vdt.to_record()
    assert rec.find("11LUSP0000HMFOZ0") is not None  # match_key matching
    # kinematics for animation
    assert vdt.bodies["head"].shape == (2000, 3) and "segments" in vdt.geometry
    assert vdt.geometry["belts"]["belt_shoulder"][0]["body"] == "sled"


def test_vertical_pulse_loads_the_spine_in_compression(vdt):
    lumbar = vdt.channels["11LUSP0000THFOZ0"]
    pelvis = vdt.channels["11PELV0000THACZ0"]
    assert lumbar.min() < -2000 and abs(lumbar.max()) < abs(lumbar.min())
    # the pelvis follows the seat (negative z like the sled channel) and overshoots it
    assert pelvis.min() < vdt.channels[SLED_Z].min()


def test_frontal_head_lags_chest(hia):
    """HIA -Gx: the head's x acceleration peaks after the chest's (THOR literature)."""
    t = hia.t
    head = np.abs(hia.channels["11HEAD0000THACX0"])
    chest = np.abs(hia.channels["11SPIN0100THACX0"])
    assert t[np.argmax(head)] > t[np.argmax(chest)]
    assert hia.channels["11HEAD0000THDSX0"].max() > 0.1  # head moves forward > 100 mm
    assert hia.channels["11SEBE0000B3FO00"].max() > 1000


def test_seated_lumbar_reads_weight_above():
    spec = get_test("vdt_10g_40ms").with_(harness_pretension_n=0.0)
    r = simulate(spec, duration=0.002)
    parts = load_model().parts
    above = ("thorax", "sternum", "arms", "head", "neck_top", "neck_disc_1", "neck_disc_2",
             "neck_disc_3", "neck_base")
    weight = sum(parts[n]["mass"] for n in above) * G0
    assert -r.channels["11LUSP0000THFOZ0"][0] == pytest.approx(weight, rel=0.05)


@pytest.mark.parametrize("name", ["vdt_10g_40ms", "hia_8g_100ms", "drop_trapezoid_b",
                                  "cfr27_562_down", "neck_pendulum_flexion"])
def test_energy_balance_in_matrix_tests(name):
    r = simulate(name)
    assert r.energy_balance_error < 0.01
    assert np.max(np.abs(r.energy["external_work"])) > 1.0


def test_halving_the_time_step_changes_peaks_little(vdt):
    fine = simulate("vdt_10g_40ms", dt=vdt.metadata["dt_s"] / 2)
    for code in DAQ:
        a, b = np.max(np.abs(vdt.channels[code])), np.max(np.abs(fine.channels[code]))
        assert b == pytest.approx(a, rel=0.01), code


def test_deterministic_and_streaming_is_bit_identical(vdt):
    again = simulate("vdt_10g_40ms")
    for code in vdt.channels:
        assert np.array_equal(vdt.channels[code], again.channels[code])
    spec = get_test("vdt_10g_40ms")
    t, ch = sled_input(spec, 10_000)
    sess = SolverSession(spec)
    assert sess.last_block_tracks() == {}
    blocks, tracks = [], []
    for a, n in ((0, 1), (1, 7), (8, 500), (508, 1492)):
        out = sess.step({k: v[a:a + n] for k, v in ch.items()})
        assert len(out["11LUSP0000THFOZ0"]) == n
        blocks.append(out)
        tracks.append((a, n, sess.last_block_tracks()))
    streamed = sess.finish()
    for code in vdt.channels:
        assert np.array_equal(vdt.channels[code], streamed.channels[code]), code
    # the solver node's markers: each block's body tracks are that slice of the whole run's
    for a, n, block in tracks:
        assert block.keys() == vdt.bodies.keys()
        for body, xzt in block.items():
            assert np.array_equal(xzt, vdt.bodies[body][a:a + n]), body


def test_session_names_its_channels_and_loads_its_kernels_without_advancing(vdt):
    """The solver node reads the channel codes and loads the kernels from its own session (no
    probe session): loading leaves the session at t0, and every step gives those codes."""
    spec = get_test("vdt_10g_40ms")
    _, ch = sled_input(spec, 10_000)
    sess = SolverSession(spec)
    sess.load_kernels()
    assert sess.k == 0 and sess.input_codes == [SLED_X, SLED_Z]
    out = sess.step({k: v[:40] for k, v in ch.items()})
    assert list(out) == sess.channel_codes == list(vdt.channels)
    for code, values in out.items():
        assert np.array_equal(values, vdt.channels[code][:40]), code
    with pytest.raises(SimulationError, match="before the first step"):
        sess.load_kernels()
    some = SolverSession(spec, channels=list(DAQ))
    assert list(some.step({k: v[:2] for k, v in ch.items()})) == some.channel_codes
    assert set(some.channel_codes) == set(DAQ)
    nbdl = SolverSession("nbdl_15g_frontal")
    nbdl.load_kernels()
    rest = {c: np.zeros(3) for c in nbdl.input_codes}
    assert list(nbdl.step(rest)) == nbdl.channel_codes


def test_calibration_parameters_exposed():
    cal = calibration_parameters()
    assert CALIBRATED <= set(cal)
    for name, spec in cal.items():
        assert spec.lo <= spec.nominal <= spec.hi and spec.source and spec.unit
    # calibrated on the NBDL runs (issue 13); the study's 0.6 -> 0.99 stays in its provenance
    assert cal["neck.cable_friction"].nominal == pytest.approx(load_model().parts["neck"]["cable_friction"])
    assert "0.6 -> 0.99" in cal["neck.cable_friction"].source


def test_parameters_change_the_response(vdt):
    soft = simulate("vdt_10g_40ms", params={"pelvis_flesh.qs_scale": 0.5})
    assert soft.metadata["params"] == {"pelvis_flesh.qs_scale": 0.5}
    assert not np.allclose(soft.channels["11LUSP0000THFOZ0"], vdt.channels["11LUSP0000THFOZ0"])


def test_effects_catalog_documented_and_off_by_default(vdt):
    assert set(EFFECTS) == {"pelvis_foam_rate", "pelvis_foam_hysteresis", "neck_damping",
                            "spine_damping", "seat_friction", "belt_slack", "posture",
                            "seat_cushion", "sensor_mount_resonance", "helmet_mass",
                            "time_zero_offset", "channel_gain"}
    for e in EFFECTS.values():
        assert e.layer in ("model", "sensor") and e.description and e.signature
        for p in e.params.values():
            assert p.lo <= p.nominal <= p.hi and p.unit and p.source
    assert vdt.metadata["effects"] == {}


@pytest.mark.parametrize("name", sorted(EFFECTS))
def test_each_effect_changes_the_channels(name, vdt):
    r = simulate("vdt_10g_40ms", effects=[name])
    assert r.metadata["synthetic"] is True and name in r.metadata["effects"]
    assert r.energy_balance_error < 0.01
    diff = max(np.max(np.abs(r.channels[c] - vdt.channels[c])) / np.max(np.abs(vdt.channels[c]))
               for c in DAQ)
    assert diff > 0.02, name


def test_effect_at_its_no_effect_end_reproduces_the_baseline(vdt):
    r = simulate("vdt_10g_40ms", effects={"helmet_mass": {"mass": 0.0, "inertia": 0.0},
                                          "channel_gain": {"gain": 1.0}})
    for c in DAQ:
        assert np.allclose(r.channels[c], vdt.channels[c], rtol=1e-9, atol=1e-9)


def test_random_effect_draws_are_seeded():
    a = simulate("vdt_10g_40ms", effects={"posture": "random"}, seed=3, duration=0.02)
    b = simulate("vdt_10g_40ms", effects={"posture": "random"}, seed=3, duration=0.02)
    c = simulate("vdt_10g_40ms", effects={"posture": "random"}, seed=4, duration=0.02)
    assert a.metadata["effects"] == b.metadata["effects"] != c.metadata["effects"]
    lo, hi = EFFECTS["posture"].params["head_pitch_deg"].lo, EFFECTS["posture"].params["head_pitch_deg"].hi
    assert lo <= a.metadata["effects"]["posture"]["head_pitch_deg"] <= hi


def test_lab_is_deterministic_per_seed(vdt):
    a = simulate("vdt_10g_40ms", lab=True, seed=11)
    b = simulate("vdt_10g_40ms", lab=True, seed=11)
    c = simulate("vdt_10g_40ms", lab=True, seed=12)
    assert a.metadata["source"] == "lab" and a.metadata["synthetic"] is True
    for code in a.channels:
        assert np.array_equal(a.channels[code], b.channels[code])
    assert any(not np.array_equal(a.channels[k], c.channels[k]) for k in a.channels)
    assert a.truth is not None and a.metadata["params"] != c.metadata["params"]
    # a few % scatter, not a different dummy
    peak = np.max(np.abs(a.truth["11LUSP0000THFOZ0"]))
    assert peak == pytest.approx(np.max(np.abs(vdt.channels["11LUSP0000THFOZ0"])), rel=0.25)


def test_simulate_many_equals_serial():
    runs = [dict(test="vdt_8g_70ms", duration=0.05), dict(test="hia_6g_40ms", duration=0.05,
                                                           params={"neck.puck_stiffness_scale": 1.5})]
    par = simulate_many(runs, workers=2)
    ser = [simulate(**r) for r in runs]
    for p, s in zip(par, ser):
        for code in s.channels:
            assert np.array_equal(p.channels[code], s.channels[code])


@pytest.mark.slow
def test_simulate_many_in_order_and_identical_with_the_caller_working():
    """More runs than workers: the calling process and its helpers share the runs; every result
    (channels, energy, body tracks) equals the serial one at its own position."""
    runs = [dict(test="vdt_8g_70ms", duration=0.02, params={"pelvis_flesh.qs_scale": s})
            for s in (0.9, 1.0, 1.1)]
    runs += [dict(test="hia_6g_40ms", duration=0.02, lab=True, seed=4),
             dict(test="drop_trapezoid_a", duration=0.02, effects=["neck_damping"])]
    par = simulate_many(runs, workers=3)
    ser = simulate_many(runs, workers=1)
    assert [p.metadata["test"] for p in par] == [r["test"] for r in runs]
    for p, s in zip(par, ser):
        assert p.channels.keys() == s.channels.keys()
        for d_p, d_s in ((p.channels, s.channels), (p.energy, s.energy), (p.bodies, s.bodies)):
            for k in d_s:
                assert np.array_equal(d_p[k], d_s[k]), k


def test_measured_input_replaces_the_pulse(vdt):
    spec = get_test("vdt_10g_40ms")
    t, ch = sled_input(spec, 10_000)
    r = simulate(spec, input={"t": t, "10SLED000000ACZD": ch[SLED_Z]})
    assert np.array_equal(r.channels["11LUSP0000THFOZ0"], vdt.channels["11LUSP0000THFOZ0"])


def test_meshed_cushion_region_runs():
    spec = get_test("vdt_6g_100ms").with_(seat={"cushion": True, "cushion_model": "meshed"},
                                          duration_s=0.06)
    r = simulate(spec)
    assert r.metadata["dt_s"] < 5e-5 and np.all(np.isfinite(r.channels["11LUSP0000THFOZ0"]))
    assert r.geometry["cushion"]["quads"]


MESHED = {"cushion": True, "cushion_model": "meshed"}


@pytest.mark.parametrize("name, duration", [("vdt_10g_40ms", 0.06), ("hia_12g_40ms", 0.06),
                                            ("drop_trapezoid_b", 0.05)])
def test_meshed_cushion_balances_energy_and_stays_stable(name, duration):
    # before the fix: vdt 3.9 % balance error (flesh on a fixed mesh segment it had left),
    # hia_12g_40ms diverged at 49.8 ms, drop_trapezoid_b inverted a quad at 39.0 ms
    r = simulate(get_test(name).with_(seat=MESHED), duration=duration)
    assert r.energy_balance_error < 1e-3
    assert np.max(np.abs(r.energy["external_work"])) > 50.0
    assert r.metadata["dt_limiting_element"].startswith("mesh cushion_quad")


def test_meshed_cushion_inversion_names_the_element_and_time():
    sess = SolverSession(get_test("vdt_10g_40ms").with_(seat=MESHED))
    t, ch = sled_input(get_test("vdt_10g_40ms"), 10_000)
    sess.step({c: v[:5] for c, v in ch.items()})
    node = sess.asm.body("cushion_node_5_2")
    sess.q[node, 1] -= 0.03   # below the row under it: its quads turn inside out in the next step
    # (the first sub-step after sample 4, t = 0.4 ms + dt)
    with pytest.raises(InstabilityError, match=r"mesh element cushion_quad_\d_\d inverted "
                                               r"\(det F = -[\d.e-]+\) at t = 0\.000414 s"):
        sess.step({c: v[5:10] for c, v in ch.items()})


# ---------------------------------------------------------------- bad input
def test_unknown_names_and_ranges_are_clear_errors():
    with pytest.raises(UnknownNameError, match="unknown effect 'helmet'"):
        simulate("vdt_10g_40ms", effects=["helmet"])
    with pytest.raises(UnknownNameError, match="unknown parameter"):
        simulate("vdt_10g_40ms", effects={"helmet_mass": {"weight": 1.0}})
    with pytest.raises(ConfigError, match="helmet_mass.mass"):
        simulate("vdt_10g_40ms", effects={"helmet_mass": {"mass": 30.0}})
    with pytest.raises(UnknownNameError, match="unknown model part 'pelvis_flsh'"):
        simulate("vdt_10g_40ms", params={"pelvis_flsh.qs_scale": 1.0})
    with pytest.raises(UnknownNameError, match="pelvis_flesh.qs_scal"):
        simulate("vdt_10g_40ms", params={"pelvis_flesh.qs_scal": 1.0})
    with pytest.raises(ConfigError, match="pelvis_flesh.qs_scale = 9"):
        simulate("vdt_10g_40ms", params={"pelvis_flesh.qs_scale": 9})
    with pytest.raises(ConfigError, match="seed"):
        simulate("vdt_10g_40ms", lab=True)


def test_time_step_above_the_stability_limit_names_the_element(vdt):
    limit = vdt.metadata["dt_stable_s"]
    with pytest.raises(SimulationError, match=vdt.metadata["dt_limiting_element"].split(" (")[0]):
        simulate("vdt_10g_40ms", dt=2e-4 if limit < 2e-4 else 1e-3)


def test_bad_pulses_are_refused():
    spec = get_test("vdt_10g_40ms")
    t, ch = sled_input(spec, 10_000)
    bad = ch[SLED_Z].copy()
    bad[100] = np.nan
    with pytest.raises(InputDataError, match="NaN"):
        simulate(spec, input={"t": t, SLED_Z: bad})
    with pytest.raises(SimulationError, match="absurd"):
        simulate(spec, input={"t": t, SLED_Z: ch[SLED_Z] * 100})
    with pytest.raises(ConfigError, match="T1 motion"):
        simulate("nbdl_15g_frontal")


def test_a_step_block_with_channels_of_unequal_length_names_the_channel():
    """SolverSession.step checks every input channel before it uses any (a short one used to
    surface as numpy's broadcasting ValueError)."""
    sess = SolverSession("vdt_10g_40ms")
    with pytest.raises(InputDataError, match=f"input channel {SLED_Z}: 4 samples, expected 5"):
        sess.step({SLED_X: np.zeros(5), SLED_Z: np.zeros(4)})
    nbdl = SolverSession("nbdl_15g_frontal")
    t1 = {"11SPIN0100THDSX0": np.zeros(5), "11SPIN0100THDSZ0": np.zeros(5), "11SPIN0100THANY0": np.zeros(3)}
    with pytest.raises(InputDataError, match="input channel 11SPIN0100THANY0: 3 samples, expected 5"):
        nbdl.step(t1)


def test_model_file_validation(tmp_path):
    from thor_twin.solver.model import MODEL_FILE

    text = MODEL_FILE.read_text()
    bad = tmp_path / "unknown_part.yaml"
    bad.write_text(text.replace("  neck_top:\n", "  neck_tip:\n", 1))
    with pytest.raises(UnknownNameError, match="neck_tip"):
        load_model(bad)
    bad2 = tmp_path / "range.yaml"
    bad2.write_text(text.replace("    puck_stiffness_scale: {value: 1.0, unit: '1', range: [0.2, 5.0]",
                                 "    puck_stiffness_scale: {value: 9.0, unit: '1', range: [0.2, 5.0]", 1))
    with pytest.raises(ConfigError, match="neck.puck_stiffness_scale"):
        load_model(bad2)
    bad3 = tmp_path / "param.yaml"
    bad3.write_text(text.replace("    pin_damping: {value: 200.0", "    pin_dumping: {value: 200.0", 1))
    with pytest.raises(UnknownNameError, match="pin_dumping"):
        load_model(bad3)


# ---------------------------------------------------------------- NBDL: prescribed T1 motion
def test_nbdl_head_kinematics_from_volunteer_t1_motion():
    folder = shared_data("nbdl_15g_frontal")
    from thor_twin.io.nbdl import read_nbdl

    run = read_nbdl(folder)[0]
    r = simulate("nbdl_15g_frontal", input=run)
    assert r.metadata["rig"] == "nbdl" and r.t.size == round(0.3 * 10_000)
    pitch = r.channels["11HEAD0000THANY0"]
    assert np.all(np.isfinite(pitch)) and pitch.min() < np.radians(-20)  # the head flexes (J211: < 0)
    assert "10SLED000000ACX0" in r.metadata["input_channels"]  # the derived sled pulse drives it
    np.testing.assert_allclose(r.channels["10SLED000000ACX0"][:5 * run.t.size:5],
                               run.find("10SLED000000ACX0").values, atol=1e-9)
    assert r.channels["11SPIN0100THDSX0"].max() == pytest.approx(
        run.find("11SPIN0100HMDSX0").values.max(), rel=0.02)
    assert r.energy_balance_error < 0.01


def test_nbdl_sled_channel_applies_the_sled_frame_pseudo_force():
    """T1 held at rest on a sled decelerating at 10 g: in the sled frame the free head is thrown
    forward by +10 g (free flight at first, the neck holds it back later) and flexes; the T1
    accelerometer reads the sled's acceleration; without the sled channel nothing moves.
    Streaming the same input block by block is bit-identical."""
    from thor_twin.solver.api import _input_block

    n = 400
    t = np.arange(n) / 10_000
    ramp = np.clip(t / 0.002, 0.0, 1.0)
    t1 = {"t": t, "11SPIN0100HMDSX0": np.zeros(n), "11SPIN0100HMDSZ0": np.zeros(n),
          "11SPIN0100HMANY0": np.zeros(n)}
    still = simulate("nbdl_15g_frontal", input=t1, duration=0.04)
    assert np.max(np.abs(still.channels["11HEAD0000THDSX0"])) < 1e-5
    sled = dict(t1, **{SLED_X: -10 * G0 * ramp, SLED_Z: np.zeros(n)})
    r = simulate("nbdl_15g_frontal", input=sled, duration=0.04)
    assert r.metadata["input_channels"][-2:] == [SLED_X, SLED_Z]
    free = np.concatenate([[0.0], np.cumsum(np.cumsum(10 * G0 * ramp) / 10_000)[:-1] / 10_000])
    dsx = r.channels["11HEAD0000THDSX0"]
    assert 0.85 < dsx[100] / free[100] < 1.02            # 10 ms: nearly free flight, forward
    assert dsx[399] > 0.02 and dsx[399] < free[399]      # 40 ms: the neck holds the head back
    assert r.channels["11HEAD0000THANY0"][399] < np.radians(-5)   # flexion
    np.testing.assert_allclose(r.channels["11SPIN0100THACX0"][30:], -10 * G0, rtol=1e-9)
    assert abs(r.channels["11HEAD0000THACX0"][30]) < 0.1 * 10 * G0  # the head lags the sled
    spec = get_test("nbdl_15g_frontal")
    block = _input_block(spec, t, sled, 10_000, 0.0)
    sess = SolverSession(spec)
    for a, m in ((0, 1), (1, 99), (100, 300)):
        sess.step({k: v[a:a + m] for k, v in block.items()})
    streamed = sess.finish()
    for code in r.channels:
        assert np.array_equal(streamed.channels[code], r.channels[code]), code


def test_simulate_many_raises_the_first_failing_runs_error_and_leaves_no_files():
    """A bad run in a parallel batch is the same clear error as in a serial one (the one of the
    lowest failing index), and the batch's temporary result folder is removed."""
    import glob
    import tempfile

    def leftovers():
        return set(glob.glob("/dev/shm/thor_twin_batch_*")
                   + glob.glob(str(Path(tempfile.gettempdir()) / "thor_twin_batch_*")))

    before = leftovers()
    good = dict(test="vdt_8g_70ms", duration=0.01)
    runs = [good, dict(good, params={"no_such.parameter": 1.0}), good,
            dict(good, params={"pelvis_flesh.qs_scale": 99.0})]
    with pytest.raises(ConfigError) as serial:
        simulate_many(runs, workers=1)
    with pytest.raises(ConfigError) as par:
        simulate_many(runs, workers=2)
    assert str(par.value) == str(serial.value)
    assert "no_such.parameter" in str(par.value)
    assert leftovers() == before


def test_random_mount_resonance_is_drawn_log_uniformly():
    """f0 spans two decades (50 Hz - 5 kHz): NAME:random draws it log-uniformly, so half the
    draws lie below the geometric middle (500 Hz) instead of a tenth."""
    from thor_twin.solver.effects import resolve_effects

    f0 = np.array([resolve_effects({"sensor_mount_resonance": "random"}, seed=s)["sensor_mount_resonance"]["f0_hz"]
                   for s in range(400)])
    assert f0.min() >= 50.0 and f0.max() <= 5000.0
    assert 0.4 < np.mean(f0 < 500.0) < 0.6
    zeta = [resolve_effects({"sensor_mount_resonance": "random"}, seed=s)["sensor_mount_resonance"]["zeta"]
            for s in range(400)]
    assert 0.4 < np.mean(np.array(zeta) < 0.355) < 0.6   # zeta stays uniform on 0.01 .. 0.7


@pytest.mark.parametrize("test, posture", [("hia_8g_100ms", None), ("vdt_10g_40ms", {"head_pitch_deg": 8.0}),
                                           ("nbdl_15g_frontal", None)])
def test_helmet_offset_is_in_the_head_frame_on_every_rig(test, posture):
    """helmet_mass's cg_dx / cg_dz are forward of / above the head CG in the head's own frame:
    the head with the helmet has its CG moved by m_h / (m_0 + m_h) of that offset, turned with the
    head, whatever reclines or pitches it (the seat back recline was once left out)."""
    import math

    spec = get_test(test) if posture is None else get_test(test).with_(posture=posture)
    hm = {"mass": 2.0, "cg_dx": 0.05, "cg_dz": 0.03, "inertia": 0.0}
    bare = SolverSession(spec).asm
    helm = SolverSession(spec, effects={"helmet_mass": hm}).asm
    i = bare.body_names.index("head")
    x0, z0, a0 = bare.q0[i]
    x1, z1, a1 = helm.q0[i]
    assert a1 == a0
    # the CG shift, turned back into the head frame
    c, s = math.cos(-a0), math.sin(-a0)
    dx, dz = c * (x1 - x0) - s * (z1 - z0), s * (x1 - x0) + c * (z1 - z0)
    share = hm["mass"] / (hm["mass"] + load_model().parts["head"]["mass"])
    assert dx == pytest.approx(share * hm["cg_dx"], abs=1e-9)
    assert dz == pytest.approx(share * hm["cg_dz"], abs=1e-9)
