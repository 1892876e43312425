"""Self-check: the diagnosis on synthetic lab data whose effect is withheld.

For each effect of the catalog and each seed, the lab is the twin with that effect switched on,
its parameters drawn at random within their declared ranges from the seed (what
``thor-twin simulate --lab --effect NAME:random`` does), and the lab nuisance of
``simulate(lab=True, seed=...)`` (sensor noise, bias, ...); null cases have no effect at all.
The lab records lose their label (effects, params, seed) before the diagnosis sees them. The
diagnosis calibrates on some pulses and validates on others; the check counts how often it names
the withheld effect (hit rate), how often it names one on null data (false attribution), and the
validation shrink when it is right.

All data made here is synthetic (``metadata['synthetic'] = True``); a pass says the method finds
effects the twin can express, not that the twin matches reality.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError
from ..progress import progress
from .candidates import EFFECT_NAMES, catalog

# Calibrate on three pulses, validate on two others (frontal HIA and spinal VDT mixed, so that
# effects that act in one loading direction only still show).
CALIBRATION_PULSES = ("hia_12g_70ms", "vdt_12g_70ms", "hia_10g_40ms")
VALIDATION_PULSES = ("hia_12g_40ms", "vdt_12g_100ms")
NULL = "none"
UNEXPLAINED = "unexplained"
# A drawn effect whose own signature (the gap between the ideal twin with it and without it, on
# the case's pulses, rated as the diagnosis rates) is below this cannot be told from the lab's
# nuisance by any method (e.g. a mount resonance drawn at 3 kHz, above every rated band): it is
# replaced by the next draw (seed + k * REDRAW_STRIDE), and the case records how many it took.
MIN_SIGNATURE_GAP = 0.01
MAX_DRAWS = 25
REDRAW_STRIDE = 100_003
# Keys that would give the withheld label away.
LABEL_KEYS = ("effects", "params", "seed", "config_hash", "lab_seed", "sensor_config")


def draw_params(effect: str, seed: int) -> dict[str, float]:
    """Parameters of ``effect`` drawn within their declared ranges from ``seed`` with each
    parameter's declared draw (uniform, or log-uniform): the solver's own "random" draw, exactly
    what ``simulate --effect NAME:random`` makes."""
    from ..solver.effects import resolve_effects

    return {k: float(v) for k, v in resolve_effects({effect: "random"}, seed=int(seed))[effect].items()}


def strip_label(record, name: str):
    """A copy of a lab record under a new name, without anything that names its effect."""
    from ..testdata import TestRecord

    meta = {k: v for k, v in record.metadata.items() if k not in LABEL_KEYS}
    meta["synthetic"] = True
    meta["source"] = "lab"
    return TestRecord(name, record.t, dict(record.channels), meta)


def signature_gap(effect: str, params: dict, pulses, metric: str = "iso18571") -> float:
    """Mean gap, over ``pulses``, between the ideal twin with ``effect`` at ``params`` and the
    ideal twin without it (no lab nuisance): how visible the effect itself is in the rated
    channels."""
    from ..channels import load_channel_map
    from ..rating import rate_tests
    from ..solver import simulate
    from .inputs import common_channels

    cmap = load_channel_map()
    gaps = []
    for test in pulses:
        base = simulate(test).to_record(name=f"{test}@twin")
        with_effect = simulate(test, effects={effect: params}).to_record(name=f"{test}@effect")
        # a channel that stays zero in either (a belt that never loads) has no rating
        codes = [c for c in common_channels([with_effect], cmap)
                 if np.any(with_effect.find(c).values) and np.any(base.find(c).values)]
        gaps.append(1.0 - float(rate_tests(with_effect, base, metric=metric, channels=codes,
                                           channel_map=cmap).total))
    return float(np.mean(gaps))


def draw_visible(effect: str, seed: int, pulses, metric: str = "iso18571",
                 min_gap: float = MIN_SIGNATURE_GAP) -> tuple[dict, int, float]:
    """(params, draws, signature gap): the first draw from ``seed`` (then seed + k ·
    REDRAW_STRIDE) whose signature gap on ``pulses`` is at least ``min_gap``."""
    sig = 0.0
    for k in range(MAX_DRAWS):
        params = draw_params(effect, int(seed) + k * REDRAW_STRIDE)
        sig = signature_gap(effect, params, pulses, metric) if min_gap > 0 else math.nan
        if not min_gap > 0 or sig >= min_gap:
            return params, k + 1, sig
    raise ConfigError(f"self-check: {MAX_DRAWS} draws of {effect} from seed {seed} all have a signature "
                      f"gap below {min_gap:g} (last {sig:.4f}): its declared range is not visible in "
                      "the rated channels of these pulses")


def make_case(effect: str | None, seed: int, cal_pulses=CALIBRATION_PULSES, val_pulses=VALIDATION_PULSES,
              metric: str = "iso18571", min_signature_gap: float = MIN_SIGNATURE_GAP):
    """(calibration records, validation records, drawn params, draws, signature gap) of one
    case: the same effect parameters on every test (one lab), a different lab-nuisance seed per
    test."""
    from ..solver import simulate

    pulses = list(cal_pulses) + list(val_pulses)
    params, draws, sig = (draw_visible(effect, seed, pulses, metric, min_signature_gap) if effect
                          else ({}, 0, 0.0))
    effects = {effect: params} if effect else None
    recs = []
    for i, test in enumerate(pulses):
        lab_seed = int(seed) * 1000 + i + 1
        res = simulate(test, effects=effects, lab=True, seed=lab_seed)
        recs.append(strip_label(res.to_record(name=test), f"{test}@lab{seed}"))
    n = len(cal_pulses)
    return recs[:n], recs[n:], params, draws, sig


@dataclass
class CaseResult:
    truth: str                 # effect name or "none"
    seed: int
    params: dict
    predicted: str             # verdict name or "unexplained"
    best: str | None
    gap_before: float
    gap_after: float
    shrink: float
    best_shrink: float
    noise_floor: float
    seconds: float
    rank_of_truth: int | None = None   # 1-based rank of the true effect among the candidates
    # validation gap of the twin with the withheld effect at its true parameters (what a perfect
    # fit would reach: the lab nuisance left), and the diagnosis's own nuisance-gap estimate
    oracle_gap_after: float | None = None
    nuisance_gap: float | None = None
    draws: int = 0                     # parameter draws until a visible one (0: null case)
    signature_gap: float | None = None  # gap the effect alone makes (ideal twin with vs without)

    @property
    def oracle_shrink(self) -> float | None:
        if self.oracle_gap_after is None or not self.gap_before > 0:
            return None
        return (self.gap_before - self.oracle_gap_after) / self.gap_before

    @property
    def hit(self) -> bool:
        return self.truth != NULL and self.predicted == self.truth

    def to_json(self) -> dict:
        return {"truth": self.truth, "seed": self.seed, "params": self.params, "predicted": self.predicted,
                "best_candidate": self.best, "gap_before": self.gap_before, "gap_after": self.gap_after,
                "shrink": self.shrink, "best_shrink": self.best_shrink, "noise_floor": self.noise_floor,
                "rank_of_truth": self.rank_of_truth, "oracle_gap_after": self.oracle_gap_after,
                "oracle_shrink": self.oracle_shrink, "nuisance_gap": self.nuisance_gap,
                "draws": self.draws, "signature_gap": self.signature_gap,
                "seconds": round(self.seconds, 2), "hit": self.hit}


@dataclass
class SelfCheck:
    cases: list[CaseResult] = field(default_factory=list)
    calibration_pulses: tuple = CALIBRATION_PULSES
    validation_pulses: tuple = VALIDATION_PULSES
    metric: str = "iso18571"
    min_signature_gap: float = MIN_SIGNATURE_GAP

    @property
    def effect_cases(self) -> list[CaseResult]:
        return [c for c in self.cases if c.truth != NULL]

    @property
    def null_cases(self) -> list[CaseResult]:
        return [c for c in self.cases if c.truth == NULL]

    @property
    def hit_rate(self) -> float | None:
        e = self.effect_cases
        return sum(c.hit for c in e) / len(e) if e else None

    @property
    def false_attribution(self) -> float | None:
        n = self.null_cases
        return sum(c.predicted != UNEXPLAINED for c in n) / len(n) if n else None

    @property
    def median_shrink_hits(self) -> float | None:
        s = [c.shrink for c in self.effect_cases if c.hit]
        return float(np.median(s)) if s else None

    @property
    def median_oracle_shrink_hits(self) -> float | None:
        """Median shrink a perfect fit of the withheld effect reaches on the same hit cases (the
        ceiling the lab nuisance leaves)."""
        s = [c.oracle_shrink for c in self.effect_cases if c.hit and c.oracle_shrink is not None]
        return float(np.median(s)) if s else None

    def confusion(self) -> tuple[list[str], list[str], np.ndarray]:
        """(true labels, predicted labels, counts[true, predicted])."""
        truths = [t for t in list(EFFECT_NAMES) + [NULL] if any(c.truth == t for c in self.cases)]
        preds = sorted({c.predicted for c in self.cases} - set(truths) - {UNEXPLAINED})
        preds = [t for t in truths if t != NULL] + preds + [UNEXPLAINED]
        m = np.zeros((len(truths), len(preds)), dtype=int)
        for c in self.cases:
            m[truths.index(c.truth), preds.index(c.predicted)] += 1
        return truths, preds, m

    def confusion_markdown(self) -> str:
        truths, preds, m = self.confusion()
        short = [_abbrev(p) for p in preds]
        lines = ["| true \\ named | " + " | ".join(short) + " |",
                 "|---|" + "---|" * len(preds)]
        for t, row in zip(truths, m):
            lines.append(f"| {t} | " + " | ".join(str(v) if v else "." for v in row) + " |")
        legend = ", ".join(f"{s} = {p}" for s, p in zip(short, preds) if s != p)
        return "\n".join(lines) + (f"\n\nColumns: {legend}." if legend else "")

    def summary(self) -> str:
        hr, fa, ms = self.hit_rate, self.false_attribution, self.median_shrink_hits
        parts = [f"self-check ({self.metric}): {len(self.effect_cases)} effect cases, {len(self.null_cases)} null cases"]
        if hr is not None:
            parts.append(f"hit rate {hr * 100:.1f} %")
        if fa is not None:
            parts.append(f"false attribution on null cases {fa * 100:.1f} %")
        if ms is not None:
            parts.append(f"median validation shrink when right {ms * 100:.1f} %")
        mo = self.median_oracle_shrink_hits
        if mo is not None:
            parts.append(f"(with the true parameters {mo * 100:.1f} %)")
        redrawn = sum(c.draws - 1 for c in self.effect_cases if c.draws > 1)
        if self.effect_cases and self.min_signature_gap > 0:
            parts.append(f"{redrawn} effect draw(s) replaced as invisible (signature gap < {self.min_signature_gap:g})")
        return "; ".join(parts)

    def to_json(self) -> dict:
        truths, preds, m = self.confusion()
        return {"metric": self.metric, "synthetic": True,
                "calibration_pulses": list(self.calibration_pulses),
                "validation_pulses": list(self.validation_pulses),
                "min_signature_gap": self.min_signature_gap,
                "hit_rate": self.hit_rate, "false_attribution": self.false_attribution,
                "median_shrink_hits": self.median_shrink_hits,
                "median_oracle_shrink_hits": self.median_oracle_shrink_hits,
                "confusion": {"true": truths, "predicted": preds, "counts": m.tolist()},
                "cases": [c.to_json() for c in self.cases]}


def _abbrev(name: str) -> str:
    if name == UNEXPLAINED:
        return "unexpl."
    if name.startswith("calibration:"):
        return "cal:" + name.split(":", 1)[1]
    return name


def self_check(effects=None, seeds: int = 3, null_cases: int = 5, candidates="all",
               metric: str = "iso18571", cal_pulses=CALIBRATION_PULSES, val_pulses=VALIDATION_PULSES,
               workers: int | None = None, on_case=None, min_signature_gap: float = MIN_SIGNATURE_GAP,
               **diagnose_kwargs) -> SelfCheck:
    """Run the self-check: every effect (default: the whole catalog) × ``seeds`` seeds, plus
    ``null_cases`` cases without an effect. ``on_case(case)`` is called after each case.
    ``min_signature_gap``: effect draws less visible than this are redrawn (0: keep every draw)."""
    from ..calibration.campaign import Campaign
    from .candidates import make_candidate
    from .core import diagnose

    known, _ = catalog()
    names = [n for n in EFFECT_NAMES if n in known] if effects in (None, "all", ["all"]) else list(effects)
    for n in names:
        make_candidate(n)  # UnknownNameError for a misspelt effect
        if n.startswith("calibration:"):
            raise ConfigError(f"self-check withholds effects, not calibration parameters ({n})")
    if not isinstance(seeds, int) or seeds < 0 or not isinstance(null_cases, int) or null_cases < 0:
        raise ConfigError(f"seeds ({seeds!r}) and null cases ({null_cases!r}) must be whole numbers >= 0")
    if not (isinstance(min_signature_gap, (int, float)) and 0 <= min_signature_gap < 1):
        raise ConfigError(f"min_signature_gap {min_signature_gap!r}: a gap between 0 (keep every draw) and 1")
    if seeds * len(names) + null_cases == 0:
        raise ConfigError("self-check with no cases: give effects and seeds >= 1, or null cases")
    # round by round (every effect at seed 1, a null case, every effect at seed 2, ...), so that a
    # partial run already covers the whole catalog
    plan = []
    for r in range(1, max(seeds, null_cases) + 1):
        plan += [(n, r) for n in names] if r <= seeds else []
        plan += [(None, r)] if r <= null_cases else []
    out = SelfCheck(calibration_pulses=tuple(cal_pulses), validation_pulses=tuple(val_pulses), metric=metric,
                    min_signature_gap=float(min_signature_gap))
    with Campaign(workers=workers, desc="self-check") as campaign:
        for effect, seed in progress(plan, total=len(plan), desc="self-check", unit="case"):
            t0 = time.perf_counter()
            cal, val, params, draws, sig = make_case(effect, seed, cal_pulses, val_pulses, metric,
                                                     min_signature_gap)
            kwargs = {"rate_screened": False, **diagnose_kwargs}
            d = diagnose(cal, val, candidates=candidates, metric=metric, campaign=campaign, seed=seed,
                         keep_overlays=False, **kwargs)
            truth = effect or NULL
            ranks = [i + 1 for i, c in enumerate(d.candidates) if c.name == truth]
            oracle = _oracle_gap(effect, params, val, d) if effect else None
            case = CaseResult(truth, seed, params, d.verdict.name or UNEXPLAINED, d.verdict.best,
                              d.verdict.gap_before, d.verdict.gap_after, d.verdict.shrink,
                              d.candidates[0].shrink if d.candidates else 0.0, d.noise_floor,
                              time.perf_counter() - t0, ranks[0] if ranks else None, oracle,
                              d.nuisance_gap, draws, sig if effect else None)
            out.cases.append(case)
            if on_case is not None:
                on_case(case)
    return out


def _oracle_gap(effect: str, params: dict, validation, diagnosis) -> float:
    """Validation gap of the twin given the withheld effect at its true parameters, rated as the
    diagnosis rates (metric, channels): the floor a perfect fit of the right candidate reaches."""
    from ..calibration.objective import ReplayObjective
    from .candidates import make_candidate

    cand = make_candidate(effect)
    obj = ReplayObjective(validation, space=cand.space, metric=diagnosis.metric,
                          channels=diagnosis.channels)
    return float(obj.evaluate({f"{effect}.{k}": float(v) for k, v in params.items()}).gap)
