"""Issue 16 part C: the time loop with and without what part C records, in ONE process
(cross-process A/B ratios on the shared machine carry +-20 %).

    .venv/bin/python tests/benchmarks/bench_history_ab.py [--n 40]

``integrator.advance`` of vdt_10g_40ms from the seated state with fresh history buffers per
call (as ``simulate`` allocates them): every element output row and no trig history (what
kernels/batch.py records) vs the compact rows (``ChannelSites.out_rows``) and / or the trig
history, alternated; thread CPU medians and ratios to the first case. A timing benchmark:
normal priority, not nice.
"""
import argparse
import os
import statistics as st
import time

import numpy as np

from thor_twin.pulses import get_test, sled_input
from thor_twin.solver import api, simulate
from thor_twin.solver.kernels import integrator as integ

TEST = "vdt_10g_40ms"
ap = argparse.ArgumentParser()
ap.add_argument("--n", type=int, default=40)
args = ap.parse_args()
simulate(TEST)
spec = get_test(TEST)
_, ch = sled_input(spec, 10_000)
s0 = api.SolverSession(spec)
m = len(ch[next(iter(ch))])
fx, fz, presc, sled = s0._input_arrays(ch, m)
asm, sites = s0.asm, s0.prepared.sites
nb, ne = s0.q.shape[0], asm.n_elements
def run(compact, trig):
    k = api.SolverSession(spec)
    nr = len(sites.out_rows) if compact else ne
    cols = sites.out_cols if compact else np.arange(ne)
    hq, hv, ha = (np.empty((m, nb, 3)) for _ in range(3))
    ho, he = np.empty((m, nr, 6)), np.empty((m, 5))
    ht = np.empty((m, 2, nb)) if trig else np.empty((0, 2, nb))
    c0 = time.thread_time()
    integ.initialize(k.q, k.v, k.f, asm.inv_mass, asm.kind, k.tables, k.dt, k.energy, fx[0], fz[0], k.status, hq, hv, ha, ho, he, ht, cols)
    integ.advance(k.q, k.v, k.f, asm.inv_mass, asm.kind, k.tables, k.dt, k.n_sub, k.energy, k.fprev, fx, fz, asm.presc_idx, presc, 1, k.first_step, k.status, hq, hv, ha, ho, he, ht, cols)
    return time.thread_time() - c0
cases = {"full rows, no trig": (False, False), "compact rows, no trig": (True, False),
         "full rows, trig": (False, True), "compact rows, trig": (True, True)}
res = {c: [] for c in cases}
for c, a in cases.items():
    run(*a)
for i in range(args.n):
    for c, a in cases.items():
        res[c].append(run(*a))
base = st.median(res["full rows, no trig"])
for c, v in res.items():
    print(f"{c}: {st.median(v) * 1e3:.2f} ms ({base / st.median(v):.3f}x)")
print(f"medians of {args.n} each; load average (1 min) {os.getloadavg()[0]:.1f}")
