"""Sensitivity studies: Sobol indices (SALib), Latin hypercube designs and response surfaces.

The factors are a :class:`ParameterSpace` (calibration parameters, effect parameters, test
fields); the outputs are injury criteria of the twin's test (``HIC15``, ``HIC36``, ``BC``,
``lumbar_load``, ``Nij``, ``BrIC``, ``DRI`` from :func:`thor_twin.injury.injury_summary`) or
the peak of any channel (``peak:CODE``, absolute peak after the channel map's CFC filter;
``max:CODE`` / ``min:CODE`` for a signed extreme). Each design point is one simulation, run
through the campaign engine (parallel, Dask, cached).

- ``method="sobol"``: Saltelli/Sobol' sequence sampling (``SALib.sample.sobol``) of ``n`` base
  points (a power of two), first-order and total indices (and second order on request) with
  bootstrap confidence intervals (``SALib.analyze.sobol``).
- ``method="lhs"``: a Latin hypercube of ``n`` points (``SALib.sample.latin``, as the reference
  study's posture study), a full quadratic response surface per output fitted by least squares
  on the normalised factors (R², coefficients), standardised regression coefficients, and the
  percent changes of each output against the nominal configuration.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from ..errors import ConfigError, UnknownNameError
from .campaign import Campaign, config_hash
from .space import ParameterSpace, apply_test_changes, merge_effects, split_values

METHODS = ("sobol", "lhs")
CRITERIA = {"hic15": "HIC15", "hic36": "HIC36", "bc": "BC", "lumbar_load": "lumbar_load",
            "lumbar": "lumbar_load", "nij": "Nij", "bric": "BrIC", "dri": "DRI"}
PEAK_KINDS = ("peak", "max", "min")
MIN_SOBOL_N = 16


def parse_outputs(names) -> list[str]:
    """Canonical output names (criteria by their injury_summary key, ``peak:CODE`` checked)."""
    from ..channels import ChannelCode

    names = list(names or [])
    if not names:
        raise ConfigError("no outputs given: name at least one (HIC15, HIC36, BC, lumbar_load, Nij, "
                          "BrIC, DRI, peak:CODE)")
    out = []
    for name in names:
        kind, sep, code = name.partition(":")
        if sep:
            if kind.lower() not in PEAK_KINDS:
                raise UnknownNameError(f"unknown output {name!r}: write peak:CODE, max:CODE or min:CODE")
            ChannelCode.parse(code)
            out.append(f"{kind.lower()}:{code}")
        elif name.lower() in CRITERIA:
            out.append(CRITERIA[name.lower()])
        else:
            raise UnknownNameError(f"unknown output {name!r} (known: HIC15, HIC36, BC, lumbar_load, Nij, "
                                   "BrIC, DRI, peak:CODE, max:CODE, min:CODE)")
    if len(set(out)) != len(out):
        raise ConfigError(f"output given more than once: {', '.join(names)}")
    return out


@runtime_checkable
class DesignModel(Protocol):
    """What :func:`run_design` evaluates at every point of a design: ``outputs`` (their names)
    and ``evaluate(values) -> {output: value}``; it must pickle for a parallel campaign."""

    outputs: list[str]

    def evaluate(self, values: dict[str, float]) -> dict[str, float]: ...


@runtime_checkable
class CachedDesignModel(DesignModel, Protocol):
    """A :class:`DesignModel` whose evaluations a campaign's cache can hold: ``point_key(values)``
    is the cache key of one (:class:`OutputModel` is one)."""

    def point_key(self, values: dict[str, float]) -> str: ...


class OutputModel:
    """The campaign context of a sensitivity study: one test, fixed effects / params, a space
    of factors and the outputs to compute at each point."""

    def __init__(self, test, space: ParameterSpace, outputs, effects=None, params=None,
                 seed: int | None = None, lab: bool = False, duration: float | None = None,
                 output_rate: float = 10_000):
        from ..pulses import get_test

        self.spec = get_test(test)
        self.space = space.with_test_nominals(self.spec)
        self.outputs = parse_outputs(outputs)
        self.effects = merge_effects(effects, {})
        self.params = dict(params or {})
        self.seed = seed
        self.lab = bool(lab)
        self.duration = duration
        self.output_rate = output_rate

    def configuration(self, values: dict):
        p, e, t = split_values(self.space, values)
        params = {**self.params, **p}
        return apply_test_changes(self.spec, t), merge_effects(self.effects, e), params

    def point_key(self, values: dict) -> str:
        spec, effects, params = self.configuration(values)
        return config_hash({"outputs": self.outputs, "test": spec.to_dict(), "effects": effects,
                            "params": params, "seed": self.seed, "lab": self.lab,
                            "duration": self.duration, "output_rate": self.output_rate})

    def simulate(self, values: dict):
        from ..solver import simulate

        spec, effects, params = self.configuration(values)
        return simulate(spec, effects=effects or None, params=params or None, duration=self.duration,
                        output_rate=self.output_rate, lab=self.lab, seed=self.seed)

    def evaluate(self, values: dict) -> dict[str, float]:
        record = self.simulate(values).to_record()
        return compute_outputs(record, self.outputs)


def compute_outputs(record, outputs) -> dict[str, float]:
    """The named outputs of a TestRecord (see the module docstring).

    Criteria are those of :func:`thor_twin.injury.injury_summary` (same channels, same CFC
    policy), computed on a copy of the record that holds only the channels they read
    (``injury.CRITERION_CHANNELS``), so that a study asking for lumbar load does not pay for HIC
    and DRI; HIC15 / HIC36 alone use :func:`thor_twin.injury.hic` for just the window asked for,
    on :func:`thor_twin.injury.head_resultant_g`. A channel's peak is read after the same
    filtering (:func:`thor_twin.injury.filtered_channel`).
    """
    from ..channels import ChannelCode, load_channel_map
    from ..injury import CRITERION_CHANNELS, HIC_WINDOWS, filtered_channel

    out: dict[str, float] = {}
    criteria = [o for o in outputs if ":" not in o]
    hic_only = [o for o in criteria if o in HIC_WINDOWS]
    summary_needed = [o for o in criteria if o not in HIC_WINDOWS]
    cmap = load_channel_map()
    if hic_only:
        out.update(_hic_outputs(record, hic_only, cmap))
    if summary_needed:
        from ..injury import injury_summary
        from ..testdata import TestRecord

        wanted = {ChannelCode.parse(code).match_key for o in summary_needed for code in CRITERION_CHANNELS[o]}
        keep = {c: ch for c, ch in record.channels.items() if ch.parsed.match_key in wanted}
        summary = injury_summary(TestRecord(record.name, record.t, keep, record.metadata), channel_map=cmap)
        for name in summary_needed:
            if name not in summary:
                skipped = summary.get("skipped", {})
                why = skipped.get(name) or skipped.get(name[:3], "")
                raise ConfigError(f"output {name} cannot be computed for test {record.name}: "
                                  f"{why or 'its channels are missing'}")
            out[name] = float(summary[name]["value"])
    for name in outputs:
        if ":" not in name:
            continue
        kind, _, code = name.partition(":")
        ch = record.find(code)
        if ch is None:
            from ..errors import ChannelError

            raise ChannelError(f"output {name}: test {record.name} has no channel {code}")
        values = filtered_channel(record, ch, None, cmap)
        out[name] = float(np.max(np.abs(values)) if kind == "peak" else
                          np.max(values) if kind == "max" else np.min(values))
    return {o: out[o] for o in outputs}


def _hic_outputs(record, names, cmap) -> dict[str, float]:
    """HIC over the requested windows on the resultant of the head accelerations, filtered as
    injury_summary filters them."""
    from ..injury import HIC_WINDOWS, head_resultant_g, hic

    _, acc_g = head_resultant_g(record, cmap)
    if acc_g is None:
        raise ConfigError(f"output {names[0]} cannot be computed for test {record.name}: needs at least "
                          "two head acceleration components")
    return {name: float(hic(record.t, acc_g, HIC_WINDOWS[name]).value) for name in names}


def _outputs_job(model: OutputModel, values: dict) -> dict:
    return model.evaluate(values)


# ---------------------------------------------------------------------------------------------
# Designs


def design(space: ParameterSpace, method: str, n: int, seed: int = 0,
           second_order: bool = False) -> np.ndarray:
    """The design matrix (points × factors, in parameter units)."""
    problem = space.salib_problem()
    if method == "sobol":
        if not isinstance(n, int) or n < MIN_SOBOL_N:
            raise ConfigError(f"n = {n!r} is too small for Sobol indices: need a base sample of at "
                              f"least {MIN_SOBOL_N} (a power of two, e.g. 1024)")
        if n & (n - 1):
            raise ConfigError(f"n = {n} must be a power of two for Sobol' sampling (e.g. "
                              f"{1 << (n.bit_length() - 1)} or {1 << n.bit_length()})")
        from SALib.sample import sobol as sobol_sample

        return sobol_sample.sample(problem, n, calc_second_order=second_order, scramble=True, seed=seed)
    if method == "lhs":
        d = len(space)
        need = n_terms(d) + 1
        if not isinstance(n, int) or n < need:
            raise ConfigError(f"n = {n!r} is too small for a Latin hypercube response surface of {d} "
                              f"factor(s): a quadratic surface has {n_terms(d)} terms, so n >= {need}")
        from SALib.sample import latin

        return latin.sample(problem, n, seed=seed)
    raise UnknownNameError(f"unknown method {method!r} (known: {', '.join(METHODS)})")


def n_terms(d: int) -> int:
    """Terms of a full quadratic in d variables: 1 + d + d (squares) + d(d-1)/2 (products)."""
    return 1 + 2 * d + d * (d - 1) // 2


def quadratic_features(u: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Columns 1, u_i, u_i², u_i·u_j of normalised factors ``u`` (points × d) and their labels."""
    u = np.atleast_2d(u)
    d = u.shape[1]
    cols, labels = [np.ones(len(u))], ["1"]
    for i in range(d):
        cols.append(u[:, i])
        labels.append(f"x{i}")
    for i in range(d):
        cols.append(u[:, i] ** 2)
        labels.append(f"x{i}^2")
    for i in range(d):
        for j in range(i + 1, d):
            cols.append(u[:, i] * u[:, j])
            labels.append(f"x{i}*x{j}")
    return np.column_stack(cols), labels


@dataclass(kw_only=True)
class ResponseSurface:
    """A full quadratic in the factors normalised to [-1, 1] over their ranges."""

    space: ParameterSpace
    coef: np.ndarray
    labels: list[str]
    r2: float

    @classmethod
    def fit(cls, space: ParameterSpace, x: np.ndarray, y: np.ndarray) -> "ResponseSurface":
        u = 2 * (np.asarray(x) - space.lo) / (space.hi - space.lo) - 1
        a, labels = quadratic_features(u)
        coef, *_ = np.linalg.lstsq(a, y, rcond=None)
        resid = y - a @ coef
        ss = float(np.sum((y - y.mean()) ** 2))
        r2 = 1.0 - float(resid @ resid) / ss if ss > 0 else 1.0
        names = space.names
        pretty = []
        for lab in labels:
            for i in range(len(names) - 1, -1, -1):
                lab = lab.replace(f"x{i}", names[i])
            pretty.append(lab)
        return cls(space=space, coef=coef, labels=pretty, r2=r2)

    def predict(self, x) -> np.ndarray:
        u = 2 * (np.atleast_2d(x) - self.space.lo) / (self.space.hi - self.space.lo) - 1
        a, _ = quadratic_features(u)
        return a @ self.coef

    def to_json(self) -> dict:
        return {"r2": self.r2, "terms": dict(zip(self.labels, map(float, self.coef))),
                "normalisation": "each factor mapped to [-1, 1] over its range"}


@dataclass(kw_only=True)
class SensitivityResult:
    test: str
    method: str
    n: int
    seed: int
    space: ParameterSpace
    outputs: list[str]
    x: np.ndarray                      # design (points × factors)
    y: dict[str, np.ndarray]           # output → values at the design points
    baseline_values: dict[str, float]
    baseline: dict[str, float]         # outputs at the nominal factor values
    indices: dict = field(default_factory=dict)     # sobol: output → S1, ST (+ conf, S2)
    surfaces: dict = field(default_factory=dict)    # lhs: output → ResponseSurface
    where: str = ""

    def percent_changes(self) -> dict:
        """Per output: the largest change against the nominal configuration over the design
        (``max_abs_pct``, signed ``min_pct`` / ``max_pct``), and per factor the change the
        response surface (LHS) gives when that factor crosses its range, others nominal."""
        out = {}
        for name in self.outputs:
            y0 = self.baseline[name]
            y = self.y[name]
            pct = 100.0 * (y - y0) / y0 if y0 else np.full_like(y, np.nan)
            entry = {"baseline": y0, "min": float(y.min()), "max": float(y.max()),
                     "min_pct": float(np.min(pct)), "max_pct": float(np.max(pct)),
                     "max_abs_pct": float(np.max(np.abs(pct))),
                     "range_pct": float(100.0 * (y.max() - y.min()) / y0) if y0 else float("nan")}
            surf = self.surfaces.get(name)
            if surf is not None and y0:
                per = {}
                base = self.space.vector(self.baseline_values)
                for i, p in enumerate(self.space):
                    grid = np.repeat(base[None, :], 41, axis=0)
                    grid[:, i] = np.linspace(p.lo, p.hi, 41)
                    pred = surf.predict(grid)
                    per[p.name] = {"pct_at_lo": float(100 * (pred[0] - y0) / y0),
                                   "pct_at_hi": float(100 * (pred[-1] - y0) / y0),
                                   "max_abs_pct": float(np.max(np.abs(100 * (pred - y0) / y0)))}
                entry["per_factor_surface"] = per
            out[name] = entry
        return out

    def to_json(self) -> dict:
        return {"test": self.test, "method": self.method, "n": self.n, "seed": self.seed,
                "runs": int(len(self.x)), "where": self.where, "factors": self.space.to_json(),
                "outputs": self.outputs, "baseline_values": self.baseline_values,
                "baseline": self.baseline, "indices": self.indices,
                "surfaces": {k: v.to_json() for k, v in self.surfaces.items()},
                "percent_changes": self.percent_changes(),
                "design": [dict(zip(self.space.names, map(float, row))) for row in self.x],
                "responses": {k: list(map(float, v)) for k, v in self.y.items()}}


def run_sensitivity(test, space: ParameterSpace, outputs, method: str = "sobol", n: int = 1024,
                    seed: int = 0, campaign: Campaign | None = None, second_order: bool = False,
                    effects=None, params=None, lab: bool = False) -> SensitivityResult:
    """Run a sensitivity study of the twin on ``test`` (see the module docstring)."""
    model = OutputModel(test, space, outputs, effects=effects, params=params,
                        seed=seed if lab else None, lab=lab)
    return run_design(model, model.space, method, n, seed=seed, campaign=campaign,
                      second_order=second_order, name=model.spec.name)


def run_design(model, space: ParameterSpace, method: str, n: int, seed: int = 0,
               campaign: Campaign | None = None, second_order: bool = False,
               name: str = "") -> SensitivityResult:
    """Evaluate ``model`` (a :class:`DesignModel`; cached when it is a :class:`CachedDesignModel`
    and the campaign has a cache) at the nominal point and a design, and analyse it."""
    if not isinstance(model, DesignModel):
        raise ConfigError(f"a sensitivity study needs a model with outputs and evaluate(values), "
                          f"not a {type(model).__name__}")
    if method not in METHODS:
        raise UnknownNameError(f"unknown method {method!r} (known: {', '.join(METHODS)})")
    x = design(space, method, n, seed=seed, second_order=second_order)
    nominal = space.nominal()
    points = [nominal] + [dict(zip(space.names, map(float, row))) for row in x]
    own = campaign is None
    campaign = campaign or Campaign(desc="sensitivity")
    try:
        keys = ([model.point_key(p) for p in points]
                if campaign.cache is not None and isinstance(model, CachedDesignModel) else None)
        rows = campaign.map(_outputs_job, points, context=model, keys=keys,
                            desc=f"sensitivity {method} {name}")
    finally:
        if own:
            campaign.close()
    outputs = list(model.outputs)
    y = {o: np.array([r[o] for r in rows[1:]], dtype=float) for o in outputs}
    result = SensitivityResult(test=name, method=method, n=n, seed=seed, space=space, outputs=outputs, x=x, y=y,
                               baseline_values=nominal, baseline=rows[0], where=campaign.where)
    if method == "sobol":
        from SALib.analyze import sobol

        problem = space.salib_problem()
        for o in outputs:
            if np.ptp(y[o]) == 0:
                result.indices[o] = {"note": "output does not vary over the design",
                                     "S1": [0.0] * len(space), "ST": [0.0] * len(space)}
                continue
            si = sobol.analyze(problem, y[o], calc_second_order=second_order, seed=seed,
                               print_to_console=False)
            keys_ = ("S1", "S1_conf", "ST", "ST_conf") + (("S2", "S2_conf") if second_order else ())
            result.indices[o] = {k: _jsonable(si[k]) for k in keys_}
    else:
        for o in outputs:
            result.surfaces[o] = ResponseSurface.fit(space, x, y[o])
            result.indices[o] = {"SRC": _src(space, x, y[o])}
    return result


def _src(space: ParameterSpace, x: np.ndarray, y: np.ndarray) -> list[float]:
    """Standardised regression coefficients of a linear fit (β_i σ_xi / σ_y)."""
    a = np.column_stack([np.ones(len(x)), x])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    sy = float(np.std(y))
    return [float(coef[i + 1] * np.std(x[:, i]) / sy) if sy > 0 else 0.0 for i in range(len(space))]


def _jsonable(v):
    arr = np.asarray(v, dtype=float)
    return [[None if not math.isfinite(e) else float(e) for e in row] for row in arr] if arr.ndim == 2 \
        else [None if not math.isfinite(e) else float(e) for e in arr]
