"""The candidates of a diagnosis: the effect catalog and ``calibration:<parameter>``.

A candidate is a bounded parameter space (the effect's parameters, or one calibration
parameter, each within its declared range) and a rule that turns a point of it into
``simulate(effects=..., params=...)`` arguments. Spaces are
:class:`thor_twin.calibration.space.ParameterSpace` objects so that the calibration engineer's
objective and optimizers take them as they are.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..calibration.space import Parameter, ParameterSpace, split_values
from ..errors import ConfigError, UnknownNameError, did_you_mean

CALIBRATION_PREFIX = "calibration:"
# The catalog of DESIGN.md §8, in its order (names are part of the interface).
EFFECT_NAMES = ("pelvis_foam_rate", "pelvis_foam_hysteresis", "neck_damping", "spine_damping",
                "seat_friction", "belt_slack", "posture", "seat_cushion", "sensor_mount_resonance",
                "helmet_mass", "time_zero_offset", "channel_gain")


@dataclass(frozen=True)
class Candidate:
    name: str            # effect name, or calibration:<dotted parameter>
    kind: str            # "effect" | "calibration"
    space: ParameterSpace

    @property
    def target(self) -> str:
        """The effect name, or the calibration parameter's dotted name."""
        return self.name[len(CALIBRATION_PREFIX):] if self.kind == "calibration" else self.name

    def display_params(self, values: dict) -> dict[str, float]:
        """Fitted values keyed as users read them: effect parameter names, or the dotted
        calibration parameter."""
        if self.kind == "calibration":
            return {self.target: float(values[self.target])}
        return {n.split(".", 1)[1]: float(values[n]) for n in self.space.names}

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


def all_candidate_names() -> list[str]:
    effects, cal = catalog()
    names = [n for n in EFFECT_NAMES if n in effects] + [n for n in effects if n not in EFFECT_NAMES]
    return names + [CALIBRATION_PREFIX + p for p in cal]


def make_candidate(name: str) -> Candidate:
    """One candidate by name (UnknownNameError, with close names, for anything else)."""
    effects, cal = catalog()
    if name.startswith(CALIBRATION_PREFIX):
        pname = name[len(CALIBRATION_PREFIX):]
        spec = cal.get(pname)
        if spec is None:
            _unknown(name, [CALIBRATION_PREFIX + p for p in cal] + list(effects))
        return Candidate(name, "calibration", ParameterSpace([_param(pname, "model", spec)]))
    effect = effects.get(name)
    if effect is None:
        _unknown(name, list(effects) + [CALIBRATION_PREFIX + p for p in cal])
    if not effect.params:
        raise ConfigError(f"effect {name} declares no parameters; there is nothing to fit")
    return Candidate(name, "effect", ParameterSpace(
        [_param(f"{name}.{p}", "effect", spec) for p, spec in effect.params.items()]))


def resolve_candidates(candidates="all") -> list[Candidate]:
    """``"all"`` (every effect, then every calibration parameter) or a list of names."""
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
    return [make_candidate(n) for n in names]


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
                           f"{', '.join(EFFECT_NAMES)}, or calibration:<parameter>; "
                           "'all' takes every one)")
