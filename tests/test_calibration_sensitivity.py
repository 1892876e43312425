"""Sensitivity designs and analysis against closed forms (Ishigami function, exact quadratic);
the twin's own studies are in test_calibration_replay.py."""
from __future__ import annotations

import math

import numpy as np
import pytest

from thor_twin.calibration.campaign import Campaign
from thor_twin.calibration.sensitivity import (ResponseSurface, design, n_terms, parse_outputs,
                                               run_design)
from thor_twin.calibration.space import Parameter, ParameterSpace
from thor_twin.errors import ChannelError, ConfigError, UnknownNameError

PI = math.pi
ISHIGAMI = ParameterSpace([Parameter(f"x{i}", -PI, PI) for i in (1, 2, 3)])
A, B = 7.0, 0.1


class Ishigami:
    """y = sin x1 + a sin² x2 + b x3⁴ sin x1; its Sobol indices have closed forms."""

    outputs = ["y"]

    def evaluate(self, v):
        return {"y": math.sin(v["x1"]) + A * math.sin(v["x2"]) ** 2 + B * v["x3"] ** 4 * math.sin(v["x1"])}


def ishigami_indices():
    var = A**2 / 8 + B * PI**4 / 5 + B**2 * PI**8 / 18 + 0.5
    v1 = 0.5 * (1 + B * PI**4 / 5) ** 2
    v2 = A**2 / 8
    v13 = B**2 * PI**8 * (1 / 18 - 1 / 50)
    return [v1 / var, v2 / var, 0.0], [(v1 + v13) / var, v2 / var, v13 / var]


def test_sobol_matches_ishigami_closed_form():
    res = run_design(Ishigami(), ISHIGAMI, "sobol", 2048, seed=1, campaign=Campaign(workers=1))
    s1, st = ishigami_indices()
    idx = res.indices["y"]
    assert len(res.x) == 2048 * (3 + 2)
    assert np.allclose(idx["S1"], s1, atol=0.03), idx["S1"]
    assert np.allclose(idx["ST"], st, atol=0.03), idx["ST"]
    # parallel pool gives the same numbers
    with Campaign(workers=2) as c:
        par = run_design(Ishigami(), ISHIGAMI, "sobol", 64, seed=1, campaign=c)
    ser = run_design(Ishigami(), ISHIGAMI, "sobol", 64, seed=1, campaign=Campaign(workers=1))
    assert np.array_equal(par.y["y"], ser.y["y"])


class Quadratic:
    outputs = ["q"]

    def evaluate(self, v):
        return {"q": 3.0 + 2.0 * v["a"] - 1.5 * v["b"] ** 2 + 0.5 * v["a"] * v["b"]}


def test_lhs_response_surface_is_exact_for_a_quadratic():
    space = ParameterSpace([Parameter("a", -5, 5, nominal=0.0), Parameter("b", 0, 5, nominal=0.0)])
    res = run_design(Quadratic(), space, "lhs", 20, seed=4, campaign=Campaign(workers=1))
    x = res.x
    assert x.shape == (20, 2)
    # Latin hypercube: one point per stratum in each factor
    for i, p in enumerate(space):
        strata = np.floor((x[:, i] - p.lo) / p.span * 20).astype(int)
        assert sorted(strata) == list(range(20))
    surf = res.surfaces["q"]
    assert surf.r2 == pytest.approx(1.0, abs=1e-12)
    probe = np.array([[1.0, 2.0], [-4.0, 0.5]])
    assert np.allclose(surf.predict(probe), [3 + 2 - 6 + 1, 3 - 8 - 0.375 - 1], atol=1e-9)
    pc = res.percent_changes()["q"]
    assert res.baseline["q"] == 3.0
    # along b from 0 to 5 with a = 0: 3 - 1.5 b² → -37.5 / 3 = -1250 %
    assert pc["per_factor_surface"]["b"]["pct_at_hi"] == pytest.approx(-1250.0, rel=1e-9)
    assert pc["max_abs_pct"] == pytest.approx(np.max(np.abs(100 * (res.y["q"] - 3) / 3)))


def test_design_errors():
    with pytest.raises(ConfigError, match="power of two"):
        design(ISHIGAMI, "sobol", 1000)
    with pytest.raises(ConfigError, match="too small for Sobol"):
        design(ISHIGAMI, "sobol", 8)
    with pytest.raises(ConfigError, match=f"n >= {n_terms(3) + 1}"):
        design(ISHIGAMI, "lhs", 5)
    with pytest.raises(UnknownNameError, match="unknown method 'morris'"):
        design(ISHIGAMI, "morris", 64)


def test_design_model_contract():
    """run_design takes a DesignModel (outputs, evaluate) and caches only a CachedDesignModel."""
    from thor_twin.calibration.sensitivity import CachedDesignModel, DesignModel, OutputModel

    assert isinstance(Ishigami(), DesignModel) and not isinstance(Ishigami(), CachedDesignModel)
    model = OutputModel("hia_6g_40ms", ParameterSpace([Parameter("neck.puck_stiffness_scale", 0.8, 1.2)]), ["HIC15"])
    assert isinstance(model, CachedDesignModel)
    with pytest.raises(ConfigError, match="needs a model with outputs and evaluate.*not a function"):
        run_design(lambda v: v, ISHIGAMI, "lhs", 20, campaign=Campaign(workers=1))


def test_outputs_parse():
    assert parse_outputs(["hic15", "HIC36", "bc", "lumbar", "Nij", "peak:11LUSP0000THFOZ0"]) == \
        ["HIC15", "HIC36", "BC", "lumbar_load", "Nij", "peak:11LUSP0000THFOZ0"]
    with pytest.raises(UnknownNameError, match="unknown output 'hic99'"):
        parse_outputs(["hic99"])
    with pytest.raises(ChannelError, match="malformed"):
        parse_outputs(["peak:LUSP"])
    with pytest.raises(ConfigError, match="no outputs"):
        parse_outputs([])


def test_surface_labels():
    space = ParameterSpace([Parameter("a", 0, 1), Parameter("b", 0, 1)])
    x = np.random.default_rng(0).random((12, 2))
    surf = ResponseSurface.fit(space, x, x[:, 0] + x[:, 1])
    assert surf.labels == ["1", "a", "b", "a^2", "b^2", "a*b"]
