"""Objective ratings of a twin against a test: ISO/TS 18571, CORA, multi-channel totals,
characteristic averages / corridors and ISO 9790 style biofidelity, and the rating of a whole
test (:func:`rate_tests`). Methods, parameters and sources: docs/RATING.md."""
from .cora import CORA_RELEASES, CORAParams, CORAResult, cora
from .corridors import BiofidelityResult, Corridor, biofidelity, characteristic_corridor
from .iso18571 import ISO18571Params, ISO18571Result, iso18571
from ..metrics import METRICS
from .rate import ChannelRating, TestRating, rate_tests
from .totals import resolve_weights, signal_kind, study_weights, weighted_total

__all__ = ["CORA_RELEASES", "METRICS", "BiofidelityResult", "CORAParams", "CORAResult", "ChannelRating",
           "Corridor", "ISO18571Params", "ISO18571Result", "TestRating", "biofidelity",
           "characteristic_corridor", "cora", "iso18571", "rate_tests", "resolve_weights", "signal_kind",
           "study_weights", "weighted_total"]
