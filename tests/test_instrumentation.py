"""Sensor models against their transfer functions, the DAQ chain, configurations and effects."""
from __future__ import annotations

import numpy as np
import pytest

from thor_twin.channels import load_channel_map
from thor_twin.errors import ConfigError, InputDataError
from thor_twin.instrumentation import (SensorConfig, SensorModel, analytic_response, apply_filter,
                                       apply_model, discrete_filter, instrument, log_decrement)

FS = 10_000.0
DT = 1.0 / FS


def sine_response(kind, f0, zeta, f, dt=DT, duration=0.5):
    """Steady-state complex gain of the digital filter for a sampled sine of frequency f."""
    t = np.arange(int(duration / dt)) * dt
    y = apply_filter(np.sin(2 * np.pi * f * t), kind, f0, zeta, dt)
    tail = t > duration / 2
    basis = np.column_stack([np.sin(2 * np.pi * f * t[tail]), np.cos(2 * np.pi * f * t[tail])])
    (s, c), *_ = np.linalg.lstsq(basis, y[tail], rcond=None)
    return complex(s, c)  # y = s sin + c cos = Im[(s + jc) e^{jωt}]


def plain_filter(b, a, x):
    """Obviously correct difference equation, starting at rest at the level of x[0]."""
    y = [x[0]] * len(x)
    xs = [x[0]] * (len(b) - 1) + list(x)
    ys = [x[0]] * (len(a) - 1)
    for k in range(len(x)):
        acc = sum(b[i] * xs[k + len(b) - 1 - i] for i in range(len(b)))
        acc -= sum(a[i] * ys[-i] for i in range(1, len(a)))
        ys.append(acc / a[0])
        y[k] = ys[-1]
    return np.array(y)


def test_filter_kernel_matches_plain_difference_equation():
    rng = np.random.default_rng(0)
    x = 5.0 + rng.standard_normal(300)
    for kind, f0, zeta in (("mount", 800.0, 0.05), ("lowpass", 26_000.0, 0.03)):
        b, a = discrete_filter(kind, f0, zeta, DT)
        np.testing.assert_allclose(apply_filter(x, kind, f0, zeta, DT), plain_filter(b, a, x), rtol=0, atol=1e-9)


@pytest.mark.parametrize("f0, zeta", [(800.0, 0.05), (1500.0, 0.1), (400.0, 0.02)])
def test_mount_resonance_rings_at_f0_with_the_right_decrement(f0, zeta):
    n0 = 100
    x = np.zeros(4000)
    x[n0:] = 1.0  # a step of the structure's acceleration
    model = SensorModel(mount_f0_hz=f0, mount_zeta=zeta)
    t = np.arange(x.size) * DT
    r = apply_model(t, x, model, None)[n0 + 2:] - 1.0  # the free ringing after the step
    tr = t[n0 + 2:]
    # damped frequency from upward zero crossings (linear interpolation) over many periods
    up = np.flatnonzero((r[:-1] < 0) & (r[1:] >= 0))
    tz = tr[up] - r[up] * DT / (r[up + 1] - r[up])
    k = min(len(tz) - 1, 12)
    f_meas = k / (tz[k] - tz[0])
    assert f_meas == pytest.approx(f0 * np.sqrt(1 - zeta ** 2), rel=2e-3)
    # logarithmic decrement from the envelope: fit a decaying sinusoid at the measured frequency
    w = 2 * np.pi * f_meas
    amplitude = []
    for period in range(8):  # amplitude of each period by least squares
        sel = (tr >= tr[0] + period / f_meas) & (tr < tr[0] + (period + 1) / f_meas)
        coef, *_ = np.linalg.lstsq(np.column_stack([np.cos(w * tr[sel]), np.sin(w * tr[sel])]), r[sel], rcond=None)
        amplitude.append(np.hypot(*coef))
    delta = np.mean(-np.diff(np.log(amplitude)))
    assert delta == pytest.approx(log_decrement(zeta), rel=0.03)


@pytest.mark.parametrize("kind, f0, zeta", [("lowpass", 1500.0, 0.4), ("lowpass", 2000.0, 0.7),
                                             ("lowpass", 26_000.0, 0.03), ("mount", 800.0, 0.08),
                                             ("lowpass", 4000.0, 0.1)])
def test_frequency_response_matches_analytic(kind, f0, zeta):
    """A 2nd-order accelerometer / load cell / mount: gain and phase against H(j 2π f)."""
    for f in (20.0, 100.0, 300.0, 600.0, 1000.0, 1500.0, 2000.0):
        got = sine_response(kind, f0, zeta, f)
        want = complex(analytic_response(kind, f0, zeta, f))
        assert abs(got) == pytest.approx(abs(want), rel=0.01), f
        assert np.degrees(abs(np.angle(got / want))) < 1.0, f


def test_ideal_config_is_the_identity():
    cmap = load_channel_map()
    t = np.arange(500) * DT
    rng = np.random.default_rng(1)
    truth = {s.code: rng.standard_normal(t.size) for s in cmap}
    out = instrument(t, truth, SensorConfig.ideal())
    assert list(out) == list(truth)
    for code in truth:
        assert np.array_equal(out[code], truth[code]) and out[code] is not truth[code]
    assert SensorConfig.ideal().is_ideal and not SensorConfig.lab(0).is_ideal


def test_chain_gain_bias_noise_range_quantisation():
    t = np.arange(20_000) * DT
    x = np.linspace(-12.0, 12.0, t.size)
    model = SensorModel(gain=1.1, bias=0.5, noise_rms=0.3, quant_step=0.25, full_scale=10.0)
    y = apply_model(t, x, model, np.random.default_rng(5))
    np.testing.assert_allclose(np.round(y / 0.25) * 0.25, y, atol=1e-12)  # on the ADC grid
    assert y.max() == pytest.approx(10.0) and y.min() == pytest.approx(-10.0)  # saturated
    inside = np.abs(1.1 * x + 0.5) < 8.0
    resid = y[inside] - (1.1 * x[inside] + 0.5)
    assert abs(resid.mean()) < 0.02
    assert resid.std() == pytest.approx(np.sqrt(0.3 ** 2 + 0.25 ** 2 / 12), rel=0.05)


def test_time_zero_offset_shifts_the_dummy_not_the_sled():
    t = np.arange(2000) * DT
    x = np.sin(2 * np.pi * 30 * t)
    cfg = SensorConfig.ideal().with_effects({"time_zero_offset": {"offset_s": 2.5e-4}, "neck_damping": {"c": 2}})
    out = instrument(t, {"11HEAD0000THACX0": x, "10SLED000000ACX0": x}, cfg)
    assert np.array_equal(out["10SLED000000ACX0"], x)
    inner = t > 1e-3
    np.testing.assert_allclose(out["11HEAD0000THACX0"][inner], np.sin(2 * np.pi * 30 * (t[inner] - 2.5e-4)),
                               atol=2e-3)
    assert cfg.effects == {"time_zero_offset": {"offset_s": 2.5e-4}}


def test_channel_gain_and_mount_effects_select_channels():
    t = np.arange(1000) * DT
    ones = {s.code: np.full(t.size, 2.0) for s in load_channel_map()}
    cfg = SensorConfig.ideal().with_effects({"channel_gain": {"gain": 1.05, "region": "head"},
                                             "sensor_mount_resonance": {"f0": 900.0, "zeta": 0.1}})
    out = instrument(t, ones, cfg)
    assert out["11HEAD0000THACX0"] == pytest.approx(2.1)
    assert np.array_equal(out["11NECKUP00THFOZ0"], ones["11NECKUP00THFOZ0"])
    assert cfg.model_for("11CHST0000THACX0").mount_f0_hz == 900.0      # accelerometers
    assert cfg.model_for("11LUSP0000THFOZ0").mount_f0_hz is None       # not load cells
    assert cfg.model_for("10SLED000000ACX0").mount_f0_hz is None       # not the rig input
    common = SensorConfig.ideal().with_effects({"channel_gain": {"gain": 1.1}})
    assert common.model_for("11PELV0000THACZ0").gain == pytest.approx(1.1)
    assert common.model_for("10SLED000000ACZ0").gain == 1.0
    by_code = SensorConfig.ideal().with_effects({"channel_gain": {"gains": {"11LUSP0000THFOZ0": 0.9}}})
    assert by_code.model_for("11LUSP0000THFOZ0").gain == pytest.approx(0.9)


def test_lab_config_is_seeded_and_labelled():
    a, b, c = SensorConfig.lab(1), SensorConfig.lab(1), SensorConfig.lab(2)
    assert a.to_dict() == b.to_dict() and a.to_dict() != c.to_dict()
    for code, model in a.channels.items():
        assert "assumed — calibrate" in model.provenance, code
        if model.quant_step:
            assert model.quant_step == pytest.approx(2 * model.full_scale / 2 ** 16)
    t = np.arange(2000) * DT
    truth = {s.code: np.zeros(t.size) for s in load_channel_map()}
    r1, r2 = instrument(t, truth, a), instrument(t, truth, b)
    assert all(np.array_equal(r1[k], r2[k]) for k in truth)  # reproducible noise
    assert np.std(r1["11HEAD0000THACX0"]) > 0


def test_lab_load_cell_moments_get_noise_and_bias_as_a_share_of_their_range():
    """The load-cell class values (2 N noise, 5 N bias sd) are of the force bridges; a moment
    channel in N·m gets the same share of its ±400 N·m range, not 2 N·m of noise (which buried
    the upper neck moment of a spinal test and made it the lab's worst channel)."""
    share = 400.0 / 15_000.0
    biases = []
    for seed in range(60):
        cfg = SensorConfig.lab(seed)
        force, moment = cfg.model_for("11NECKUP00THFOX0"), cfg.model_for("11NECKUP00THMOY0")
        assert moment.full_scale == 400.0 and force.full_scale == 15_000.0
        assert moment.noise_rms == pytest.approx(force.noise_rms * share)
        biases.append(moment.bias)
    assert np.std(biases) == pytest.approx(5.0 * share, rel=0.3)


def test_bad_input_is_named():
    t = np.arange(100) * DT
    x = np.zeros(100)
    x[7] = np.nan
    with pytest.raises(InputDataError, match="11HEAD0000THACX0 has NaN/Inf at sample 7"):
        instrument(t, {"11HEAD0000THACX0": x}, SensorConfig.lab(0))
    with pytest.raises(InputDataError, match="11HEAD0000THACX0 has 50 samples"):
        instrument(t, {"11HEAD0000THACX0": np.zeros(50)})
    with pytest.raises(ConfigError, match=r"sensor_mount_resonance: unknown parameters \['q'\]"):
        SensorConfig.ideal().with_effects({"sensor_mount_resonance": {"f0_hz": 800, "q": 3}})
    with pytest.raises(ConfigError, match="missing parameters"):
        SensorConfig.ideal().with_effects({"time_zero_offset": {}})
    with pytest.raises(ConfigError, match="damping ratio"):
        discrete_filter("mount", 800.0, -0.1, DT)
