"""fit() and parameter spaces on analytic objectives (the replay objective is tested with the
solver in test_calibration_replay.py)."""
from __future__ import annotations

import numpy as np
import pytest

from thor_twin.calibration.campaign import Campaign
from thor_twin.calibration.objective import fit, min_budget
from thor_twin.calibration.space import (CatalogEntry, Parameter, ParameterSpace, apply_test_changes,
                                         parse_factor, resolve_parameter, space_from_args,
                                         split_values)
from thor_twin.errors import ConfigError, UnknownNameError

TARGET = {"k": 1.37, "c": 0.42, "m": 12.0, "f": 0.06}
SPACE = ParameterSpace([Parameter("k", 0.5, 2.0), Parameter("c", 0.0, 1.0), Parameter("m", 5.0, 25.0),
                        Parameter("f", 0.0, 0.1)])


_ROT = np.linalg.qr(np.random.default_rng(7).normal(size=(4, 4)))[0]
_SCALE = np.array([1.0, 2.0, 4.0, 10.0])  # condition number 100 in the unit cube


def oscillator_fit(values):
    """Score in (0, 1]: exp(-q) with q a rotated, ill-conditioned quadratic of the distance to
    TARGET in the unit cube — one optimum, correlated parameters, as rating landscapes are."""
    d = SPACE.to_unit(values) - SPACE.to_unit(TARGET)
    z = _ROT @ d * _SCALE
    return float(np.exp(-float(z @ z)))


@pytest.mark.parametrize("optimizer", ["cmaes", "de"])
def test_fit_recovers_parameters_and_is_deterministic(optimizer):
    budget = 300 if optimizer == "cmaes" else 400
    r = fit(oscillator_fit, SPACE, optimizer=optimizer, budget=budget, seed=3)
    assert r.evaluations <= budget
    assert r.score >= r.score_x0
    tol = 0.01 if optimizer == "cmaes" else 0.05
    for p in SPACE:
        assert abs(r.values[p.name] - TARGET[p.name]) <= tol * p.span, (p.name, r.values)
    again = fit(oscillator_fit, SPACE, optimizer=optimizer, budget=budget, seed=3)
    assert again.values == r.values and [h["score"] for h in again.history] == [h["score"] for h in r.history]
    best = r.best_so_far()
    assert np.all(np.diff(best) >= 0) and best[-1] == r.score


def test_fit_parallel_equals_serial():
    serial = fit(oscillator_fit, SPACE, optimizer="cmaes", budget=60, seed=5)
    with Campaign(workers=2) as c:
        par = fit(oscillator_fit, SPACE, optimizer="cmaes", budget=60, seed=5, campaign=c)
    assert par.values == serial.values and par.history == serial.history


def test_budget_too_small_and_bad_optimizer():
    need = min_budget("cmaes", 4)
    with pytest.raises(ConfigError, match=f"budget 10 is too small for cmaes with 4 parameter.*{need}"):
        fit(oscillator_fit, SPACE, budget=10)
    with pytest.raises(ConfigError, match="too small for de"):
        fit(oscillator_fit, SPACE, optimizer="de", budget=min_budget("de", 4) - 1)
    with pytest.raises(UnknownNameError, match="unknown optimizer 'ga'"):
        fit(oscillator_fit, SPACE, optimizer="ga", budget=100)


def test_one_parameter_cmaes():
    space = ParameterSpace([Parameter("k", 0.5, 2.0)])
    r = fit(lambda v: -(v["k"] - 1.7) ** 2, space, budget=80, seed=1)
    assert abs(r.values["k"] - 1.7) < 0.01


def test_objective_contract():
    """fit takes an Objective (evaluate) or a plain function, and nothing else; a CachedObjective
    (point_key, remember) gets its parallel results back, a plain Objective needs neither."""
    from thor_twin.calibration.objective import (CachedObjective, FunctionObjective, Objective, ObjectiveResult,
                                                 ReplayObjective, as_objective, evaluate_points)

    space = ParameterSpace([Parameter("k", 0.5, 2.0)])

    class Plain:
        def evaluate(self, values):
            return -(values["k"] - 1.2) ** 2

    class Cached(Plain):
        def __init__(self):
            self.remembered = []

        def evaluate(self, values):
            return ObjectiveResult(values=dict(values), total=super().evaluate(values))

        def point_key(self, values):
            return f"k={values['k']!r}"

        def remember(self, result):
            self.remembered.append(result)

    assert isinstance(Plain(), Objective) and not isinstance(Plain(), CachedObjective)
    assert isinstance(Cached(), CachedObjective)
    assert issubclass(ReplayObjective, CachedObjective)
    wrapped = as_objective(oscillator_fit)
    assert isinstance(wrapped, FunctionObjective) and wrapped.evaluate(TARGET) == pytest.approx(1.0)
    assert abs(fit(Plain(), space, budget=60, seed=1).values["k"] - 1.2) < 0.02
    cached = Cached()
    out = evaluate_points(cached, [{"k": 1.0}, {"k": 1.5}])
    assert [r.total for r in out] == pytest.approx([-0.04, -0.09]) and cached.remembered == out
    with pytest.raises(ConfigError, match="cannot maximise a int"):
        fit(3, space, budget=60)


CATALOG = {"neck.puck_stiffness_scale": CatalogEntry("neck.puck_stiffness_scale", "model", 1.0, 0.5, 2.0),
           "posture.head_pitch_deg": CatalogEntry("posture.head_pitch_deg", "effect", 0.0, -10, 10, "deg")}


def test_parse_and_resolve():
    assert parse_factor("a.b") == ("a.b", None, None)
    assert parse_factor("a.b:0.5:1.5") == ("a.b", 0.5, 1.5)
    space = space_from_args(["neck.puck_stiffness_scale", "posture.head_pitch_deg:-5:5",
                             "test.posture.thorax_pitch_deg:0:5"], catalog=CATALOG)
    assert space.names == ["neck.puck_stiffness_scale", "posture.head_pitch_deg", "test.posture.thorax_pitch_deg"]
    assert [p.kind for p in space] == ["model", "effect", "test"]
    assert space.parameters[0].lo == 0.5 and space.parameters[0].hi == 2.0
    u = space.to_unit({"neck.puck_stiffness_scale": 1.25, "posture.head_pitch_deg": 0.0,
                       "test.posture.thorax_pitch_deg": 5.0})
    assert np.allclose(u, [0.5, 0.5, 1.0])
    params, effects, test = split_values(space, space.from_unit(u))
    assert params == {"neck.puck_stiffness_scale": 1.25}
    assert effects == {"posture": {"head_pitch_deg": 0.0}}
    assert test == {"posture.thorax_pitch_deg": 5.0}


def test_test_field_changes():
    from thor_twin.pulses import get_test

    spec = get_test("vdt_10g_40ms")
    new = apply_test_changes(spec, {"posture.thorax_pitch_deg": 3.0, "pulse.peak_g": 9.0,
                                    "harness_pretension_n": 70.0})
    assert new.posture["thorax_pitch_deg"] == 3.0 and new.posture["head_pitch_deg"] == 0.0
    assert new.pulse.peak_g == 9.0 and new.pulse.rise_s == spec.pulse.rise_s
    assert new.harness_pretension_n == 70.0 and spec.posture["thorax_pitch_deg"] == 0.0


@pytest.mark.parametrize("arg, err, msg", [
    ("neck.puck_stifness_scale", UnknownNameError, "did you mean neck.puck_stiffness_scale"),
    ("neck.puck_stiffness_scale:1.5:0.8", ConfigError, "inverted range 1.5:0.8"),
    ("neck.puck_stiffness_scale:1:1", ConfigError, "empty range"),
    ("neck.puck_stiffness_scale:0.1:1", ConfigError, "leaves the allowed range 0.5:2"),
    ("neck.puck_stiffness_scale:a:b", ConfigError, "not numbers"),
    ("neck.puck_stiffness_scale:1", ConfigError, "NAME:lo:hi"),
    ("test.posture.thorax_pitch_deg", ConfigError, "give one as"),
    ("test.colour", UnknownNameError, "unknown test field"),
])
def test_bad_parameters(arg, err, msg):
    with pytest.raises(err, match=msg):
        space_from_args([arg], catalog=CATALOG)


def test_duplicate_and_empty():
    with pytest.raises(ConfigError, match="more than once"):
        space_from_args(["neck.puck_stiffness_scale", "neck.puck_stiffness_scale"], catalog=CATALOG)
    with pytest.raises(ConfigError, match="no parameters"):
        space_from_args([], catalog=CATALOG)
    with pytest.raises(ConfigError, match="outside its range"):
        SPACE.check({"k": 3.0})
    assert resolve_parameter("posture.head_pitch_deg", catalog=CATALOG).unit == "deg"


def test_test_field_nominal_is_the_tests_value():
    from thor_twin.pulses import get_test

    space = space_from_args(["test.posture.thorax_pitch_deg:0:5", "test.pulse.peak_g:5:15"], catalog=CATALOG)
    assert space.nominal() == {"test.posture.thorax_pitch_deg": 2.5, "test.pulse.peak_g": 10.0}
    a, b = get_test("vdt_10g_40ms"), get_test("vdt_8g_40ms")
    assert space.with_test_nominals(a).nominal() == {"test.posture.thorax_pitch_deg": 0.0, "test.pulse.peak_g": 10.0}
    # tests that disagree keep the middle of the range
    assert space.with_test_nominals(a, b).nominal()["test.pulse.peak_g"] == 10.0
    assert space.with_test_nominals(b).nominal()["test.pulse.peak_g"] == 8.0


def test_load_stages(tmp_path):
    from thor_twin.calibration.protocol import load_stages, union_space

    f = tmp_path / "stages.yaml"
    f.write_text("stages:\n  - name: neck\n    tests: [a]\n    params: [neck.puck_stiffness_scale]\n    budget: 40\n"
                 "  - params: ['posture.head_pitch_deg:-5:5', neck.puck_stiffness_scale]\n    optimizer: de\n")
    st = load_stages(f, ["a", "b"], budget=100, optimizer="cmaes", catalog=CATALOG)
    assert [s.name for s in st] == ["neck", "stage 2"]
    assert st[0].tests == ["a"] and st[1].tests == ["a", "b"]
    assert (st[0].budget, st[1].budget, st[1].optimizer) == (40, 100, "de")
    assert union_space(st).names == ["neck.puck_stiffness_scale", "posture.head_pitch_deg"]
    for text, err, msg in [
        ("stages: []\n", ConfigError, "non-empty 'stages'"),
        ("stages:\n  - params: [neck.puck_stiffness_scale]\n    tests: [zz]\n", UnknownNameError, "zz are not among"),
        ("stages:\n  - params: [neck.puck_stiffness_scale]\n    colour: red\n", ConfigError, "unknown key"),
        ("stages:\n  - tests: [a]\n", ConfigError, "'params' must list"),
        ("stages:\n  - params: [neck.puck_stiffness_scale:2:1]\n", ConfigError, "stage 1: parameter .* inverted"),
        ("stages:\n  - params: [neck.puck_stiffness_scale]\n    optimizer: ga\n", UnknownNameError, "unknown optimizer"),
        ("stages: [\n", ConfigError, "not valid YAML"),
    ]:
        f.write_text(text)
        with pytest.raises(err, match=msg):
            load_stages(f, ["a", "b"], budget=100, optimizer="cmaes", catalog=CATALOG)
    with pytest.raises(ConfigError, match="does not exist"):
        load_stages(tmp_path / "none.yaml", ["a"], 100, "cmaes", catalog=CATALOG)


def test_log_scale_parameter_maps_the_unit_interval_by_decades():
    from thor_twin.calibration.space import Parameter, ParameterSpace

    p = Parameter("sensor_mount_resonance.f0_hz", 50.0, 5000.0, kind="effect", scale="log")
    assert p.at(0.0) == 50.0 and p.at(1.0) == 5000.0    # exactly the ends: values get range-checked
    assert p.at(0.5) == pytest.approx(500.0)          # the geometric middle
    space = ParameterSpace([p, Parameter("x", 0.0, 2.0)])
    u = space.to_unit({"sensor_mount_resonance.f0_hz": 500.0, "x": 0.5})
    assert u == pytest.approx([0.5, 0.25])
    assert space.from_unit(u)["sensor_mount_resonance.f0_hz"] == pytest.approx(500.0)
    with pytest.raises(ConfigError, match="log scale needs a positive range"):
        Parameter("bad", 0.0, 1.0, scale="log")
