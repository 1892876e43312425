"""Calibration intervals (issue 11): a least-squares polish of the fit, then the 95 % interval of
the weighted residuals (Gauss-Newton covariance, ends checked along the profile path)."""
from __future__ import annotations

import numpy as np
import pytest

from thor_twin.errors import ConfigError

T = np.linspace(0.0, 1.0, 400)


class Curves:
    """A plain objective of two 'channels' whose shapes depend on the parameters ``a.k`` (a
    decay rate), ``a.g`` (a gain) and ``a.z`` (felt by nothing), with white noise of its own seed:
    ``evaluate`` gives a rating-like score (higher is better), ``curves`` the data/twin pairs."""

    def __init__(self, truth: dict, noise: float, seed: int, coupled: bool = False):
        self.truth, self.noise, self.coupled = dict(truth), noise, coupled
        rng = np.random.default_rng(seed)
        self.data = {k: v + rng.normal(0.0, noise, T.size) for k, v in self.model(self.truth).items()}

    def model(self, values: dict) -> dict:
        v = {**self.truth, **values}
        k = v["a.k"] + (v["a.g"] if self.coupled else 0.0)
        g = 1.0 if self.coupled else v["a.g"]
        return {"c1": g * np.exp(-k * T), "c2": np.sin(3.0 * T) * (1.0 + 0.2 * k)}

    def evaluate(self, values: dict) -> float:
        m = self.model(values)
        return float(1.0 - np.mean([np.mean((m[c] - self.data[c]) ** 2) for c in m]))


def curve_residuals(objective: Curves, values: dict) -> dict:
    m = objective.model(values)
    return {c: m[c] - objective.data[c] for c in m}


def _space(*names):
    from thor_twin.calibration.space import Parameter, ParameterSpace

    ranges = {"a.k": (0.5, 4.0), "a.g": (0.5, 2.0), "a.z": (0.0, 1.0)}
    return ParameterSpace([Parameter(n, *ranges[n]) for n in names])


def _run(obj, space, budget=60, seed=0):
    from thor_twin.calibration.intervals import converged_intervals
    from thor_twin.calibration.objective import fit

    f = fit(obj, space, budget=budget, seed=seed)
    return f, converged_intervals(obj, space, f, job=curve_residuals)


def test_autocorrelation_time_of_white_and_correlated_noise():
    from thor_twin.calibration.intervals import autocorrelation_time

    rng = np.random.default_rng(0)
    assert autocorrelation_time(rng.normal(size=20000)) == pytest.approx(1.0, abs=0.15)
    phi, e = 0.8, rng.normal(size=20000)
    x = np.zeros_like(e)
    for i in range(1, x.size):
        x[i] = phi * x[i - 1] + e[i]
    assert autocorrelation_time(x) == pytest.approx((1 + phi) / (1 - phi), rel=0.25)
    assert autocorrelation_time(np.zeros(50)) == 1.0


@pytest.mark.slow
def test_intervals_cover_the_truth_about_95_percent_and_hold_the_fit():
    """20 noise seeds, two parameters: the 95 % intervals hold the truth in 34-40 of the 40
    cases (binomial: 95 % of 40 is 38, 34 is ~2.9 sigma below), every one holds the reported
    value, and their width follows the noise (4x the noise: about 4x the width)."""
    space = _space("a.k", "a.g")
    truth = {"a.k": 1.7, "a.g": 1.25}
    hits, widths = 0, []
    for s in range(20):
        f, res = _run(Curves(truth, 0.02, seed=100 + s), space, budget=40)
        for p in space:
            lo, hi = res["uncertainty"][p.name]["interval"]
            assert lo <= res["values"][p.name] <= hi
            hits += lo <= truth[p.name] <= hi
            assert res["uncertainty"][p.name]["identifiable"]
        widths.append(res["uncertainty"]["a.k"]["width"])
    assert 34 <= hits <= 40
    _, loud = _run(Curves(truth, 0.08, seed=7), space)
    assert loud["uncertainty"]["a.k"]["width"] == pytest.approx(4 * np.median(widths), rel=0.4)


def test_the_polish_converges_an_optimizer_that_stopped_short():
    """A minimal CMA-ES budget stops well short; the polish reaches the least-squares optimum
    (the truth within its interval) and is adopted because it rates at least as well."""
    space = _space("a.k", "a.g")
    truth = {"a.k": 2.9, "a.g": 0.8}
    f, res = _run(Curves(truth, 0.01, seed=3), space, budget=13, seed=5)
    assert res["polished"] and res["score"] >= f.score
    for p in space:
        lo, hi = res["uncertainty"][p.name]["interval"]
        assert lo <= truth[p.name] <= hi
        assert abs(f.values[p.name] - truth[p.name]) > hi - lo  # the optimizer's own best was outside it


def test_a_parameter_nothing_feels_and_two_that_trade_off_are_not_identifiable():
    truth = {"a.k": 1.7, "a.g": 1.25, "a.z": 0.4}
    _, res = _run(Curves(truth, 0.02, seed=1), _space("a.k", "a.z"))
    assert res["uncertainty"]["a.k"]["identifiable"]
    assert not res["uncertainty"]["a.z"]["identifiable"]
    assert res["uncertainty"]["a.z"]["interval"] == pytest.approx([0.0, 1.0])
    # only the sum k + g is felt: the two trade off one for one along a ridge
    _, res = _run(Curves(truth, 0.02, seed=1, coupled=True), _space("a.k", "a.g"))
    for name in ("a.k", "a.g"):
        u = res["uncertainty"][name]
        assert not u["identifiable"]
        assert u["interval"][0] <= u["interval"][1]


def test_too_few_samples_is_an_error():
    from thor_twin.calibration.intervals import ResidualProblem, least_squares_intervals

    space = _space("a.k", "a.g")
    problem = ResidualProblem(None, space, job=lambda _o, v: {"c": np.array([v["a.k"] - 1.0])})
    problem.reweight(np.array([0.5, 0.5]))
    with pytest.raises(ConfigError, match="more residual samples"):
        least_squares_intervals(problem, np.array([0.5, 0.5]))


@pytest.mark.slow
def test_calibrate_on_the_twin_reports_converged_intervals_that_hold_the_truth():
    """The real objective: the recovery case's oc_joint stiffness and neck puck stiffness at a
    hidden value, one test with the lab's sensor noise, a CMA-ES budget far too small to
    converge; calibrate's polish and intervals hold the truth and the reported value."""
    from thor_twin.calibration.protocol import calibrate
    from thor_twin.calibration.recovery import lab_record, RECOVERY_TRUE
    from thor_twin.calibration.space import space_from_args

    true = {**RECOVERY_TRUE, "oc_joint.stiffness_scale": 1.3, "neck.puck_stiffness_scale": 1.2}
    rec = lab_record("vdt_10g_70ms", true, noise=True, seed=5)
    space = space_from_args(["oc_joint.stiffness_scale:0.3:2.0", "neck.puck_stiffness_scale:0.5:2.5"])
    res = calibrate([rec], space, metric="cora", budget=13, seed=0,
                    params={k: v for k, v in true.items() if k not in space.names})
    js = res.to_json()
    assert set(js["intervals"]) == set(space.names) == set(js["identifiable"])
    assert js["stages"][0]["polish"]["residual_evaluations"] > 0
    for p in space:
        lo, hi = js["intervals"][p.name]
        assert lo <= res.params[p.name] <= hi
        assert lo <= true[p.name] <= hi, (p.name, lo, hi, true[p.name])
        assert js["identifiable"][p.name]


def test_lab_replicates_widen_the_interval_by_the_refit_shift_they_cause():
    """Replicates whose nuisance moves the decay rate by N(0, 0.05): their one-step refit shifts
    have that spread, and the interval spans it (the basic bootstrap), much wider than the
    noise alone allows."""
    from thor_twin.calibration.intervals import ResidualProblem, least_squares_intervals, polish

    space = _space("a.k", "a.g")
    obj = Curves({"a.k": 1.7, "a.g": 1.25}, 0.005, seed=4)
    problem = ResidualProblem(obj, space, job=curve_residuals)
    u, _ = polish(problem, space.to_unit({"a.k": 1.6, "a.g": 1.3}))
    at = space.from_unit(u)
    rng = np.random.default_rng(9)
    reps = []
    for d in rng.normal(0.0, 0.05, 200):
        m, shifted = obj.model(at), obj.model({**at, "a.k": at["a.k"] + d})
        reps.append({c: m[c] - (shifted[c] + obj.data[c] - m[c]) for c in m})  # the twin at u minus a replicate
    plain = least_squares_intervals(problem, u)
    wide = least_squares_intervals(problem, u, replicates=reps)
    assert wide["lab_shift_sd"][0] * 3.5 == pytest.approx(0.05, rel=0.2)
    assert wide["width"][0] * 3.5 == pytest.approx(2 * 1.96 * 0.05, rel=0.25)
    assert wide["width"][0] > 5 * plain["width"][0]
    assert plain["lab_shift_sd"] is None


def test_calibrate_refuses_too_few_lab_draws():
    from thor_twin.calibration.protocol import calibrate

    for bad in (5, -1, 2.5, True):
        with pytest.raises(ConfigError, match="lab draws"):
            calibrate([], None, lab_draws=bad)


def test_lab_replicates_of_the_twin_are_residuals_of_the_fit_units():
    """A twin-made lab replicate (whole lab nuisance, its own measured rig input) gives
    residuals on the same (test, channel) units as the fit, reproducible from its seed, and
    larger than those of sensor noise alone."""
    from thor_twin.calibration.intervals import lab_replicate_job, residual_job
    from thor_twin.calibration.objective import ReplayObjective
    from thor_twin.calibration.recovery import RECOVERY_TRUE, lab_record
    from thor_twin.calibration.space import space_from_args

    space = space_from_args(["oc_joint.stiffness_scale:0.3:2.0"])
    rec = lab_record("hia_8g_70ms", RECOVERY_TRUE, noise=True, seed=5)
    obj = ReplayObjective([rec], space=space, metric="cora",
                          params={k: v for k, v in RECOVERY_TRUE.items() if k not in space.names})
    at = {"oc_joint.stiffness_scale": RECOVERY_TRUE["oc_joint.stiffness_scale"]}
    own = residual_job(obj, at)
    rep = lab_replicate_job(obj, (at, 10**9 + 1))
    assert set(rep) == set(own) and len(own) > 10
    again = lab_replicate_job(obj, (at, 10**9 + 1))
    assert all(np.array_equal(rep[k], again[k]) for k in rep)
    louder = [np.sqrt(np.mean(rep[k] ** 2)) > np.sqrt(np.mean(own[k] ** 2)) for k in own]
    assert np.mean(louder) > 0.8


def _shifted_replicate(objective, values, seeds):
    """A noise-free replicate of the Curves data at ``values`` whose nuisance moves the decay rate
    by ``seeds[0] / 1000`` (the refit shift it causes is known exactly)."""
    import copy

    rep = copy.copy(objective)
    rep.data = objective.model({**values, "a.k": values["a.k"] + seeds[0] / 1000.0})
    return rep


def test_lab_refit_follows_a_nonlinear_shift_that_one_step_misses():
    """A replicate whose nuisance moves the decay rate by 0.6 (17 % of its range, where the
    exponential is far from linear): the Gauss-Newton refit with the fit's Jacobian ends within
    0.1 % of the range of the exact shift; the one-step shift is further off."""
    from thor_twin.calibration.intervals import (LAB_REFIT_STEPS, ResidualProblem, lab_refit_job,
                                                 polish)

    space = _space("a.k", "a.g")
    obj = Curves({"a.k": 1.7, "a.g": 1.25}, 0.002, seed=4)
    problem = ResidualProblem(obj, space, job=curve_residuals)
    u, _ = polish(problem, space.to_unit({"a.k": 1.6, "a.g": 1.3}))
    j = problem.jacobian(u, central=True)
    gain = -np.linalg.pinv(j.T @ j) @ j.T
    out = lab_refit_job(obj, (space, u, [600], gain, dict(problem.weights), LAB_REFIT_STEPS, curve_residuals,
                              _shifted_replicate))
    exact = 0.6 / 3.5
    assert out["shift"][0] == pytest.approx(exact, abs=1e-3)
    assert abs(out["shift"][1]) < 1e-3                       # the gain is not moved
    assert abs(out["linear"][0] - exact) > 3 * abs(out["shift"][0] - exact)
    assert out["evaluations"] == LAB_REFIT_STEPS + 1 and len(out["chi2"]) == LAB_REFIT_STEPS + 1
    assert out["chi2"][0] > 100 * min(out["chi2"][1:])


def test_lab_shifts_with_a_bias_move_the_interval_against_it():
    """Refit shifts of mean +0.08 and SD 0.02 (unit cube): the fit is biased upwards by the
    nuisance, so the interval is about u - 0.08 +- 1.96 x 0.02 and need not hold u + 0.08."""
    from thor_twin.calibration.intervals import ResidualProblem, least_squares_intervals, polish

    space = _space("a.k", "a.g")
    obj = Curves({"a.k": 1.7, "a.g": 1.25}, 0.002, seed=4)
    problem = ResidualProblem(obj, space, job=curve_residuals)
    u, _ = polish(problem, space.to_unit({"a.k": 1.6, "a.g": 1.3}))
    rng = np.random.default_rng(3)
    shifts = np.column_stack([rng.normal(0.08, 0.02, 400), np.zeros(400)])
    iv = least_squares_intervals(problem, u, shifts=shifts)
    assert iv["lab_bias"][0] == pytest.approx(0.08, abs=0.005)
    assert iv["lab_spread"][0] == pytest.approx(0.02, rel=0.15)
    assert iv["lo"][0] == pytest.approx(u[0] - 0.08 - 1.96 * 0.02, abs=0.01)
    assert iv["hi"][0] < u[0] + 0.01          # u itself is held (the reported value), u + 0.08 is not
    assert iv["hi"][0] >= u[0]
    assert iv["noise_hi"][0] - iv["noise_lo"][0] < 0.01


def test_converged_intervals_with_lab_draws_report_their_cost_and_bias():
    """calibrate's path with lab replicates on the Curves objective: every replicate is refitted,
    the cost (residual evaluations) is counted, the bias and spread are reported per parameter,
    and a parameter the nuisance moves by far more than 20 % of its range is not identifiable."""
    from thor_twin.calibration.intervals import LAB_REFIT_STEPS, converged_intervals
    from thor_twin.calibration.objective import fit

    space = _space("a.k", "a.g")
    obj = Curves({"a.k": 1.7, "a.g": 1.25}, 0.002, seed=4)
    f = fit(obj, space, budget=40, seed=0)
    res = converged_intervals(obj, space, f, job=curve_residuals, lab_draws=20, seed=1,
                              replicate=_spread_replicate)
    pol = res["polish"]
    assert pol["lab_residual_evaluations"] == 20 * (LAB_REFIT_STEPS + 1)
    assert len(pol["lab_shifts"]) == len(pol["lab_linear_shifts"]) == 20
    k, g = res["uncertainty"]["a.k"], res["uncertainty"]["a.g"]
    assert k["lab_spread"] > 0.1 and not k["identifiable"]
    assert abs(g["lab_bias"]) < 0.01 and g["identifiable"]
    assert k["interval"][0] < 1.7 - 0.7 and k["interval"][1] > 1.7 + 0.7     # about ±1.96 × 0.5
    assert k["noise_interval"][1] - k["noise_interval"][0] < 0.05
    assert g["interval"][1] - g["interval"][0] < 0.01
    level = pol["lab_chi2_threshold"]                 # the profile thresholds: large for a.k only
    assert level[0] > 1e4 and level[1] < 100
    # noise-free replicates refit to below the noisy data's chi2: consistent, ratio far below 1
    assert pol["lab_consistency"] >= 0.9 and pol["lab_chi2_ratio"] < 0.1
    assert len(pol["lab_chi2_replicates"]) == 20


def _spread_replicate(objective, values, seeds):
    """A replicate whose nuisance moves the decay rate by N(0, 0.5) drawn from its seed."""
    shift = 0.5 * np.random.default_rng(seeds[0]).standard_normal()
    return _shifted_replicate(objective, values, [1000.0 * shift])
