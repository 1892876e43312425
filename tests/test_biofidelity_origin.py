"""What the NBDL head displacements are measured from (issue 13, forensics of the comparison):
the T1 point, not the sled. The data's own kinematics decide it, and the twin's head
displacement is rated measured from its T1 point in the same way."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import shared_data
from thor_twin.biofidelity import reference_frame, t1_relative_displacement, twin_channel
from thor_twin.errors import ChannelError, ConfigError
from thor_twin.io.nbdl import HEAD_DISP_ORIGIN, head_disp_origin_check, read_nbdl
from thor_twin.solver import simulate
from thor_twin.testdata import TestRecord

HEAD_DS = ("11HEAD0000HMDSX0", "11HEAD0000HMDSZ0")


@pytest.fixture(scope="module")
def runs():
    return read_nbdl(shared_data("nbdl_15g_frontal"))


def test_nbdl_head_displacements_are_measured_from_t1(runs):
    """In every run the measured head acceleration is the T1 acceleration plus the second
    derivative of the head displacement (sled axes) to well under 1 g, correlation > 0.99; read as
    sled-relative (derived sled pulse + the same second derivative) it misses by several g. Were
    the displacements sled-relative, the first residual would be the T1 motion's own second
    derivative (~10 g), so this can fail."""
    assert HEAD_DISP_ORIGIN == "t1"
    for rec in runs:
        check = head_disp_origin_check(rec)
        t1, sled = check["t1"], check["sled"]
        assert t1["rms_x_g"] < 1.0 and t1["rms_z_g"] < 1.0, (rec.name, t1)
        assert t1["corr_x"] > 0.99 and t1["corr_z"] > 0.99, (rec.name, t1)
        assert sled["rms_x_g"] > 3.0 and sled["rms_z_g"] > 3.0, (rec.name, sled)
        for code in HEAD_DS:
            assert rec.metadata["displacement_origins"][code] == "t1"
            assert reference_frame(rec, code) == "t1"
        # the T1 displacements (the rig input) are sled-relative, the angles the twin's own
        assert reference_frame(rec, "11SPIN0100HMDSX0") == "body"
        assert reference_frame(rec, "11HEAD0000HMANY0") == "body"


def test_t1_to_head_distance_holds_through_the_flexion_only_when_measured_from_t1(runs):
    """A neck keeps the T1-to-head distance roughly: with the head displacements read from T1 it
    stays within 12 % of its t0 value up to 150 ms in every run (head CG 229 mm from T1 in the
    twin's geometry, thor50m.yaml head cg and t1_accel); read as sled-relative the neck would
    shorten by 30-50 % at the flexion peak."""
    r0 = np.array([0.04245 + 0.06, 0.645 - 0.44])      # head CG - T1, x forward, z up
    for rec in runs:
        w = rec.t <= 0.150
        hx, hz = rec.values(HEAD_DS[0])[w], -rec.values(HEAD_DS[1])[w]
        tx, tz = rec.values("11SPIN0100HMDSX0")[w], -rec.values("11SPIN0100HMDSZ0")[w]
        from_t1 = np.hypot(r0[0] + hx, r0[1] + hz) / np.hypot(*r0)
        from_sled = np.hypot(r0[0] + hx - tx, r0[1] + hz - tz) / np.hypot(*r0)
        assert np.all(np.abs(from_t1 - 1) < 0.12), (rec.name, from_t1.min(), from_t1.max())
        assert from_sled.min() < 0.75, (rec.name, from_sled.min())



def test_head_accelerations_and_displacements_describe_one_head_point(runs):
    """Section 0d: fitting a head-fixed offset r between the point of the head accelerations and
    that of the head displacements gives |r| < 5 mm in every run (0.3 mm measured), and a 50 mm
    offset along either head axis raises the residual several-fold; so the rated twin channels
    (both at its head CG) are compared point for point. Fails if the two channels described points
    some centimetres apart."""
    from thor_twin.io.nbdl import head_point_offset_check

    for rec in runs:
        chk = head_point_offset_check(rec)
        assert np.hypot(*chk["r_m"]) < 0.005, (rec.name, chk)
        assert chk["rms_fit_g"] < 1.0 and chk["rms_zero_g"] < 1.0, (rec.name, chk)
        assert chk["rms_probe_g"] > 3.0 * chk["rms_fit_g"], (rec.name, chk)

def test_head_displacements_from_t1_are_in_the_sled_axes_not_t1_fixed_axes(runs):
    """Section 0e: the head displacements from T1 are given in the sled axes (where the head and T1
    accelerations are): a_T1 + d2[d]/dt2 matches the head acceleration to < 1 g rms over 50-250 ms
    in every run (0.38-0.48 g measured), while reading them as T1-fixed axes turning with the given
    T1 angle, with the best-fitting T1-to-head vector, misses by > 3x that (2.1-3.8 g). So the late
    head x drift of five runs is not a T1-frame displacement read as a sled-frame one. Fails if the
    displacements were T1-fixed (then the sled reading would carry the rotation terms)."""
    from thor_twin.io.nbdl import head_disp_axes_check

    for rec in runs:
        chk = head_disp_axes_check(rec)
        assert chk["sled"]["rms_g"] < 1.0, (rec.name, chk)
        assert chk["t1"]["rms_g"] > 3.0 * chk["sled"]["rms_g"], (rec.name, chk)


def test_head_disp_axes_check_finds_t1_fixed_axes_when_they_are():
    """The check is not one-sided: a synthetic run whose head displacement is given in T1-fixed
    axes (a rigid T1-to-head link of 229 mm turning with T1 by -25 deg, so d = 0 in those axes) is
    recognised as such (T1-axes residual ~0, sled-axes residual several g)."""
    from thor_twin.io.nbdl import head_disp_axes_check

    t = np.arange(600) / 2000.0
    ramp = 0.5 - 0.5 * np.cos(np.pi * np.clip((t - 0.06) / 0.09, 0.0, 1.0))
    phi = np.radians(-25.0) * ramp
    r0 = np.array([0.1025, -0.205])                     # J211 x forward, z down
    c, s = np.cos(phi), np.sin(phi)
    px, pz = c * r0[0] + s * r0[1], -s * r0[0] + c * r0[1]   # R(phi) r0, sled x, z
    dt = t[1] - t[0]
    d2 = lambda y: np.gradient(np.gradient(y, dt), dt)  # noqa: E731
    zero = np.zeros_like(t)
    ch = {"11SPIN0100HMACX0": zero, "11SPIN0100HMACZ0": zero, "11SPIN0100HMANY0": phi,
          "11HEAD0000HMACX0": d2(px), "11HEAD0000HMACZ0": d2(pz),
          "11HEAD0000HMDSX0": zero, "11HEAD0000HMDSZ0": zero, "11HEAD0000HMANY0": phi}
    from thor_twin.testdata import Channel

    units = {"AC": "m/s^2", "DS": "m", "AN": "rad"}
    rec = TestRecord("synthetic_t1_axes", t, channels={k: Channel(k, v, units[k[12:14]]) for k, v in ch.items()},
                     metadata={"synthetic": True})
    chk = head_disp_axes_check(rec, cfc=180)
    assert chk["t1"]["rms_g"] < 0.1 * chk["sled"]["rms_g"], chk
    assert chk["sled"]["rms_g"] > 1.0, chk
    np.testing.assert_allclose(chk["t1"]["r0_m"], r0, atol=0.01)


def test_older_import_falls_back_to_the_t1_origin(runs):
    rec = runs[0]
    meta = {k: v for k, v in rec.metadata.items() if k != "displacement_origins"}
    old = TestRecord(rec.name, rec.t, channels=dict(rec.channels), metadata=meta)
    assert reference_frame(old, HEAD_DS[0]) == "t1"
    lab = TestRecord("lab", rec.t, channels=dict(rec.channels), metadata={"source": "lab"})
    assert reference_frame(lab, HEAD_DS[0]) == "body"


def _t1_input(n=1500, rate=10_000):
    t = np.arange(n) / rate
    ramp = 0.5 - 0.5 * np.cos(np.pi * np.clip((t - 0.02) / 0.06, 0.0, 1.0))
    return {"t": t, "11SPIN0100HMDSX0": 0.05 * ramp, "11SPIN0100HMDSZ0": -0.01 * ramp,
            "11SPIN0100HMANY0": np.radians(-10.0) * ramp}


def test_twin_channel_from_t1():
    """frame="t1" rates the twin's head displacement minus its T1 displacement (filtered as the
    head channel); it differs from the sled-relative one by the T1 motion; not for other channels."""
    sim = simulate("nbdl_15g_frontal", input=_t1_input(), duration=0.14)
    grid = sim.t[10:1300]
    for axis in ("X", "Z"):
        rel = t1_relative_displacement(sim, f"11HEAD0000THDS{axis}0")
        np.testing.assert_array_equal(rel, sim.channels[f"11HEAD0000THDS{axis}0"]
                                      - sim.channels[f"11SPIN0100THDS{axis}0"])
        y_t1, code, _ = twin_channel(sim, f"11HEAD0000HMDS{axis}0", grid, frame="t1")
        y_body, _, _ = twin_channel(sim, f"11HEAD0000HMDS{axis}0", grid, frame="body")
        t1 = np.interp(grid, sim.t, sim.channels[f"11SPIN0100THDS{axis}0"])
        assert code == f"11HEAD0000THDS{axis}0"
        assert np.max(np.abs(y_body - y_t1 - t1)) < 0.02 * np.max(np.abs(t1)) + 1e-4
        assert np.max(np.abs(t1)) > 5e-3
    with pytest.raises(ChannelError, match="x / z displacement"):
        twin_channel(sim, "11HEAD0000HMANY0", grid, frame="t1")
    with pytest.raises(ConfigError, match="frame 'head'"):
        twin_channel(sim, "11HEAD0000HMDSX0", grid, frame="head")


def test_t1_input_is_filtered_not_raw(runs):
    """Prescribed raw, the T1 displacements' second derivative (plus the derived sled pulse) misses
    the measured T1 acceleration by several g rms (digitisation noise, double-differentiated);
    filtered with the sled derivation's CFC 60 it equals it, and the twin's drive (CFC 10 since
    section 0d, test below) equals the measured T1 acceleration low-passed the same way. The stored
    channels stay as distributed; the sled pulse is passed as stored."""
    from thor_twin.biofidelity import simulate_twin
    from thor_twin.io.nbdl import INPUT_CODES, SLED_CFC, T1_INPUT_CFC, rig_input, t1_input_consistency
    from thor_twin.pulses import SLED_X, SLED_Z

    assert T1_INPUT_CFC < SLED_CFC
    for rec in runs:
        raw, at_sled = t1_input_consistency(rec, cfc=None), t1_input_consistency(rec, cfc=SLED_CFC)
        assert raw["rms_x_g"] > 5.0 and raw["rms_z_g"] > 1.5, (rec.name, raw)
        assert at_sled["rms_x_g"] < 0.01 and at_sled["rms_z_g"] < 0.01, (rec.name, at_sled)
    rec = runs[0]
    drive = rig_input(rec)
    for c in INPUT_CODES:
        assert not np.array_equal(drive[c], rec.values(c))
        assert np.max(np.abs(drive[c] - rec.values(c))) < 0.12 * np.max(np.abs(rec.values(c)))
    for c in (SLED_X, SLED_Z):
        np.testing.assert_array_equal(drive[c], rec.values(c))
    short = TestRecord(rec.name, rec.t[:200], channels={c: type(ch)(ch.code, ch.values[:200], ch.unit)
                                                       for c, ch in rec.channels.items()},
                       metadata=dict(rec.metadata))
    a = simulate_twin(short)
    b = simulate("nbdl_15g_frontal", input=rig_input(short), duration=short.duration_s, output_rate=10_000)
    np.testing.assert_array_equal(a.channels["11HEAD0000THANY0"], b.channels["11HEAD0000THANY0"])
    with pytest.raises(ChannelError, match="T1 motion"):
        rig_input(TestRecord("x", rec.t, channels={}, metadata={}))


def test_t1_oscillation_after_onset_does_not_reach_the_volunteers_heads(runs):
    """Data only (section 0d): after the pulse onset the T1 channels oscillate at 30-80 Hz, 6-31 g
    rms in z over 85-125 ms, while the volunteers' heads carry 1.6-2.8 g in that band whatever
    their T1 carries (not correlated over the runs). A head that received the T1 band would follow
    it run by run, so this can fail."""
    from thor_twin.io.nbdl import t1_band_check

    checks = [t1_band_check(rec) for rec in runs]
    t1 = np.array([c["t1_z_g"] for c in checks])
    head = np.array([c["head_z_g"] for c in checks])
    assert t1.min() > 5.0 and t1.max() > 25.0, t1
    assert head.max() < 3.0, head
    assert np.all(head < 0.35 * t1), (head, t1)
    assert abs(np.corrcoef(t1, head)[0, 1]) < 0.3


def test_rig_input_leaves_the_t1_oscillation_out(runs):
    """The twin's T1 is driven with the T1 motion filtered CFC 10 (io.nbdl.T1_INPUT_CFC): the T1
    acceleration it feels keeps < 2 g (and < 10 %) of the measured T1 z band, where CFC 60 (the
    class before section 0d) kept > 90 % of it; this fails with the old class."""
    from thor_twin.io.nbdl import t1_band_check

    for rec in runs:
        now, old = t1_band_check(rec), t1_band_check(rec, cfc=60)
        assert now["input_z_g"] < 2.0 and now["input_z_g"] < 0.1 * now["t1_z_g"], (rec.name, now)
        assert now["input_x_g"] < 0.15 * now["t1_x_g"], (rec.name, now)
        assert old["input_z_g"] > 0.9 * old["t1_z_g"], (rec.name, old)


def test_twin_head_does_not_ring_with_the_t1_band(runs):
    """Run 1635 (the largest T1 band, 31 g), 0-130 ms: the twin's head z acceleration (sled axes)
    in the 30-80 Hz band over 85-125 ms is at the volunteers' level (< 4 g) with the CFC 10 input,
    and several times it (> 10 g; 15.7 g over the whole run) with the CFC 60 one."""
    from scipy.signal import butter, sosfiltfilt

    from thor_twin.biofidelity import simulate_twin, sled_axes_acceleration
    from thor_twin.io.nbdl import T1_BAND_HZ, T1_BAND_WINDOW_S, rig_input
    from thor_twin.units import G0

    rec = next(r for r in runs if r.metadata["run"] == "1635")
    n = int(0.13 / rec.dt)
    short = TestRecord(rec.name, rec.t[:n], channels={c: type(ch)(ch.code, ch.values[:n], ch.unit)
                                                     for c, ch in rec.channels.items()},
                       metadata=dict(rec.metadata))

    def band(sim):
        t = sim.t
        sos = butter(4, T1_BAND_HZ, btype="band", fs=1.0 / (t[1] - t[0]), output="sos")
        y = sosfiltfilt(sos, sled_axes_acceleration(sim, "11HEAD0000THACZ0"))
        w = (t >= T1_BAND_WINDOW_S[0]) & (t <= T1_BAND_WINDOW_S[1])
        return float(np.sqrt(np.mean(y[w] ** 2)) / G0)

    now = band(simulate_twin(short))
    old = band(simulate("nbdl_15g_frontal", input=rig_input(short, cfc=60), duration=short.duration_s,
                        output_rate=10_000))
    assert now < 4.0, now
    assert old > 10.0, old
