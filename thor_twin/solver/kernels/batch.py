"""Many variants of one test in lockstep: one kernel call integrates N structurally equal
assemblies (same bodies, element tables of the same shapes, same prescribed bodies; values,
time steps and inputs per variant), ``prange`` over the variants. Each variant runs exactly
:func:`integrator.initialize` and :func:`integrator.advance` on its own arrays, so its result is
bit-identical to a single run.

Arrays carry the variant as their leading axis (structure of arrays across variants):
``tabs[j][i]`` is table j (:meth:`builder.Builder.tables`) of variant i.
"""
from __future__ import annotations

# hash of the kernel modules, so that numba recompiles this one (see kernels/__init__.py)
SOURCES_STAMP = "11c56b25354187ec"

from numba import njit, prange

from .integrator import advance, initialize


@njit(cache=True, parallel=True, nogil=True)
def run_variants(q, v, f, fprev, inv_mass, kind, tabs, dt, n_sub, energy, field_x, field_z,
                 presc_idx, presc_q, first_step, status, hist_q, hist_v, hist_a, hist_o, hist_e,
                 done):
    """Whole runs of N variants: for variant i, output sample 0 from ``q[i]`` and the samples
    1 .. n - 1 (``field_x[i]``, ``presc_q[i]``: its rig input on the output time base). ``done[i]``:
    the samples completed (n unless ``status[i]`` reports an instability, as for one run)."""
    n = field_x.shape[1]
    for i in prange(q.shape[0]):
        tables = (tabs[0][i],
                  tabs[1][i],
                  tabs[2][i],
                  tabs[3][i],
                  tabs[4][i],
                  tabs[5][i],
                  tabs[6][i],
                  tabs[7][i],
                  tabs[8][i],
                  tabs[9][i],
                  tabs[10][i],
                  tabs[11][i],
                  tabs[12][i],
                  tabs[13][i],
                  tabs[14][i],
                  tabs[15][i],
                  tabs[16][i],
                  tabs[17][i],
                  tabs[18][i],
                  tabs[19][i],
                  tabs[20][i],
                  tabs[21][i],
                  tabs[22][i],
                  tabs[23][i],
                  tabs[24][i],
                  tabs[25][i],
                  tabs[26][i],
                  tabs[27][i],
                  tabs[28][i],
                  tabs[29][i],
                  tabs[30][i],
                  tabs[31][i],
                  tabs[32][i],
                  tabs[33][i],
                  tabs[34][i],
                  tabs[35][i],
                  tabs[36][i],
                  tabs[37][i],
                  tabs[38][i],
                  tabs[39][i],
                  tabs[40][i],
                  tabs[41][i],
                  tabs[42][i],
                  tabs[43][i])
        ok = initialize(q[i], v[i], f[i], inv_mass[i], kind, tables, dt[i], energy[i],
                        field_x[i, 0], field_z[i, 0], status[i], hist_q[i], hist_v[i],
                        hist_a[i], hist_o[i], hist_e[i])
        if not ok:
            done[i] = 0
            continue
        done[i] = 1 + advance(q[i], v[i], f[i], inv_mass[i], kind, tables, dt[i], n_sub[i],
                              energy[i], fprev[i], field_x[i], field_z[i], presc_idx, presc_q[i],
                              1, first_step[i], status[i], hist_q[i], hist_v[i], hist_a[i],
                              hist_o[i], hist_e[i])
