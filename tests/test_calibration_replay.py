"""Calibration with the twin: the replay objective, parameter recovery on synthetic lab data,
Dask vs local, cached simulations, and the calibrate / sensitivity commands end to end.

Budgets are small here; the full acceptance runs (4 parameters, budget 300; Sobol N = 1024) are
in tests/benchmarks/bench_calibration.py."""
from __future__ import annotations

import json

import numpy as np
import pytest

from thor_twin.calibration.campaign import Campaign
from thor_twin.calibration.objective import ReplayObjective, fit, rated_channels
from thor_twin.calibration.protocol import calibrate
from thor_twin.calibration.recovery import lab_record
from thor_twin.calibration.space import space_from_args
from thor_twin.cli import main
from thor_twin.errors import InputDataError, UnknownNameError

TRUE = {"pelvis_flesh.qs_scale": 1.6, "lfj.loading_scale": 0.7}
SPACE_ARGS = ["pelvis_flesh.qs_scale:0.5:2.5", "lfj.loading_scale:0.4:2.0"]


@pytest.fixture(scope="module")
def lab_data():
    """Synthetic lab data: the twin with TRUE on a calibration and a held-out pulse."""
    return lab_record("vdt_10g_70ms", TRUE), lab_record("vdt_10g_40ms", TRUE)


def test_replay_scores_itself_one_and_penalises_a_change(lab_data):
    cal, _ = lab_data
    space = space_from_args(SPACE_ARGS)
    obj = ReplayObjective([cal], space=space, metric="cora")
    at_truth = obj.evaluate(TRUE)
    assert at_truth.total == pytest.approx(1.0, abs=1e-9)
    ts = at_truth.tests[cal.name]
    assert set(ts.channels) == set(rated_channels(cal))
    assert not any(c.startswith("10SLED") for c in ts.channels)
    assert all("components" in d for d in ts.channels.values())
    off = obj.evaluate({"pelvis_flesh.qs_scale": 1.0, "lfj.loading_scale": 1.0})
    assert off.total < 0.99
    assert obj.evaluate(TRUE) is at_truth  # memoised


@pytest.mark.slow
def test_recovery_small_budget(lab_data):
    """Two parameters from a spinal pulse, CMA-ES with 60 evaluations; validated on another pulse."""
    cal, val = lab_data
    space = space_from_args(SPACE_ARGS)
    with Campaign(workers=2) as c:
        res = calibrate([cal], space, [val], metric="cora", budget=60, seed=0, campaign=c)
    for p in space:
        assert abs(res.params[p.name] - TRUE[p.name]) <= 0.05 * p.span, (p.name, res.params)
    assert res.after.total >= 0.99 > res.before.total
    assert res.validation_after.total >= 0.97
    js = res.to_json()
    for key in ("params", "score_before", "score_after", "validation_score_before", "validation_score_after"):
        assert key in js


@pytest.mark.slow
def test_dask_cluster_gives_the_local_results(lab_data):
    from distributed import LocalCluster

    cal, _ = lab_data
    space = space_from_args(SPACE_ARGS)
    obj = ReplayObjective([cal], space=space, metric="cora")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster, Campaign(scheduler=cluster.scheduler_address) as c:
        on_dask = fit(obj, space, budget=17, seed=2, campaign=c)
    with Campaign(workers=2) as c:
        local = fit(ReplayObjective([cal], space=space, metric="cora"), space, budget=17, seed=2, campaign=c)
    assert on_dask.history == local.history


def test_cached_simulations_resume(tmp_path):
    runs = [{"test": "vdt_10g_40ms", "params": {"pelvis_flesh.qs_scale": s}} for s in (0.8, 1.2)]
    with Campaign(workers=1, cache=tmp_path) as c:
        first = c.simulate(runs)
        assert c.computed == 2
    with Campaign(workers=1, cache=tmp_path) as c:
        again = c.simulate(runs)
        assert c.computed == 0 and c.cache.hits == 2
    for a, b in zip(first, again):
        for code in a.channels:
            assert np.array_equal(a.channels[code], b.channels[code])


def test_outputs_equal_injury_summary(lab_data):
    from thor_twin.calibration.sensitivity import compute_outputs
    from thor_twin.injury import injury_summary

    rec, _ = lab_data
    names = ["HIC15", "HIC36", "BC", "lumbar_load", "Nij", "BrIC", "DRI"]
    full = injury_summary(rec)
    assert compute_outputs(rec, names) == {n: full[n]["value"] for n in names}
    for one in names:
        assert compute_outputs(rec, [one]) == {one: full[one]["value"]}
    fz = compute_outputs(rec, ["peak:11LUSP0000THFOZ0", "min:11LUSP0000THFOZ0"])
    assert fz["peak:11LUSP0000THFOZ0"] == pytest.approx(full["lumbar_load"]["value"]) == -fz["min:11LUSP0000THFOZ0"]


def test_objective_input_errors(lab_data):
    cal, _ = lab_data
    with pytest.raises(UnknownNameError, match="unknown metric"):
        ReplayObjective([cal], metric="r2")
    bare = lab_record("vdt_10g_40ms", {})
    bare.metadata.pop("test", None)
    bare.metadata.pop("test_spec", None)
    with pytest.raises(InputDataError, match="names no test"):
        ReplayObjective([bare])


@pytest.mark.slow
def test_calibrate_and_sensitivity_commands(lab_data, tmp_path, capsys):
    from thor_twin.io.bag import write_test_bag

    cal, val = lab_data
    write_test_bag(tmp_path / "cal", cal)
    write_test_bag(tmp_path / "val", val)
    js, rep = tmp_path / "cal.json", tmp_path / "report"
    stages = tmp_path / "stages.yaml"
    stages.write_text("stages:\n  - name: pelvis\n    tests: [cal]\n    params: ['pelvis_flesh.qs_scale:0.5:2.5']\n"
                      "  - name: lfj\n    params: ['lfj.loading_scale:0.4:2.0']\n")
    rc = main(["calibrate", "--tests", str(tmp_path / "cal"), "--validation", str(tmp_path / "val"),
               "--stages", str(stages), "--budget", "13", "--workers", "1",
               "--cache", str(tmp_path / "cache"), "--json", str(js), "--report", str(rep)])
    assert rc == 0, capsys.readouterr().err
    data = json.loads(js.read_text())
    assert data["score_after"] > data["score_before"]
    assert data["validation_score_after"] > data["validation_score_before"]
    assert [s["name"] for s in data["stages"]] == ["pelvis", "lfj"]
    assert data["stages"][1]["score_start"] == pytest.approx(data["stages"][0]["score_best"])
    assert abs(data["params"]["pelvis_flesh.qs_scale"] - 1.6) < abs(1.0 - 1.6)
    assert (rep / "index.html").is_file() and (rep / "convergence.png").is_file()
    assert "original" in (rep / "index.html").read_text()
    rc = main(["calibrate", "--tests", str(tmp_path / "cal"), "--params", "pelvis_flesh.qs_scal",
               "--no-cache"])
    assert rc == 2 and "did you mean pelvis_flesh.qs_scale" in capsys.readouterr().err
    rc = main(["calibrate", "--tests", str(tmp_path / "cal"), "--params", "pelvis_flesh.qs_scale",
               "--budget", "5", "--no-cache"])
    assert rc == 2 and "too small for cmaes" in capsys.readouterr().err

    sj = tmp_path / "s.json"
    rc = main(["sensitivity", "--test", "vdt_10g_40ms", "--factors", "test.posture.thorax_pitch_deg:0:5",
               "pelvis_flesh.qs_scale:0.5:2", "--outputs", "HIC15", "lumbar_load", "peak:11PELV0000THACZ0",
               "--method", "lhs", "--n", "8", "--workers", "1", "--no-cache", "--json", str(sj),
               "--report", str(tmp_path / "srep")])
    assert rc == 0, capsys.readouterr().err
    s = json.loads(sj.read_text())
    assert len(s["design"]) == 8 and set(s["percent_changes"]) == {"HIC15", "lumbar_load", "peak:11PELV0000THACZ0"}
    assert all(v > 0 for v in s["baseline"].values())
    assert (tmp_path / "srep" / "surface.png").is_file()


def test_report_overlays_filter_with_the_class_the_rating_applied(lab_data):
    """A test sampled at 2 kHz (the NBDL rate): CFC 1000 is not possible there, so the rating
    applies CFC 180 to both signals; the report's overlays draw that, instead of failing."""
    from thor_twin.calibration.report import channels_figure
    from thor_twin.rating import rate_tests
    from thor_twin.report.plots import display
    from thor_twin.signals import cfc_filter
    from thor_twin.testdata import TestRecord

    rec, _ = lab_data
    code = "11HEAD0000THACX0"
    slow = TestRecord("slow", rec.t[::5], metadata=dict(rec.metadata))
    slow.add(code, rec.values(code)[::5], rec.channels[code].unit)
    assert rate_tests(slow, slow, channels=[code]).channels[code].cfc == 180
    fig = channels_figure(slow, {"twin": slow}, {code: (1.0,)}, "2 kHz")
    drawn = fig.axes[0].lines[0].get_ydata()
    expect, _ = display(cfc_filter(slow.values(code), slow.dt, 180), slow.channels[code].unit)
    np.testing.assert_array_equal(drawn, expect)
