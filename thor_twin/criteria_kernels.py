"""numba kernels of the injury criteria (:mod:`thor_twin.injury`): the exact HIC window search
and the exact discrete response of a linear single-degree-of-freedom system (DRI, Brinkley).

They live apart from the rating's kernels (:mod:`thor_twin.rating._kernels`) because the
injury criteria are not part of the rating: ``injury`` imports these, not the rating's private
module. Plain-Python twins in ``tests/naive.py``; ``error_model="numpy"`` as the rating's
kernels, no ``fastmath``.
"""
from __future__ import annotations

import numpy as np
from numba import njit

_JIT = dict(cache=True, error_model="numpy")


@njit(**_JIT)
def hic_search(t, a, window):
    """Exact HIC over all sample-to-sample windows not longer than ``window`` (s), with the
    trapezoidal integral of the piecewise-linear acceleration. O(n * w). Returns (hic, i1, i2)."""
    n = t.size
    c = np.empty(n)
    c[0] = 0.0
    for i in range(1, n):
        c[i] = c[i - 1] + 0.5 * (a[i] + a[i - 1]) * (t[i] - t[i - 1])
    best = -1.0
    bi = 0
    bj = 1
    tol = 1e-9 * window
    for i in range(n - 1):
        for j in range(i + 1, n):
            dt = t[j] - t[i]
            if dt > window + tol:
                break
            avg = (c[j] - c[i]) / dt
            if avg <= 0.0:
                continue
            v = dt * avg ** 2.5
            if v > best:
                best = v
                bi = i
                bj = j
    return best, bi, bj


@njit(**_JIT)
def sdof_response(u, phi, gam0, gam1):
    """Exact discrete response of a linear 2-state system to a piecewise-linear input u:
    s[k+1] = phi s[k] + gam0 u[k] + gam1 u[k+1], starting at rest. Returns the first state."""
    n = u.size
    x = np.empty(n)
    s0 = 0.0
    s1 = 0.0
    x[0] = 0.0
    for k in range(n - 1):
        n0 = phi[0, 0] * s0 + phi[0, 1] * s1 + gam0[0] * u[k] + gam1[0] * u[k + 1]
        n1 = phi[1, 0] * s0 + phi[1, 1] * s1 + gam0[1] * u[k] + gam1[1] * u[k + 1]
        s0 = n0
        s1 = n1
        x[k + 1] = s0
    return x
