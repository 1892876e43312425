"""Plain, obviously-correct Python versions of the rating's kernels (:mod:`thor_twin.rating._kernels`)
and of the injury criteria's (:mod:`thor_twin.criteria_kernels`), as stumpy keeps its
``tests/naive.py``.

Slow (full matrices, explicit loops); used only by the tests to check the numba kernels.
"""
from __future__ import annotations

import math

import numpy as np


def corridor_scores(reference, comparison, inner, outer, exponent):
    out = []
    for r, c in zip(reference, comparison):
        d = abs(c - r)
        out.append(1.0 if d < inner else 0.0 if d > outer else ((outer - d) / (outer - inner)) ** exponent)
    return np.array(out)


def iso_phase_shift(reference, comparison, n_shifts):
    n = len(reference)
    best, shift = np.corrcoef(reference, comparison)[0, 1], 0
    for s in range(1, n_shifts):
        left = np.corrcoef(reference[:n - s], comparison[s:])[0, 1]
        if left > best + 1e-12:
            best, shift = left, s
        right = np.corrcoef(reference[s:], comparison[:n - s])[0, 1]
        if right > best + 1e-12:
            best, shift = right, -s
    return shift, best


def dtw_band_path(x, y, band):
    n = len(x)
    D = [[math.inf] * n for _ in range(n)]
    for i in range(n):
        for j in range(n):
            if abs(i - j) > band:
                continue
            c = (x[i] - y[j]) ** 2
            if i == 0 and j == 0:
                D[0][0] = c
                continue
            prev = [D[i - 1][j] if i else math.inf, D[i][j - 1] if j else math.inf,
                    D[i - 1][j - 1] if i and j else math.inf]
            if min(prev) < math.inf:
                D[i][j] = min(prev) + c
    i = j = n - 1
    path = [(i, j)]
    while (i, j) != (0, 0):
        cand = [D[i - 1][j] if i else math.inf, D[i][j - 1] if j else math.inf,
                D[i - 1][j - 1] if i and j else math.inf]
        if min(cand) == math.inf:
            break
        k = cand.index(min(cand))
        i, j = (i - 1, j) if k == 0 else (i, j - 1) if k == 1 else (i - 1, j - 1)
        path.append((i, j))
    path.reverse()
    return np.array([p[0] for p in path]), np.array([p[1] for p in path])


def iso_slope(y, dt):
    d = np.gradient(np.asarray(y, dtype=float), dt)
    n = len(d)
    out = np.zeros(n)
    for i in range(n):
        half = min(4, i, n - 1 - i)
        out[i] = sum(d[i - half:i + half + 1]) / (2 * half + 1)
    return out


def cora_cross_correlation(reference, comparison, max_shift):
    n = len(reference)
    best, best_s, ks = -math.inf, 0, {}
    for a in range(max_shift + 1):
        for s in ((a,) if a == 0 else (a, -a)):
            if s >= 0:
                x, y = reference[:n - a], comparison[a:]
            else:
                x, y = reference[a:], comparison[:n - a]
            den = math.sqrt(sum(v * v for v in x) * sum(v * v for v in y))
            k = sum(p * q for p, q in zip(x, y)) / den if den > 0 else 0.0
            ks[s] = k
            if k > best:
                best, best_s = k, s
    return best_s, best, np.array([ks[s] for s in range(-max_shift, max_shift + 1)])


def hic_search(t, a, window):
    best, bi, bj = -1.0, 0, 1
    n = len(t)
    for i in range(n - 1):
        for j in range(i + 1, n):
            dt = t[j] - t[i]
            if dt > window * (1 + 1e-9):
                break
            integral = sum(0.5 * (a[k] + a[k + 1]) * (t[k + 1] - t[k]) for k in range(i, j))
            avg = integral / dt
            if avg > 0 and dt * avg ** 2.5 > best:
                best, bi, bj = dt * avg ** 2.5, i, j
    return best, bi, bj


def ellipse_envelope(cx, cy, rx, ry, grid):
    up = np.full(len(grid), np.nan)
    lo = np.full(len(grid), np.nan)
    for g, x in enumerate(grid):
        tops, bots = [], []
        for k in range(len(cx)):
            if rx[k] > 0 and abs(x - cx[k]) <= rx[k]:
                h = ry[k] * math.sqrt(max(0.0, 1 - ((x - cx[k]) / rx[k]) ** 2))
                tops.append(cy[k] + h)
                bots.append(cy[k] - h)
        if tops:
            up[g], lo[g] = max(tops), min(bots)
    return up, lo
