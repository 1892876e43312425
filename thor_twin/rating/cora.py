"""CORA (CORrelation and Analysis, Gehre, Gades & Wernicke 2009; PDB CORA 3.6 / CORAplus 4.0).

A corridor rating C and a cross-correlation rating (phase E_P, size E_G, progression E_V),
combined with weights; every parameter is in :class:`CORAParams`. The formulas (docs/RATING.md):

* evaluation interval (automatic): t_a = first time |x| >= A_THRES * max|x|, t_b = last time
  |x| >= B_THRES * max|x| (x the reference); T_MIN = t_a - A_EVAL * (t_b - t_a), T_MAX = t_b +
  B_DELTA_END * (t_b - t_a), both clipped to the record. ``t_min`` / ``t_max`` override it.
* corridor: inner / outer half-widths a_0 * Y_NORM (+ a_sigma * sigma(t)) and b_0 * Y_NORM
  (+ b_sigma * sigma(t)), Y_NORM = max|x| in the interval; per-sample score 1 / 0 / ((outer - d)
  / (outer - inner)) ** K; C = mean over the interval.
* cross correlation: the comparison y is shifted by delta (samples, both directions) while at
  least INT_MIN of the interval still overlaps; K(delta) = sum x y_delta / sqrt(sum x^2 sum
  y_delta^2) (normalised, not mean-removed) over the overlap; delta* maximises K.
  Phase: E_P = 1 for |delta*| <= D_MIN * T, 0 for >= D_MAX * T, ((D_MAX T - |delta*|) /
  (D_MAX T - D_MIN T)) ** K_P between (T the interval length). Size: E_G = (min(Ex, Ey) /
  max(Ex, Ey)) ** K_G with Ex, Ey the energies (sum of squares) of the overlapping parts at
  delta*. Progression: E_V = ((1 + K(delta*)) / 2) ** K_V.
* cross-correlation rating = (G_V E_V + G_G E_G + G_P E_P) / (G_V + G_G + G_P); total =
  (G_1 C + G_2 CC) / (G_1 + G_2).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from ..errors import InputDataError, UnknownNameError
from . import _kernels as K
from .iso18571 import check_pair


@dataclass(frozen=True)
class CORAParams:
    """CORA parameters (names as in the CORA global-parameter block)."""

    a_thres: float = 0.03
    b_thres: float = 0.075
    a_eval: float = 0.01
    b_delta_end: float = 0.2
    t_min: float | None = None     # None: automatic
    t_max: float | None = None
    k: float = 2.0                 # corridor exponent
    g_1: float = 0.5               # corridor weight
    a_0: float = 0.05
    b_0: float = 0.5
    a_sigma: float = 0.0
    b_sigma: float = 0.0
    d_min: float = 0.01
    d_max: float = 0.12
    int_min: float = 0.8
    k_v: float = 10.0
    k_g: float = 1.0
    k_p: float = 1.0
    g_v: float = 0.5
    g_g: float = 0.25
    g_p: float = 0.25
    g_2: float = 0.5               # cross-correlation weight
    release: str = "4.0"

    def __post_init__(self):
        if not 0 <= self.a_0 < self.b_0:
            raise InputDataError(f"CORA: need 0 <= a_0 < b_0, got {self.a_0}, {self.b_0}")
        if not 0 <= self.d_min < self.d_max:
            raise InputDataError(f"CORA: need 0 <= d_min < d_max, got {self.d_min}, {self.d_max}")
        if not 0 < self.int_min <= 1:
            raise InputDataError(f"CORA: int_min must lie in (0, 1], got {self.int_min}")
        if not 0 < self.a_thres <= 1 or not 0 < self.b_thres <= 1:
            raise InputDataError("CORA: a_thres and b_thres must lie in (0, 1]")
        if min(self.g_1, self.g_2, self.g_v, self.g_g, self.g_p) < 0 or self.g_1 + self.g_2 <= 0 \
                or self.g_v + self.g_g + self.g_p <= 0:
            raise InputDataError("CORA: weights must be non-negative with positive sums")

    # Effective weight of each component in the total (CORAResult.component_weights).
    @property
    def w_corridor(self) -> float:
        return self.g_1 / (self.g_1 + self.g_2)

    def _cc_share(self, g):
        return self.g_2 / (self.g_1 + self.g_2) * g / (self.g_v + self.g_g + self.g_p)

    @property
    def w_phase(self) -> float:
        return self._cc_share(self.g_p)

    @property
    def w_size(self) -> float:
        return self._cc_share(self.g_g)

    @property
    def w_progression(self) -> float:
        return self._cc_share(self.g_v)

    @classmethod
    def for_release(cls, release: str = "4.0", **overrides) -> "CORAParams":
        if release not in CORA_RELEASES:
            raise UnknownNameError(f"unknown CORA release {release!r}; known: {sorted(CORA_RELEASES)}")
        base = dict(CORA_RELEASES[release]["values"])
        base.update(overrides)
        return cls(release=release, **base)

    @classmethod
    def from_dict(cls, d: dict | None) -> "CORAParams":
        if d is None:
            return cls()
        d = dict(d)
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise UnknownNameError(f"unknown CORA parameter(s) {unknown}; known: {sorted(known)}")
        release = d.pop("release", "4.0")
        return cls.for_release(release, **d)


# The field defaults of CORAParams are the release defaults.
_DEFAULTS = {f.name: f.default for f in fields(CORAParams) if f.name not in ("t_min", "t_max", "release")}
CORA_RELEASES = {
    "4.0": {"values": dict(_DEFAULTS),
            "source": "CORAplus 4.0.5 default GLOBAL_PARAMETERS block (a published CORAplus "
                      "configuration file; PDB / Thunert, CORAplus release notes)"},
    "3.6": {"values": dict(_DEFAULTS),
            "source": "CORA 3.6 user's manual (Gehre & Stahlschmidt, PDB 2011) defaults, as recalled:"
                      " the same values as 4.0.5; not re-checked against the manual here"},
}


@dataclass(kw_only=True)
class CORAResult:
    total: float
    corridor: float
    phase: float
    size: float
    progression: float
    cross_correlation: float
    t: np.ndarray                  # the evaluation interval's time base
    reference: np.ndarray
    comparison: np.ndarray
    t_min: float
    t_max: float
    inner_lower: np.ndarray
    inner_upper: np.ndarray
    outer_lower: np.ndarray
    outer_upper: np.ndarray
    corridor_scores: np.ndarray
    shift_samples: int             # > 0: comparison lags
    shift_s: float
    k_max: float                   # normalised cross-correlation at the shift
    k_curve: np.ndarray = field(repr=False)  # K over shifts -max..+max
    y_norm: float = 0.0
    params: CORAParams = field(default_factory=CORAParams)

    metric = "cora"

    @property
    def components(self) -> dict:
        return {"corridor": self.corridor, "phase": self.phase, "size": self.size,
                "progression": self.progression}

    @property
    def component_weights(self) -> dict[str, float]:
        """The effective weight of each of :attr:`components` in :attr:`total` (same keys, same
        order): the corridor's ``g_1 / (g_1 + g_2)``, and the cross-correlation's share
        ``g_2 / (g_1 + g_2)`` split over phase, size and progression by ``g_p``, ``g_g``, ``g_v``."""
        p = self.params
        return {"corridor": float(p.w_corridor), "phase": float(p.w_phase), "size": float(p.w_size),
                "progression": float(p.w_progression)}

    def summary(self) -> dict:
        return {"total": self.total, **self.components, "cross_correlation": self.cross_correlation,
                "shift_s": self.shift_s, "shift_samples": self.shift_samples, "k_max": self.k_max,
                "t_min": self.t_min, "t_max": self.t_max, "release": self.params.release}


def evaluation_interval(t, reference, p: CORAParams) -> tuple[int, int]:
    """Indices [i0, i1] (inclusive) of the evaluation interval (see the module docstring)."""
    n = t.size
    if p.t_min is not None or p.t_max is not None:
        lo = t[0] if p.t_min is None else p.t_min
        hi = t[-1] if p.t_max is None else p.t_max
        i0 = int(np.searchsorted(t, lo - 1e-12, side="left"))
        i1 = int(np.searchsorted(t, hi + 1e-12, side="right")) - 1
    else:
        a = np.abs(reference)
        peak = a.max()
        above_a = np.nonzero(a >= p.a_thres * peak)[0]
        above_b = np.nonzero(a >= p.b_thres * peak)[0]
        ia, ib = int(above_a[0]), int(above_b[-1])
        span = t[ib] - t[ia]
        i0 = int(np.searchsorted(t, t[ia] - p.a_eval * span - 1e-12, side="left"))
        i1 = int(np.searchsorted(t, t[ib] + p.b_delta_end * span + 1e-12, side="right")) - 1
    i0, i1 = max(i0, 0), min(i1, n - 1)
    if i1 - i0 + 1 < 10:
        raise InputDataError(f"CORA: evaluation interval [{t[i0]:.6g}, {t[i1]:.6g}] s holds "
                             f"{i1 - i0 + 1} samples, need at least 10")
    return i0, i1


def cora(t, reference, comparison, params: CORAParams | dict | None = None, reference_std=None,
         name: str = "channel") -> CORAResult:
    """Rate ``comparison`` against ``reference`` with CORA. ``params``: CORAParams or a dict of
    overrides (``{"release": "3.6", "k_v": 5}``); ``reference_std``: per-sample standard deviation
    of the reference family (for a_sigma / b_sigma corridors)."""
    p = params if isinstance(params, CORAParams) else CORAParams.from_dict(params)
    what = f"CORA {name}"
    t, ref, cmp_, dt = check_pair(t, reference, comparison, what, min_samples=10)
    i0, i1 = evaluation_interval(t, ref, p)
    ti, x, y = t[i0:i1 + 1], ref[i0:i1 + 1], cmp_[i0:i1 + 1]
    n = x.size

    y_norm = float(np.max(np.abs(x)))
    if y_norm == 0:
        raise InputDataError(f"{what}: the reference is zero over the evaluation interval")
    if reference_std is not None:
        sd = np.asarray(reference_std, dtype=np.float64)
        if sd.shape != ref.shape or not np.all(np.isfinite(sd)) or np.any(sd < 0):
            raise InputDataError(f"{what}: reference_std must be finite, >= 0 and like the reference")
        sd = sd[i0:i1 + 1]
    else:
        sd = np.zeros(n)
    inner = p.a_0 * y_norm + p.a_sigma * sd
    outer = p.b_0 * y_norm + p.b_sigma * sd
    scores = K.corridor_scores_varying(x, y, inner, np.maximum(outer, inner + 1e-300), p.k)
    c = float(scores.mean())

    max_shift = int(math.floor((1.0 - p.int_min) * n + 1e-9))
    shift, kmax, kcurve = K.cora_cross_correlation(np.ascontiguousarray(x), np.ascontiguousarray(y), max_shift)
    T = ti[-1] - ti[0]
    d = abs(shift) * dt
    lo, hi = p.d_min * T, p.d_max * T
    if d <= lo:
        e_p = 1.0
    elif d >= hi:
        e_p = 0.0
    else:
        e_p = ((hi - d) / (hi - lo)) ** p.k_p
    a = abs(shift)
    xs, ys = (x[:n - a], y[a:]) if shift >= 0 else (x[a:], y[:n - a])
    ex, ey = float(np.dot(xs, xs)), float(np.dot(ys, ys))
    e_g = (min(ex, ey) / max(ex, ey)) ** p.k_g if max(ex, ey) > 0 else 0.0
    e_v = ((1.0 + max(kmax, -1.0)) / 2.0) ** p.k_v
    cc = (p.g_v * e_v + p.g_g * e_g + p.g_p * e_p) / (p.g_v + p.g_g + p.g_p)
    total = (p.g_1 * c + p.g_2 * cc) / (p.g_1 + p.g_2)
    return CORAResult(
        total=float(total), corridor=c, phase=float(e_p), size=float(e_g), progression=float(e_v),
        cross_correlation=float(cc), t=ti, reference=x, comparison=y, t_min=float(ti[0]),
        t_max=float(ti[-1]), inner_lower=x - inner, inner_upper=x + inner, outer_lower=x - outer,
        outer_upper=x + outer, corridor_scores=scores, shift_samples=int(shift),
        shift_s=float(shift * dt), k_max=float(kmax), k_curve=kcurve, y_norm=y_norm, params=p)

