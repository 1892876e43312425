"""Calibration protocols: one stage, or the reference study's staged protocol, then validation.

The reference study (Putnam 2014) calibrated its head-neck first (neck pucks), then springs
and cables, then the head skin, each stage on the tests that load those parts, and validated
the result on held-out tests. A protocol here is a list of :class:`Stage` (tests, parameters,
budget, optimizer); each stage maximises the weighted total rating of its tests with the
values of earlier stages held fixed, starting from them where a parameter recurs. The stages
file (YAML)::

    stages:
      - name: neck pucks
        tests: [pendulum_flexion, pendulum_extension]   # names of --tests (default: all)
        params: [neck.puck_stiffness_scale]
        budget: 120                                        # optional (default --budget)
        optimizer: cmaes                                   # optional (default --optimizer)
      - name: springs and cables
        params: ["neck.cable_friction:0.3:1.0", oc_joint.stiffness_scale]
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..errors import ConfigError, UnknownNameError
from ..pulses import spec_of_record
from .campaign import Campaign
from .intervals import LAB_DRAWS_MIN, LAB_REFIT_STEPS, METHOD as INTERVAL_METHOD, converged_intervals
from .objective import OPTIMIZERS, FitResult, ObjectiveResult, ReplayObjective, fit
from .space import ParameterSpace, space_from_args

STAGE_KEYS = ("name", "tests", "params", "budget", "optimizer", "sigma0", "popsize")


@dataclass
class Stage:
    name: str
    tests: list[str]
    space: ParameterSpace
    budget: int
    optimizer: str = "cmaes"
    sigma0: float = 0.25
    popsize: int | None = None


@dataclass(kw_only=True)
class StageResult:
    stage: Stage
    fit: FitResult
    polish: dict = field(default_factory=dict)   # intervals.converged_intervals' "polish" (empty: none)

    @property
    def adopted(self) -> bool:
        """Whether the polished point replaced the optimizer's best (intervals.converged_intervals)."""
        return bool(self.polish.get("adopted"))

    def to_json(self) -> dict:
        f = self.fit
        p = self.polish
        return {"name": self.stage.name, "tests": self.stage.tests, "params": self.stage.space.names,
                "optimizer": f.optimizer, "budget": self.stage.budget, "evaluations": f.evaluations,
                "stop": f.stop, "score_start": f.score_x0,
                # the stage's result: the polished point where it was adopted, else the optimizer's best
                "score_best": p["score_polished"] if self.adopted else f.score,
                "values": p["values_polished"] if self.adopted else f.values,
                "score_optimizer": f.score, "values_optimizer": f.values, "polish": p,
                "history": [{"eval": h["eval"], "score": h["score"]} for h in f.history]}


@dataclass(kw_only=True)
class CalibrationResult:
    metric: str
    space: ParameterSpace                # every parameter of every stage
    original: dict[str, float]           # nominal values (the start)
    params: dict[str, float]             # calibrated values
    stages: list[StageResult]
    before: ObjectiveResult              # calibration tests, original values
    after: ObjectiveResult               # calibration tests, calibrated values
    validation_before: ObjectiveResult | None = None
    validation_after: ObjectiveResult | None = None
    where: str = ""
    cache: dict = field(default_factory=dict)
    # {param: {"interval": [lo, hi], "width": share of range, "identifiable": bool}} (intervals.py)
    uncertainty: dict = field(default_factory=dict)
    uncertainty_note: str = ""

    @property
    def intervals(self) -> dict:
        return {k: list(v["interval"]) for k, v in self.uncertainty.items()}

    @property
    def identifiable(self) -> dict:
        return {k: bool(v["identifiable"]) for k, v in self.uncertainty.items()}

    def to_json(self) -> dict:
        vb, va = self.validation_before, self.validation_after
        return {
            "intervals": self.intervals, "identifiable": self.identifiable,
            "interval_width": {k: v["width"] for k, v in self.uncertainty.items()},
            "interval_method": self.uncertainty_note,
            "metric": self.metric, "params": self.params, "original": self.original,
            "parameters": self.space.to_json(),
            "score_before": self.before.total, "score_after": self.after.total,
            "validation_score_before": vb.total if vb else None,
            "validation_score_after": va.total if va else None,
            "calibration_tests": list(self.before.tests), "validation_tests": list(vb.tests) if vb else [],
            "stages": [s.to_json() for s in self.stages],
            "before": self.before.to_json(), "after": self.after.to_json(),
            "validation_before": vb.to_json() if vb else None,
            "validation_after": va.to_json() if va else None,
            "where": self.where, "cache": self.cache,
        }


def load_stages(path, test_names: list[str], budget: int, optimizer: str, catalog=None) -> list[Stage]:
    """Stages from a YAML protocol file (see the module docstring)."""
    import yaml

    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ConfigError(f"stages file {path} does not exist") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"stages file {path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict) or not isinstance(data.get("stages"), list) or not data["stages"]:
        raise ConfigError(f"stages file {path}: expected a mapping with a non-empty 'stages' list")
    stages = []
    for i, entry in enumerate(data["stages"], start=1):
        where = f"stages file {path}, stage {i}"
        if not isinstance(entry, dict):
            raise ConfigError(f"{where}: expected a mapping")
        unknown = sorted(set(entry) - set(STAGE_KEYS))
        if unknown:
            raise ConfigError(f"{where}: unknown key(s) {', '.join(unknown)} (known: {', '.join(STAGE_KEYS)})")
        params = entry.get("params")
        if not params or not isinstance(params, list):
            raise ConfigError(f"{where}: 'params' must list at least one NAME or NAME:lo:hi")
        tests = entry.get("tests") or list(test_names)
        missing = [t for t in tests if t not in test_names]
        if missing:
            raise UnknownNameError(f"{where}: test(s) {', '.join(map(str, missing))} are not among the "
                                   f"calibration tests ({', '.join(test_names)})")
        try:
            space = space_from_args([str(p) for p in params], catalog=catalog)
        except ConfigError as exc:
            raise type(exc)(f"{where}: {exc}") from None
        opt = entry.get("optimizer", optimizer)
        if opt not in OPTIMIZERS:
            raise UnknownNameError(f"{where}: unknown optimizer {opt!r} (known: {', '.join(OPTIMIZERS)})")
        b = entry.get("budget", budget)
        if not isinstance(b, int) or isinstance(b, bool):
            raise ConfigError(f"{where}: budget {b!r} must be a whole number")
        stages.append(Stage(str(entry.get("name") or f"stage {i}"), list(tests), space, b, opt,
                            float(entry.get("sigma0", 0.25)), entry.get("popsize")))
    return stages


def union_space(stages: list[Stage]) -> ParameterSpace:
    """Every parameter of the stages once (first range wins; a recurring one must agree)."""
    seen: dict = {}
    for st in stages:
        for p in st.space:
            q = seen.get(p.name)
            if q is not None and (q.lo, q.hi) != (p.lo, p.hi):
                raise ConfigError(f"parameter {p.name} has range {q.lo:g}:{q.hi:g} in one stage and "
                                  f"{p.lo:g}:{p.hi:g} in another")
            seen.setdefault(p.name, p)
    return ParameterSpace(list(seen.values()))


def calibrate(records, space: ParameterSpace | None = None, validation=None, *, stages=None,
              metric: str = "iso18571", optimizer: str = "cmaes", budget: int = 200, seed: int = 0,
              campaign: Campaign | None = None, effects=None, params=None, channels=None,
              sigma0: float = 0.25, lab_draws: int = 0) -> CalibrationResult:
    """Maximise the weighted total rating of ``records`` over ``space`` (or run ``stages``),
    polish each stage's fit and draw its 95 % intervals (``lab_draws`` twin-made lab replicates
    widen them by the lab nuisance; :mod:`.intervals`), then score the calibrated twin on the
    held-out ``validation`` records."""
    if not isinstance(lab_draws, int) or isinstance(lab_draws, bool) or not (
            lab_draws == 0 or lab_draws >= LAB_DRAWS_MIN):
        raise ConfigError(f"lab draws {lab_draws!r}: 0 or a whole number >= {LAB_DRAWS_MIN}")
    records = list(records)
    validation = list(validation or [])
    names = [r.name for r in records]
    overlap = sorted(set(names) & {r.name for r in validation})
    if overlap:
        raise ConfigError(f"test(s) {', '.join(overlap)} are both calibration and validation tests")
    if stages is None:
        if space is None:
            raise ConfigError("calibrate needs a parameter space or stages")
        stages = [Stage("calibration", names, space, budget, optimizer, sigma0)]
    by_name = {r.name: r for r in records}
    specs = [spec_of_record(r) for r in records]
    full = union_space(stages).with_test_nominals(*specs)
    for st in stages:
        st.space = ParameterSpace([next(q for q in full if q.name == p.name) for p in st.space])
    own = campaign is None
    campaign = campaign or Campaign(desc="calibrate")
    common = dict(metric=metric, effects=effects, params=params, channels=channels)
    try:
        original = full.nominal()
        current = dict(original)
        results = []
        uncertainty, notes = {}, []
        for st in stages:
            others = {k: v for k, v in current.items() if k not in st.space.names}
            obj = ReplayObjective([by_name[n] for n in st.tests], space=full, fixed=others, **common)
            x0 = {k: current[k] for k in st.space.names}
            f = fit(obj, st.space, optimizer=st.optimizer, budget=st.budget, seed=seed, x0=x0,
                    campaign=campaign, sigma0=st.sigma0, popsize=st.popsize, desc=f"calibrate {st.name}")
            polished = {}
            try:  # the fit polished to convergence, then its intervals; a later stage's recurring parameter wins
                conv = converged_intervals(obj, st.space, f, campaign, lab_draws=lab_draws, seed=seed)
            except ConfigError as exc:
                notes.append(f"stage {st.name}: no intervals ({exc})")
                current.update(f.values)
            else:
                current.update(conv["values"])
                uncertainty.update(conv["uncertainty"])
                polished = conv["polish"]
            results.append(StageResult(stage=st, fit=f, polish=polished))
        cal = ReplayObjective(records, space=full, **common)
        before, after = _pair(cal, original, current, campaign)
        vb = va = None
        if validation:
            val = ReplayObjective(validation, space=full, **common)
            vb, va = _pair(val, original, current, campaign)
        cache = {}
        if campaign.cache is not None:
            cache = {"dir": str(campaign.cache.root), "hits": campaign.cache.hits,
                     "corrupt_recomputed": campaign.cache.corrupt}
        if lab_draws:
            notes.insert(0, f"widened by refits of {lab_draws} twin-made lab replicates ({LAB_REFIT_STEPS} "
                            "Gauss-Newton steps each; the shifts' spread and bias, ends moved out on each parameter's "
                            "profile: polish.lab_method) (simulate(lab=True): the twin's own lab nuisance "
                            "model, assumed)")
        notes.insert(0, INTERVAL_METHOD)
        return CalibrationResult(metric=metric, space=full, original=original, params=current, stages=results,
                                 before=before, after=after, validation_before=vb, validation_after=va,
                                 where=campaign.where, cache=cache, uncertainty=uncertainty,
                                 uncertainty_note="; ".join(notes))
    finally:
        if own:
            campaign.close()


def _pair(objective: ReplayObjective, a: dict, b: dict, campaign: Campaign):
    from .objective import evaluate_points

    ra, rb = evaluate_points(objective, [a, b], campaign, desc="score")
    return ra, rb
