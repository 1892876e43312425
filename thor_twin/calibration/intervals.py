"""How sure a calibration is: a 95 % interval per parameter and whether its tests pin it down.

Method (issue 11): a bootstrap over the rated (test, channel) units of a local quadratic
surrogate, at no extra simulation. The optimizer's own history supplies the points: the
``K`` best-scoring evaluations (``K = max(KEEP_PER_COEF · q, KEEP_MIN)``, ``q`` the number of
quadratic coefficients in ``n`` parameters) in the unit cube of the search ranges. Every unit's
score (a channel of a test) gets its own least-squares quadratic in the parameters over those
points; a bootstrap resample draws the units with replacement, and its optimum is the
maximiser of the resampled surrogate total over the region the points span (their bounding
box, widened by ``WIDEN`` of its size on each side, inside the search range). The 2.5 / 97.5 %
percentiles of the resampled optima are the interval.

What it measures: how far the best point moves when the channels that decide it are
re-weighted, i.e. how strongly and how consistently the data pull each parameter. A parameter
that few channels feel, or that the channels pull different ways (noise, compensation between
parameters along a flat ridge), gets a wide interval; one that every channel pins gets a
narrow one. A parameter whose interval spans more than ``IDENTIFIABLE_WIDTH`` of its search
range is flagged not identifiable. The check on the recovery benchmark (lab nuisance, several
hidden truths) is in docs/CALIBRATION.md.
"""
from __future__ import annotations

import numpy as np

from ..errors import ConfigError

KEEP_PER_COEF = 6
KEEP_MIN = 30
WIDEN = 0.5
N_BOOT = 1000
N_CANDIDATES = 3000
LEVEL = 0.95
IDENTIFIABLE_WIDTH = 0.2


def quadratic_features(d: np.ndarray) -> np.ndarray:
    """[1, d_i, d_i d_j (i <= j)] for rows of ``d`` (points x parameters)."""
    d = np.atleast_2d(d)
    n = d.shape[1]
    cols = [np.ones(d.shape[0])] + [d[:, i] for i in range(n)]
    cols += [d[:, i] * d[:, j] for i in range(n) for j in range(i, n)]
    return np.column_stack(cols)


def surrogate_intervals(x: np.ndarray, unit_scores: np.ndarray, seed: int = 0, n_boot: int = N_BOOT,
                        level: float = LEVEL) -> dict:
    """Bootstrap intervals from evaluated points.

    ``x``: (points, n) unit-cube coordinates of the evaluations; ``unit_scores``: (points,
    units) score of each rated unit at each point (higher is better). Returns ``{"best": (n,),
    "lo": (n,), "hi": (n,), "width": (n,), "points": K}`` in unit coordinates.
    """
    x = np.asarray(x, dtype=np.float64)
    s = np.asarray(unit_scores, dtype=np.float64)
    if x.ndim != 2 or s.ndim != 2 or x.shape[0] != s.shape[0]:
        raise ConfigError(f"intervals need points x parameters and points x units arrays "
                          f"(got {x.shape} and {s.shape})")
    if not np.all(np.isfinite(s)).any():
        raise ConfigError("intervals need finite unit scores")
    ok = np.all(np.isfinite(s), axis=1)
    x, s = x[ok], s[ok]
    n = x.shape[1]
    q = 1 + n + n * (n + 1) // 2
    k = max(KEEP_PER_COEF * q, KEEP_MIN)
    if x.shape[0] < q + 2:
        raise ConfigError(f"intervals need at least {q + 2} evaluated points for {n} parameter(s) "
                          f"(got {x.shape[0]}): give the optimizer a larger budget")
    total = s.mean(axis=1)
    keep = np.argsort(-total)[:min(k, x.shape[0])]
    xk, sk = x[keep], s[keep]
    centre = xk[0]
    phi = quadratic_features(xk - centre)
    coef, *_ = np.linalg.lstsq(phi, sk, rcond=None)          # (q, units)
    lo_box, hi_box = xk.min(axis=0), xk.max(axis=0)
    pad = WIDEN * np.maximum(hi_box - lo_box, 1e-3)
    lo_box, hi_box = np.clip(lo_box - pad, 0, 1), np.clip(hi_box + pad, 0, 1)
    rng = np.random.default_rng(seed)
    cand = np.vstack([xk, lo_box + rng.random((N_CANDIDATES, n)) * (hi_box - lo_box)])
    f = quadratic_features(cand - centre) @ coef              # (candidates, units)
    m = s.shape[1]
    w = rng.multinomial(m, np.full(m, 1.0 / m), size=n_boot).T.astype(np.float64)  # (units, boot)
    best_boot = cand[np.argmax(f @ w, axis=0)]                # (boot, n)
    best = cand[int(np.argmax(f.sum(axis=1)))]
    a = (1.0 - level) / 2.0
    lo = np.quantile(best_boot, a, axis=0)
    hi = np.quantile(best_boot, 1.0 - a, axis=0)
    return {"best": best, "lo": lo, "hi": hi, "width": hi - lo, "points": int(len(keep))}


def fit_intervals(objective, space, fit_result, seed: int = 0) -> dict:
    """``{param: {"interval": [lo, hi], "identifiable": bool, "width": share of range}}`` of a
    finished fit of a :class:`~thor_twin.calibration.objective.ReplayObjective` (its memo holds
    every evaluation of the history), in parameter units."""
    x, rows = [], []
    keys = None
    for h in fit_result.history:
        r = objective.evaluate(h["values"])  # memo hit: the fit evaluated it
        units = {(t, c): float(d["score"]) for t, ts in r.tests.items() for c, d in ts.channels.items()}
        if keys is None:
            keys = sorted(units)
        x.append(space.to_unit(h["values"]))
        rows.append([units.get(k, np.nan) for k in keys])
    res = surrogate_intervals(np.array(x), np.array(rows), seed=seed)
    out = {}
    for i, p in enumerate(space):
        lo, hi = p.at(float(res["lo"][i])), p.at(float(res["hi"][i]))
        width = float(res["width"][i])
        out[p.name] = {"interval": [lo, hi], "width": width, "identifiable": bool(width <= IDENTIFIABLE_WIDTH)}
    return out
