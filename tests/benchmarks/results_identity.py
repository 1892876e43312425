"""Identical rating, injury, calibration and diagnosis results between this tree and a pinned
previous one (issue 14, the rating / calibration / diagnosis side).

    git worktree add --detach /tmp/shape_base_c <commit>
    nice .venv/bin/python tests/benchmarks/results_identity.py --baseline /tmp/shape_base_c

Runs, in a child process per tree (``sys.path`` and working folder at the tree, the tree's own
bags/reference and model files), a fixed set of command-line and library runs and writes each
result as JSON (keys sorted): ``thor-twin rate`` of three pairs of reference bags (ISO/TS 18571;
CORA; CORA 3.6 with equal weights), ``injury_summary`` of three bags for two dummies,
``thor-twin calibrate`` (one parameter, CORA, CMA-ES budget 13, seed 3, a validation test),
``thor-twin sensitivity`` (LHS of 4 points, six outputs), one diagnosis (2 calibration + 1
validation synthetic tests with helmet_mass withheld, 4 candidates, 1 worker, seed 5) with its
summary text, ``thor-twin biofidelity`` of the NBDL family (two channels; needs
../shared/data/nbdl_15g_frontal) and a two-case self-check (classes a and e). The JSON files are
then compared byte for byte. Left out, as wall-clock: ``timing_s``, ``seconds`` (and ``where``,
which names the campaign's workers); the biofidelity's ``volunteers`` folder is reduced to its
name. The baseline's outputs are kept in ``--cache`` (keyed by the baseline's commit). Exits 1 on
any difference.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PARTS = ("rate", "injury", "calib", "sens", "diag", "bio", "selfcheck")
TIMING_KEYS = ("timing_s", "seconds", "where")
BAGS = "bags/reference"


# ------------------------------------------------------------------ child side (either tree)
def _strip(o):
    if isinstance(o, dict):
        return {k: _strip(v) for k, v in o.items() if k not in TIMING_KEYS}
    if isinstance(o, list):
        return [_strip(v) for v in o]
    return o


def _child(tree: Path, out: Path, parts: list[str]) -> None:
    sys.path.insert(0, str(tree))
    os.chdir(tree)
    import thor_twin

    assert Path(thor_twin.__file__).resolve().is_relative_to(tree.resolve()), thor_twin.__file__
    from thor_twin.cli import main

    out.mkdir(parents=True, exist_ok=True)

    def dump(name, obj):
        (out / f"{name}.json").write_text(json.dumps(_strip(obj), indent=1, sort_keys=True, default=repr))

    def cli(name, argv):
        raw = out / f"{name}.raw.json"
        raw.unlink(missing_ok=True)
        rc = main(argv + ["--json", str(raw)])
        if rc != 0:
            raise SystemExit(f"{name}: thor-twin {argv[0]} exited {rc}")
        doc = json.loads(raw.read_text())
        raw.unlink()
        return doc

    if "rate" in parts:
        dump("rate_iso", cli("rate_iso", ["rate", f"{BAGS}/hia_6g_40ms_lab", f"{BAGS}/hia_8g_40ms_lab"]))
        dump("rate_cora", cli("rate_cora", ["rate", f"{BAGS}/vdt_6g_40ms_lab", f"{BAGS}/vdt_8g_70ms_lab",
                                            "--metric", "cora"]))
        dump("rate_cora36", cli("rate_cora36", ["rate", f"{BAGS}/drop_trapezoid_a_lab", f"{BAGS}/drop_trapezoid_b_lab",
                                                "--metric", "cora", "--cora-release", "3.6", "--weights", "equal"]))
    if "injury" in parts:
        from thor_twin.injury import injury_summary
        from thor_twin.io.bag import read_test_bag

        inj = {}
        for b in ("hia_10g_40ms_lab", "vdt_10g_100ms_lab", "drop_halfsine_orion_lab"):
            r = read_test_bag(f"{BAGS}/{b}")
            inj[b] = {"THOR": injury_summary(r), "Hybrid3-50M": injury_summary(r, dummy="Hybrid3-50M")}
        dump("injury", inj)
    if "calib" in parts:
        dump("calibrate", cli("calibrate", [
            "calibrate", "--tests", f"{BAGS}/hia_6g_40ms_lab", "--validation", f"{BAGS}/vdt_6g_40ms_lab",
            "--params", "oc_joint.stiffness_scale", "--budget", "13", "--seed", "3", "--no-cache",
            "--workers", "1", "--metric", "cora"]))
    if "sens" in parts:
        dump("sensitivity", cli("sensitivity", [
            "sensitivity", "--test", "vdt_10g_40ms", "--factors", "neck.puck_stiffness_scale:0.8:1.2",
            "--outputs", "HIC15", "lumbar_load", "BC", "Nij", "DRI", "peak:11LUSP0000THFOZ0",
            "--method", "lhs", "--n", "4", "--seed", "2", "--no-cache", "--workers", "1"]))
    if "diag" in parts:
        from thor_twin.diagnosis import diagnose
        from thor_twin.diagnosis.selfcheck import make_case

        cal, val, _, _, _ = make_case("helmet_mass", 1, cal_pulses=("hia_12g_70ms", "vdt_12g_70ms"),
                                      val_pulses=("hia_12g_40ms",))
        d = diagnose(cal, val, candidates=["helmet_mass", "channel_gain", "calibration:oc_joint.stiffness_scale",
                                           "model:neck.cable_preload"],
                     workers=1, refine_top=2, max_steps=2, seed=5)
        dump("diagnosis", json.loads(d.dumps()))
        dump("diagnosis_summary", {"summary": d.summary(), "simulations": d.simulations})
    if "bio" in parts:
        from thor_twin.io.nbdl import import_nbdl

        runs = out / "nbdl_runs"
        shutil.rmtree(runs, ignore_errors=True)
        family = import_nbdl(ROOT.parent / "shared" / "data" / "nbdl_15g_frontal", runs)
        doc = cli("biofidelity", ["biofidelity", "--volunteers", str(family),
                                  "--channels", "11HEAD0000HMACX0", "11HEAD0000HMAAY0"])
        doc["volunteers"] = Path(doc["volunteers"]).name  # the output folder differs per tree
        dump("biofidelity", doc)
        shutil.rmtree(runs, ignore_errors=True)
    if "selfcheck" in parts:
        from thor_twin.diagnosis.selfcheck import self_check

        sc = self_check(effects=["channel_gain"], seeds=1, null_cases=1, candidates=["channel_gain", "time_zero_offset"],
                        workers=1, classes=["a", "e"], max_steps=1)
        dump("selfcheck", sc.to_json())
        dump("selfcheck_text", {"summary": sc.summary(), "confusion": sc.confusion_markdown()})


# ------------------------------------------------------------------ parent side
def _run(tree: Path, out: Path, parts) -> None:
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run([sys.executable, __file__, "--child", str(tree), str(out), ",".join(parts)], check=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--baseline", type=Path, help="worktree of the previous commit")
    ap.add_argument("--parts", nargs="+", choices=PARTS, default=list(PARTS))
    ap.add_argument("--cache", type=Path, default=Path("/tmp/results_identity_cache"),
                    help="baseline outputs, per baseline commit (default %(default)s)")
    ap.add_argument("--child", nargs=3, metavar=("TREE", "OUT", "PARTS"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        _child(Path(args.child[0]), Path(args.child[1]), args.child[2].split(","))
        return 0
    if args.baseline is None:
        ap.error("--baseline DIR is required")
    commit = subprocess.run(["git", "-C", str(args.baseline), "rev-parse", "HEAD"], capture_output=True,
                            text=True, check=True).stdout.strip()
    base_out = args.cache / commit
    missing = [p for p in args.parts if not (base_out / f".done_{p}").exists()]
    if missing:
        tmp = args.cache / f"{commit}.partial"
        _run(args.baseline.resolve(), tmp, missing)
        base_out.mkdir(parents=True, exist_ok=True)
        for f in tmp.glob("*.json"):
            shutil.move(str(f), base_out / f.name)
        for p in missing:
            (base_out / f".done_{p}").touch()
        shutil.rmtree(tmp, ignore_errors=True)
    here = args.cache / "this_tree"
    _run(ROOT, here, args.parts)
    differ = 0
    for f in sorted(here.glob("*.json")):
        same = (base_out / f.name).is_file() and (base_out / f.name).read_bytes() == f.read_bytes()
        differ += not same
        print(f"{'IDENTICAL' if same else 'DIFFER   '} {f.name}")
    print(f"{differ} of {len(list(here.glob('*.json')))} differ (baseline {commit[:10]})")
    return 1 if differ else 0


if __name__ == "__main__":
    raise SystemExit(main())
