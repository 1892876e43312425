"""Solver benchmark (issues 7, 16): this tree against a pinned previous solver, side by side.

Run by path:

    git worktree add --detach /tmp/solver_base16 463ce8b     # the solver when issue 16 was filed
    git show 2d5de38:thor_twin/model/thor50m.yaml > /tmp/thor50m_main16.yaml
    # + the five neck keys the solver requires since the issue-13 merges (ad6bd84), at neutral
    #   values: puck_relaxation_stiffness 0 (off), puck_relaxation_time 0.05,
    #   cable_front_scale 1, cable_rear_scale 1, cable_damping_engage 0:
    .venv/bin/python tests/benchmarks/bench_solver.py --make-model /tmp/thor50m_bench16.yaml
    nice .venv/bin/python tests/benchmarks/bench_solver.py --baseline /tmp/solver_base16 \
        --model /tmp/thor50m_bench16.yaml [--runs 200] [--rounds 3] [--write]

The issue-16 baseline carries local edits to its model.py: ``copy.deepcopy`` restored (ebec166
had carried this issue's model copy into it) and ``cable_friction_slip`` plus those five neck keys
accepted in its neck schema, so that both trees read one model file (the new solver requires
the keys; the old one ignores them and keeps its tanh cable friction, so the two trees' results
differ slightly and the batch rows check equality against this tree's own single runs).

Every measurement runs in child processes of this script, one per tree (``--child``), with the
same model file in both (``--model``: the neck work changes thor50m.yaml meanwhile), alternating
old / new so that both see the same machine load; ratios are of medians measured in this one run.
With --write the results replace the "Solver" section of docs/BENCHMARKS.md.
"""
from __future__ import annotations

import argparse
import inspect
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TEST = "vdt_10g_40ms"
DAQ8 = ["11HEAD0000THACX0", "11HEAD0000THACZ0", "11NECKUP00THFOZ0", "11NECKLO00THMOY0",
        "11SPIN0100THACZ0", "11CHST0000THDSX0", "11LUSP0000THFOZ0", "11PELV0000THACZ0"]


# ------------------------------------------------------------------ child side (either tree)
def _variants(n, seed=5):
    """n distinct draws of the calibration parameters (uniform in their ranges)."""
    import numpy as np
    from thor_twin.solver.model import shared_model

    m = shared_model()
    rng = np.random.default_rng(seed)
    names = sorted(m.calibration)
    return [{k: float(rng.uniform(m.specs[k].lo, m.specs[k].hi)) for k in names} for _ in range(n)]


def _times(fn, n):
    walls, cpus = [], []
    for _ in range(n):
        t0, c0 = time.perf_counter(), time.thread_time()
        fn()
        cpus.append(time.thread_time() - c0)
        walls.append(time.perf_counter() - t0)
    return walls, cpus


def _digest(res) -> str:
    """Hash of every channel of a result (bitwise)."""
    import hashlib

    h = hashlib.sha1()
    for code in sorted(res.channels):
        h.update(code.encode())
        h.update(res.channels[code].tobytes())
    return h.hexdigest()


class AdvanceTimer:
    """``integrator.advance`` over the whole of ``test`` from a fresh seated session, timed (CPU
    of the calling thread) per call; the history buffers are allocated once and reused, so a
    call measures the time loop, not first-touch page faults. Also used by bench_time_loop.py;
    runs in either tree (only the session's long-standing attributes)."""

    def __init__(self, test: str):
        import numpy as np

        from thor_twin.pulses import get_test, sled_input
        from thor_twin.solver import api

        self.spec = get_test(test)
        _, self.ch = sled_input(self.spec, 10_000)
        self.session = api.SolverSession(self.spec)
        m = len(self.ch[next(iter(self.ch))])
        self.fx, self.fz, self.presc, self.sled = self.session._input_arrays(self.ch, m)
        asm = self.session.asm
        nb, ne = self.session.q.shape[0], sum(len(f.names) for f in asm.families.values())
        self.hist = [np.zeros((m, nb, 3)), np.zeros((m, nb, 3)), np.zeros((m, nb, 3)),
                     np.zeros((m, ne, 6)), np.zeros((m, 5))]
        from thor_twin.solver.kernels import integrator as integ

        params = inspect.signature(integ.advance.py_func).parameters
        if "hist_t" in params:
            self.hist.append(np.zeros((m, 2, nb)))   # the trig history (issue 16 part C)
        # the element output rows the channels read, as simulate records them (issue 16 part C)
        sites = getattr(self.session, "prepared", None) and self.session.prepared.sites
        if "out_cols" in params:
            self.hist[3] = np.zeros((m, len(sites.out_rows), 6))
            self.hist.append(sites.out_cols)

    def __call__(self) -> float:
        from thor_twin.solver import api
        from thor_twin.solver.kernels import integrator as integ

        k, asm = api.SolverSession(self.spec), self.session.asm
        integ.initialize(k.q, k.v, k.f, asm.inv_mass, asm.kind, k.tables, k.dt, k.energy,
                         self.fx[0], self.fz[0], k.status, *self.hist)
        c0 = time.thread_time()
        integ.advance(k.q, k.v, k.f, asm.inv_mass, asm.kind, k.tables, k.dt, k.n_sub, k.energy,
                      k.fprev, self.fx, self.fz, asm.presc_idx, self.presc, 1, k.first_step, k.status,
                      *self.hist)
        return time.thread_time() - c0


def child(mode: str, n: int, threads: int) -> dict:
    import numpy as np

    from thor_twin.solver import api, simulate, simulate_many

    simulate(TEST)   # JIT (cache) and the cached seating solve
    if mode == "single":
        w, c = _times(lambda: simulate(TEST), n)
        return {"wall": w, "cpu": c}
    if mode == "single_daq8":
        w, c = _times(lambda: simulate(TEST, channels=DAQ8), n)
        return {"wall": w, "cpu": c}
    if mode == "breakdown":
        from thor_twin.pulses import get_test

        spec = get_test(TEST)
        out = {}
        out["session set-up (cached configuration)"] = _times(lambda: api.SolverSession(spec), n)[1]
        timed = AdvanceTimer(TEST)
        s, hist, fx, fz, sled, ch = timed.session, timed.hist, timed.fx, timed.fz, timed.sled, timed.ch
        out["time loop (integrator.advance, 4000 steps, history buffers touched)"] = [timed() for _ in range(n)]
        out["channel assembly (channels_from_history, all channels)"] = _times(
            _channel_assembly(s, hist, (fx, fz), sled), n)[1]
        s = api.SolverSession(spec)
        s.step(ch)
        out["result assembly (finish)"] = _times(lambda: s.finish(), n)[1]
        # what simulate() does: since issue 16 the result takes the block's arrays
        own = (lambda: s._finish(take=True)) if hasattr(s, "_finish") else s.finish
        out["result assembly as simulate() does it"] = _times(own, n)[1]
        var = iter(_variants(n * 2 + 2, seed=9))
        out["new parameter set, cold seating solve (model copy, build, static solve, stable step)"] = _times(
            lambda: api.SolverSession(spec, params=next(var)), n)[1]
        import inspect

        if "warm_start" in inspect.signature(api.SolverSession).parameters:
            out["new parameter set, warm seating solve (same, from the nominal seated state)"] = _times(
                lambda: api.SolverSession(spec, params=next(var), warm_start=True), n)[1]
        return {"cpu": out}
    if mode == "families":
        return family_costs(4000, n)
    if mode in ("singles_cold", "singles_warm"):
        # the first n variants as single simulate() calls: what the batch must equal
        variants = _variants(200)[:n]
        res = [simulate(TEST, params=p, warm_start=(mode == "singles_warm")) for p in variants]
        return {"digest": [_digest(r) for r in res]}
    if mode in ("many", "batch_cold", "batch_warm"):
        variants = _variants(n)
        # steady state, in both trees: the kernels this mode calls are loaded before the timed
        # batch (simulate(TEST) above loads those of a cold single run only; the warm seating
        # solve's kernel took about 55 ms to load from the cache in the timed batch of each
        # process, and main 82ac3ce's one-core lockstep kernel about 70 ms), by the same call
        # on two other draws of 10 ms
        warm_up = _variants(2, seed=1)
        if mode == "many":
            simulate_many([dict(test=TEST, params=p, duration=0.01) for p in warm_up],
                          workers=threads)
        else:
            from thor_twin.solver.batch import simulate_batch

            simulate_batch(TEST, params=warm_up, threads=threads, duration=0.01,
                           warm_start=(mode == "batch_warm"))
        _clear_prepared(api)
        simulate(TEST)
        import resource

        kids0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0, c0 = time.perf_counter(), time.process_time()
        if mode == "many":
            res = simulate_many([dict(test=TEST, params=p) for p in variants], workers=threads)
        else:
            from thor_twin.solver.batch import simulate_batch

            res = simulate_batch(TEST, params=variants, threads=threads,
                                 warm_start=(mode == "batch_warm"))
        wall = time.perf_counter() - t0
        cpu = time.process_time() - c0
        kids = resource.getrusage(resource.RUSAGE_CHILDREN)
        kids_cpu = kids.ru_utime + kids.ru_stime - kids0.ru_utime - kids0.ru_stime
        return {"wall": wall, "cpu": cpu + kids_cpu,
                "digest": [_digest(r) for r in res]}
    raise SystemExit(f"unknown mode {mode}")


FAMILIES = ("body trig (cos/sin of 14 angles)", "axial", "rotational", "bushing", "beam", "foam",
            "contact", "belt", "compute_forces (all + field)", "kinetic energy")


def _channel_assembly(s, hist, field, sled):
    """channels_from_history of the session's assembly on the histories, in either tree (since
    issue 14 it takes the prepared model's sensor sites)."""
    from thor_twin.solver.outputs import channels_from_history, new_reference

    if hasattr(s, "prepared"):
        # with the time loop's trig history where it records one (issue 16 part C)
        trig = (None, hist[5]) if len(hist) > 5 else ()
        return lambda: channels_from_history(s.asm, s.prepared.sites, *hist[:4], field, sled, 1e-4,
                                             new_reference(hist[0]), *trig)
    return lambda: channels_from_history(s.asm, *hist[:4], field, sled, 1e-4, new_reference(hist[0]))


def _clear_prepared(api):
    """Empty the cache of prepared configurations (api._prepared before issue 14)."""
    if hasattr(api, "_prepared"):
        api._prepared.cache_clear()
    else:
        from thor_twin.solver.prepared import prepare

        prepare.cache_clear()


def family_costs(n_calls: int, repeats: int) -> dict:
    """CPU of each element family's kernel called n_calls times on the seated state (the
    model of vdt_10g_40ms), in one jitted loop per family (compiled here, not cached)."""
    from numba import njit

    from thor_twin.solver import SolverSession
    from thor_twin.solver.kernels.beams import beam_forces
    from thor_twin.solver.kernels.belts import belt_forces
    from thor_twin.solver.kernels.contact import contact_forces
    from thor_twin.solver.kernels.foam import foam_forces
    from thor_twin.solver.kernels.integrator import compute_forces, kinetic_energy
    from thor_twin.solver.kernels.rigid import body_trig
    from thor_twin.solver.kernels.springs import axial_forces, bushing_forces, rotational_forces

    @njit(_nrt=False)
    def loop(which, n, q, f, inv_mass, kind, tables, dt, energy, status):
        (cx, cy, cw, cs, rt_start, rt_lograte, rt_cid, ax_i, ax_f, ax_s, ax_o, ro_i, ro_f, ro_s,
         ro_o, bu_i, bu_f, bu_s, bu_o, be_i, be_f, be_s, be_o, fo_i, fo_f, fo_s, fo_o, co_i, co_f,
         co_s, co_o, bl_i, bl_f, bl_s, bl_o, bl_start, bl_body, bl_local, scratch, me_nodes,
         me_quads, me_f, me_s, me_o) = tables
        tc = scratch[2]
        ts = scratch[3]
        acc = 0
        for it in range(n):
            q[1, 0] += 1e-9 * ((it % 3) - 1)   # a changing state (no loop-invariant hoisting)
            if which == 0:
                body_trig(q, tc, ts)
            elif which == 1:
                acc += axial_forces(q, f, tc, ts, ax_i, ax_f, ax_s, ax_o, cx, cy, cs, dt, False, energy)
            elif which == 2:
                acc += rotational_forces(q, f, ro_i, ro_f, ro_s, ro_o, cx, cy, cs, dt, False, energy)
            elif which == 3:
                acc += bushing_forces(q, f, tc, ts, bu_i, bu_f, bu_s, bu_o, dt, False, energy)
            elif which == 4:
                acc += beam_forces(q, f, tc, ts, be_i, be_f, be_s, be_o, cx, cy, cs, dt, False, energy)
            elif which == 5:
                acc += foam_forces(q, f, tc, ts, fo_i, fo_f, fo_s, fo_o, cx, cy, cw, cs, rt_start,
                                   rt_lograte, rt_cid, me_nodes, dt, False, energy)
            elif which == 6:
                acc += contact_forces(q, f, tc, ts, co_i, co_f, co_s, co_o, dt, False, energy)
            elif which == 7:
                acc += belt_forces(q, f, tc, ts, bl_i, bl_f, bl_s, bl_o, bl_start, bl_body, bl_local,
                                   cx, cy, cs, dt, False, energy, scratch[0], scratch[1])
            elif which == 8:
                compute_forces(q, f, inv_mass, kind, tables, dt, False, energy, 0.0, -9.8, status)
            else:
                acc += kinetic_energy(q, f, inv_mass, kind, dt) > 0
        return acc

    s = SolverSession(TEST)
    out = {}
    for w, name in enumerate(FAMILIES):
        loop(w, 10, s.q.copy(), s.f, s.asm.inv_mass, s.asm.kind, s.tables, s.dt, s.energy, s.status)
        ts_ = []
        for _ in range(repeats):
            q = s.q.copy()
            c0 = time.thread_time()
            loop(w, n_calls, q, s.f, s.asm.inv_mass, s.asm.kind, s.tables, s.dt, s.energy, s.status)
            ts_.append(time.thread_time() - c0)
        out[name] = ts_
    counts = {k: len(f.names) for k, f in s.asm.families.items()}
    return {"cpu": out, "counts": counts, "steps": n_calls}


NEUTRAL_NECK = {   # keys the solver requires since ad6bd84, at values that leave 2d5de38's physics
    "puck_relaxation_stiffness": "{value: 0.0, unit: N*m/rad, range: [0.0, 1000.0], source: 'bench_solver: 0 = off, as in 2d5de38'}",
    "puck_relaxation_time": "{value: 0.05, unit: s, range: [0.005, 0.5], source: 'bench_solver: unused while off'}",
    "cable_front_scale": "{value: 1.0, unit: '1', range: [0.05, 3.0], source: 'bench_solver: 1 = the cable curve of 2d5de38'}",
    "cable_rear_scale": "{value: 1.0, unit: '1', range: [0.05, 3.0], source: 'bench_solver: 1 = the cable curve of 2d5de38'}",
    "cable_damping_engage": "{value: 0.0, unit: m, range: [0.0, 0.02], source: 'bench_solver: 0 = the plain dashpot of 2d5de38'}",
}


def make_model(out: Path) -> None:
    """The benchmark's model file: 2d5de38's thor50m.yaml with :data:`NEUTRAL_NECK` added after
    its ``cable_friction_slip`` line."""
    src = subprocess.run(["git", "-C", str(ROOT), "show", "2d5de38:thor_twin/model/thor50m.yaml"],
                         capture_output=True, text=True, check=True).stdout
    lines = src.splitlines()
    at = [i for i, line in enumerate(lines) if line.strip().startswith("cable_friction_slip:")]
    if len(at) != 1:
        raise SystemExit("2d5de38's model file has no single cable_friction_slip line")
    indent = lines[at[0]][:len(lines[at[0]]) - len(lines[at[0]].lstrip())]
    lines[at[0] + 1:at[0] + 1] = [f"{indent}{k}: {v}" for k, v in NEUTRAL_NECK.items()]
    out.write_text("\n".join(lines) + "\n")


# ------------------------------------------------------------------ parent side
def run_child(tree: Path, model: Path, mode: str, n: int, threads: int = 1) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), THOR_TWIN_BENCH_MODEL=str(model))
    out = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", mode,
                          "--n", str(n), "--threads", str(threads), "--tree", str(tree)],
                         capture_output=True, text=True, env=env, cwd=tree, check=False)
    if out.returncode != 0:
        raise SystemExit(f"child {mode} in {tree} failed:\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def med(xs):
    return statistics.median(xs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", type=Path, help="worktree of the previous solver")
    ap.add_argument("--model", type=Path, help="model file used by both trees")
    ap.add_argument("--runs", type=int, default=200, help="variants in the batch measurement")
    ap.add_argument("--rounds", type=int, default=3, help="alternating old/new rounds of 15 runs")
    ap.add_argument("--skip-batch", action="store_true")
    ap.add_argument("--families", action="store_true", help="also the per-family kernel costs")
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--make-model", type=Path, help="write the benchmark's model file and stop")
    ap.add_argument("--child")
    ap.add_argument("--n", type=int, default=15)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--tree", type=Path)
    args = ap.parse_args()
    if args.child:
        sys.path.insert(0, str(args.tree))
        model = os.environ.get("THOR_TWIN_BENCH_MODEL")
        if model:
            import thor_twin.solver.model as solver_model

            solver_model.MODEL_FILE = Path(model)
        print(json.dumps(child(args.child, args.n, args.threads)))
        return
    if args.make_model:
        make_model(args.make_model)
        return
    if args.baseline is None or args.model is None:
        raise SystemExit("give --baseline (a worktree of the previous solver) and --model")
    base = args.baseline.resolve()
    old_rev = subprocess.run(["git", "-C", str(base), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True).stdout.strip()
    old_dirty = subprocess.run(["git", "-C", str(base), "diff", "--stat"], capture_output=True,
                               text=True).stdout.strip()
    new_rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True).stdout.strip()
    load0 = os.getloadavg()
    lines = []
    # one run, old and new alternating
    single = {"old": {"wall": [], "cpu": []}, "new": {"wall": [], "cpu": []}, "daq8": {"wall": [], "cpu": []}}
    for k in range(args.rounds):
        order = (("old", base, "single"), ("new", ROOT, "single"), ("daq8", ROOT, "single_daq8"))
        for tag, tree, mode in (order if k % 2 == 0 else order[::-1]):
            r = run_child(tree, args.model, mode, 15)
            single[tag]["wall"] += r["wall"]
            single[tag]["cpu"] += r["cpu"]
    ow, nw, dw = (med(single[t]["wall"]) for t in ("old", "new", "daq8"))
    oc, nc, dc = (med(single[t]["cpu"]) for t in ("old", "new", "daq8"))
    n1 = len(single["old"]["wall"])
    lines.append(f"| one 200 ms test ({TEST}), 10 kHz, full dummy, `simulate`, median of {n1} each "
                 f"| old {ow * 1e3:.1f} ms wall / {oc * 1e3:.1f} ms CPU; new {nw * 1e3:.1f} ms / "
                 f"{nc * 1e3:.1f} ms | **{ow / nw:.2f}x** wall, {oc / nc:.2f}x CPU | >= 3x |")
    lines.append(f"| same, new, `channels=` the 8 DAQ channels of the rating | {dw * 1e3:.1f} ms wall / "
                 f"{dc * 1e3:.1f} ms CPU | {ow / dw:.2f}x wall vs old | |")
    # where the time goes (CPU, medians), old and new
    bo = run_child(base, args.model, "breakdown", 9)["cpu"]
    bn = run_child(ROOT, args.model, "breakdown", 9)["cpu"]
    prof = ["| part of a run (CPU, median of 9) | old | new |", "|---|---|---|"]
    for key in list(bo) + [k for k in bn if k not in bo]:
        cells = [f"{med(b[key]) * 1e3:.2f} ms" if key in b else "-" for b in (bo, bn)]
        prof.append(f"| {key} | {cells[0]} | {cells[1]} |")
    if args.families:
        fam = run_child(ROOT, args.model, "families", 9)
        counts = ", ".join(f"{k} {v}" for k, v in fam["counts"].items() if v)
        prof += ["", f"| kernel family, {fam['steps']} calls on the seated state ({counts} elements; "
                 f"CPU, median of 9) | new | per call |", "|---|---|---|"]
        for key, ts_ in fam["cpu"].items():
            prof.append(f"| {key} | {med(ts_) * 1e3:.2f} ms | {med(ts_) / fam['steps'] * 1e9:.0f} ns |")
    if not args.skip_batch:
        n = args.runs
        rows = {}
        for tag, tree, mode, th in (("old simulate_many, 2 workers", base, "many", 2),
                                    ("new simulate_batch, 2 cores", ROOT, "batch_cold", 2),
                                    ("new simulate_batch, 2 cores, warm_start", ROOT, "batch_warm", 2),
                                    ("old simulate_many, 1 worker", base, "many", 1),
                                    ("new simulate_batch, 1 core", ROOT, "batch_cold", 1),
                                    ("new simulate_batch, 1 core, warm_start", ROOT, "batch_warm", 1)):
            rows[tag] = (run_child(tree, args.model, mode, n, th), os.getloadavg()[0])
        ref = rows["old simulate_many, 2 workers"][0]
        for tag, (r, la) in rows.items():
            lines.append(f"| {n} variants of {TEST} (distinct draws of the 11 calibration parameters): {tag} | "
                         f"{r['wall']:.1f} s, {n / r['wall']:.1f} runs/s (CPU {r['cpu']:.1f} s; load {la:.1f}) | "
                         f"{ref['wall'] / r['wall']:.2f}x the runs/s of old 2 workers | >= 5x |")
        k = min(n, 20)
        for kind in ("cold", "warm"):
            single = run_child(ROOT, args.model, f"singles_{kind}", k)["digest"]
            tags = [t for t in rows if t.startswith("new") and (kind == "warm") == t.endswith("warm_start")]
            same = all(rows[t][0]["digest"][:k] == single for t in tags)
            agree = all(rows[t][0]["digest"] == rows[tags[0]][0]["digest"] for t in tags)
            lines.append(f"| {kind} seating: new batch results bit-identical to single `simulate` runs "
                         f"(all channels, first {k} variants; 1 and 2 cores agree on all {n}) | "
                         f"{same and agree} | | |")
    load = os.getloadavg()
    niced = "nice " if os.nice(0) > 0 else ""
    head = (f"## Solver (issues 7, 16)\n\n`{niced}.venv/bin/python tests/benchmarks/bench_solver.py --baseline "
            f"{args.baseline} --model {args.model} --runs {args.runs} --rounds {args.rounds}"
            f"{' --skip-batch' if args.skip_batch else ''}{' --families' if args.families else ''}{' --write' if args.write else ''}` — {time.strftime('%Y-%m-%d %H:%M')} on "
            f"{platform.node()} ({os.cpu_count()} cores, {platform.processor() or platform.machine()}); old = "
            f"worktree of {old_rev}{' with local edits (' + old_dirty.splitlines()[-1].strip() + ')' if old_dirty else ''}, "
            f"new = this tree (HEAD {new_rev}); both on the same model file; load average (1 / 5 min) {load0[0]:.1f} / "
            f"{load0[1]:.1f} at the start, {load[0]:.1f} / {load[1]:.1f} at the end (shared machine: "
            f"the ratios were measured side by side, absolute times depend on the load).\n\n"
            f"| measure | result | ratio | target |\n|---|---|---|---|\n")
    section = head + "\n".join(lines) + "\n\n" + "\n".join(prof) + "\n\n" + NOTES + "\n"
    print(section)
    if args.write:
        from thor_twin.io.atomic import atomic_file

        path = ROOT / "docs" / "BENCHMARKS.md"
        text = path.read_text()
        start = text.find("## Solver (issue")
        if start >= 0:
            end = text.find("\n## ", start + 5)
            text = text[:start] + section + (text[end + 1:] if end >= 0 else "")
        else:
            text = text.rstrip("\n") + "\n\n" + section
        with atomic_file(path, overwrite=True) as fh:
            fh.write(text)


NOTES = """Notes (issue 16). The profile rows are CPU medians in each tree's own child process; the
"old" tree is the solver when the issue was filed (see the module docstring for its two local
edits). `simulate_batch` on more than one core runs each variant as a single `simulate` call in
the caller or in forked helpers that take variants from one shared counter and hand results back
in reused slots of shared memory (solver/forked.py, the issue-7 design of `simulate_many`; files
in /dev/shm only for a result that finds no free slot); the earlier threads (set-ups in a thread
pool, one `prange` kernel call per 16 variants) held the GIL through every set-up, channel and
result assembly. On one core the variants run one after the other through the single run's
kernels, history arrays reused from variant to variant (since issue 16 part D; the lockstep
kernel `kernels/batch.run_variants` is used by threads without fork). Each batch row is the
steady state of its tree: the kernels its mode calls are loaded before the timed batch (a
10 ms batch of two other draws), in both trees. Results pickle without
their drawing (`prepared.LazyDrawing`), so a helper no longer describes the drawing of every
variant it hands back. The seating solve's finite-difference Jacobian perturbs groups of columns
that no residual row sees together (seating.jacobian_colouring: 21 groups for 39 DOFs),
bit-identical to one column at a time; the colouring is kept per element topology, and the
Newton solves hand the residual they hold to the Jacobian (one force evaluation fewer per
iteration, same numbers). Every variant is bit-identical to `simulate` with the same arguments
(the two equality rows; tests/test_solver_batch.py). `warm_start=True` starts a parameter
variant's seating solve from the nominal seated state (since issue 16 part B: chord Newton
steps without springs, the forward-difference Jacobian and its LU kept while each step halves
the residual, `kernels/static.warm_solve`; the first session's chord iteration with the
nominal's Jacobian stalled on 7 of 20 draws): its seated state then differs from the cold
solve's within the solve's tolerance (1e-3 N), which changes its outputs (up to a few % of a
channel's peak on the near-slack neck cables), so it is off by default. A parameter variant's
set-up copies the model per part dict (`Model.build_copy`) and re-encodes for its hash only the
values it replaced; curve slopes and packed curves are kept per curve content (bit-identical,
tests/test_solver_setup.py)."""


if __name__ == "__main__":
    main()
