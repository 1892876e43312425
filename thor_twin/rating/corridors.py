"""Characteristic averages and corridors of a family of curves, and an ISO 9790 style
biofidelity rating against them.

Two corridor methods, chosen by name (:data:`CORRIDOR_METHODS`, ``method=`` of
:func:`characteristic_corridor`); every :class:`Corridor` says which one made it (``.method``):

``"point-wise"`` — at each time of a common time base, the mean of the curves ± k standard
deviations (sample SD, n - 1). This is how the corridors distributed with the NBDL 15 g
volunteer data (``*_PointWiseAvg.mat``, ARCGen's test case) were computed: mean and
mean ± 1 SD, reproduced to 1e-15 of the signal range (tests/test_rating_corridors.py). Curves on
different time bases are interpolated onto a uniform grid over the span they all cover.

``"arc-length"`` — the characteristic average and corridor of ARCGen (Hartlen & Cronin 2022,
"Arc-Length Re-Parametrization and Signal Registration to Determine a Characteristic Average and
Statistical Response Corridors of Biomechanical Data", Front. Bioeng. Biotechnol. 10:843148),
written here from the paper and ARCGen's documented defaults (no ARCGen code; the GPL-3
``arcgen-python`` is a test-only oracle):

1. each axis is divided by the mean extent of the curves' bounding boxes (mean of the maxima
   minus mean of the minima), so that time and value weigh equally in the arc length;
2. each curve is re-parametrised by its normalised cumulative arc length s in [0, 1] (repeated
   arc-length points dropped) and resampled at ``n_points`` equally spaced s;
3. registration (``n_warp`` interior control points, 0 disables): each curve's s is warped by a
   monotone cubic (PCHIP) through (0, 0), ``n_warp`` control points (s_i, w_i) and (1, 1); the
   control points of all curves are chosen by SLSQP to maximise the mean pairwise correlation of
   the resampled curves (Nusholtz et al. 2009 score, x and y averaged) less a penalty
   ``warp_penalty`` × the mean over curves of sum((u - w(u))^2) over the n resampled u; bounds
   0.05-0.95, successive control points at least 0.05 apart, started evenly spaced;
4. at each resampled point the mean point (t_mean, y_mean) is the characteristic average, the
   sample SDs (sd_t, sd_y) the spread along both axes (``min_width``: SDs below that fraction of
   their maximum are raised to it, ARCGen's MinCorridorWidth);
5. the corridor is the envelope of the ellipses centred on the mean points with semi-axes
   (k sd_t, k sd_y). ARCGen traces that envelope by marching squares on a grid; here it is
   evaluated exactly on a uniform time grid (upper / lower bound per grid time), the form a
   rating in time needs.

Which to use: a family sampled on one time base whose features line up in time (the NBDL
runs) is what the point-wise method is made for, and it is what the data set's authors
distributed; the arc-length method suits families with different durations or time bases,
features shifted in time, or non-monotonic (hysteretic) responses, where a point-wise mean
blurs the features and its SD mixes timing with magnitude.

Biofidelity (ISO/TR 9790 style): per channel 10 if the response lies inside the corridor, 5 if
inside a corridor of twice its width about the same centre line, 0 otherwise; a response is
"inside" when at least ``coverage`` (default 1.0: every sample) of the corridor grid points
within the response's time span lie between the bounds. The rating is the weighted mean of the
channel ratings; >= 2.6 is acceptable (ISO/TR 9790 classes: excellent > 8.6, good > 6.5,
fair > 4.4, marginal > 2.6, unacceptable).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..errors import InputDataError, UnknownNameError
from ..signals.checks import finite_1d
from . import _kernels as K

BIOFIDELITY_CLASSES = ((8.6, "excellent"), (6.5, "good"), (4.4, "fair"), (2.6, "marginal"),
                       (-1.0, "unacceptable"))
ACCEPTABLE = 2.6


CORRIDOR_METHODS = ("point-wise", "arc-length")
# ARCGen's registration bounds and spacing of the warp control points (normalised arc length)
WARP_BOUNDS = (0.05, 0.95)
WARP_MIN_GAP = 0.05


@dataclass(kw_only=True)
class Corridor:
    """A characteristic average with its corridor."""

    t: np.ndarray            # uniform grid of the corridor
    lower: np.ndarray
    upper: np.ndarray
    average: np.ndarray      # characteristic average on the grid
    t_mean: np.ndarray = field(repr=False)   # mean points (arc-length: along the arc length)
    y_mean: np.ndarray = field(repr=False)
    sd_t: np.ndarray = field(repr=False)
    sd_y: np.ndarray = field(repr=False)
    k: float = 1.0
    n_curves: int = 0
    method: str = "arc-length"
    registration: dict = field(default_factory=dict, repr=False)  # arc-length: the warp fit

    @property
    def centre(self) -> np.ndarray:
        return 0.5 * (self.lower + self.upper)

    @property
    def half_width(self) -> np.ndarray:
        return 0.5 * (self.upper - self.lower)

    def sd_on_grid(self) -> np.ndarray:
        """The value SD at each grid time (point-wise: the SD itself; arc-length: the SD of the
        mean point at that time)."""
        return np.interp(self.t, np.maximum.accumulate(self.t_mean), self.sd_y)

    def widened(self, factor: float) -> "Corridor":
        """The corridor with its width scaled by ``factor`` about the same centre line."""
        c, h = self.centre, self.half_width * factor
        return Corridor(t=self.t, lower=c - h, upper=c + h, average=self.average, t_mean=self.t_mean,
                        y_mean=self.y_mean, sd_t=self.sd_t, sd_y=self.sd_y, k=self.k * factor,
                        n_curves=self.n_curves, method=self.method, registration=self.registration)


def _curve(c, i):
    if not (isinstance(c, (tuple, list)) and len(c) == 2):
        raise InputDataError(f"curve {i}: expected a (t, y) pair")
    t = finite_1d(c[0], f"curve {i} t", min_samples=2)
    y = finite_1d(c[1], f"curve {i} y", min_samples=2)
    if t.shape != y.shape:
        raise InputDataError(f"curve {i}: t has {t.size} samples, y {y.size}")
    if np.any(np.diff(t) <= 0):
        raise InputDataError(f"curve {i}: time stamps must be strictly increasing")
    return t, y


def _family(curves, k):
    curves = [_curve(c, i) for i, c in enumerate(curves)]
    if len(curves) < 2:
        raise InputDataError(f"a corridor needs at least 2 curves, got {len(curves)}")
    if not k > 0:
        raise InputDataError(f"corridor: need k > 0, got {k}")
    return curves


def _median_dt(curves) -> float:
    return float(np.median([np.median(np.diff(t)) for t, _ in curves]))


def characteristic_corridor(curves, k: float = 1.0, n_points: int = 400, dt: float | None = None,
                            method: str = "arc-length", n_warp: int = 2, warp_penalty: float = 1e-2,
                            min_width: float = 0.0) -> Corridor:
    """Characteristic average and a k-standard-deviation corridor of ``curves`` [(t, y), ...].

    ``method``: ``"arc-length"`` (ARCGen, with ``n_points``, ``n_warp``, ``warp_penalty``,
    ``min_width``) or ``"point-wise"`` (see the module docstring). ``dt``: the corridor grid step
    (default: the curves' median sample interval)."""
    if method == "point-wise":
        return pointwise_corridor(curves, k=k, dt=dt)
    if method == "arc-length":
        return arclength_corridor(curves, k=k, n_points=n_points, dt=dt, n_warp=n_warp,
                                  warp_penalty=warp_penalty, min_width=min_width)
    raise UnknownNameError(f"unknown corridor method {method!r}; known: {', '.join(CORRIDOR_METHODS)}")


def pointwise_corridor(curves, k: float = 1.0, dt: float | None = None) -> Corridor:
    """Mean ± k sample SD at each time. Curves that share one time base are used as they are (no
    interpolation); otherwise they are interpolated onto a uniform grid of step ``dt`` (default:
    the median sample interval) over the time span that every curve covers."""
    curves = _family(curves, k)
    t0 = curves[0][0]
    if dt is None and all(t.shape == t0.shape and np.array_equal(t, t0) for t, _ in curves):
        grid = t0
        yy = np.array([y for _, y in curves])
    else:
        lo = max(t[0] for t, _ in curves)
        hi = min(t[-1] for t, _ in curves)
        step = _median_dt(curves) if dt is None else float(dt)
        if not (step > 0 and hi - lo >= step):
            raise InputDataError(f"point-wise corridor: the curves share no common time span of at least "
                                 f"one step (common span {lo:.6g}..{hi:.6g} s, step {step:.6g} s)")
        grid = lo + step * np.arange(int(np.floor((hi - lo) / step + 1e-9)) + 1)
        yy = np.array([np.interp(grid, t, y) for t, y in curves])
    mean = yy.mean(axis=0)
    sd = yy.std(axis=0, ddof=1)
    return Corridor(t=grid.copy(), lower=mean - k * sd, upper=mean + k * sd, average=mean, t_mean=grid.copy(),
                    y_mean=mean, sd_t=np.zeros_like(sd), sd_y=sd, k=float(k), n_curves=len(curves),
                    method="point-wise", registration={})


# ---------------------------------------------------------------------------- arc-length (ARCGen)
def _arc_parametrise(curves):
    """Each curve's points with their normalised arc length in the bounding-box scaling
    (steps 1-2 of the module docstring); repeated arc-length values dropped (first kept)."""
    x_ext = np.mean([t.max() for t, _ in curves]) - np.mean([t.min() for t, _ in curves])
    y_ext = np.mean([y.max() for _, y in curves]) - np.mean([y.min() for _, y in curves])
    if not (x_ext > 0 and y_ext > 0):
        raise InputDataError("arc-length corridor: the curves' mean extent in time or value is zero "
                             "(a family of constant curves has no arc length to average along)")
    out = []
    for t, y in curves:
        s = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(t) / x_ext, np.diff(y) / y_ext))))
        s /= s[-1]
        keep = np.concatenate(([True], np.diff(s) > 0))
        out.append((s[keep], t[keep], y[keep]))
    return out


def _pchip_slopes(x, y):
    """Slopes of the monotone piecewise-cubic Hermite interpolant (Fritsch & Carlson 1980, with the
    one-sided three-point end slopes of Moler's pchip) through each row of (x, y): arrays
    (curves, knots), knots >= 3 and strictly increasing. Equals scipy's PchipInterpolator."""
    h = np.diff(x, axis=1)
    m = np.diff(y, axis=1) / h
    d = np.zeros_like(x)
    w1 = 2.0 * h[:, 1:] + h[:, :-1]
    w2 = h[:, 1:] + 2.0 * h[:, :-1]
    same = (np.sign(m[:, 1:]) * np.sign(m[:, :-1])) > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        harm = (w1 + w2) / (w1 / m[:, :-1] + w2 / m[:, 1:])
    d[:, 1:-1] = np.where(same, harm, 0.0)
    for end, (h0, h1, m0, m1) in ((0, (h[:, 0], h[:, 1], m[:, 0], m[:, 1])),
                                 (-1, (h[:, -1], h[:, -2], m[:, -1], m[:, -2]))):
        e = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
        e = np.where(np.sign(e) != np.sign(m0), 0.0, e)
        e = np.where((np.sign(m0) != np.sign(m1)) & (np.abs(e) > 3.0 * np.abs(m0)), 3.0 * m0, e)
        d[:, end] = e
    return d


@njit(cache=True)
def _pchip_row(x, y, d, q):
    """The Hermite cubic of knots (x, y) with slopes d at the ascending points q."""
    out = np.empty(q.size)
    j = 0
    last = x.size - 2
    for i in range(q.size):
        while j < last and q[i] >= x[j + 1]:
            j += 1
        h = x[j + 1] - x[j]
        s = (q[i] - x[j]) / h
        out[i] = ((1 + 2 * s) * (1 - s) ** 2 * y[j] + s * (1 - s) ** 2 * h * d[j]
                  + s * s * (3 - 2 * s) * y[j + 1] + s * s * (s - 1) * h * d[j + 1])
    return out


def _pchip_eval(x, y, d, q):
    """The interpolant of :func:`_pchip_slopes` of row i evaluated at the ascending q[i]."""
    return np.array([_pchip_row(x[i], y[i], d[i], q[i]) for i in range(x.shape[0])])


def _resample_warped(param, warps, u):
    """Curves resampled at warped arc length ``u``; ``warps`` (s_ctrl, w_ctrl, slopes) arrays
    (curves, knots) or None."""
    xs = np.empty((len(param), u.size))
    ys = np.empty_like(xs)
    for i, (s, t, y) in enumerate(param):
        w = s if warps is None else _pchip_row(warps[0][i], warps[1][i], warps[2][i], s)
        xs[i] = np.interp(u, w, t)
        ys[i] = np.interp(u, w, y)
    return xs, ys


def _correlation_score(xs, ys) -> float:
    """Mean off-diagonal correlation coefficient of the curves, x and y averaged (Nusholtz 2009)."""
    n = xs.shape[0]
    cx = (np.corrcoef(xs).sum() - n) / (n * (n - 1))
    cy = (np.corrcoef(ys).sum() - n) / (n * (n - 1))
    return 0.5 * (cx + cy)


def _warps(z, n_curves, n_warp):
    """Control points from the optimiser's vector: column j holds the j-th interior point of every
    curve, its warped positions (rows 0..n-1) above its arc-length positions (rows n..2n-1).
    Returns (s_ctrl, w_ctrl, slopes), each (curves, n_warp + 2)."""
    a = z.reshape((2 * n_curves, n_warp), order="F")
    zeros, ones = np.zeros((n_curves, 1)), np.ones((n_curves, 1))
    s_ctrl = np.hstack((zeros, a[n_curves:], ones))
    w_ctrl = np.hstack((zeros, a[:n_curves], ones))
    return s_ctrl, w_ctrl, _pchip_slopes(s_ctrl, w_ctrl)


def _register(param, n_points, n_warp, warp_penalty):
    """Step 3: the control points that maximise correlation less the warp penalty (SLSQP)."""
    from scipy.optimize import LinearConstraint, minimize

    n = len(param)
    u = np.linspace(0.0, 1.0, n_points)
    uu = np.tile(u, (n, 1))

    def cost(z):
        warps = _warps(z, n, n_warp)
        penalty = np.mean(np.sum((uu - _pchip_eval(*warps, uu)) ** 2, axis=1))
        return 1.0 - _correlation_score(*_resample_warped(param, warps, u)) + warp_penalty * penalty

    m = 2 * n
    z0 = np.repeat(np.arange(1, n_warp + 1) / (n_warp + 1.0), m)
    constraints = []
    if n_warp > 1:  # z[r + j m] - z[r + (j + 1) m] <= -gap for every row r and successive j
        rows = (n_warp - 1) * m
        a = np.zeros((rows, n_warp * m))
        idx = np.arange(rows)
        a[idx, idx] = 1.0
        a[idx, idx + m] = -1.0
        constraints = LinearConstraint(a, -np.inf, -WARP_MIN_GAP)
    res = minimize(cost, z0, method="SLSQP", bounds=[WARP_BOUNDS] * z0.size, constraints=constraints)
    warps = _warps(res.x, n, n_warp)
    return warps, {
        "n_warp": int(n_warp), "warp_penalty": float(warp_penalty), "optimizer": "SLSQP",
        "converged": bool(res.success), "message": str(res.message), "iterations": int(res.nit),
        "correlation_before": float(_correlation_score(*_resample_warped(param, None, u))),
        "correlation_after": float(_correlation_score(*_resample_warped(param, warps, u))),
        "cost": float(res.fun),
        "control_points": {"arc_length": warps[0][:, 1:-1].tolist(), "warped": warps[1][:, 1:-1].tolist()}}


def arclength_corridor(curves, k: float = 1.0, n_points: int = 400, dt: float | None = None,
                       n_warp: int = 2, warp_penalty: float = 1e-2, min_width: float = 0.0,
                       control_points=None) -> Corridor:
    """ARCGen characteristic average and k-SD corridor (see the module docstring, steps 1-5).

    ``control_points``: (arc_length, warped), each (curves, n_warp), to use a registration
    already found (e.g. a published one) instead of fitting it."""
    curves = _family(curves, k)
    if n_points < 10 or not (isinstance(n_warp, (int, np.integer)) and 0 <= n_warp < 15):
        raise InputDataError(f"arc-length corridor: need n_points >= 10 and 0 <= n_warp < 15, "
                             f"got {n_points}, {n_warp}")
    if not (warp_penalty >= 0 and 0 <= min_width <= 1):
        raise InputDataError(f"arc-length corridor: need warp_penalty >= 0 and 0 <= min_width <= 1, "
                             f"got {warp_penalty}, {min_width}")
    param = _arc_parametrise(curves)
    u = np.linspace(0.0, 1.0, n_points)
    warps, registration = (None, {"n_warp": 0})
    if control_points is not None:
        s_c, w_c = (np.atleast_2d(np.asarray(a, dtype=float)) for a in control_points)
        if s_c.shape != w_c.shape or s_c.shape[0] != len(curves):
            raise InputDataError(f"arc-length corridor: control points must be two (curves, n) arrays "
                                 f"for {len(curves)} curves, got {s_c.shape} and {w_c.shape}")
        ends = np.zeros((len(curves), 1)), np.ones((len(curves), 1))
        s_c, w_c = np.hstack((ends[0], s_c, ends[1])), np.hstack((ends[0], w_c, ends[1]))
        if np.any(np.diff(s_c, axis=1) <= 0) or np.any(np.diff(w_c, axis=1) <= 0):
            raise InputDataError("arc-length corridor: control points must increase strictly within (0, 1)")
        warps = (s_c, w_c, _pchip_slopes(s_c, w_c))
        registration = {"n_warp": int(s_c.shape[1] - 2), "given": True}
    elif n_warp > 0:
        warps, registration = _register(param, n_points, n_warp, warp_penalty)
    tt, yy = _resample_warped(param, warps, u)
    t_mean, y_mean = tt.mean(axis=0), yy.mean(axis=0)
    sd_t, sd_y = tt.std(axis=0, ddof=1), yy.std(axis=0, ddof=1)
    if min_width > 0:
        sd_t = np.maximum(sd_t, min_width * sd_t.max())
        sd_y = np.maximum(sd_y, min_width * sd_y.max())
    if dt is None:
        dt = _median_dt(curves)
    grid = np.arange(t_mean[0], t_mean[-1] + 0.5 * dt, dt)
    # an ellipse narrower than the grid step would fall between grid points: widen it to half
    # a step so that every mean point reaches the grid.
    rx = np.maximum(k * sd_t, 0.5 * dt)
    upper, lower = K.ellipse_envelope(t_mean, y_mean, rx, k * sd_y, grid)
    average = np.interp(grid, np.maximum.accumulate(t_mean), y_mean)
    # where the SD vanishes (all curves start at 0) the ellipses shrink to their centres and the
    # chords of the average between them fall outside: the corridor always holds the average
    ok = np.isfinite(upper)
    upper = np.where(ok, np.maximum(upper, average), average)
    lower = np.where(ok, np.minimum(lower, average), average)
    return Corridor(t=grid, lower=lower, upper=upper, average=average, t_mean=t_mean, y_mean=y_mean, sd_t=sd_t,
                    sd_y=sd_y, k=float(k), n_curves=len(curves), method="arc-length", registration=registration)


@dataclass(kw_only=True)
class ChannelBiofidelity:
    rating: float            # 10, 5 or 0
    inside_fraction: float   # of the corridor points in the response's span
    inside_double_fraction: float
    n_points: int


@dataclass(kw_only=True)
class BiofidelityResult:
    rating: float
    channels: dict
    weights: dict
    coverage: float

    @property
    def acceptable(self) -> bool:
        return self.rating >= ACCEPTABLE

    @property
    def classification(self) -> str:
        for limit, name in BIOFIDELITY_CLASSES:
            if self.rating > limit:
                return name
        return "unacceptable"


def _inside_fraction(corridor: Corridor, t, y):
    sel = (corridor.t >= t[0]) & (corridor.t <= t[-1])
    if not sel.any():
        raise InputDataError("biofidelity: the response does not overlap the corridor in time")
    yi = np.interp(corridor.t[sel], t, y)
    inside = (yi >= corridor.lower[sel]) & (yi <= corridor.upper[sel])
    return float(inside.mean()), int(sel.sum())


def biofidelity(corridors: dict, responses: dict, weights: dict | None = None,
                coverage: float = 1.0) -> BiofidelityResult:
    """ISO 9790 style rating of ``responses`` {name: (t, y)} against ``corridors`` {name: Corridor}."""
    if not 0 < coverage <= 1:
        raise InputDataError(f"biofidelity: coverage must lie in (0, 1], got {coverage}")
    missing = sorted(set(corridors) - set(responses))
    if missing:
        raise InputDataError(f"biofidelity: no response for corridor(s) {missing}")
    w = {name: 1.0 for name in corridors} if weights is None else {n: float(weights[n]) for n in corridors}
    if sum(w.values()) <= 0:
        raise InputDataError("biofidelity: weights sum to zero")
    out = {}
    for name, cor in corridors.items():
        t, y = _curve(responses[name], name)
        f1, n = _inside_fraction(cor, t, y)
        f2, _ = _inside_fraction(cor.widened(2.0), t, y)
        rating = 10.0 if f1 >= coverage else 5.0 if f2 >= coverage else 0.0
        out[name] = ChannelBiofidelity(rating=rating, inside_fraction=f1, inside_double_fraction=f2, n_points=n)
    total = sum(w[nm] * out[nm].rating for nm in out) / sum(w.values())
    return BiofidelityResult(rating=float(total), channels=out, weights=w, coverage=coverage)
