"""Calibration intervals (issue 11): the unit-bootstrap of a local quadratic surrogate."""
from __future__ import annotations

import numpy as np
import pytest

from thor_twin.errors import ConfigError


def _units(x, pulls, weights):
    """Scores of units that each pull the parameters towards their own optimum (a quadratic
    bowl per unit, with its own sensitivity to each parameter)."""
    return -np.stack([((x - p) ** 2 * w).sum(axis=1) for p, w in zip(pulls, weights)], axis=1)


def test_a_pinned_parameter_gets_a_narrow_interval_a_loose_one_a_wide_one():
    from thor_twin.calibration.intervals import IDENTIFIABLE_WIDTH, surrogate_intervals

    rng = np.random.default_rng(3)
    m = 40
    truth = np.array([0.4, 0.6])
    # parameter 0: every unit feels it and agrees within 0.01; parameter 1: units disagree by
    # 0.3 and only a few feel it at all
    pulls = truth + np.column_stack([rng.normal(0, 0.01, m), rng.normal(0, 0.3, m)])
    weights = np.column_stack([np.ones(m), np.where(rng.random(m) < 0.2, 1.0, 1e-3)])
    x = np.clip(truth + rng.normal(0, 0.15, (300, 2)), 0, 1)
    res = surrogate_intervals(x, _units(x, pulls, weights), seed=0)
    assert res["lo"][0] <= truth[0] <= res["hi"][0]
    assert res["width"][0] < 0.05 < IDENTIFIABLE_WIDTH < res["width"][1]
    # the interval of the pinned one is where the units' consensus is
    assert res["best"][0] == pytest.approx(pulls[:, 0].mean(), abs=0.02)


def test_too_few_points_is_an_error():
    from thor_twin.calibration.intervals import surrogate_intervals

    with pytest.raises(ConfigError, match="larger budget"):
        surrogate_intervals(np.zeros((4, 2)), np.zeros((4, 5)))
    with pytest.raises(ConfigError, match="points x parameters"):
        surrogate_intervals(np.zeros((4,)), np.zeros((4, 5)))


def test_quadratic_features_reproduce_a_quadratic():
    from thor_twin.calibration.intervals import quadratic_features

    rng = np.random.default_rng(0)
    d = rng.random((30, 3))
    y = 1 + d[:, 0] - 2 * d[:, 1] * d[:, 2] + 0.5 * d[:, 2] ** 2
    coef, *_ = np.linalg.lstsq(quadratic_features(d), y, rcond=None)
    assert np.allclose(quadratic_features(d) @ coef, y)


def test_fit_intervals_reads_the_fit_history_and_flags_a_flat_parameter():
    """Through fit(): a plain objective with per-unit scores (the shape of a ReplayObjective's
    results), one parameter pinned by every unit, one that the units barely feel and pull
    different ways (what noise does to a parameter the tests cannot see)."""
    from thor_twin.calibration.intervals import fit_intervals
    from thor_twin.calibration.objective import ObjectiveResult, TestScore, fit
    from thor_twin.calibration.space import Parameter, ParameterSpace

    space = ParameterSpace([Parameter("a.x", 0.0, 2.0), Parameter("a.y", 0.0, 2.0)])
    pulls = np.linspace(1.18, 1.22, 12)
    loose = np.random.default_rng(2).uniform(0.0, 2.0, 12)

    class Obj:
        def __init__(self):
            self.memo = {}

        def evaluate(self, values):
            key = tuple(sorted(values.items()))
            if key not in self.memo:
                x = values["a.x"]
                ch = {f"c{i}": {"score": float(1 - (x - p) ** 2 - 1e-3 * (values["a.y"] - q) ** 2),
                                "components": {}} for i, (p, q) in enumerate(zip(pulls, loose))}
                total = float(np.mean([c["score"] for c in ch.values()]))
                score = TestScore(name="t", total=total, weight=1.0, channels=ch)
                self.memo[key] = ObjectiveResult(values=dict(values), total=total, tests={"t": score})
            return self.memo[key]

    obj = Obj()
    f = fit(obj, space, budget=120, seed=1)
    iv = fit_intervals(obj, space, f)
    lo, hi = iv["a.x"]["interval"]
    assert lo <= 1.2 <= hi and iv["a.x"]["identifiable"]
    assert not iv["a.y"]["identifiable"]
