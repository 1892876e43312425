"""The candidates of a diagnosis: the open world of effects, calibration parameters and model parts.

Three families, each a candidate class of its own:

- **effects** of the catalog (``neck_damping`` ...): physics the baseline leaves out;
- ``calibration:<part>.<parameter>``: a parameter the reference study calibrated, mis-set;
- ``model:<part>.<parameter>``: any other parameter of the model file that ``simulate --set``
  accepts (a range in the model file), off its nominal: a discrepancy located at a named part of
  the dummy, seat or harness that no catalog entry describes.

A candidate is a bounded parameter space (each parameter within its declared range) and a rule
that turns a point of it into ``simulate(effects=..., params=...)`` arguments; ``parts`` are
the model parts it changes. Spaces are :class:`thor_twin.calibration.space.ParameterSpace`
objects so that the calibration engineer's objective and optimizers take them as they are.
"""
from __future__ import annotations

import fnmatch
import re
from dataclasses import dataclass

from ..calibration.space import Parameter, ParameterSpace, split_values
from ..errors import ConfigError, UnknownNameError, did_you_mean

CALIBRATION_PREFIX = "calibration:"
MODEL_PREFIX = "model:"
KINDS = ("effect", "calibration", "model")
# The model parts (thor_twin/model/thor50m.yaml) each effect's parameters act on
# (thor_twin.solver.assemble / instrumentation.sensors); sensor-layer effects act on the DAQ,
# which is no part of the model file ("daq" / "accelerometers").
EFFECT_PARTS = {
    "pelvis_foam_rate": ("pelvis_flesh",),
    "pelvis_foam_hysteresis": ("pelvis_flesh",),
    "neck_damping": ("neck", "oc_joint"),
    "spine_damping": ("ufj", "lfj"),
    "seat_friction": ("pelvis_flesh", "thigh_flesh", "back_contact"),
    "belt_slack": ("harness",),
    "posture": ("head", "thorax"),
    "seat_cushion": ("seat_cushion",),
    "sensor_mount_resonance": ("accelerometers",),
    "helmet_mass": ("head",),
    "time_zero_offset": ("daq",),
    "channel_gain": ("daq",),
}
# The catalog of DESIGN.md §8, in its order (names are part of the interface).
EFFECT_NAMES = ("pelvis_foam_rate", "pelvis_foam_hysteresis", "neck_damping", "spine_damping",
                "seat_friction", "belt_slack", "posture", "seat_cushion", "sensor_mount_resonance",
                "helmet_mass", "time_zero_offset", "channel_gain")


@dataclass(frozen=True)
class Candidate:
    name: str            # effect name, calibration:<dotted parameter> or model:<dotted parameter>
    kind: str            # "effect" | "calibration" | "model"
    space: ParameterSpace
    parts: tuple = ()    # model parts it changes
    # ((space parameter, value at which it switches the effect off), ...): an effect's "0 = off"
    # of its declared source (thor_twin/solver/effects.py); empty for model / calibration ones
    off: tuple = ()

    def off_value(self, param: str) -> float | None:
        """The value at which ``param`` switches the effect off (None: no such value declared)."""
        return dict(self.off).get(param)

    @property
    def target(self) -> str:
        """The effect name, or the parameter's dotted name."""
        return self.name.split(":", 1)[1] if self.kind in ("calibration", "model") else self.name

    def display_params(self, values: dict) -> dict[str, float]:
        """Fitted values keyed as users read them: effect parameter names, or the dotted
        model parameter."""
        if self.kind in ("calibration", "model"):
            return {self.target: float(values[self.target])}
        return {n.split(".", 1)[1]: float(values[n]) for n in self.space.names}

    def display_name(self, param: str) -> str:
        """A parameter of the space as users read it (``mass`` of helmet_mass, the dotted name of
        a model parameter)."""
        return param if self.kind in ("calibration", "model") else param.split(".", 1)[1]

    def simulate_kwargs(self, values: dict) -> dict:
        """``{"effects": {...}, "params": {...}}`` for simulate at a point of the space."""
        params, effects, test = split_values(self.space, values)
        if test:
            raise ConfigError(f"candidate {self.name}: test-field factors are not candidates")
        return {"effects": effects or None, "params": params or None}


def catalog():
    """(effects {name: EffectSpec}, calibration parameters {dotted: ParamSpec}) from the solver."""
    from ..solver.effects import EFFECTS, calibration_parameters

    return EFFECTS, calibration_parameters()


def model_parameters() -> dict:
    """{dotted: ParamSpec} of the model file's parameters that ``--set`` accepts (a range in the
    model file) and that are not calibration parameters, in the file's order. A range of one
    value (``harness.crotch_straps`` 1..1) leaves nothing to vary and is not a candidate."""
    from ..solver.model import shared_model

    m = shared_model()
    return {k: s for k, s in m.specs.items() if k not in m.calibration and s.lo < s.hi}


def all_candidate_names() -> list[str]:
    """The whole open world: every effect, every calibration parameter, every model parameter."""
    effects, cal = catalog()
    names = [n for n in EFFECT_NAMES if n in effects] + [n for n in effects if n not in EFFECT_NAMES]
    return names + [CALIBRATION_PREFIX + p for p in cal] + [MODEL_PREFIX + p for p in model_parameters()]


def make_candidate(name: str) -> Candidate:
    """One candidate by name (UnknownNameError, with close names, for anything else)."""
    effects, cal = catalog()
    for prefix, kind, table in ((CALIBRATION_PREFIX, "calibration", cal), (MODEL_PREFIX, "model", None)):
        if name.startswith(prefix):
            table = model_parameters() if table is None else table
            pname = name[len(prefix):]
            spec = table.get(pname)
            if spec is None:
                _unknown(name, [prefix + p for p in table] + list(effects))
            return Candidate(name, kind, ParameterSpace([_param(pname, "model", spec)]),
                             (pname.split(".", 1)[0],))
    effect = effects.get(name)
    if effect is None:
        _unknown(name, list(effects) + [CALIBRATION_PREFIX + p for p in cal])
    if not effect.params:
        raise ConfigError(f"effect {name} declares no parameters; there is nothing to fit")
    off = tuple((f"{name}.{p}", v) for p, spec in effect.params.items()
                if (v := off_value(spec)) is not None)
    return Candidate(name, "effect", ParameterSpace(
        [_param(f"{name}.{p}", "effect", spec) for p, spec in effect.params.items()]),
        tuple(EFFECT_PARTS.get(name, ())), off)


def resolve_candidates(candidates="all", exclude=None) -> list[Candidate]:
    """``"all"`` (the whole open world: every effect, calibration parameter and model
    parameter) or a list of names, less those ``exclude`` names (see :func:`exclude_candidates`)."""
    if candidates is None or candidates == "all" or list(candidates) == ["all"]:
        names = all_candidate_names()
    elif isinstance(candidates, str):
        names = [candidates]
    else:
        names = list(candidates)
        if not names:
            raise ConfigError("no candidates given (name some, or 'all')")
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ConfigError(f"candidate named twice: {', '.join(dup)}")
    return exclude_candidates([make_candidate(n) for n in names], exclude)


def exclude_candidates(cands: list[Candidate], exclude) -> list[Candidate]:
    """``cands`` less those that an entry of ``exclude`` names: a candidate name, a model part
    (every candidate whose parts include it), a family (``model:*``, ``calibration:*``,
    ``effect:*``) or any glob pattern of names (``model:neck.*``). An entry that matches no
    candidate is an UnknownNameError (with close names); excluding every candidate is a
    ConfigError."""
    if not exclude:
        return cands
    if isinstance(exclude, str):
        exclude = [exclude]
    drop = set()
    names = [c.name for c in cands]
    parts = sorted({p for c in cands for p in c.parts})
    for entry in exclude:
        entry = str(entry).strip()
        if entry in ("effect:*", "effects"):
            hit = {c.name for c in cands if c.kind == "effect"}
        else:
            hit = {c.name for c in cands if c.name == entry or entry in c.parts
                   or fnmatch.fnmatchcase(c.name, entry)}
        if not hit:
            raise UnknownNameError(f"--exclude {entry!r} matches no candidate"
                                   f"{did_you_mean(entry, names + parts, cutoff=0.5)} (give a candidate "
                                   "name, a model part, a family model:* / calibration:* / effect:*, or "
                                   "a glob pattern of names)")
        drop |= hit
    left = [c for c in cands if c.name not in drop]
    if not left:
        raise ConfigError(f"--exclude {' '.join(map(str, exclude))} leaves no candidate to diagnose with "
                          f"(it drops all {len(cands)})")
    return left


_OFF = re.compile(r"(?<![\w.])([-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?) = (?:off|negligible)\b")


def off_value(spec) -> float | None:
    """The value at which an effect parameter switches its effect off, as its declared source
    states it ("0 = off", "1 = off", "5000 = negligible"; thor_twin/solver/effects.py), when that
    value lies in the declared range; else None."""
    m = _OFF.search(str(getattr(spec, "source", "") or ""))
    if m is None:
        return None
    v = float(m.group(1))
    return v if float(spec.lo) <= v <= float(spec.hi) else None


def _param(name: str, kind: str, spec) -> Parameter:
    lo, hi = float(spec.lo), float(spec.hi)
    if not lo < hi:
        raise ConfigError(f"candidate parameter {name}: declared range {lo:g}..{hi:g} is empty")
    scale = "log" if getattr(spec, "draw", "uniform") == "log-uniform" else "linear"
    return Parameter(name, lo, hi, kind=kind, nominal=float(spec.nominal), unit=str(spec.unit or ""),
                     scale=scale)


def _unknown(name: str, known: list[str]):
    raise UnknownNameError(f"unknown candidate {name!r}{did_you_mean(name, known, cutoff=0.5)} "
                           f"(candidates: the effect catalog "
                           f"{', '.join(EFFECT_NAMES)}, calibration:<parameter> or model:<part>.<parameter>; "
                           "'all' takes every one)")
