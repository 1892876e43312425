"""numba kernels of the objective ratings (ISO/TS 18571, CORA, corridors).

Each kernel has a plain-Python twin in ``tests/naive.py``; the tests compare the two. (The injury
criteria's kernels are :mod:`thor_twin.criteria_kernels`.) ``error_model="numpy"`` so that 0/0 gives NaN (a constant curve has no correlation) instead of
raising; no ``fastmath`` because NaN handling matters.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

_JIT = dict(cache=True, error_model="numpy")


@njit(**_JIT)
def corridor_scores(reference, comparison, inner, outer, exponent):
    """Per-sample corridor score: 1 inside the inner half-width, 0 outside the outer one,
    ((outer - d) / (outer - inner)) ** exponent between (d = |comparison - reference|)."""
    n = reference.size
    out = np.empty(n)
    for i in range(n):
        d = abs(comparison[i] - reference[i])
        if d < inner:
            out[i] = 1.0
        elif d > outer:
            out[i] = 0.0
        else:
            out[i] = ((outer - d) / (outer - inner)) ** exponent
    return out


@njit(**_JIT)
def corridor_scores_varying(reference, comparison, inner, outer, exponent):
    """As :func:`corridor_scores` with per-sample half-widths (CORA with sigma-scaled widths)."""
    n = reference.size
    out = np.empty(n)
    for i in range(n):
        d = abs(comparison[i] - reference[i])
        if d < inner[i]:
            out[i] = 1.0
        elif d > outer[i]:
            out[i] = 0.0
        else:
            out[i] = ((outer[i] - d) / (outer[i] - inner[i])) ** exponent
    return out


@njit(**_JIT)
def pearson(x, x0, y, y0, m):
    """Pearson correlation of x[x0:x0+m] and y[y0:y0+m] (two-pass, clipped to [-1, 1] as
    numpy.corrcoef does; NaN when either segment is constant)."""
    sx = 0.0
    sy = 0.0
    for k in range(m):
        sx += x[x0 + k]
        sy += y[y0 + k]
    mx = sx / m
    my = sy / m
    sxy = 0.0
    sxx = 0.0
    syy = 0.0
    for k in range(m):
        dx = x[x0 + k] - mx
        dy = y[y0 + k] - my
        sxy += dx * dy
        sxx += dx * dx
        syy += dy * dy
    r = sxy / math.sqrt(sxx * syy)
    if r > 1.0:
        r = 1.0
    elif r < -1.0:
        r = -1.0
    return r


@njit(**_JIT)
def iso_phase_shift(reference, comparison, n_shifts):
    """ISO/TS 18571 phase search: the shift (in samples) of the comparison that maximises the
    Pearson correlation over the overlapping parts, for shifts 1..n_shifts-1 in both directions.

    Returns (shift, rho). shift > 0: the comparison lags (is late): reference[:-s] pairs with
    comparison[s:]; shift < 0: it leads. A candidate must beat the incumbent by more than
    ``tie`` (1e-12): ties keep the smaller shift, and of a pair the lagging candidate, tried
    first (ISO/TS 18571 prefers rho_L). objective_rating_metrics uses a strict ``>`` on
    numpy.corrcoef values, so where left and right correlations are mathematically equal (the
    comparison an affine copy of the reference with a negative factor) its choice depends on
    rounding; ours does not.
    """
    tie = 1e-12
    n = reference.size
    best = pearson(reference, 0, comparison, 0, n)
    shift = 0
    for s in range(1, n_shifts):
        m = n - s
        left = pearson(reference, 0, comparison, s, m)
        if left > best + tie:
            best = left
            shift = s
        right = pearson(reference, s, comparison, 0, m)
        if right > best + tie:
            best = right
            shift = -s
    return shift, best


@njit(**_JIT)
def dtw_band_path(x, y, band):
    """Dynamic time warping of x against y (equal length n) inside a Sakoe-Chiba band
    |i - j| <= band, squared-difference local cost, steps (-1, 0), (0, -1), (-1, -1) with unit
    weight. Returns (ix, iy): the warping path from (0, 0) to (n-1, n-1).

    Tie-breaking matches dtwalign (used by objective_rating_metrics): the cumulative cost takes the
    minimum of the three predecessors; backtracking prefers (-1, 0), then (0, -1), then (-1, -1).
    Storage is the band only: D[i, j - i + band].
    """
    n = x.size
    w = 2 * band + 1
    inf = np.inf
    D = np.full((n, w), inf)
    for i in range(n):
        j_lo = max(0, i - band)
        j_hi = min(n - 1, i + band)
        for j in range(j_lo, j_hi + 1):
            c = x[i] - y[j]
            c = c * c
            if i == 0 and j == 0:
                D[0, band] = c
                continue
            best = inf
            if i >= 1 and abs(i - 1 - j) <= band:  # (i-1, j)
                v = D[i - 1, j - i + 1 + band]
                if v < best:
                    best = v
            if j >= 1 and abs(i - j + 1) <= band:  # (i, j-1)
                v = D[i, j - 1 - i + band]
                if v < best:
                    best = v
            if i >= 1 and j >= 1:  # (i-1, j-1): always inside the band
                v = D[i - 1, j - i + band]
                if v < best:
                    best = v
            if best != inf:
                D[i, j - i + band] = best + c
    # backtrack
    ix = np.empty(2 * n, np.int64)
    iy = np.empty(2 * n, np.int64)
    i = n - 1
    j = n - 1
    k = 0
    ix[0] = i
    iy[0] = j
    k = 1
    while not (i == 0 and j == 0):
        c0 = inf
        c1 = inf
        c2 = inf
        if i >= 1 and abs(i - 1 - j) <= band:
            c0 = D[i - 1, j - i + 1 + band]
        if j >= 1 and abs(i - j + 1) <= band:
            c1 = D[i, j - 1 - i + band]
        if i >= 1 and j >= 1:
            c2 = D[i - 1, j - i + band]
        if c0 == inf and c1 == inf and c2 == inf:
            break
        if c0 <= c1 and c0 <= c2:
            i -= 1
        elif c1 <= c2:
            j -= 1
        else:
            i -= 1
            j -= 1
        ix[k] = i
        iy[k] = j
        k += 1
    return ix[:k][::-1].copy(), iy[:k][::-1].copy()


@njit(**_JIT)
def iso_slope(y, dt):
    """ISO/TS 18571 slope: central-difference derivative (one-sided at the ends, as
    numpy.gradient), smoothed by a centred 9-point moving average; the first and last four
    points use centred 1-, 3-, 5- and 7-point averages."""
    n = y.size
    d = np.empty(n)
    d[0] = (y[1] - y[0]) / dt
    d[n - 1] = (y[n - 1] - y[n - 2]) / dt
    for i in range(1, n - 1):
        d[i] = (y[i + 1] - y[i - 1]) / (2.0 * dt)
    out = np.empty(n)
    for i in range(4, n - 4):
        s = 0.0
        for k in range(-4, 5):
            s += d[i + k]
        out[i] = s / 9.0
    for idx in range(4):
        nr = 2 * idx + 1
        s0 = 0.0
        s1 = 0.0
        for k in range(nr):
            s0 += d[k]
            s1 += d[n - nr + k]
        out[idx] = s0 / nr
        out[n - 1 - idx] = s1 / nr
    return out


@njit(**_JIT)
def cora_cross_correlation(reference, comparison, max_shift):
    """CORA cross-correlation search: normalised (not mean-removed) cross-correlation
    K(s) = sum x_i y_{i+s} / sqrt(sum x_i^2 sum y_{i+s}^2) over the overlap, for s in
    [-max_shift, max_shift]. Returns (best shift, K at best, array of K over shifts).
    s > 0: the comparison lags. Ties keep the smallest |s| (lagging first)."""
    n = reference.size
    ks = np.empty(2 * max_shift + 1)
    best = -np.inf
    best_s = 0
    for a in range(0, max_shift + 1):
        for sign in (1, -1):
            if a == 0 and sign == -1:
                continue
            s = a * sign
            m = n - a
            sxy = 0.0
            sxx = 0.0
            syy = 0.0
            if s >= 0:
                for k in range(m):
                    xv = reference[k]
                    yv = comparison[k + a]
                    sxy += xv * yv
                    sxx += xv * xv
                    syy += yv * yv
            else:
                for k in range(m):
                    xv = reference[k + a]
                    yv = comparison[k]
                    sxy += xv * yv
                    sxx += xv * xv
                    syy += yv * yv
            den = math.sqrt(sxx * syy)
            kv = sxy / den if den > 0 else 0.0
            ks[s + max_shift] = kv
            if kv > best:
                best = kv
                best_s = s
    return best_s, best, ks


@njit(**_JIT)
def ellipse_envelope(cx, cy, rx, ry, grid):
    """Upper and lower envelope, on ``grid``, of axis-aligned ellipses centred (cx, cy) with
    semi-axes (rx, ry). NaN where no ellipse covers a grid point."""
    m = grid.size
    up = np.full(m, -np.inf)
    lo = np.full(m, np.inf)
    for k in range(cx.size):
        if rx[k] <= 0.0:
            continue
        g0 = np.searchsorted(grid, cx[k] - rx[k])
        for g in range(g0, m):
            u = (grid[g] - cx[k]) / rx[k]
            if u > 1.0:
                break
            h = ry[k] * math.sqrt(max(0.0, 1.0 - u * u))
            if cy[k] + h > up[g]:
                up[g] = cy[k] + h
            if cy[k] - h < lo[g]:
                lo[g] = cy[k] - h
    for g in range(m):
        if up[g] == -np.inf:
            up[g] = np.nan
            lo[g] = np.nan
    return up, lo
