"""Named, bounded parameters for calibration and sensitivity campaigns.

A campaign varies *factors*; each one is one of

- a **calibration / model parameter** of the solver (``pelvis_flesh.qs_scale``), passed to
  ``simulate(params=...)``;
- an **effect parameter** (``posture.head_pitch_deg``: effect ``posture`` of
  ``thor_twin.solver.effects.EFFECTS``), passed to ``simulate(effects={effect: {param: v}})``;
- a **test field** (``test.harness_pretension_n``, ``test.posture.thorax_pitch_deg``,
  ``test.pulse.peak_g``), changing the test spec itself; these have no catalog range, so the
  user gives one.

Optimizers work in the unit cube: :class:`ParameterSpace` maps ``[0, 1]^n`` onto the named
ranges and back, so every parameter counts the same whatever its unit.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, UnknownNameError, did_you_mean

KINDS = ("model", "effect", "test")
TEST_PREFIX = "test."


@dataclass(frozen=True)
class CatalogEntry:
    """What the solver says about one parameter: kind, nominal value and allowed range."""

    name: str
    kind: str
    nominal: float | None
    lo: float | None
    hi: float | None
    unit: str = ""
    source: str = ""


@dataclass(frozen=True)
class Parameter:
    """One factor of a campaign with its search range ``[lo, hi]``. ``scale`` "log" maps the
    unit interval to the range logarithmically (a frequency spanning decades), "linear" evenly."""

    name: str
    lo: float
    hi: float
    kind: str = "model"
    nominal: float | None = None
    unit: str = ""
    scale: str = "linear"

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ConfigError(f"parameter {self.name}: unknown kind {self.kind!r} (known: {', '.join(KINDS)})")
        for label, v in (("lower bound", self.lo), ("upper bound", self.hi)):
            if not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ConfigError(f"parameter {self.name}: {label} {v!r} is not a finite number")
        if self.lo == self.hi:
            raise ConfigError(f"parameter {self.name}: empty range {self.lo:g}:{self.hi:g} (lo == hi)")
        if self.lo > self.hi:
            raise ConfigError(f"parameter {self.name}: inverted range {self.lo:g}:{self.hi:g} (lo > hi)")
        if self.scale not in ("linear", "log"):
            raise ConfigError(f"parameter {self.name}: unknown scale {self.scale!r} (linear or log)")
        if self.scale == "log" and not self.lo > 0:
            raise ConfigError(f"parameter {self.name}: a log scale needs a positive range, "
                              f"got {self.lo:g}:{self.hi:g}")

    def at(self, u: float) -> float:
        """The value at ``u`` in [0, 1] of the range (0 = lo, 1 = hi)."""
        if self.scale == "log":
            v = math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo)))
            return float(min(max(v, self.lo), self.hi))  # exp(log(50)) is 49.999...
        return float(self.lo + u * (self.hi - self.lo))

    def unit_of(self, value: float) -> float:
        """Inverse of :meth:`at`."""
        if self.scale == "log":
            return (math.log(value) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (value - self.lo) / (self.hi - self.lo)

    @property
    def span(self) -> float:
        return self.hi - self.lo


class ParameterSpace:
    """An ordered set of bounded parameters and the map to and from the unit cube."""

    def __init__(self, parameters):
        parameters = list(parameters)
        if not parameters:
            raise ConfigError("no parameters given: name at least one (NAME or NAME:lo:hi)")
        names = [p.name for p in parameters]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ConfigError(f"parameter given more than once: {', '.join(dup)}")
        self.parameters: tuple[Parameter, ...] = tuple(parameters)

    def __len__(self) -> int:
        return len(self.parameters)

    def __iter__(self):
        return iter(self.parameters)

    def __repr__(self) -> str:
        inner = ", ".join(f"{p.name}:{p.lo:g}:{p.hi:g}" for p in self.parameters)
        return f"ParameterSpace({inner})"

    @property
    def names(self) -> list[str]:
        return [p.name for p in self.parameters]

    @property
    def lo(self) -> np.ndarray:
        return np.array([p.lo for p in self.parameters])

    @property
    def hi(self) -> np.ndarray:
        return np.array([p.hi for p in self.parameters])

    def from_unit(self, u) -> dict[str, float]:
        """Values for a point of the unit cube (clipped into it)."""
        u = np.clip(np.asarray(u, dtype=np.float64), 0.0, 1.0)
        return {p.name: p.at(float(v)) for p, v in zip(self.parameters, u)}

    def to_unit(self, values: dict) -> np.ndarray:
        x = self.vector(values)
        return np.array([p.unit_of(float(v)) for p, v in zip(self.parameters, x)])

    def vector(self, values: dict) -> np.ndarray:
        missing = [n for n in self.names if n not in values]
        if missing:
            raise ConfigError(f"values missing for parameter(s): {', '.join(missing)}")
        return np.array([float(values[n]) for n in self.names])

    def nominal(self) -> dict[str, float]:
        """Nominal values (catalog nominal, or the middle of the range where there is none),
        clipped into the search range."""
        out = {}
        for p in self.parameters:
            v = p.nominal if p.nominal is not None else 0.5 * (p.lo + p.hi)
            out[p.name] = float(min(max(v, p.lo), p.hi))
        return out

    def with_test_nominals(self, *specs) -> "ParameterSpace":
        """A copy whose test-field parameters take the tests' own values as nominal (when all
        ``specs`` agree on it), so that "nominal" means the test as specified."""
        from dataclasses import replace

        params = []
        for p in self.parameters:
            if p.kind == "test" and specs:
                vals = {test_field_value(s, p.name[len(TEST_PREFIX):]) for s in specs}
                if len(vals) == 1 and None not in vals:
                    p = replace(p, nominal=vals.pop())
            params.append(p)
        return ParameterSpace(params)

    def check(self, values: dict) -> None:
        """Raise ConfigError for a value outside its range."""
        for p in self.parameters:
            v = values.get(p.name)
            if v is None:
                continue
            if not (p.lo <= v <= p.hi):
                raise ConfigError(f"parameter {p.name} = {v:g} outside its range {p.lo:g}:{p.hi:g}")

    def salib_problem(self) -> dict:
        return {"num_vars": len(self), "names": self.names,
                "bounds": [[p.lo, p.hi] for p in self.parameters]}

    def to_json(self) -> list[dict]:
        return [{"name": p.name, "kind": p.kind, "lo": p.lo, "hi": p.hi, "nominal": p.nominal,
                 "unit": p.unit} for p in self.parameters]


# ---------------------------------------------------------------------------------------------
# The solver's catalog


def solver_catalog() -> dict[str, CatalogEntry]:
    """Calibration parameters (first), the model file's other parameters, and effect
    parameters (``EFFECT.PARAM``) the solver knows, by dotted name."""
    from ..solver import calibration_parameters, load_model
    from ..solver.effects import EFFECTS

    out: dict[str, CatalogEntry] = {}
    for name, spec in calibration_parameters().items():
        out[name] = _entry(name, "model", spec)
    for name, spec in load_model().specs.items():  # every other model parameter with a range
        out.setdefault(name, _entry(name, "model", spec))
    for ename, effect in EFFECTS.items():
        for pname, spec in effect.params.items():
            name = f"{ename}.{pname}"
            out.setdefault(name, _entry(name, "effect", spec))
    return out


def _entry(name: str, kind: str, spec) -> CatalogEntry:
    def num(attr):
        v = getattr(spec, attr, None)
        return None if v is None else float(v)

    return CatalogEntry(name, kind, num("nominal"), num("lo"), num("hi"),
                        str(getattr(spec, "unit", "") or ""), str(getattr(spec, "source", "") or ""))


def parse_factor(text: str) -> tuple[str, float | None, float | None]:
    """``NAME``, ``NAME:lo:hi`` → (name, lo, hi); lo/hi None when not given."""
    text = text.strip()
    parts = text.split(":")
    name = parts[0].strip()
    if not name:
        raise ConfigError(f"parameter {text!r}: empty name")
    if len(parts) == 1:
        return name, None, None
    if len(parts) != 3:
        raise ConfigError(f"parameter {text!r}: write NAME or NAME:lo:hi")
    try:
        lo, hi = float(parts[1]), float(parts[2])
    except ValueError:
        raise ConfigError(f"parameter {text!r}: bounds {parts[1]!r}, {parts[2]!r} are not numbers") from None
    return name, lo, hi


def resolve_parameter(name: str, lo: float | None = None, hi: float | None = None,
                      catalog: dict[str, CatalogEntry] | None = None) -> Parameter:
    """A :class:`Parameter` from a name (and optional range) checked against the catalog.

    Catalog parameters take the catalog range when none is given; a given range must lie
    inside the catalog range. Test fields (``test.…``) need a range.
    """
    if name.startswith(TEST_PREFIX):
        field = name[len(TEST_PREFIX):]
        _check_test_field(field)
        if lo is None:
            raise ConfigError(f"parameter {name}: a test field has no catalog range; give one as {name}:lo:hi")
        return Parameter(name, lo, hi, kind="test")
    catalog = solver_catalog() if catalog is None else catalog
    entry = catalog.get(name)
    if entry is None:
        raise UnknownNameError(f"unknown parameter {name!r}{did_you_mean(name, catalog, cutoff=0.5)} "
                               f"(calibration parameters, "
                               f"EFFECT.PARAM of the effect catalog, or test.FIELD; known: "
                               f"{', '.join(sorted(catalog))})")
    if lo is None:
        if entry.lo is None or entry.hi is None:
            raise ConfigError(f"parameter {name} has no catalog range; give one as {name}:lo:hi")
        lo, hi = entry.lo, entry.hi
    param = Parameter(name, float(lo), float(hi), kind=entry.kind, nominal=entry.nominal, unit=entry.unit)
    eps = 1e-12 * max(1.0, abs(lo), abs(hi))
    if entry.lo is not None and param.lo < entry.lo - eps or entry.hi is not None and param.hi > entry.hi + eps:
        raise ConfigError(f"parameter {name}: range {param.lo:g}:{param.hi:g} leaves the allowed range "
                          f"{entry.lo:g}:{entry.hi:g}")
    return param


def space_from_args(specs, catalog: dict[str, CatalogEntry] | None = None) -> ParameterSpace:
    """A space from ``NAME[:lo:hi]`` strings (the CLI's ``--params`` / ``--factors``)."""
    specs = list(specs or [])
    if not specs:
        raise ConfigError("no parameters given: name at least one (NAME or NAME:lo:hi)")
    needs_catalog = any(not parse_factor(s)[0].startswith(TEST_PREFIX) for s in specs)
    if catalog is None and needs_catalog:
        catalog = solver_catalog()
    return ParameterSpace(resolve_parameter(*parse_factor(s), catalog=catalog) for s in specs)


_TEST_FIELDS = ("harness_pretension_n", "impact_velocity_mps", "duration_s")
_TEST_DICT_FIELDS = ("posture", "seat", "pulse")


def _check_test_field(field: str) -> None:
    head, _, rest = field.partition(".")
    if head in _TEST_FIELDS and not rest:
        return
    if head in _TEST_DICT_FIELDS and rest and "." not in rest:
        return
    raise UnknownNameError(f"unknown test field test.{field} (known: "
                           f"{', '.join('test.' + f for f in _TEST_FIELDS)}, "
                           f"{', '.join('test.' + f + '.KEY' for f in _TEST_DICT_FIELDS)})")


def test_field_value(spec, field: str) -> float | None:
    """The value of a test field (``posture.head_pitch_deg``, ``pulse.peak_g`` ...) of a spec."""
    head, _, key = field.partition(".")
    v = getattr(spec, head, None)
    if key:
        v = v.get(key) if isinstance(v, dict) else getattr(v, key, None)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def split_values(space_or_kinds, values: dict) -> tuple[dict, dict, dict]:
    """Sort factor values into (params, effects, test changes) for ``simulate``.

    ``space_or_kinds`` is a :class:`ParameterSpace` or a {name: kind} mapping.
    """
    kinds = ({p.name: p.kind for p in space_or_kinds} if isinstance(space_or_kinds, ParameterSpace)
             else dict(space_or_kinds))
    params: dict = {}
    effects: dict = {}
    test: dict = {}
    for name, v in values.items():
        kind = kinds.get(name)
        if kind is None:
            kind = "test" if name.startswith(TEST_PREFIX) else "model"
        if kind == "model":
            params[name] = float(v)
        elif kind == "effect":
            ename, _, pname = name.partition(".")
            effects.setdefault(ename, {})[pname] = float(v)
        else:
            test[name[len(TEST_PREFIX):]] = float(v)
    return params, effects, test


def apply_test_changes(spec, changes: dict):
    """A TestSpec with ``test.…`` field changes applied (dict fields updated key by key)."""
    if not changes:
        return spec
    from dataclasses import replace

    updates: dict = {}
    for field, v in changes.items():
        head, _, key = field.partition(".")
        if not key:
            updates[head] = v
        elif head == "pulse":
            pulse = updates.get("pulse", spec.pulse)
            if not hasattr(pulse, key):
                raise UnknownNameError(f"unknown pulse field test.pulse.{key}")
            updates["pulse"] = replace(pulse, **{key: v})
        else:
            d = dict(updates.get(head, getattr(spec, head)) or {})
            d[key] = v
            updates[head] = d
    return replace(spec, **updates)


def merge_effects(base: dict | list | None, extra: dict) -> dict:
    """Effects as ``{name: {param: value}}``: a base (dict or list of names) with factor values
    laid over it."""
    if base is None:
        out: dict = {}
    elif isinstance(base, dict):
        out = {k: dict(v or {}) for k, v in base.items()}
    else:
        out = {str(name): {} for name in base}
    for ename, params in extra.items():
        out.setdefault(ename, {}).update(params)
    return out
