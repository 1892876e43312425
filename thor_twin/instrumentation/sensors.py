"""Virtual instrumentation: from solver truth to what the lab DAQ records.

Per channel, in the order a signal meets them::

    truth x(t) -> time offset (T0 / trigger) -> mount resonance (f0, ζ) -> sensor response
    (2nd order, fn, ζ) -> gain (sensitivity error) -> bias -> noise -> range saturation (ADC full
    scale) -> quantisation (ADC step)  =  recorded, raw, filter class 0, SI, SAE J211 signs

A :class:`SensorModel` holds one channel's parameters; a :class:`SensorConfig` holds the models
per sensor class (the channel map's ``sensor`` field: accelerometer, load_cell, ...) and per
channel code, plus DAQ-wide values. :meth:`SensorConfig.ideal` is the identity (the baseline
twin records ideal sensors); :meth:`SensorConfig.lab` turns realism on with seeded per-channel
draws; every value says where it comes from or "assumed — calibrate".

Sensor-layer effects of the effect catalog (the solver passes them on, see
:meth:`SensorConfig.with_effects`)::

    sensor_mount_resonance  {"f0_hz": 800.0, "zeta": 0.08}   the dummy's accelerometers (default)
                            + optional "sensors": [...], "region": "head", "channels": [codes]
    time_zero_offset        {"offset_s": 0.0005}             every channel but the rig input
    channel_gain            {"gain": 1.05}                   every channel but the rig input,
                            + optional "region"/"channels"/"sensors", or {"gains": {code | region: g}}

The parameter names are those of thor_twin.solver.effects.EFFECTS (f0_hz, zeta, offset_s, gain).

Accepted aliases: f0 -> f0_hz, damping/zeta_ratio -> zeta, offset/dt/dt_s/t0_s -> offset_s.
"""
from __future__ import annotations

import math
import zlib
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from ..channels import ChannelCode, ChannelMap, load_channel_map
from ..errors import ConfigError, InputDataError
from ..units import G0
from .dynamics import apply_filter

ASSUMED = "assumed — calibrate"
# ranges of a 6-axis dummy load cell (assumed — calibrate): forces in N, moments in N·m
LOAD_CELL_FORCE_FS = 15_000.0
LOAD_CELL_MOMENT_FS = 400.0


@dataclass(frozen=True)
class SensorModel:
    """One channel's sensor and DAQ parameters (SI units of the channel). Defaults are ideal."""

    gain: float = 1.0                   # sensitivity ratio recorded / true
    bias: float = 0.0                   # zero offset left after pre-test zeroing
    noise_rms: float = 0.0              # white noise at the recorded rate
    quant_step: float = 0.0             # ADC step (0: none)
    full_scale: float = math.inf        # ± range; beyond it the ADC saturates
    time_offset_s: float = 0.0          # recorded y(t) = x(t - offset): positive = late
    mount_f0_hz: float | None = None    # mount resonance (None: rigid mount)
    mount_zeta: float = 0.05
    response_fn_hz: float | None = None  # the sensor's own 2nd-order response (None: flat)
    response_zeta: float = 0.7
    provenance: str = ""

    def __post_init__(self):
        for name in ("gain", "bias", "noise_rms", "quant_step", "time_offset_s", "mount_zeta", "response_zeta"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise ConfigError(f"sensor model: {name} = {v!r} must be a finite number")
        if self.noise_rms < 0 or self.quant_step < 0:
            raise ConfigError("sensor model: noise_rms and quant_step must be >= 0")
        if not self.full_scale > 0:
            raise ConfigError(f"sensor model: full_scale {self.full_scale!r} must be > 0")
        for name in ("mount_f0_hz", "response_fn_hz"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise ConfigError(f"sensor model: {name} = {v!r} must be > 0 Hz or None")

    @property
    def is_ideal(self) -> bool:
        return (self.gain == 1.0 and self.bias == 0.0 and self.noise_rms == 0.0 and self.quant_step == 0.0
                and math.isinf(self.full_scale) and self.time_offset_s == 0.0 and self.mount_f0_hz is None
                and self.response_fn_hz is None)

    def to_dict(self) -> dict:
        d = asdict(self)
        if math.isinf(d["full_scale"]):
            d["full_scale"] = None
        return d


IDEAL = SensorModel(provenance="ideal sensor")


def _lab_classes() -> dict[str, dict]:
    """Lab sensor classes: nominal values and the spread of the per-channel draws.

    Ranges and ADC resolution are of typical crash-test instrumentation; none was read from a
    datasheet here, so all are labelled assumed.
    """
    g = G0
    adc_bits = 16  # ISO-MME sample header "Bit resolution: 16" (the real sample); assumed here
    return {
        "accelerometer": dict(full_scale=2000 * g, adc_bits=adc_bits, noise_rms=0.02 * g, bias_sd=0.05 * g,
                              gain_sd=0.01, response_fn_hz=26_000.0, response_zeta=0.03,
                              provenance=f"{ASSUMED}: piezoresistive crash accelerometer, ±2000 g, "
                                         "undamped resonance ~26 kHz, 1 % sensitivity uncertainty"),
        "load_cell": dict(full_scale=LOAD_CELL_FORCE_FS, adc_bits=adc_bits, noise_rms=2.0, bias_sd=5.0, gain_sd=0.01,
                          response_fn_hz=4_000.0, response_zeta=0.1,
                          provenance=f"{ASSUMED}: 6-axis dummy load cell, ±15 kN / ±400 N·m, resonance of "
                                     "the cell with the mass it carries ~4 kHz; noise and bias are "
                                     "of the force bridges, moment bridges get the same share of "
                                     "their range"),
        "belt_load_cell": dict(full_scale=16_000.0, adc_bits=adc_bits, noise_rms=3.0, bias_sd=5.0, gain_sd=0.01,
                               provenance=f"{ASSUMED}: webbing load cell ±16 kN"),
        "angular_rate_sensor": dict(full_scale=math.radians(8000.0), adc_bits=adc_bits, noise_rms=0.02,
                                    bias_sd=0.01, gain_sd=0.01, response_fn_hz=2_000.0, response_zeta=0.7,
                                    provenance=f"{ASSUMED}: MEMS angular rate sensor ±8000 deg/s, 2 kHz bandwidth"),
        "deflection": dict(full_scale=0.1, adc_bits=adc_bits, noise_rms=1e-4, bias_sd=2e-4, gain_sd=0.01,
                           provenance=f"{ASSUMED}: chest deflection (IR-TRACC) ±100 mm"),
        "angular_sensor": dict(full_scale=math.radians(180.0), adc_bits=adc_bits, noise_rms=math.radians(0.05),
                               bias_sd=math.radians(0.1), gain_sd=0.01,
                               provenance=f"{ASSUMED}: rotary potentiometer ±180 deg"),
        "film": dict(noise_rms=5e-4, bias_sd=0.0, gain_sd=0.0, noise_rms_angle=math.radians(0.3),
                     provenance=f"{ASSUMED}: high-speed film target tracking, 0.5 mm / 0.3 deg rms"),
        "derived": dict(noise_rms=20.0, bias_sd=0.0, gain_sd=0.01,
                        provenance=f"{ASSUMED}: angular acceleration differentiated from the rate sensor"),
    }


def _load_cell_scale(code: ChannelCode) -> float:
    """Full scale of a load-cell channel: moments in N·m, forces in N."""
    return LOAD_CELL_MOMENT_FS if code.dimension == "MO" else LOAD_CELL_FORCE_FS


@dataclass
class SensorConfig:
    """Sensor models per sensor class and per channel, and DAQ-wide settings.

    ``classes``: sensor class (channel map ``sensor``) -> SensorModel; ``channels``: code ->
    SensorModel (wins over the class); ``time_offset_s``: DAQ-wide T0 offset applied to every
    channel except groups in ``time_offset_exempt`` (the rig input, by default: the effect is
    the dummy's channels shifted against the pulse); ``gains``: code | region | "all" -> extra
    gain factor (channel_gain effect; "all" = every dummy channel, the exempt groups excepted).
    """

    name: str = "ideal"
    classes: dict[str, SensorModel] = field(default_factory=dict)
    channels: dict[str, SensorModel] = field(default_factory=dict)
    time_offset_s: float = 0.0
    time_offset_exempt: tuple[str, ...] = ("input",)
    gains: dict[str, float] = field(default_factory=dict)
    seed: int | None = None
    synthetic: bool = True
    effects: dict = field(default_factory=dict)

    @classmethod
    def ideal(cls) -> "SensorConfig":
        """Identity: recorded = truth, bit for bit."""
        return cls(name="ideal")

    @classmethod
    def lab(cls, seed: int = 0, channel_map: ChannelMap | None = None) -> "SensorConfig":
        """A realistic DAQ: per-channel gain, bias, noise, ADC range and step, sensor response.

        Per-channel draws come from ``numpy.random.default_rng([seed, crc32(code)])``, so a
        channel's sensor does not change when other channels are added. Values are assumed
        (see :func:`_lab_classes`); calibrate them against real tests.
        """
        cmap = channel_map or load_channel_map()
        table = _lab_classes()
        channels = {}
        for spec in cmap:
            p = table.get(spec.sensor)
            if p is None:
                continue
            code = spec.parsed
            rng = np.random.default_rng([int(seed), zlib.crc32(spec.code.encode())])
            full_scale = p.get("full_scale", math.inf)
            noise, bias_sd = p["noise_rms"], p["bias_sd"]
            if spec.sensor == "load_cell":
                # the class values are of the force bridges (N); every bridge has the same noise
                # and zeroing residual as a share of its own range (a moment bridge in N·m)
                full_scale = _load_cell_scale(code)
                share = full_scale / p["full_scale"]
                noise, bias_sd = noise * share, bias_sd * share
            if spec.group == "input":  # sled accelerometer: ±100 g
                full_scale = 100 * G0
            if spec.sensor == "film" and code.dimension == "AN":
                noise = p["noise_rms_angle"]
            bits = p.get("adc_bits")
            step = 2 * full_scale / 2 ** bits if bits and math.isfinite(full_scale) else 0.0
            channels[spec.code] = SensorModel(
                gain=float(1.0 + p["gain_sd"] * rng.standard_normal()),
                bias=float(bias_sd * rng.standard_normal()) if spec.sensor != "film" else 0.0,
                noise_rms=float(noise), quant_step=float(step), full_scale=float(full_scale),
                response_fn_hz=p.get("response_fn_hz"), response_zeta=p.get("response_zeta", 0.7),
                provenance=p["provenance"] + f"; gain/bias drawn with seed {seed}")
        return cls(name=f"lab(seed={seed})", channels=channels, seed=int(seed))

    # -- effects ----------------------------------------------------------------------------------

    def with_effects(self, effects: dict | None, channel_map: ChannelMap | None = None) -> "SensorConfig":
        """A copy with the sensor-layer effects applied (see the module docstring); model-layer
        effects in ``effects`` are ignored here (the solver applies them)."""
        cfg = replace(self, classes=dict(self.classes), channels=dict(self.channels), gains=dict(self.gains),
                      effects=dict(self.effects))
        cmap = channel_map or load_channel_map()
        for name, params in (effects or {}).items():
            if name not in SENSOR_EFFECTS:
                continue
            params = _canonical(name, dict(params or {}))
            cfg.effects[name] = params
            if name == "time_zero_offset":
                cfg.time_offset_s = float(params["offset_s"])
            elif name == "sensor_mount_resonance":
                targets = _targets(params, cmap, default_sensors=("accelerometer",))
                for code in targets:
                    base = cfg.model_for(code, cmap, include_daq=False)
                    cfg.channels[code] = replace(base, mount_f0_hz=float(params["f0_hz"]),
                                                 mount_zeta=float(params.get("zeta", 0.05)))
            elif name == "channel_gain":
                if "gains" in params:
                    for key, g in params["gains"].items():
                        cfg.gains[key] = cfg.gains.get(key, 1.0) * float(g)
                else:
                    keys = [params["region"]] if "region" in params else (
                        _targets(params, cmap, default_sensors=None) if ("channels" in params or "sensors" in params)
                        else ["all"])
                    for key in keys:
                        cfg.gains[key] = cfg.gains.get(key, 1.0) * float(params["gain"])
        return cfg

    # -- lookup -----------------------------------------------------------------------------------

    def model_for(self, code: str, channel_map: ChannelMap | None = None, include_daq: bool = True) -> SensorModel:
        """The model of one channel: per-code, else its sensor class, else ideal; with the DAQ-wide
        time offset and gains folded in when ``include_daq``."""
        cmap = channel_map or load_channel_map()
        spec = cmap.by_code.get(code)
        model = self.channels.get(code)
        if model is None:
            model = self.classes.get(spec.sensor, IDEAL) if spec is not None else IDEAL
        if not include_daq:
            return model
        gain = 1.0
        parsed = ChannelCode.parse(code)
        exempt = spec is not None and spec.group in self.time_offset_exempt
        for key in ("all", parsed.region, code):
            if key == "all" and exempt:  # "every dummy channel": not the rig input
                continue
            gain *= self.gains.get(key, 1.0)
        offset = 0.0 if exempt else self.time_offset_s
        if gain != 1.0 or offset != 0.0:
            model = replace(model, gain=model.gain * gain, time_offset_s=model.time_offset_s + offset)
        return model

    @property
    def is_ideal(self) -> bool:
        return (not self.effects and self.time_offset_s == 0.0 and all(g == 1.0 for g in self.gains.values())
                and all(m.is_ideal for m in (*self.classes.values(), *self.channels.values())))

    def to_dict(self) -> dict:
        """JSON-able description (stored in bag metadata and the reference manifest)."""
        return {"name": self.name, "seed": self.seed, "time_offset_s": self.time_offset_s,
                "time_offset_exempt": list(self.time_offset_exempt), "gains": dict(self.gains),
                "effects": self.effects,
                "classes": {k: m.to_dict() for k, m in self.classes.items()},
                "channels": {k: m.to_dict() for k, m in self.channels.items()}}


SENSOR_EFFECTS = ("sensor_mount_resonance", "time_zero_offset", "channel_gain")
_ALIASES = {"f0": "f0_hz", "damping": "zeta", "zeta_ratio": "zeta", "offset": "offset_s", "dt": "offset_s",
            "dt_s": "offset_s", "t0_s": "offset_s"}
_KNOWN = {"sensor_mount_resonance": {"f0_hz", "zeta", "sensors", "region", "channels"},
          "time_zero_offset": {"offset_s"},
          "channel_gain": {"gain", "gains", "region", "channels", "sensors"}}
_REQUIRED = {"sensor_mount_resonance": ("f0_hz",), "time_zero_offset": ("offset_s",), "channel_gain": ()}


def _canonical(name: str, params: dict) -> dict:
    out = {_ALIASES.get(k, k): v for k, v in params.items()}
    unknown = set(out) - _KNOWN[name]
    if unknown:
        raise ConfigError(f"effect {name}: unknown parameters {sorted(unknown)} (known: {sorted(_KNOWN[name])})")
    missing = [k for k in _REQUIRED[name] if k not in out]
    if name == "channel_gain" and "gain" not in out and "gains" not in out:
        missing.append("gain")
    if missing:
        raise ConfigError(f"effect {name}: missing parameters {missing}")
    return out


def _targets(params: dict, cmap: ChannelMap, default_sensors) -> list[str]:
    if "channels" in params:
        codes = list(params["channels"])
        for c in codes:
            ChannelCode.parse(c)
        return codes
    sensors = params.get("sensors", default_sensors)
    region = params.get("region")
    out = [s.code for s in cmap  # dummy channels: the rig input (sled accelerometer) is not selected
           if s.group != "input" and (sensors is None or s.sensor in sensors)
           and (region is None or s.parsed.region == region)]
    if not out:
        raise ConfigError(f"effect parameters {params}: select no channel of the channel map")
    return out


# -- the chain ------------------------------------------------------------------------------------


def shift_in_time(t: np.ndarray, x: np.ndarray, offset_s: float) -> np.ndarray:
    """y(t) = x(t - offset), linear interpolation, ends held at the first / last value."""
    return np.interp(t - offset_s, t, x)


def apply_model(t: np.ndarray, x: np.ndarray, model: SensorModel, rng: np.random.Generator | None) -> np.ndarray:
    """One channel through the sensor chain (see the module docstring)."""
    y = np.asarray(x, dtype=np.float64)
    if model.is_ideal:
        return y.copy()
    dt = float((t[-1] - t[0]) / (t.size - 1))
    if model.time_offset_s:
        y = shift_in_time(t, y, model.time_offset_s)
    if model.mount_f0_hz is not None:
        y = apply_filter(y, "mount", model.mount_f0_hz, model.mount_zeta, dt)
    if model.response_fn_hz is not None:
        y = apply_filter(y, "lowpass", model.response_fn_hz, model.response_zeta, dt)
    if model.gain != 1.0 or model.bias != 0.0:
        y = y * model.gain + model.bias
    if model.noise_rms > 0:
        if rng is None:
            raise InputDataError("sensor model with noise needs a random generator")
        y = y + rng.normal(0.0, model.noise_rms, y.size)
    if math.isfinite(model.full_scale):
        y = np.clip(y, -model.full_scale, model.full_scale)
    if model.quant_step > 0:
        y = np.round(y / model.quant_step) * model.quant_step
    return y


def instrument(t, channels: dict, config: SensorConfig | None = None, rng=None,
               channel_map: ChannelMap | None = None) -> dict:
    """Solver truth ``{code: values}`` on time base ``t`` -> what the DAQ records (raw, filter
    class 0, SI, J211). ``config`` None or :meth:`SensorConfig.ideal` is the identity.

    Noise: ``rng`` (a numpy Generator) draws for the channels in sorted code order; without it
    each channel gets ``default_rng([config.seed or 0, crc32(code), 1])``, so results are
    reproducible and independent of which other channels are present.
    """
    t = np.asarray(t, dtype=np.float64)
    if t.ndim != 1 or t.size < 2:
        raise InputDataError("instrument: time base needs at least 2 samples")
    config = config or SensorConfig.ideal()
    out = {}
    for code in sorted(channels):
        x = np.asarray(channels[code], dtype=np.float64)
        if x.shape != t.shape:
            raise InputDataError(f"instrument: channel {code} has {x.size} samples, time base has {t.size}")
        bad = ~np.isfinite(x)
        if bad.any():
            i = int(np.argmax(bad))
            raise InputDataError(f"instrument: channel {code} has NaN/Inf at sample {i} (t = {t[i]:.6f} s)")
        model = config.model_for(code, channel_map)
        gen = rng
        if gen is None and model.noise_rms > 0:
            gen = np.random.default_rng([int(config.seed or 0), zlib.crc32(code.encode()), 1])
        out[code] = apply_model(t, x, model, gen)
    return {code: out[code] for code in channels}
