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
from bench_diagnosis import machine  # noqa: E402  (one description of the machine for all benchmarks)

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
    path = REPO / "docs" / "BENCHMARKS.md"
    text = path.read_text()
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
    block = "\n".join(lines).rstrip() + "\n"
    if SECTION in text:
        start = text.index(SECTION)
        nxt = text.find("\n## ", start + len(SECTION))
        text = text[:start] + block + (text[nxt:] if nxt >= 0 else "")
    else:
        text = text.rstrip() + "\n\n" + block
    path.write_text(text)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--recovery", action="store_true")
    ap.add_argument("--noise", action="store_true", help="recovery also with the lab's sensor noise")
    ap.add_argument("--sobol", action="store_true")
    ap.add_argument("--posture", action="store_true")
    ap.add_argument("--write-docs", action="store_true")
    args = ap.parse_args()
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
