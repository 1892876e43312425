"""Calibration and sensitivity benchmarks (issue 6). Not collected by pytest; run by path:

    .venv/bin/python tests/benchmarks/bench_calibration.py [--recovery] [--sobol] [--posture]
                                                          [--write-docs]

- recovery: lab data (synthetic: the twin with known, non-nominal values of 4 calibration
  parameters, ideal sensors or the lab's sensor noise) on the calibration pulses; calibrate the 4
  parameters with CMA-ES, budget 300 evaluations; error of each recovered value in % of its
  range, total rating on the calibration tests and on a held-out pulse; wall time.
- sobol: Sobol indices of 4 factors, N = 1024 (N·(4 + 2) = 6144 runs + nominal); wall time.
- posture: the reference study's posture study (Latin hypercube, 20 configurations, head pitch
  -5..+5 deg, thorax pitch 0..5 deg) on the spinal validation pulse and the drop tests; prints
  the numbers (percent changes, R²) and, with --write-docs, writes the reports into
  docs/figures/calibration/ (no doc table is written).

--write-docs replaces this benchmark's section of docs/BENCHMARKS.md (recovery and Sobol; the
command line written there is the one that ran).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))
os.environ.setdefault("THOR_TWIN_PROGRESS", "0")

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_diagnosis import machine, write_section  # noqa: E402  (one machine description, one section writer)

from thor_twin.calibration.recovery import RECOVERY_TRUE, recovery_case  # noqa: E402

SECTION = "## Calibration and sensitivity (issue 6)"
POSTURE_TESTS = ("vdt_10g_40ms", "drop_trapezoid_a", "drop_trapezoid_b", "drop_halfsine_orion")
POSTURE_FACTORS = ("test.posture.head_pitch_deg:-5:5", "test.posture.thorax_pitch_deg:0:5")


def bench_recovery(noise: bool, budget: int = 300) -> dict:
    from thor_twin.calibration.campaign import Campaign
    from thor_twin.calibration.protocol import calibrate

    t0 = time.perf_counter()
    cal, val, space = recovery_case(noise=noise)
    t_data = time.perf_counter() - t0
    t0 = time.perf_counter()
    with Campaign() as campaign:
        res = calibrate(cal, space, val, metric="cora", optimizer="cmaes", budget=budget, seed=0,
                        campaign=campaign)
        where = campaign.where
    wall = time.perf_counter() - t0
    err = {p.name: 100 * abs(res.params[p.name] - RECOVERY_TRUE[p.name]) / p.span for p in space}
    evals = sum(s.fit.evaluations for s in res.stages)
    return {"noise": noise, "budget": budget, "evaluations": evals,
            "simulations": evals * len(cal) + 2 * (len(cal) + len(val)),
            "wall_s": wall, "data_s": t_data, "where": where, "true": RECOVERY_TRUE,
            "found": res.params, "error_pct_of_range": err, "max_error_pct": max(err.values()),
            "score_before": res.before.total, "score_after": res.after.total,
            "validation_before": res.validation_before.total, "validation_after": res.validation_after.total,
            "calibration_tests": [r.name for r in cal], "validation_tests": [r.name for r in val]}


def bench_intervals(truths: int, budget: int = 300, nuisance: bool = True, truth_base: int | None = None,
                    lab_draws: int = 0) -> dict:
    """Issue 11: the 95 % intervals and identifiable flags of calibrate on the recovery case with
    the whole lab nuisance (simulate(lab=True)) or the sensor noise only, at ``truths`` hidden
    truths: seeds 0 .. truths-1 (seed 0 = RECOVERY_TRUE, others drawn), or with ``truth_base``
    seeds truth_base+1 .. truth_base+truths, all drawn (truths no development run saw; the lab
    noise seeds follow the truth seed). Coverage = share of parameters whose interval holds the
    truth; a parameter off by more than 5 % of its range must be flagged or covered."""
    from thor_twin.calibration.campaign import Campaign
    from thor_twin.calibration.protocol import calibrate
    from thor_twin.calibration.recovery import hidden_truth

    rows, t0 = [], time.perf_counter()
    with Campaign() as campaign:
        seeds = range(truths) if truth_base is None else range(truth_base + 1, truth_base + truths + 1)
        for k in seeds:
            true = hidden_truth(k)
            cal, val, space = recovery_case(true=true, nuisance=nuisance, noise=not nuisance, seed=k)
            t1 = time.perf_counter()
            res = calibrate(cal, space, val, metric="cora", optimizer="cmaes", budget=budget, seed=0,
                            campaign=campaign, lab_draws=lab_draws)
            true_score = calibrate_score(cal, space, true, campaign)
            st = res.stages[0]
            for p in space:
                lo, hi = res.intervals[p.name]
                err = 100 * abs(res.params[p.name] - true[p.name]) / p.span
                covered = lo <= true[p.name] <= hi
                row = {"truth_seed": k, "param": p.name, "true": true[p.name], "found": res.params[p.name],
                       "interval": [lo, hi], "width_pct": 100 * res.uncertainty[p.name]["width"],
                       "identifiable": res.identifiable[p.name], "covered": covered, "error_pct": err,
                       "off_5pct_flagged_or_covered": (err <= 5) or covered or not res.identifiable[p.name],
                       "score_after": res.after.total, "score_true": true_score, "wall_s": time.perf_counter() - t1,
                       "optimizer_value": st.fit.values[p.name], "score_optimizer": st.fit.score,
                       "optimizer_error_pct": 100 * abs(st.fit.values[p.name] - true[p.name]) / p.span,
                       "polished": bool(st.polish.get("adopted")),
                       "residual_evaluations": st.polish.get("residual_evaluations"),
                       "sigma_pct": 100 * res.uncertainty[p.name]["sigma"],
                       "noise_interval": res.uncertainty[p.name].get("noise_interval"),
                       "lab_bias_pct": _pct(res.uncertainty[p.name].get("lab_bias")),
                       "lab_spread_pct": _pct(res.uncertainty[p.name].get("lab_spread")),
                       "lab_residual_evaluations": st.polish.get("lab_residual_evaluations"),
                       "lab_refit_converged": st.polish.get("lab_refit_converged"),
                       "one_step_interval": _one_step_interval(res, st, space, p),
                       "max_abs_correlation": max([abs(c) for c in res.uncertainty[p.name]["correlation"].values()],
                                                  default=0.0)}
                one = row["one_step_interval"]
                row["one_step_covered"] = None if one is None else bool(one[0] <= true[p.name] <= one[1])
                rows.append(row)
                print(json.dumps(row), flush=True)
        where = campaign.where
    cov = sum(r["covered"] for r in rows) / len(rows)
    ok5 = all(r["off_5pct_flagged_or_covered"] for r in rows)
    one = [r["one_step_covered"] for r in rows if r["one_step_covered"] is not None]
    return {"rows": rows, "coverage": cov, "off_by_5pct_rule": ok5,
            "coverage_one_step": (sum(one) / len(one)) if one else None,
            "flagged": sum(not r["identifiable"] for r in rows),
            "off_5pct": sum(r["error_pct"] > 5 for r in rows), "wall_s": time.perf_counter() - t0,
            "truths": truths, "truth_seeds": list(seeds), "budget": budget, "where": where, "nuisance": nuisance,
            "synthetic": True, "interval_method": res.uncertainty_note, "lab_draws": lab_draws,
            "lab_method": res.stages[0].polish.get("lab_method", "")}


def _pct(x):
    return None if x is None else 100 * x


def _one_step_interval(res, st, space, p):
    """The interval that the one-step (linear) refit shifts of the same replicates would give (the
    method before the Gauss-Newton refits; same rule: noise interval joined with the polished value
    minus the shifts' 2.5-97.5 % quantiles and mean +- 1.96 SD), in the parameter's units; None
    without lab draws."""
    import numpy as np

    from thor_twin.calibration.intervals import LEVEL, Z

    lin = st.polish.get("lab_linear_shifts")
    if not lin:
        return None
    i = space.names.index(p.name)
    d = np.array(lin)[:, i]
    u = space.to_unit(st.polish["values_polished"])[i]
    q_lo, q_hi = np.quantile(d, [(1 - LEVEL) / 2, (1 + LEVEL) / 2])
    m, sd = d.mean(), d.std(ddof=1)
    lo_u, hi_u = u - max(q_hi, m + Z * sd), u - min(q_lo, m - Z * sd)
    nlo, nhi = res.uncertainty[p.name]["noise_interval"]
    return [min(nlo, p.at(float(np.clip(lo_u, 0, 1)))), max(nhi, p.at(float(np.clip(hi_u, 0, 1))))]


def calibrate_score(cal, space, values, campaign) -> float:
    """Total CORA of the calibration tests at ``values`` (the score of the true values)."""
    from thor_twin.calibration.objective import ReplayObjective, evaluate_points

    return float(evaluate_points(ReplayObjective(cal, space=space, metric="cora"), [dict(values)], campaign)[0].total)


INTERVAL_SECTION = "## Calibration intervals (issue 11)"


def write_intervals(r: dict) -> None:
    stamp = subprocess.run(["date"], capture_output=True, text=True).stdout.strip()
    niced = f"nice -n {os.nice(0)} " if os.nice(0) > 0 else ""
    lines = [INTERVAL_SECTION, "", f"Measured {stamp} on {machine()}, load average {os.getloadavg()[0]:.1f} at the end.",
             f"Command: `{niced}.venv/bin/python tests/benchmarks/bench_calibration.py {' '.join(sys.argv[1:])}`.",
             "Synthetic lab data: the twin at hidden true values of the 4 recovery parameters with "
             + ("the whole lab nuisance of `simulate(lab=True, seed)`" if r["nuisance"] else
                "the lab's sensor noise (the recovery benchmark's)")
             + " on vdt_10g_70ms and hia_8g_70ms; CMA-ES on CORA, budget "
             f"{r['budget']}; truth seeds {', '.join(map(str, r['truth_seeds']))} (seed 0 = the recovery benchmark's "
             "values, others drawn uniformly in 10-90 % of each range). "
             f"{len(r['rows'])} parameter cases, {r['wall_s']:.0f} s.", "",
             f"Coverage of the 95 % intervals: **{r['coverage'] * 100:.0f} %** (target >= 90 %); every parameter "
             f"off by more than 5 % of its range flagged or covered: **{'yes' if r['off_by_5pct_rule'] else 'no'}**.",
             f"Method: {r.get('interval_method', '')}." + (f" Lab part: {r['lab_method']}." if r.get("lab_method") else ""),
             "", "| truth | parameter | true | CMA-ES best (error % of range) | found | error (% of range) | "
             "95 % interval | width (% of range) | identifiable | covered | CORA CMA-ES / found / true |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for x in r["rows"]:
        lines.append(f"| {x['truth_seed']} | {x['param']} | {x['true']:.6g} | {x['optimizer_value']:.6g} "
                     f"({x['optimizer_error_pct']:.2f}) | {x['found']:.6g} | {x['error_pct']:.4f} | "
                     f"[{x['interval'][0]:.6g}, {x['interval'][1]:.6g}] | {x['width_pct']:.4f} | "
                     f"{'yes' if x['identifiable'] else 'NO'} | {'yes' if x['covered'] else '**no**'} | "
                     f"{x['score_optimizer']:.6f} / {x['score_after']:.6f} / {x['score_true']:.6f} |")
    write_section("\n".join(lines).rstrip() + "\n\n", INTERVAL_SECTION)


def bench_sobol(n: int = 1024) -> dict:
    from thor_twin.calibration.campaign import Campaign
    from thor_twin.calibration.sensitivity import run_sensitivity
    from thor_twin.calibration.space import space_from_args

    space = space_from_args(["pelvis_flesh.qs_scale", "lfj.loading_scale", "test.posture.head_pitch_deg:-5:5",
                             "test.posture.thorax_pitch_deg:0:5"])
    outputs = ["HIC15", "lumbar_load", "BC", "Nij", "peak:11LUSP0000THFOZ0"]
    t0 = time.perf_counter()
    with Campaign() as campaign:
        res = run_sensitivity("vdt_10g_40ms", space, outputs, method="sobol", n=n, seed=0, campaign=campaign)
        where = campaign.where
    wall = time.perf_counter() - t0
    return {"n": n, "runs": len(res.x) + 1, "wall_s": wall, "where": where, "factors": space.names,
            "outputs": outputs, "ST": {o: res.indices[o].get("ST") for o in outputs},
            "S1": {o: res.indices[o].get("S1") for o in outputs}}


def bench_posture(write_docs: bool) -> dict:
    out = {}
    figdir = REPO / "docs" / "figures" / "calibration"
    for test in POSTURE_TESTS:
        with tempfile.TemporaryDirectory() as tmp:
            js = Path(tmp) / "posture.json"
            cmd = [sys.executable, "-m", "thor_twin", "sensitivity", "--test", test, "--factors", *POSTURE_FACTORS,
                   "--outputs", "HIC15", "lumbar_load", "--method", "lhs", "--n", "20", "--seed", "0",
                   "--no-cache", "--json", str(js)]
            if write_docs:
                cmd += ["--report", str(figdir / f"posture_{test}"), "--overwrite"]
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, cwd=REPO)
            data = json.loads(js.read_text())
            out[test] = {"wall_s": time.perf_counter() - t0, "percent_changes": data["percent_changes"],
                         "baseline": data["baseline"], "r2": {k: v["r2"] for k, v in data["surfaces"].items()}}
    return out


def write_benchmarks(results: dict) -> None:
    stamp = subprocess.run(["date"], capture_output=True, text=True).stdout.strip()
    niced = f"nice -n {os.nice(0)} " if os.nice(0) > 0 else ""
    lines = [SECTION, "", f"Measured {stamp} on {machine()}.",
             f"Command: `{niced}.venv/bin/python tests/benchmarks/bench_calibration.py {' '.join(sys.argv[1:])}`.", ""]
    for r in results.get("recovery", []):
        lines += [f"**Parameter recovery** ({'lab sensor noise' if r['noise'] else 'ideal sensors'}; synthetic "
                  f"lab data made by the twin itself): CMA-ES, budget {r['budget']} evaluations "
                  f"({r['evaluations']} used; about {r['simulations']} simulations, counted as evaluations × "
                  f"{len(r['calibration_tests'])} calibration tests + the before/after ratings), {r['where']}: "
                  f"**{r['wall_s']:.1f} s** wall (target ≤ 120 s).", "",
                  "| parameter | true | found | error (% of range) |", "|---|---|---|---|"]
        for k, v in r["true"].items():
            lines.append(f"| {k} | {v:.4g} | {r['found'][k]:.4g} | {r['error_pct_of_range'][k]:.2f} |")
        lines += ["", f"Total CORA rating, calibration tests ({', '.join(r['calibration_tests'])}): "
                      f"{r['score_before']:.4f} → **{r['score_after']:.4f}** (target ≥ 0.99); held-out "
                      f"({', '.join(r['validation_tests'])}): {r['validation_before']:.4f} → "
                      f"**{r['validation_after']:.4f}** (target ≥ 0.97).", ""]
    s = results.get("sobol")
    if s:
        lines += [f"**Sobol indices**, {len(s['factors'])} factors ({', '.join(s['factors'])}), N = {s['n']}: "
                  f"{s['runs']} runs of vdt_10g_40ms with outputs {', '.join(s['outputs'])}, {s['where']}: "
                  f"**{s['wall_s']:.1f} s** wall (target ≤ 300 s).", ""]
    write_section("\n".join(lines).rstrip() + "\n\n", SECTION)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--recovery", action="store_true")
    ap.add_argument("--noise", action="store_true", help="recovery also with the lab's sensor noise")
    ap.add_argument("--sobol", action="store_true")
    ap.add_argument("--posture", action="store_true")
    ap.add_argument("--write-docs", action="store_true")
    ap.add_argument("--intervals", type=int, default=0, metavar="TRUTHS",
                    help="issue 11: intervals and identifiable flags at TRUTHS hidden truths, lab nuisance")
    ap.add_argument("--sensor-noise-only", action="store_true",
                    help="--intervals: the recovery benchmark's sensor noise instead of the whole lab nuisance")
    ap.add_argument("--truth-base", type=int, default=None, metavar="B",
                    help="--intervals: truth seeds B+1 .. B+TRUTHS (fixed before the run) instead of 0 .. TRUTHS-1")
    ap.add_argument("--lab-draws", type=int, default=0, metavar="K",
                    help="--intervals: widen the intervals by K twin-made lab replicates (calibrate(lab_draws=K))")
    args = ap.parse_args()
    if args.truth_base is not None and not args.intervals:
        ap.error("--truth-base needs --intervals")
    if args.intervals:
        r = bench_intervals(args.intervals, nuisance=not args.sensor_noise_only, truth_base=args.truth_base,
                            lab_draws=args.lab_draws)
        print(json.dumps({k: v for k, v in r.items() if k != "rows"}, indent=1))
        if args.write_docs:
            from thor_twin.io.atomic import atomic_file

            out = REPO / "docs" / "figures" / "calibration" / (
                "intervals_sensor_noise.json" if args.sensor_noise_only else "intervals_lab_nuisance.json")
            out.parent.mkdir(parents=True, exist_ok=True)
            with atomic_file(out, overwrite=True) as fh:
                fh.write(json.dumps(r, indent=1))
            write_intervals(r)
        return 0
    if not (args.recovery or args.sobol or args.posture):
        args.recovery = args.sobol = True
    results: dict = {}
    if args.recovery:
        results["recovery"] = [bench_recovery(False)]
        if args.noise:
            results["recovery"].append(bench_recovery(True))
        for r in results["recovery"]:
            print(json.dumps({k: v for k, v in r.items()}, indent=1))
    if args.sobol:
        results["sobol"] = bench_sobol()
        print(json.dumps(results["sobol"], indent=1))
    if args.posture:
        results["posture"] = bench_posture(args.write_docs)
        print(json.dumps(results["posture"], indent=1))
    if args.write_docs and (args.recovery or args.sobol):
        write_benchmarks(results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
