"""Bit-identity of the solver's outputs between this tree and a pinned previous one (issue 14).

    git worktree add --detach /tmp/shape_base <commit>
    nice .venv/bin/python tests/benchmarks/solver_identity.py --baseline /tmp/shape_base

Runs the same fixed list of simulations (every rig, lab, model and sensor effects, 1-D and
meshed cushion, nbdl volunteer and synthetic T1 input, streaming in blocks, ``channels=``,
``dt=``, another output rate, simulate_many forked and batched, simulate_batch cold and warm,
one instability message) in a child process per tree, both on the baseline's model file, and
compares every output array with ``np.array_equal`` (bitwise with NaN equal, same dtype and
shape) and every other output (units, metadata, drawing, error text) for equality. The baseline's
outputs are kept in ``--cache`` (keyed by the baseline's commit) so that reruns only run this
tree. Exits 1 on any difference.
"""
from __future__ import annotations

import argparse
import json
import os
import pickle
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHARED_NBDL = ROOT.parent / "shared" / "data" / "nbdl_15g_frontal"
MESHED = {"cushion": True, "cushion_model": "meshed"}
MODEL_EFFECTS = {"pelvis_foam_rate": {}, "neck_damping": {}, "spine_damping": {}, "seat_friction": {},
                 "belt_slack": {}, "posture": {}, "helmet_mass": {}}


# ------------------------------------------------------------------ child side (either tree)
def _flatten(tag: str, res, out: dict) -> None:
    import numpy as np

    out[f"{tag}/t"] = res.t
    for code, v in res.channels.items():
        out[f"{tag}/ch/{code}"] = v
    for code, v in (res.truth or {}).items():
        out[f"{tag}/truth/{code}"] = v
    for k, v in res.energy.items():
        out[f"{tag}/energy/{k}"] = v
    for k, v in res.bodies.items():
        out[f"{tag}/body/{k}"] = v
    out[f"{tag}/energy_balance_error"] = np.array(res.energy_balance_error)
    out[f"{tag}/units"] = json.dumps(res.units, sort_keys=True)
    out[f"{tag}/metadata"] = json.dumps(res.metadata, sort_keys=True, default=str)
    out[f"{tag}/geometry"] = json.dumps(res.geometry, sort_keys=True, default=str)


def _runs():
    """(tag, callable returning a SimulationResult or a list of them) in a fixed order."""
    import numpy as np

    from thor_twin.pulses import get_test, sled_input
    from thor_twin.solver import SolverSession, simulate, simulate_batch, simulate_many

    runs = [(name, lambda name=name: simulate(name)) for name in (
        "vdt_10g_40ms", "hia_8g_100ms", "drop_trapezoid_b", "cfr25_562_down", "neck_pendulum_flexion")]
    if SHARED_NBDL.is_dir():
        from thor_twin.io.nbdl import read_nbdl

        vol = read_nbdl(SHARED_NBDL)[0]
        runs.append(("nbdl_volunteer", lambda: simulate("nbdl_15g_frontal", input=vol)))
        runs.append(("nbdl_volunteer_helmet", lambda: simulate("nbdl_15g_frontal", input=vol, duration=0.1,
                                                               effects=["helmet_mass"])))

    def nbdl_synthetic():
        from thor_twin.io.nbdl import INPUT_CODES

        t = np.arange(801) / 10_000
        data = {"t": t, **{c: 0.02 * np.sin(40 * t) * (k + 1) for k, c in enumerate(INPUT_CODES)},
                "10SLED000000ACX0": -50 * np.sin(30 * t)}
        return simulate("nbdl_15g_frontal", input=data, duration=0.08)

    def streamed():
        spec = get_test("vdt_10g_40ms")
        _, ch = sled_input(spec, 10_000)
        sess = SolverSession(spec)
        n = len(next(iter(ch.values())))
        a = 0
        for size in (1, 7, 13, 250, 999):
            sess.step({k: v[a:a + size] for k, v in ch.items()})
            a += size
        sess.step({k: v[a:] for k, v in ch.items()})
        assert a < n
        return sess.finish()

    def instability():
        from thor_twin.errors import InstabilityError

        spec = get_test("vdt_10g_40ms").with_(seat=MESHED)
        _, ch = sled_input(spec, 10_000)
        sess = SolverSession(spec)
        sess.step({c: v[:5] for c, v in ch.items()})
        sess.q[sess.asm.body("cushion_node_5_2"), 1] -= 0.03
        try:
            sess.step({c: v[5:10] for c, v in ch.items()})
        except InstabilityError as exc:
            return str(exc)
        return "no instability"

    p1 = {"pelvis_flesh.qs_scale": 1.1, "neck.puck_stiffness_scale": 0.9}
    variants = [{"ufj.loading_scale": 0.9}, {"ufj.loading_scale": 1.1, "neck.cable_friction": 0.2}, {}]
    runs += [
        ("nbdl_synthetic_sled", nbdl_synthetic),
        ("vdt_lab", lambda: simulate("vdt_10g_40ms", lab=True, seed=3)),
        ("hia_lab", lambda: simulate("hia_8g_100ms", lab=True, seed=11, duration=0.12)),
        ("vdt_model_effects", lambda: simulate("vdt_10g_40ms", effects=MODEL_EFFECTS)),
        ("vdt_sensor_effects", lambda: simulate("vdt_10g_40ms", seed=5, effects={
            "sensor_mount_resonance": "random", "time_zero_offset": {}, "channel_gain": {}})),
        ("vdt_cushion_1d", lambda: simulate("vdt_10g_40ms", effects=["seat_cushion"])),
        ("vdt_cushion_meshed", lambda: simulate(get_test("vdt_10g_40ms").with_(seat=MESHED), duration=0.06)),
        ("hia_cushion_meshed", lambda: simulate(get_test("hia_8g_40ms").with_(seat=MESHED), duration=0.05)),
        ("vdt_streamed", streamed),
        ("vdt_params", lambda: simulate("vdt_10g_40ms", params=p1)),
        ("vdt_params_warm", lambda: simulate("vdt_10g_40ms", params=p1, warm_start=True)),
        ("vdt_channels", lambda: simulate("vdt_10g_40ms", channels=["11HEAD0000THACZ0", "11LUSP0000THFOZ0",
                                                                     "11CHST0000THDSX0"])),
        ("vdt_dt", lambda: simulate("vdt_12g_70ms", dt=2e-5, duration=0.1)),
        ("hia_rate5k", lambda: simulate("hia_10g_70ms", output_rate=5000)),
        ("many_batched", lambda: simulate_many([dict(test="vdt_8g_70ms", params=p, duration=0.1)
                                                for p in variants], workers=2)),
        ("many_forked", lambda: simulate_many([dict(test="hia_6g_40ms", duration=0.08),
                                               dict(test="drop_halfsine_orion", duration=0.08),
                                               dict(test="neck_pendulum_flexion", duration=0.08)],
                                              workers=2)),
        ("batch_warm", lambda: simulate_batch("hia_12g_40ms", params=variants, warm_start=True,
                                              duration=0.1, threads=1)),
        ("batch_effects_seeds", lambda: simulate_batch("vdt_6g_40ms", effects=[None, ["belt_slack"], None],
                                                       seeds=[1, 2, 3], lab=True, duration=0.1, threads=2)),
        ("instability_message", instability),
    ]
    return runs


def child(out_path: str) -> None:
    out: dict = {}
    for tag, run in _runs():
        res = run()
        if isinstance(res, str):
            out[f"{tag}/message"] = res
        elif isinstance(res, list):
            for i, r in enumerate(res):
                _flatten(f"{tag}[{i}]", r, out)
        else:
            _flatten(tag, res, out)
        print(f"[identity] {tag}", file=sys.stderr, flush=True)
    with open(out_path, "wb") as fh:
        pickle.dump({"runs": [tag for tag, _ in _runs()], "outputs": out}, fh)


# ------------------------------------------------------------------ parent side
def run_child(tree: Path, model: Path, out_path: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), THOR_TWIN_IDENTITY_MODEL=str(model))
    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", str(out_path),
                           "--tree", str(tree)], env=env, cwd=tree, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"child in {tree} failed (exit {proc.returncode})")
    with open(out_path, "rb") as fh:
        return pickle.load(fh)


def compare(old: dict, new: dict) -> list[str]:
    import numpy as np

    diffs = []
    for key in sorted(set(old) | set(new)):
        if key not in old or key not in new:
            diffs.append(f"{key}: only in {'new' if key in new else 'old'}")
            continue
        a, b = old[key], new[key]
        if isinstance(a, str) or isinstance(b, str):
            if a != b:
                diffs.append(f"{key}: text differs")
            continue
        a, b = np.asarray(a), np.asarray(b)
        if a.dtype != b.dtype or a.shape != b.shape or not np.array_equal(a, b, equal_nan=a.dtype.kind == "f"):
            diffs.append(f"{key}: array differs ({a.dtype}{a.shape} vs {b.dtype}{b.shape})")
    return diffs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", type=Path)
    ap.add_argument("--cache", type=Path, default=Path("/tmp/solver_identity_cache"))
    ap.add_argument("--child")
    ap.add_argument("--tree", type=Path)
    args = ap.parse_args()
    if args.child:
        sys.path.insert(0, str(args.tree))
        import thor_twin.solver.model as solver_model

        solver_model.MODEL_FILE = Path(os.environ["THOR_TWIN_IDENTITY_MODEL"])
        child(args.child)
        return
    if args.baseline is None:
        raise SystemExit("give --baseline (a worktree of the previous solver)")
    base = args.baseline.resolve()
    rev = subprocess.run(["git", "-C", str(base), "rev-parse", "HEAD"], capture_output=True, text=True,
                         check=True).stdout.strip()
    model = base / "thor_twin" / "model" / "thor50m.yaml"
    args.cache.mkdir(parents=True, exist_ok=True)
    old_path = args.cache / f"baseline_{rev[:12]}.pkl"
    old = (pickle.loads(old_path.read_bytes()) if old_path.exists()
           else run_child(base, model, old_path))
    new = run_child(ROOT, model, args.cache / "new.pkl")
    diffs = compare(old["outputs"], new["outputs"])
    n_arrays = sum(1 for v in old["outputs"].values() if not isinstance(v, str))
    n_other = len(old["outputs"]) - n_arrays
    print(f"{len(old['runs'])} reference runs, {n_arrays} arrays and {n_other} texts "
          f"(units, metadata, drawing, messages); baseline {rev[:10]}: "
          + ("bit-identical" if not diffs else f"{len(diffs)} DIFFER"))
    for d in diffs[:40]:
        print("  " + d)
    sys.exit(1 if diffs else 0)


if __name__ == "__main__":
    main()
