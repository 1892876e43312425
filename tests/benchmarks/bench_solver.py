"""Solver benchmark (issue 7). Run by path: .venv/bin/python tests/benchmarks/bench_solver.py
[--runs 200] [--write]. With --write the results replace the "Solver" section of
docs/BENCHMARKS.md (date and machine included)."""
from __future__ import annotations

import argparse
import os
import platform
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))


# the numbers of the Solver section before the performance work (issue 7), kept for comparison
BEFORE = """Before the performance work (2026-12-13 00:46, the code before commit cb6f3c1, load average
11.5 / 10.7, wall times only):

| measure | result | target |
|---|---|---|
| one 200 ms test (vdt_10g_40ms), 10 kHz output, full dummy, `simulate` | 62.8 ms median, 55.3 ms best of 15 | <= 20 ms |
| same, session set-up + integration + channels (no result assembly) | 57.6 ms median | |
| 200 ms with the meshed cushion (vdt_6g_100ms, 36 quads, dt 16.7 us) | 769 ms median of 5 | <= 1 s |
| fresh process: import + first simulate from the numba cache | 2.30 s median of 3 | <= 2 s |
| 200-run batch (distinct pelvis_flesh.qs_scale, each with its seating solve), 1 vs 2 workers | 42.9 s vs 47.0 s: 0.91x, identical: True | >= 1.8x |
"""

NOTE = """How the batch runs: the calling process and one forked helper per further worker take
the next run from one shared counter; helpers leave each result as a file in /dev/shm (pickle
protocol 5, arrays out of band and aligned), which the caller maps copy-on-write between its own
runs instead of reading and unpickling a copy (`thor_twin.solver.api._forked_batch`; measured
once, 2026-12-13 with commit 177f85e, not by this script: +4 % on the ratio against plain pickle
files, 1.86x vs 1.79x, medians of 3 side-by-side pairs).
The "machine ceiling" row is what two forked halves reach when they keep and return nothing. The earlier design, a
ProcessPoolExecutor with the caller working too, measured 1.33x with +27 % CPU (2026-12-13
01:59, load < 1): the helper finished only 76-86 of 200 runs because the caller's executor
threads, which hand out runs and read back the 1.3 MB results, waited for the GIL that the
caller's kernels held. The ratio needs two free cores: on this shared VM other sessions' jobs can
take the second one, and the wall ratio then measures the machine, not the solver; the CPU row
is the overhead of going parallel.
"""


def median_time(fn, n):
    """(median wall, best wall, median CPU of this thread) in s over n calls."""
    ts, cs = [], []
    for _ in range(n):
        t0 = time.perf_counter()
        c0 = time.thread_time()
        fn()
        cs.append(time.thread_time() - c0)
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), min(ts), statistics.median(cs)


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=7, help="1-worker / 2-worker batch pairs")
    ap.add_argument("--write", action="store_true")
    args = ap.parse_args()
    from thor_twin.pulses import get_test
    from thor_twin.pulses import sled_input
    from thor_twin.solver import SolverSession, api, simulate, simulate_many

    lines = []
    simulate("vdt_10g_40ms")  # JIT warm-up (cache) and the cached seating solve
    load0 = os.getloadavg()
    med, best, cpu = median_time(lambda: simulate("vdt_10g_40ms"), 15)
    lines.append(f"| one 200 ms test (vdt_10g_40ms), 10 kHz output, full dummy, `simulate` | "
                 f"{med * 1e3:.1f} ms median, {best * 1e3:.1f} ms best of 15 (CPU {cpu * 1e3:.1f} ms median) "
                 f"| <= 20 ms |")
    spec = get_test("vdt_10g_40ms")
    t, ch = sled_input(spec, 10_000)

    def kernel_only():
        s = SolverSession(spec)
        s.step(ch)
    med, best, cpu = median_time(kernel_only, 15)
    lines.append(f"| same, session set-up + integration + channels (no result assembly) | "
                 f"{med * 1e3:.1f} ms median (CPU {cpu * 1e3:.1f} ms) | |")
    api._prepared.cache_clear()
    qs = iter(np.linspace(0.8, 1.2, 9))
    med, best, cpu = median_time(lambda: SolverSession(spec, params={"pelvis_flesh.qs_scale": float(next(qs))}), 9)
    lines.append(f"| session with a new parameter set (model build + static seating solve + stable step) | "
                 f"{med * 1e3:.1f} ms median of 9 (CPU {cpu * 1e3:.1f} ms) | |")
    r = simulate("vdt_10g_40ms")
    lines.append(f"| time step / sub-steps per output sample | {r.metadata['dt_s'] * 1e6:.0f} us / "
                 f"{round(1e-4 / r.metadata['dt_s'])} (stable limit {r.metadata['dt_stable_s'] * 1e6:.0f} us, "
                 f"{r.metadata['dt_limiting_element']}) | |")
    mesh = get_test("vdt_6g_100ms").with_(seat={"cushion": True, "cushion_model": "meshed"},
                                          duration_s=0.2)
    simulate(mesh)
    med, best, cpu = median_time(lambda: simulate(mesh), 5)
    rm = simulate(mesh)
    lines.append(f"| 200 ms with the meshed cushion (vdt_6g_100ms, {len(rm.geometry['cushion']['quads'])} quads, "
                 f"dt {rm.metadata['dt_s'] * 1e6:.1f} us) | {med * 1e3:.0f} ms median of 5 (CPU {cpu * 1e3:.0f} ms) | <= 1 s |")
    code = ("import time; t0=time.perf_counter(); from thor_twin.solver import simulate; "
            "simulate('vdt_10g_40ms'); print(time.perf_counter()-t0)")
    fresh = []
    for _ in range(3):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                             check=True)
        fresh.append(float(out.stdout.strip().splitlines()[-1]))
    lines.append(f"| fresh process: import + first simulate from the numba cache | "
                 f"{statistics.median(fresh):.2f} s median of 3 | <= 2 s |")
    n = args.runs
    runs = [dict(test="vdt_10g_40ms", params={"pelvis_flesh.qs_scale": float(v)})
            for v in np.linspace(0.6, 1.6, n)]
    # 1 and 2 workers side by side, alternating; the in-process seating cache is cleared before
    # each batch so that every run pays its static solve (the workers are forked from here)
    walls = {1: [], 2: []}
    cpus = {1: [], 2: []}
    loads = []
    serial = par = None
    for k in range(args.repeat):
        for w in ((1, 2) if k % 2 == 0 else (2, 1)):
            api._prepared.cache_clear()
            loads.append(os.getloadavg()[0])
            c0, k0, t0 = time.process_time(), children_cpu(), time.perf_counter()
            res = simulate_many(runs, workers=w)
            walls[w].append(time.perf_counter() - t0)
            cpus[w].append(time.process_time() - c0 + children_cpu() - k0)
            if w == 1:
                serial = res
            else:
                par = res
    same = all(np.array_equal(a.channels[c], b.channels[c]) for a, b in zip(serial, par) for c in a.channels)
    w1, w2 = statistics.median(walls[1]), statistics.median(walls[2])
    c1, c2 = statistics.median(cpus[1]), statistics.median(cpus[2])
    ratios = [a / b for a, b in zip(walls[1], walls[2])]
    lines.append(f"| {n}-run batch (distinct pelvis_flesh.qs_scale, each with its seating solve), 1 vs 2 workers, "
                 f"{args.repeat} pairs side by side | median of the pair ratios {statistics.median(ratios):.2f}x "
                 f"(range {min(ratios):.2f}-{max(ratios):.2f}); median walls {w1:.1f} s vs {w2:.1f} s "
                 f"(pairs: {', '.join(f'{a:.1f}/{b:.1f}' for a, b in zip(walls[1], walls[2]))}; "
                 f"load average at each start {', '.join(f'{x:.1f}' for x in loads)}); identical: {same} | >= 1.8x |")
    lines.append(f"| same, CPU time of all processes (parent + workers) | {c1:.1f} s vs {c2:.1f} s "
                 f"(parallel overhead {100 * (c2 / c1 - 1):+.0f} %) | |")
    # the machine's own ceiling: the same runs split into two forked halves that keep and return
    # nothing, against the serial loop that keeps nothing either, side by side
    ceil = []
    for _ in range(3):
        api._prepared.cache_clear()
        t0 = time.perf_counter()
        for r in runs:
            simulate(**r)
        t_serial = time.perf_counter() - t0
        api._prepared.cache_clear()
        t0 = time.perf_counter()
        pid = os.fork()
        if pid == 0:
            for r in runs[1::2]:
                simulate(**r)
            os._exit(0)
        for r in runs[0::2]:
            simulate(**r)
        os.waitpid(pid, 0)
        ceil.append(t_serial / (time.perf_counter() - t0))
    lines.append(f"| machine ceiling: the same runs in two forked halves that return nothing, vs serial, "
                 f"3 pairs | {statistics.median(ceil):.2f}x (range {min(ceil):.2f}-{max(ceil):.2f}) | |")
    load = os.getloadavg()
    niced = "nice " if os.nice(0) > 0 else ""
    head = (f"## Solver (issue 7)\n\n`{niced}.venv/bin/python tests/benchmarks/bench_solver.py --write --repeat {args.repeat}` — "
            f"{time.strftime('%Y-%m-%d %H:%M')} on {platform.node()} ({os.cpu_count()} cores, "
            f"{platform.processor() or platform.machine()}), load average (1 / 5 min) {load0[0]:.1f} / "
            f"{load0[1]:.1f} at the start, {load[0]:.1f} / {load[1]:.1f} at the end (shared machine; "
            f"wall times depend on the load, CPU times much less).\n\n| measure | result | target |\n|---|---|---|\n")
    section = head + "\n".join(lines) + "\n\n" + NOTE + "\n" + BEFORE + "\n"  # blank line before the next section
    print(section)
    if args.write:
        from thor_twin.io.atomic import atomic_file

        path = ROOT / "docs" / "BENCHMARKS.md"
        text = path.read_text()
        start = text.find("## Solver (issue 7)")
        if start >= 0:
            end = text.find("\n## ", start + 5)
            text = text[:start] + section + (text[end + 1:] if end >= 0 else "")
        else:
            text = text.rstrip("\n") + "\n\n" + section
        with atomic_file(path, overwrite=True) as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
