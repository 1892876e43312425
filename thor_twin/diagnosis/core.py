"""The gap diagnosis: where the sim-to-real gap lies, which candidate explains it, how far it
shrinks (DESIGN.md §8; method in docs/DIAGNOSIS.md).

Steps of :func:`diagnose`:

1. checks: the split, channel sets, rig inputs, candidate names (before any simulation);
2. baseline: the twin replays each test's own input (``ReplayObjective`` of
   :mod:`thor_twin.calibration.objective`), rated against the test: the gap per test, channel,
   region and rating component, and where in time and frequency it sits (:mod:`.where`);
3. noise floor (:mod:`.noise`): from repeats when there are some, else the paired bootstrap of
   the first-ranked candidate's improvement; lab-nuisance replicas of the baseline give the
   nuisance gap (the shrink ceiling);
4. screening: the nominal point, a sweep of each candidate parameter over its declared range and,
   for candidates of two or more parameters, scrambled-Sobol points, on the calibration tests,
   scored by a cheap signal-space proxy (normalised residual energy of the CFC-filtered
   channels); it ranks the candidates and gives each a start point;
5. fit: the best-screened candidates are fitted on the calibration tests with
   :func:`thor_twin.calibration.objective.fit` (CMA-ES on the screening proxy, or on the rating
   objective itself with ``fit_on="rating"``), from their screening point;
6. validation: every candidate is rated on the validation tests at its point; the ranking is by
   validation shrink; a candidate that ranks above the fitted ones without having been fitted is
   fitted too, so the verdict always rests on a fitted, validated shrink;
7. verdict: the best candidate explains the gap when its validation improvement exceeds the noise
   floor and its paired bootstrap over validation (test, channel) units shows an improvement in at
   least ``P_IMPROVE`` of the resamples; otherwise the answer is "unexplained".

Parallel and cached through :class:`thor_twin.calibration.campaign.Campaign`.
"""
from __future__ import annotations

import math
import time

import numpy as np

from ..channels import ChannelCode, load_channel_map
from ..errors import ConfigError, SimulationError, UnknownNameError
from ..progress import progress
from . import inputs as _inputs
from . import noise as _noise
from . import where as _where
from .candidates import Candidate, resolve_candidates
from .result import Baseline, CandidateResult, ChannelGap, Diagnosis, Verdict, shrink_of

METRICS = ("iso18571", "cora")
FIT_OBJECTIVES = ("proxy", "rating")
# Screening levels along each parameter axis, in the unit cube of its declared range.
SCREEN_LEVELS = (0.0, 0.25, 0.5, 0.75, 1.0)
# Space-filling screening points of candidates with two or more parameters (a power of two).
SCREEN_FILL = 8
# Candidates fitted on the calibration tests after screening (best screened first).
REFINE_TOP = 5
# Extra CMA-ES generations beyond the optimizer's minimum budget.
FIT_EXTRA_GENERATIONS = 1
CMA_SIGMA0 = 0.15
# Lab-nuisance replicas per validation test for the nuisance gap (when there are no repeats).
REPLICAS = 1
# Share of bootstrap resamples that must show an improvement for a verdict.
P_IMPROVE = 0.95


class DivergedPoint:
    """An evaluation at which the twin diverged: rates as gap 1 (nothing matches)."""

    def __init__(self, message: str):
        self.message = message
        self.total = 0.0
        self.tests = {}

    @property
    def gap(self) -> float:
        return 1.0


class _Work:
    """The context every parallel job of one diagnosis shares (sent to each worker once)."""

    def __init__(self, cal, val, codes, cfc, ref_cal):
        self.cal = cal            # ReplayObjective on the calibration tests
        self.val = val            # ReplayObjective on the validation tests
        self.codes = codes
        self.cfc = cfc            # {code: CFC class or None}
        self.ref_cal = ref_cal    # [{code: filtered test values}] per calibration test

    def __call__(self, values) -> float:
        """The signal-space fit objective on the calibration tests: minus the screening proxy
        (what ``fit`` maximises when ``fit_on="proxy"``); -inf where the twin diverges."""
        try:
            return -_screen_cost(work=self, values=values)
        except SimulationError:
            return -math.inf


class _RatingObjective:
    """The rating objective on the calibration tests (``fit_on="rating"``), as ``fit`` sees it;
    a point where the twin diverges scores -inf."""

    def __init__(self, work: _Work):
        self.cal = work.cal

    def evaluate(self, values):
        try:
            return self.cal.evaluate(values)
        except SimulationError:
            return -math.inf

    def point_key(self, values):
        return self.cal.point_key(values)

    def remember(self, result):
        self.cal.remember(result)


def _job(work: _Work, job):
    """One parallel job. A candidate point at which the twin diverges (``SimulationError``, e.g.
    a parameter at the end of its declared range) is not an error of the diagnosis: it scores as
    the worst possible (screening cost inf, evaluation a :class:`DivergedPoint`)."""
    kind, payload = job
    try:
        if kind == "screen":
            return _screen_cost(work, payload)
        if kind == "val":
            return work.val.evaluate(payload)
        if kind == "cal":
            return work.cal.evaluate(payload)
    except SimulationError as exc:
        return math.inf if kind == "screen" else DivergedPoint(str(exc))
    if kind == "replica":
        index, seed = payload
        return _replica_gap(work, index, seed)
    raise ConfigError(f"unknown diagnosis job {kind!r}")


def _filtered(values: np.ndarray, dt: float, cfc) -> np.ndarray:
    from ..signals import cfc_filter, feasible_cfc

    # the highest class possible at this rate (rating layer rule, docs/RATING.md)
    return values if not cfc else cfc_filter(values, dt, feasible_cfc(cfc, dt))


def _screen_cost(work: _Work, values: dict) -> float:
    """Cheap proxy of the calibration gap: mean over tests and channels of the residual energy
    of the filtered channels, relative to the test's energy (0 = identical)."""
    costs = []
    for i, record in enumerate(work.cal.records):
        twin = work.cal.replay_one(values, i)
        same_time = twin.t.size == record.t.size and np.allclose(twin.t, record.t)  # once per test
        for code in work.codes:
            ref = work.ref_cal[i][code]
            ch = twin.find(code)
            y = ch.values if same_time else np.interp(record.t, twin.t, ch.values)
            y = _filtered(y, record.dt, work.cfc[code])
            den = float(np.dot(ref, ref)) or 1e-300
            costs.append(float(np.dot(y - ref, y - ref)) / den)
    return float(np.mean(costs))


def _replica_gap(work: _Work, index: int, seed: int) -> float:
    """Nuisance gap: a lab-nuisance replica of the baseline twin of validation test ``index``,
    rated against the baseline twin itself (what sensor nuisance alone costs)."""
    from ..rating import rate_tests

    obj = work.val
    record = obj.records[index]
    spec, effects, params = obj.configuration({}, index)
    duration = float(record.t[-1] - record.t[0]) + record.dt
    kwargs = dict(effects=effects or None, params=params or None, duration=duration,
                  output_rate=record.rate_hz, input=record)
    from ..solver import simulate

    ideal = simulate(spec, **kwargs).to_record(name=f"{record.name}@twin")
    replica = simulate(spec, lab=True, seed=seed, **kwargs).to_record(name=f"{record.name}@replica{seed}")
    rating = rate_tests(replica, ideal, metric=obj.metric, channels=work.codes, channel_map=obj.channel_map)
    return 1.0 - float(rating.total)


def diagnose(calibration, validation, candidates="all", metric: str = "iso18571", *,
             channels=None, campaign=None, workers: int | None = None, refine_top: int = REFINE_TOP,
             screen_levels=SCREEN_LEVELS, replicas: int = REPLICAS, seed: int = 0,
             keep_overlays: bool = True, rate_screened: bool = True, fit_on: str = "proxy") -> Diagnosis:
    """Diagnose the gap between the twin and recorded tests.

    ``calibration`` / ``validation``: TestRecords (bags, ISO-MME, NBDL or lab records) with their
    rig input and a test spec in their metadata; the candidates are fitted on the first and scored
    on the second. ``candidates``: "all" or names (effects of the catalog, calibration:<param>).
    ``channels``: codes to rate (default: every rated channel the tests share).
    ``campaign``: a :class:`~thor_twin.calibration.campaign.Campaign` (default: a local one with
    ``workers`` processes, closed at the end). ``rate_screened=False`` skips the full rating of
    the calibration tests at the screening point of candidates that were not fitted (their
    ``gap_calibration`` is then NaN; the self-check uses it for speed). ``fit_on``: "proxy" fits
    the candidates on the signal-space residual of the calibration tests (cheaper than a rating,
    docs/DIAGNOSIS.md), "rating" on the rating objective itself; validation is always the rating.
    """
    from ..calibration.campaign import Campaign
    from ..calibration.objective import ReplayObjective

    t_start = time.perf_counter()
    timing: dict[str, float] = {}
    calibration, validation = list(calibration), list(validation)
    if metric not in METRICS:
        raise UnknownNameError(f"unknown metric {metric!r} (known: {', '.join(METRICS)})")
    if fit_on not in FIT_OBJECTIVES:
        raise UnknownNameError(f"unknown fit objective {fit_on!r} (known: {', '.join(FIT_OBJECTIVES)})")
    if not isinstance(refine_top, int) or refine_top < 1:
        raise ConfigError(f"refine_top = {refine_top!r}: fit at least one candidate")
    _inputs.check_records(calibration + validation)
    _inputs.check_split(calibration, validation)
    for r in calibration + validation:
        _inputs.input_keys(r)
    cmap = load_channel_map()
    codes = _inputs.common_channels(calibration + validation, cmap)
    if channels:
        codes = _choose_channels(codes, channels)
    cands = resolve_candidates(candidates)
    specs_all = {p.name: p for c in cands for p in c.space}
    from ..calibration.space import ParameterSpace

    kinds_space = ParameterSpace(list(specs_all.values()))
    cal = ReplayObjective(calibration, space=kinds_space, metric=metric, channels=codes, channel_map=cmap)
    val = ReplayObjective(validation, space=kinds_space, metric=metric, channels=codes, channel_map=cmap)
    cfc = {c: (cmap.get(c).cfc if c in cmap else ChannelCode.parse(c).cfc) for c in codes}
    ref_cal = [{c: _filtered(r.find(c).values, r.dt, cfc[c]) for c in codes} for r in calibration]
    work = _Work(cal, val, codes, cfc, ref_cal)

    own_campaign = campaign is None
    campaign = campaign or Campaign(workers=workers, desc="diagnose")
    sims = 0
    try:
        stage = progress(total=5, desc="diagnose", unit="stage")
        # -- baseline and where
        t0 = time.perf_counter()
        base_cal_twins = [cal.replay_one({}, i) for i in range(len(calibration))]
        base_val_twins = [val.replay_one({}, i) for i in range(len(validation))]
        sims += len(calibration) + len(validation)
        base_cal_ratings = [cal.rate_one({}, i, t) for i, t in enumerate(base_cal_twins)]
        base_val_ratings = [val.rate_one({}, i, t) for i, t in enumerate(base_val_twins)]
        baseline = _baseline(codes, calibration, validation, base_cal_ratings, base_val_ratings)
        before_units = _units(base_val_ratings, codes)
        timing["baseline"] = time.perf_counter() - t0
        stage.update(1)

        # -- noise floor
        t0 = time.perf_counter()
        repeat_floor, method, nuisance_gap = _noise_floor(
            work, campaign, calibration + validation, validation, base_cal_ratings + base_val_ratings,
            replicas, seed)
        if nuisance_gap is not None:
            sims += 2 * replicas * len(validation)
        timing["noise_floor"] = time.perf_counter() - t0
        stage.update(1)

        # -- screening
        t0 = time.perf_counter()
        points, owners = [], []
        for ci, c in enumerate(cands):
            for p in _screen_points(c, screen_levels):
                points.append(p)
                owners.append(ci)
        costs = campaign.map(_job, [("screen", p) for p in points], context=work, desc="screen")
        sims += len(points) * len(calibration)
        screen = {}
        for ci, p, cost in zip(owners, points, costs):
            if ci not in screen or cost < screen[ci][1]:
                screen[ci] = (p, float(cost))
        timing["screen"] = time.perf_counter() - t0
        stage.update(1)

        # -- fit the best-screened candidates on the calibration tests
        t0 = time.perf_counter()
        order = sorted(range(len(cands)), key=lambda ci: screen[ci][1])
        fitted: dict[int, tuple[dict, object, int]] = {}
        for ci in order[:refine_top]:
            fitted[ci] = _fit(work, cands[ci], screen[ci][0], campaign, seed, fit_on)
            sims += fitted[ci][2] * len(calibration)
        timing["fit"] = time.perf_counter() - t0
        stage.update(1)

        # -- validation (and calibration gap at the screening point of the others)
        t0 = time.perf_counter()
        results: dict[int, CandidateResult] = {}

        def score(cis):
            nonlocal sims
            jobs = []
            for ci in cis:
                vals = fitted[ci][0] if ci in fitted else screen[ci][0]
                jobs.append(("val", vals))
                if ci not in fitted and rate_screened:
                    jobs.append(("cal", vals))
            out = iter(campaign.map(_job, jobs, context=work, desc="validate"))
            sims += sum(len(validation) if j[0] == "val" else len(calibration) for j in jobs)
            for ci in cis:
                v = next(out)
                if ci in fitted:
                    vals, cal_gap, n_eval = fitted[ci]
                else:
                    vals, n_eval = screen[ci][0], 0
                    cal_gap = next(out).gap if rate_screened else math.nan
                if math.isinf(cal_gap):
                    cal_gap = 1.0
                results[ci] = _candidate_result(cands[ci], vals, cal_gap, v, baseline.gap_validation,
                                                before_units, codes, ci in fitted, screen[ci][1],
                                                n_eval, seed)

        score(list(range(len(cands))))
        # the verdict must rest on a fitted candidate: fit whatever outranks the fitted ones
        while True:
            ranked = sorted(results, key=lambda ci: -results[ci].shrink)
            top = ranked[0]
            if top in fitted:
                break
            fitted[top] = _fit(work, cands[top], screen[top][0], campaign, seed, fit_on)
            sims += fitted[top][2] * len(calibration)
            score([top])
        timing["validate"] = time.perf_counter() - t0
        stage.update(1)
        stage.close()

        ranked_results = [results[ci] for ci in sorted(results, key=lambda ci: -results[ci].shrink)]
        floor = _floor(ranked_results, repeat_floor)
        verdict = _verdict(ranked_results, baseline.gap_validation, floor, before_units, codes)
        overlays = {}
        if keep_overlays:
            after_vals = None
            if verdict.best is not None:
                best = next(c for c in ranked_results if c.name == verdict.best)
                after_vals = best.raw_values
            for i, r in enumerate(validation):
                after = val.replay_one(after_vals, i) if after_vals is not None else None
                overlays[r.name] = (r, base_val_twins[i], after)
            sims += len(validation)
    finally:
        if own_campaign:
            campaign.close()
    timing["total"] = time.perf_counter() - t_start
    return Diagnosis(metric, [r.name for r in calibration], [r.name for r in validation], floor,
                     method, baseline, ranked_results, verdict, codes, timing, sims, overlays,
                     nuisance_gap, any(bool(r.metadata.get("synthetic")) for r in calibration + validation))


# ---------------------------------------------------------------------------------------------
# pieces


def _choose_channels(available: list[str], wanted) -> list[str]:
    keys = {ChannelCode.parse(c).match_key: c for c in available}
    out = []
    for w in wanted:
        k = ChannelCode.parse(w).match_key
        if k not in keys:
            raise UnknownNameError(f"channel {w} is not among the rated channels the tests share "
                                   f"({', '.join(available)})")
        out.append(keys[k])
    return out


def _screen_points(c: Candidate, levels, fill: int = SCREEN_FILL) -> list[dict]:
    """The nominal point, a sweep of each parameter over its range (others at nominal; along a
    log-scale parameter evenly in log) and, for
    candidates of two or more parameters, ``fill`` space-filling points (scrambled Sobol, seeded
    by the candidate's name). The sweeps alone never leave the nominal's cross: a lab whose
    parameters all lie on the other side of the nominal (a posture with head and thorax both
    pitched back, where the nominal pitches both forward) had no screening point near it, and
    the fit that started from the best of them did not get there."""
    import zlib

    nominal = c.space.nominal()
    pts = [dict(nominal)]
    for p in c.space:
        for u in levels:
            q = dict(nominal)
            q[p.name] = p.at(float(u))
            if q not in pts:
                pts.append(q)
    if len(c.space) >= 2 and fill > 0:
        from scipy.stats import qmc

        sobol = qmc.Sobol(len(c.space), scramble=True, seed=zlib.crc32(c.name.encode()))
        for u in sobol.random(fill):
            pts.append(c.space.from_unit(u))
    return pts


def _fit(work: _Work, c: Candidate, x0: dict, campaign, seed: int, fit_on: str = "proxy"):
    """Fit one candidate on the calibration tests with the calibration engineer's ``fit``
    (CMA-ES). Returns (values, calibration gap at the fit, evaluations); with ``fit_on="proxy"``
    the gap is the full rating at the fitted point (one more evaluation)."""
    from ..calibration.objective import fit, min_budget, population_size

    n = len(c.space)
    budget = min_budget("cmaes", n) + FIT_EXTRA_GENERATIONS * population_size("cmaes", n)
    objective = work if fit_on == "proxy" else _RatingObjective(work)
    res = fit(objective, c.space, optimizer="cmaes", budget=budget, seed=seed, x0=x0, campaign=campaign,
              sigma0=CMA_SIGMA0, desc=f"fit {c.name}")
    values = dict(res.values)
    if fit_on == "proxy":
        rated = campaign.map(_job, [("cal", values)], context=work, desc="rate fit")[0]
        return values, float(rated.gap), int(res.evaluations) + 1
    return values, 1.0 - float(res.score), int(res.evaluations)


def _units(ratings, codes) -> np.ndarray:
    """Per (test, channel) gaps of a list of TestRatings, in (test, code) order."""
    return np.array([[1.0 - float(r.channels[_rated_code(r.channels, c)].score) for c in codes] for r in ratings])


def _rated_code(channels, code: str) -> str:
    """The key of ``channels`` (a test's rated channels) that is ``code`` or matches it by
    ``match_key`` (the rating keys channels by the reference's code)."""
    if code in channels:
        return code
    key = ChannelCode.parse(code).match_key
    for k in channels:
        if ChannelCode.parse(k).match_key == key:
            return k
    raise KeyError(code)


def _objective_units(result, codes) -> np.ndarray:
    """Per (test, channel) gaps of an ObjectiveResult, in (test, code) order."""
    return np.array([[1.0 - float(ts.channels[_rated_code(ts.channels, c)]["score"]) for c in codes]
                     for ts in result.tests.values()])


def metric_weights(result) -> dict[str, float]:
    """The component weights of a channel's rating result (ISO/TS 18571 or CORA)."""
    params = getattr(result, "params", None)
    comps = dict(getattr(result, "components", {}) or {})
    weights = {}
    for k in comps:
        for attr in (f"w_{k}", f"weight_{k}"):
            if params is not None and hasattr(params, attr):
                weights[k] = float(getattr(params, attr))
                break
    if len(weights) != len(comps) or not weights:
        weights = {k: 1.0 for k in comps}
    return weights


def _channel_where(rating, code, window_edges, band_edges):
    """(localisation, component gaps) of one channel of one TestRating."""
    cr = rating.channels[_rated_code(rating.channels, code)]
    res = cr.result
    t = np.asarray(res.t)
    loc = _where.localise(t, res.reference, res.comparison, window_edges=window_edges,
                          band_edges=band_edges)
    comps = dict(cr.components or {})
    return loc, (_where.component_gaps(comps, metric_weights(res)) if comps else {})


def _baseline(codes, calibration, validation, cal_ratings, val_ratings) -> Baseline:
    ratings = list(cal_ratings) + list(val_ratings)
    records = list(calibration) + list(validation)
    t_end = max(float(r.t[-1] + r.dt) for r in records)
    window_edges = _where.window_grid(t_end, t_start=min(0.0, min(float(r.t[0]) for r in records)))
    band_edges = _where.octave_edges(max(r.rate_hz for r in records))
    cal_units = _units(cal_ratings, codes)
    val_units = _units(val_ratings, codes)
    channels = []
    for j, code in enumerate(codes):
        loc = None
        comp_sum: dict[str, float] = {}
        for r in ratings:
            l_, comps = _channel_where(r, code, window_edges, band_edges)
            loc = l_ if loc is None else loc + l_
            for k, v in comps.items():
                comp_sum[k] = comp_sum.get(k, 0.0) + v / len(ratings)
        gap = float(np.mean(np.concatenate([cal_units[:, j], val_units[:, j]])))
        channels.append(ChannelGap(code, ChannelCode.parse(code).region, gap, comp_sum, loc.window_s,
                                   loc.band_hz, float(cal_units[:, j].mean()), float(val_units[:, j].mean()),
                                   loc.gap_by_window(gap), loc.band_energy))
    regions: dict[str, list[float]] = {}
    for c in channels:
        regions.setdefault(c.region, []).append(c.gap)
    components: dict[str, float] = {}
    for c in channels:
        for k, v in c.components.items():
            components[k] = components.get(k, 0.0) + v / len(channels)
    gap_cal = 1.0 - float(np.mean([r.total for r in cal_ratings]))
    gap_val = 1.0 - float(np.mean([r.total for r in val_ratings]))
    return Baseline(gap_cal, gap_val, channels, window_edges, band_edges,
                    {k: float(np.mean(v)) for k, v in regions.items()}, components)


def _noise_floor(work, campaign, records, validation, ratings, replicas, seed):
    """(repeat-based floor or None, description, nuisance gap or None).

    With repeats, the floor is the scatter of the gap between repeats. Without, the chance
    bound comes from the paired bootstrap of each candidate's improvement (see :func:`_verdict`);
    lab-nuisance replicas of the baseline then measure the *nuisance gap*: the gap the twin
    would have against a lab that differs from it by sensor nuisance only (the shrink ceiling)."""
    groups = _noise.repeat_groups(records)
    if groups:
        gap_of = {r.name: 1.0 - float(rt.total) for r, rt in zip(records, ratings)}
        s = _noise.pooled_std([[gap_of[n] for n in g] for g in groups])
        return (_noise.floor_from_scatter(s, len(validation)),
                f"repeats ({len(groups)} group(s) of repeated tests, pooled std {s:.4g})", None)
    if replicas < 1:
        return None, "paired bootstrap over validation (test, channel) units", None
    jobs = [("replica", (i, 10_000 + seed * 100 + k)) for i in range(len(validation)) for k in range(replicas)]
    gaps = campaign.map(_job, jobs, context=work, desc="noise replicas")
    return (None, f"paired bootstrap over validation (test, channel) units; nuisance gap from "
                  f"{replicas} lab-nuisance replica(s) per validation test", float(np.mean(gaps)))


def _floor(ranked, repeat_floor) -> float:
    """The noise floor the verdict applies: the repeat scatter when there are repeats, else the
    chance half-width (mean - 5 % bound) of the first-ranked candidate's paired bootstrap; never
    below MIN_FLOOR."""
    if repeat_floor is not None:
        return float(repeat_floor)
    if not ranked:
        return _noise.MIN_FLOOR
    imp = ranked[0].improvement
    return max(_noise.MIN_FLOOR, float(imp.get("mean", 0.0) - imp.get("lo", 0.0)))


def _candidate_result(c: Candidate, values, cal_gap, val_result, gap_before, before_units, codes,
                      fitted, screen_cost, n_eval, seed) -> CandidateResult:
    if isinstance(val_result, DivergedPoint):
        after_units = np.ones_like(before_units)
    else:
        after_units = _objective_units(val_result, codes)
    boot = _noise.bootstrap_improvement(before_units, after_units, seed=seed)
    res = CandidateResult(c.name, c.kind, c.display_params(values), float(cal_gap), float(val_result.gap),
                          shrink_of(gap_before, float(val_result.gap)), fitted, screen_cost, n_eval, boot,
                          {code: float(after_units[:, j].mean()) for j, code in enumerate(codes)},
                          dict(values))
    return res


def _verdict(ranked, gap_before, floor, before_units, codes) -> Verdict:
    before = before_units.mean(axis=0)
    if not ranked:
        return Verdict(None, False, gap_before, gap_before, 0.0, None, "no candidates")
    best = ranked[0]
    improvement = gap_before - best.gap_validation
    p = best.improvement.get("p_improve", 0.0)
    per_channel = [{"channel": code, "gap_before": float(before[j]),
                    "gap_after": float(best.channels_validation[code])} for j, code in enumerate(codes)]
    if improvement > floor and p >= P_IMPROVE:
        return Verdict(best.name, True, gap_before, best.gap_validation, best.shrink, best.name,
                       f"validation gap {gap_before:.4f} -> {best.gap_validation:.4f}: improvement "
                       f"{improvement:.4f} > noise floor {floor:.4f}, improves in {p * 100:.0f} % of "
                       "bootstrap resamples", per_channel)
    why = (f"improvement {improvement:.4f} <= noise floor {floor:.4f}" if improvement <= floor
           else f"improves in only {p * 100:.0f} % of bootstrap resamples (< {P_IMPROVE * 100:.0f} %)")
    return Verdict(None, False, gap_before, gap_before, 0.0, best.name,
                   f"no candidate beats the noise floor: best {best.name} — {why}", per_channel)
