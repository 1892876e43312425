"""Rating of a whole test: match channels, filter, put on one time base, rate, weight.

Policy (docs/RATING.md):

* channels are matched by ISO-MME match key (location, dimension, direction; test-object type
  TH/HM/H3 and filter class ignored); by default every reference channel that the candidate also
  has is rated, except the rig input (channel-map group ``input``: the sled pulse is given to the
  twin, rating it measures nothing);
* filtering: a channel whose code says it is filtered (letter A-D) is used as is; a raw one
  (letter 0) is filtered with the reference's letter's class when the reference is filtered,
  else with the channel map's class (SAE J211 method); when that class is not possible at the
  sample rate of the slower of the two records (e.g. CFC 1000 at 2 kHz), the highest standard
  class that is (``thor_twin.signals.feasible_cfc``) is applied to both signals, and the
  per-channel result records the class used (``cfc``) and the one asked for (``cfc_requested``);
* time bases: equal time bases are used directly; otherwise each signal is filtered at its own
  rate and the candidate is linearly interpolated onto the reference's samples inside the
  overlap of both records; less than ``min_overlap`` (90 %) of the reference covered is refused
  (SampleRateError). The units of a matched pair must agree (UnitError otherwise).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..channels import FILTER_LETTER_TO_CFC, load_channel_map
from ..errors import ChannelError, InputDataError, UnitError
from ..metrics import check_metric
from ..signals import cfc_filter, feasible_cfc
from ..signals.resample import overlap_grid
from .cora import CORAParams, cora
from .iso18571 import ISO18571Params, iso18571
from .totals import resolve_weights



@dataclass(kw_only=True)
class ChannelRating:
    code: str                 # the reference's channel code
    score: float
    components: dict
    result: object = field(repr=False)   # ISO18571Result or CORAResult
    weight: float = 0.0
    candidate_code: str = ""
    cfc: float | None = None            # the class applied to both signals
    resampled: bool = False
    cfc_requested: float | None = None  # the class asked for (channel map / code), if different

    def to_dict(self) -> dict:
        return {"score": self.score, "components": dict(self.components), "weight": self.weight,
                "candidate_code": self.candidate_code, "cfc": self.cfc, "resampled": self.resampled,
                "cfc_requested": self.cfc_requested,
                "detail": self.result.summary()}


@dataclass(kw_only=True)
class TestRating:
    __test__ = False  # not a pytest test class

    total: float
    metric: str
    channels: dict            # reference code -> ChannelRating
    reference: str = ""
    candidate: str = ""
    unmatched: list = field(default_factory=list)   # reference channels the candidate lacks

    @property
    def scores(self) -> dict:
        return {c: r.score for c, r in self.channels.items()}

    def to_dict(self) -> dict:
        return {"metric": self.metric, "total": self.total, "reference": self.reference,
                "candidate": self.candidate, "unmatched": list(self.unmatched),
                "channels": {c: r.to_dict() for c, r in self.channels.items()}}


def _select(reference, candidate, channels, channel_map):
    pairs, unmatched = [], []
    if channels is None:
        for code, ch in reference.channels.items():
            spec = channel_map.find(code)
            if spec is not None and spec.group == "input":
                continue
            other = candidate.find(code)
            if other is None:
                unmatched.append(code)
            else:
                pairs.append((ch, other, spec))
        if not pairs:
            raise ChannelError(f"rating {reference.name} vs {candidate.name}: no channel in common "
                               f"(reference has {', '.join(sorted(reference.channels)) or 'none'})")
    else:
        for code in channels:
            ch = reference.find(code)
            if ch is None:
                raise ChannelError(f"rating: reference {reference.name} has no channel {code}")
            other = candidate.find(code)
            if other is None:
                raise ChannelError(f"rating: candidate {candidate.name} has no channel {code}")
            pairs.append((ch, other, channel_map.find(code)))
    return pairs, unmatched


def _cfc_of(ref_ch, spec):
    letter = ref_ch.parsed.filter_class
    if letter != "0":
        return FILTER_LETTER_TO_CFC[letter]
    if spec is None or spec.cfc is None:
        raise ChannelError(f"channel {ref_ch.code}: raw (filter class 0) and not in the channel map: "
                           f"no CFC class to filter it with")
    return spec.cfc


def _prepared(record, ch, cfc):
    if ch.parsed.filter_class != "0":
        return ch.values
    return cfc_filter(ch.values, record.dt, cfc, name=f"{record.name} {ch.code}")


def rate_tests(reference, candidate, metric: str = "iso18571", channels=None, weights=None,
               channel_map=None, params=None, min_overlap: float = 0.9) -> TestRating:
    """Rate ``candidate`` (the twin) against ``reference`` (the test), channel by channel.

    ``metric``: one of ``METRICS`` ("iso18571", "cora"); ``channels``: codes to rate (matched by match key; all
    common channels but the rig input when None); ``weights``: None / "study" (kinematic and
    kinetic 0.5 / N each), "equal" or {code: weight}; ``params``: ISO18571Params / CORAParams or
    a dict of CORA parameters.
    """
    check_metric(metric)
    cmap = channel_map if channel_map is not None else load_channel_map()
    reference.check_finite()
    candidate.check_finite()
    pairs, unmatched = _select(reference, candidate, channels, cmap)
    same_time = reference.t.size == candidate.t.size and np.allclose(
        reference.t, candidate.t, rtol=0, atol=1e-6 * reference.dt)
    if not same_time:
        grid, sl = overlap_grid(reference.t, candidate.t,
                                what=f"rating {reference.name} vs {candidate.name}", min_overlap=min_overlap)
    if metric == "cora":
        cora_params = params if isinstance(params, CORAParams) else CORAParams.from_dict(params)
    else:
        iso_params = params if isinstance(params, ISO18571Params) else None
        if params is not None and iso_params is None:
            raise InputDataError("rate_tests: params for iso18571 must be an ISO18571Params")

    results = {}
    for ref_ch, cand_ch, spec in pairs:
        if ref_ch.unit != cand_ch.unit:
            raise UnitError(f"channel {ref_ch.code}: reference unit {ref_ch.unit} but candidate "
                            f"{cand_ch.code} in {cand_ch.unit}")
        wanted = _cfc_of(ref_ch, spec)
        cfc = feasible_cfc(wanted, max(reference.dt, candidate.dt)) if wanted is not None else None
        ref = _prepared(reference, ref_ch, cfc)
        cand = _prepared(candidate, cand_ch, cfc)
        t = reference.t
        if not same_time:
            t = grid
            ref = ref[sl]
            cand = np.interp(grid, candidate.t, cand)
        name = f"{ref_ch.code} ({reference.name} vs {candidate.name})"
        if metric == "iso18571":
            res = iso18571(t, ref, cand, iso_params, name=name)
        else:
            res = cora(t, ref, cand, cora_params, name=name)
        results[ref_ch.code] = ChannelRating(code=ref_ch.code, score=float(res.total), components=res.components,
                                             result=res, candidate_code=cand_ch.code, cfc=cfc,
                                             resampled=not same_time,
                                             cfc_requested=wanted if wanted != cfc else None)
    w = resolve_weights(list(results), weights)
    for code, cr in results.items():
        cr.weight = w[code]
    total = float(sum(w[c] * r.score for c, r in results.items()))
    return TestRating(total=total, metric=metric, channels=results, reference=reference.name,
                      candidate=candidate.name, unmatched=unmatched)
