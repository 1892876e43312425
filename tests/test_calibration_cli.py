"""thor-twin calibrate / sensitivity: bad input is a clear error (exit 2, message), nothing
written."""
from __future__ import annotations

import pytest

from thor_twin.cli import main


def run(argv, capsys):
    rc = main(argv)
    return rc, capsys.readouterr().err


@pytest.mark.parametrize("factors, msg", [
    (["test.posture.head_pitch_deg:5:-5"], "inverted range 5:-5"),
    (["test.posture.head_pitch_deg:2:2"], "empty range"),
    (["test.posture.head_pitch_deg"], "give one as test.posture.head_pitch_deg:lo:hi"),
    (["test.wing_span:0:1"], "unknown test field test.wing_span"),
])
def test_sensitivity_bad_factors(factors, msg, capsys, tmp_path):
    out = tmp_path / "s.json"
    rc, err = run(["sensitivity", "--test", "vdt_10g_40ms", "--factors", *factors, "--outputs", "HIC15",
                   "--method", "lhs", "--n", "20", "--json", str(out), "--no-cache"], capsys)
    assert rc == 2 and msg in err and err.startswith("thor-twin sensitivity: error:")
    assert not out.exists()


def test_sensitivity_bad_n_and_outputs(capsys):
    base = ["sensitivity", "--test", "vdt_10g_40ms", "--factors", "test.posture.head_pitch_deg:-5:5",
            "test.posture.thorax_pitch_deg:0:5", "--no-cache"]
    rc, err = run(base + ["--outputs", "HIC15", "--method", "lhs", "--n", "4"], capsys)
    assert rc == 2 and "too small for a Latin hypercube" in err
    rc, err = run(base + ["--outputs", "HIC15", "--method", "sobol", "--n", "100"], capsys)
    assert rc == 2 and "power of two" in err
    rc, err = run(base + ["--outputs", "HIC99"], capsys)
    assert rc == 2 and "unknown output 'HIC99'" in err
    rc, err = run(["sensitivity", "--test", "vdt_99g", "--factors", "test.posture.head_pitch_deg:-5:5",
                   "--outputs", "HIC15", "--method", "lhs", "--n", "20", "--no-cache"], capsys)
    assert rc == 2 and "unknown test 'vdt_99g'" in err


def test_unreachable_scheduler(capsys):
    rc, err = run(["sensitivity", "--test", "vdt_10g_40ms", "--factors", "test.posture.head_pitch_deg:-5:5",
                   "test.posture.thorax_pitch_deg:0:5", "--outputs", "HIC15", "--method", "lhs", "--n", "20",
                   "--no-cache", "--scheduler", "tcp://127.0.0.1:9", "--timeout", "1"], capsys)
    assert rc == 2 and "cannot reach the Dask scheduler at tcp://127.0.0.1:9 within 1 s" in err


def test_calibrate_needs_parameters_and_existing_output(capsys, tmp_path):
    out = tmp_path / "exists.json"
    out.write_text("{}")
    rc, err = run(["calibrate", "--tests", str(tmp_path / "nobag"), "--params", "x", "--json", str(out)], capsys)
    assert rc == 2 and "exists; refusing to overwrite" in err and out.read_text() == "{}"
    rc, err = run(["calibrate", "--tests", str(tmp_path / "nobag")], capsys)
    assert rc == 2 and "name the parameters to calibrate" in err
    rc, err = run(["calibrate", "--tests", str(tmp_path / "nobag"), "--params", "x", "--stages", "s.yaml"], capsys)
    assert rc == 2 and "not both" in err


@pytest.mark.slow
def test_calibrate_with_lab_draws_reports_bias_spread_and_cost(capsys, tmp_path):
    """thor-twin calibrate --lab-draws on one twin-made lab test (whole lab nuisance, synthetic):
    the JSON keeps intervals / identifiable and adds the lab bias, spread and cost; the report's
    parameter table shows them."""
    import json

    from thor_twin.calibration.recovery import lab_record
    from thor_twin.io.bag import write_test_bag

    write_test_bag(tmp_path / "cal", lab_record("hia_8g_70ms", {"oc_joint.stiffness_scale": 0.8},
                                                nuisance=True, seed=7))
    js, rep = tmp_path / "cal.json", tmp_path / "report"
    rc, err = run(["calibrate", "--tests", str(tmp_path / "cal"), "--params", "oc_joint.stiffness_scale:0.3:2.0",
                   "--metric", "cora", "--budget", "13", "--lab-draws", "20", "--workers", "1", "--no-cache",
                   "--json", str(js), "--report", str(rep)], capsys)
    assert rc == 0, err
    data = json.loads(js.read_text())
    lo, hi = data["intervals"]["oc_joint.stiffness_scale"]
    assert lo <= data["params"]["oc_joint.stiffness_scale"] <= hi
    assert isinstance(data["identifiable"]["oc_joint.stiffness_scale"], bool)
    pol = data["stages"][0]["polish"]
    assert pol["lab_draws"] == 20 and pol["lab_residual_evaluations"] == 20 * (pol["lab_refit_steps"] + 1)
    assert len(pol["lab_shifts"]) == 20 and pol["lab_method"]
    one = pol["per_parameter"]["oc_joint.stiffness_scale"]
    nlo, nhi = one["noise_interval"]
    assert lo <= nlo <= nhi <= hi
    assert one["lab_spread"] > 0 and one["lab_bias"] is not None
    assert "lab bias / spread" in (rep / "index.html").read_text()
