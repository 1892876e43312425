"""The effect catalog (DESIGN.md section 8): physics the baseline twin leaves out, each off by
default, switched on by name with documented parameters. Model-layer effects change the
assembled model (thor_twin.solver.assemble); sensor-layer effects are applied through
thor_twin.instrumentation. Each parameter range runs from "no effect" (or nearly none) to a
clearly visible one; the nominal value is a clearly present effect.
"""
from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, UnknownNameError, did_you_mean
from .model import calibration_parameters as _calibration_parameters
from .params import ParamSpec


@dataclass(frozen=True)
class EffectSpec:
    name: str
    description: str
    params: dict          # name -> ParamSpec
    layer: str            # "model" | "sensor"
    signature: str = ""   # where it shows in the channels (for the diagnosis)

    def nominal(self) -> dict:
        return {k: p.nominal for k, p in self.params.items()}

    def to_dict(self) -> dict:
        return {"name": self.name, "description": self.description, "layer": self.layer,
                "signature": self.signature,
                "params": {k: p.to_dict() for k, p in self.params.items()}}


A = "assumed - calibrate"
EFFECTS: dict[str, EffectSpec] = {e.name: e for e in (
    EffectSpec("pelvis_foam_rate",
               "viscous (power-law) stress of the pelvis flesh, sigma_v = C |deps/dt|^n sign(rate): "
               "acts in loading and unloading, unlike the Fu Chang rate curves of the baseline",
               {"coefficient": ParamSpec("Pa", 5.0e3, 0.0, 3.0e4, A + "; 0 = off"),
                "exponent": ParamSpec("1", 0.5, 0.2, 1.0, A + "; 1 = linear viscous")},
               "model", "pelvis and lumbar Fz onset steeper and earlier peak, extra drop in unloading, "
               "grows with pulse rate (40 ms >> 100 ms rise)"),
    EffectSpec("pelvis_foam_hysteresis",
               "rate-independent internal friction of the pelvis flesh: +/- fraction of the "
               "quasi-static stress, sign of the strain rate (a symmetric hysteresis loop)",
               {"fraction": ParamSpec("1", 0.25, 0.0, 0.6, A + "; 0 = off"),
                "rate_ref": ParamSpec("1/s", 0.5, 0.05, 10.0, A + "; smoothing of the sign")},
               "model", "higher pelvis/lumbar loading peak and lower rebound, independent of the "
               "pulse rate; damps the seat bounce after the first peak"),
    EffectSpec("neck_damping",
               "joint damping of the OC joint and the neck pucks beyond the baseline",
               {"oc_damping": ParamSpec("N*m*s/rad", 2.0, 0.0, 10.0, A + " (Putnam: missing OC joint damping); 0 = off"),
                "puck_damping_ratio": ParamSpec("1", 0.15, 0.0, 0.5, A + "; 0 = off")},
               "model", "head angular rate and upper-neck My oscillations after the peak damped, "
               "OC rotation peak lower and later"),
    EffectSpec("spine_damping",
               "viscous damping of the lumbar flex joints (UFJ, LFJ) in bending and axially",
               {"bending_damping": ParamSpec("N*m*s/rad", 20.0, 0.0, 100.0, A + "; 0 = off"),
                "axial_damping": ParamSpec("N*s/m", 3000.0, 0.0, 1.5e4, A + "; 0 = off")},
               "model", "lumbar Fz/My and T12 ringing (20-60 Hz) damped; lumbar Fz peak slightly higher "
               "and earlier"),
    EffectSpec("seat_friction",
               "Coulomb friction between the flesh / back and the seat (baseline frictionless)",
               {"mu": ParamSpec("1", 0.4, 0.0, 1.0, A + "; 0 = off"),
                "stick_stiffness": ParamSpec("N/m", 2.0e5, 1.0e4, 1.0e6, A)},
               "model", "pelvis x excursion and lap belt load reduced in frontal (hia), lumbar Fx "
               "changed; little effect in pure vertical tests"),
    EffectSpec("belt_slack",
               "slack in every harness strap (no pretension left) at the start of the test",
               {"slack": ParamSpec("m", 0.02, 0.0, 0.06, A + "; 0 = off (pretensioned)")},
               "model", "belt loads start later and peak higher, larger head/T1 x excursion, "
               "chest deflection later"),
    EffectSpec("posture",
               "pre-test posture differing from the nominal: head pitch (neck bracket) and "
               "thoracic pitch (pitch-change mechanism), flexion positive",
               {"head_pitch_deg": ParamSpec("deg", 5.0, -10.0, 10.0, "Putnam: head -5..+5 deg studied; 0 = off"),
                "thorax_pitch_deg": ParamSpec("deg", 3.0, -5.0, 10.0, "Putnam: thorax 0..5 deg studied; 0 = off")},
               "model", "static offsets and shifted loading direction: neck My and Fx (head pitch), "
               "lumbar My / Fx and the Fz split (thorax pitch)"),
    EffectSpec("seat_cushion",
               "a foam cushion on the seat pan (1-D series layer, or the meshed 2-D region when the "
               "test's seat says cushion_model: meshed)",
               {"thickness": ParamSpec("m", 0.04, 0.0, 0.10, A + "; 0 = off"),
                "stiffness_scale": ParamSpec("1", 1.0, 0.2, 5.0, A)},
               "model", "pelvis and lumbar Fz delayed and lower onset, then bottoming spike; larger "
               "seat bounce"),
    EffectSpec("sensor_mount_resonance",
               "accelerometer mount resonance (second-order, f0, zeta) on every accelerometer",
               {"f0_hz": ParamSpec("Hz", 300.0, 50.0, 5000.0, A + "; 5000 = negligible; drawn "
                                   "log-uniformly (two decades)", draw="log-uniform"),
                "zeta": ParamSpec("1", 0.05, 0.01, 0.7, A)},
               "sensor", "ringing at f0 on accelerations only (narrow band), load cells unchanged"),
    EffectSpec("helmet_mass",
               "a helmet on the head: mass at an offset from the head CG (extra inertia)",
               {"mass": ParamSpec("kg", 1.5, 0.0, 3.0, A + " (flight helmets 1-2 kg); 0 = off"),
                "cg_dx": ParamSpec("m", 0.02, -0.05, 0.08, A + "; forward of the head CG, in the head's frame"),
                "cg_dz": ParamSpec("m", 0.03, -0.03, 0.08, A + "; above the head CG, in the head's frame"),
                "inertia": ParamSpec("kg*m^2", 0.01, 0.0, 0.04, A + "; about its own CG")},
               "model", "upper/lower neck forces and moments scale up, head acceleration slightly "
               "lower, head rotation larger and slower"),
    EffectSpec("time_zero_offset",
               "DAQ time-zero offset: every dummy channel shifted against the sled pulse",
               {"offset_s": ParamSpec("s", 0.002, -0.01, 0.01, A + "; 0 = off")},
               "sensor", "a pure time shift of all dummy channels (phase), shapes unchanged"),
    EffectSpec("channel_gain",
               "calibration error: a common gain on every dummy channel",
               {"gain": ParamSpec("1", 1.1, 0.8, 1.25, A + "; 1 = off")},
               "sensor", "magnitude of all dummy channels scaled, timing and shape unchanged"),
)}
SENSOR_LAYER = tuple(n for n, e in EFFECTS.items() if e.layer == "sensor")


def calibration_parameters() -> dict[str, ParamSpec]:
    """The calibration parameters of the model file: dotted name -> ParamSpec."""
    return _calibration_parameters()


def _effect(name: str) -> EffectSpec:
    try:
        return EFFECTS[name]
    except KeyError:
        raise UnknownNameError(f"unknown effect {name!r}{did_you_mean(name, EFFECTS)} "
                               f"(known: {', '.join(EFFECTS)})") from None


def resolve_effects(effects, seed=None) -> dict[str, dict[str, float]]:
    """Effects as given to simulate (None, a list of names, or {name: {param: value} | None |
    "random"}) -> {name: {param: value}} with every parameter present and checked.

    "random" draws every parameter in its range from ``seed`` (one stream per effect; uniformly,
    or log-uniformly where the parameter says so); a partial dict fills the rest with nominal
    values."""
    if not effects:
        return {}
    if isinstance(effects, str):
        effects = [effects]
    if isinstance(effects, (list, tuple)):
        effects = {n: None for n in effects}
    if not isinstance(effects, dict):
        raise ConfigError(f"effects must be a list of names or a mapping, got {type(effects).__name__}")
    out = {}
    for name, given in effects.items():
        spec = _effect(name)
        values = spec.nominal()
        if isinstance(given, str):
            if given != "random":
                raise ConfigError(f"effect {name}: {given!r} is neither parameters nor 'random'")
            rng = np.random.default_rng([int(seed or 0), zlib.crc32(name.encode())])
            values = {k: p.sample(rng) for k, p in spec.params.items()}
        elif given:
            if not isinstance(given, dict):
                raise ConfigError(f"effect {name}: parameters must be a mapping, got {given!r}")
            for k, v in given.items():
                if k not in spec.params:
                    raise UnknownNameError(f"effect {name}: unknown parameter {k!r}"
                                           f"{did_you_mean(k, spec.params)} "
                                           f"(known: {', '.join(spec.params)})")
                values[k] = spec.params[k].check(f"{name}.{k}", v)
        out[name] = values
    return out
