"""ISO/TS 18571:2014 objective rating of a comparison curve against a reference curve.

Four component scores in [0, 1] and their weighted total (docs/RATING.md has the details):

* corridor Z: per-sample score in an inner / outer corridor of half-width a0 / b0 times the
  absolute maximum of the reference, exponent kz between them; Z is the mean over samples;
* phase E_P: the comparison is shifted (up to 20 % of the samples, both directions) to maximise
  the Pearson correlation; E_P = ((eps_p N - |n|) / (eps_p N)) ** kp, 0 at or beyond eps_p N;
* magnitude E_M: on the phase-shifted curves, dynamic time warping (Sakoe-Chiba band 10 % of the
  samples) aligns the curves; eps_mag = L1(warped comparison - warped reference) / L1(warped
  reference); E_M = ((eps_m - eps_mag) / eps_m) ** km, 0 beyond eps_m;
* slope E_S: on the phase-shifted curves, central-difference derivatives smoothed by a 9-point
  average; eps_slope = L1 difference / L1 of the reference's; E_S = (e_s - eps_slope) / e_s.

Conventions follow ``objective_rating_metrics`` 1.3 (the public implementation our tests check
against): corridor on the unshifted curves, the lagging shift tried first and kept on ties, the
DTW tie-breaking of dtwalign. Signals are rated on a 10 kHz grid (the sample rate ISO/TS 18571
prescribes): other rates are linearly resampled to 10 kHz first (``.resampled`` says so).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputDataError
from ..signals.resample import resample_to_rate
from ..testdata import check_uniform
from . import _kernels as K

ISO_RATE_HZ = 10_000.0
MIN_SAMPLES = 20  # the slope needs 9-point windows; the phase search needs room to shift

# Grades of ISO/TS 18571 Table 4.
GRADES = ((0.94, "excellent"), (0.80, "good"), (0.58, "fair"), (-math.inf, "poor"))


@dataclass(frozen=True)
class ISO18571Params:
    """Parameters of ISO/TS 18571:2014 (defaults: Table 1 and 3 of the TS)."""

    a0: float = 0.05        # inner corridor half-width, fraction of max |reference|
    b0: float = 0.50        # outer corridor half-width
    kz: float = 2.0         # corridor exponent
    eps_p: float = 0.20     # maximum allowed shift, fraction of the samples (1 - init_min)
    kp: float = 1.0         # phase exponent
    eps_m: float = 0.50     # magnitude error at which the score reaches 0
    km: float = 1.0         # magnitude exponent
    e_s: float = 2.0        # slope error at which the score reaches 0
    dtw_window: float = 0.10  # Sakoe-Chiba band, fraction of the samples
    w_corridor: float = 0.4
    w_phase: float = 0.2
    w_magnitude: float = 0.2
    w_slope: float = 0.2

    def __post_init__(self):
        if not 0 <= self.a0 < self.b0:
            raise InputDataError(f"ISO 18571: need 0 <= a0 < b0, got a0={self.a0}, b0={self.b0}")
        w = self.w_corridor + self.w_phase + self.w_magnitude + self.w_slope
        if abs(w - 1.0) > 1e-9:
            raise InputDataError(f"ISO 18571: weights must sum to 1, got {w}")
        if not 0 < self.eps_p < 1:
            raise InputDataError(f"ISO 18571: eps_p must lie in (0, 1), got {self.eps_p}")


@dataclass(kw_only=True)
class ISO18571Result:
    """Scores and the per-sample internals a plot or a gap diagnosis needs."""

    total: float
    corridor: float
    phase: float
    magnitude: float
    slope: float
    t: np.ndarray                    # time base rated on (10 kHz)
    reference: np.ndarray
    comparison: np.ndarray
    inner_lower: np.ndarray          # corridor bounds around the reference
    inner_upper: np.ndarray
    outer_lower: np.ndarray
    outer_upper: np.ndarray
    corridor_scores: np.ndarray      # per-sample corridor score in [0, 1]
    shift_samples: int               # > 0: comparison lags (is late) by that many samples
    shift_s: float
    rho: float                       # Pearson correlation at the chosen shift
    t_shifted: np.ndarray            # reference time of the overlapping, shifted pair
    reference_shifted: np.ndarray
    comparison_shifted: np.ndarray
    warp_ref_index: np.ndarray       # DTW path (indices into the shifted arrays)
    warp_cmp_index: np.ndarray
    reference_warped: np.ndarray
    comparison_warped: np.ndarray
    magnitude_error: float
    reference_slope: np.ndarray      # smoothed derivatives of the shifted curves
    comparison_slope: np.ndarray
    slope_error: float
    params: ISO18571Params = field(default_factory=ISO18571Params)
    resampled: bool = False

    metric = "iso18571"

    @property
    def grade(self) -> str:
        return grade(self.total)

    @property
    def components(self) -> dict:
        return {"corridor": self.corridor, "phase": self.phase, "magnitude": self.magnitude,
                "slope": self.slope}

    @property
    def component_weights(self) -> dict[str, float]:
        """The weight of each of :attr:`components` in :attr:`total` (same keys, same order;
        ``total = sum(component_weights[k] * components[k])``, TS 18571 eq. 12)."""
        p = self.params
        return {"corridor": float(p.w_corridor), "phase": float(p.w_phase),
                "magnitude": float(p.w_magnitude), "slope": float(p.w_slope)}

    def summary(self) -> dict:
        return {"total": self.total, **self.components, "grade": self.grade,
                "shift_s": self.shift_s, "shift_samples": self.shift_samples, "rho": self.rho,
                "magnitude_error": self.magnitude_error, "slope_error": self.slope_error,
                "resampled": self.resampled}


def grade(total: float) -> str:
    for limit, name in GRADES:
        if total > limit:
            return name
    return "poor"


def check_pair(t, reference, comparison, what: str, min_samples: int = MIN_SAMPLES):
    """Validate a (t, reference, comparison) triple; return float arrays and dt."""
    t = np.asarray(t, dtype=np.float64)
    ref = np.asarray(reference, dtype=np.float64)
    cmp_ = np.asarray(comparison, dtype=np.float64)
    for name, arr in (("time base", t), ("reference", ref), ("comparison", cmp_)):
        if arr.ndim != 1:
            raise InputDataError(f"{what}: {name} must be 1-D, got shape {arr.shape}")
        bad = ~np.isfinite(arr)
        if bad.any():
            raise InputDataError(f"{what}: {name} has NaN/Inf at sample {int(np.argmax(bad))}")
    if not (t.size == ref.size == cmp_.size):
        raise InputDataError(f"{what}: lengths differ (time base {t.size}, reference {ref.size}, "
                             f"comparison {cmp_.size}); put both curves on one time base first "
                             f"(thor_twin.signals.resample)")
    if t.size < min_samples:
        raise InputDataError(f"{what}: {t.size} samples, need at least {min_samples}")
    dt = check_uniform(t, what=f"{what} time base")
    if not np.any(ref != 0.0):
        raise InputDataError(f"{what}: the reference is all zero; a rating relative to it is undefined")
    return t, ref, cmp_, dt


def _to_iso_rate(t, ref, cmp_, dt, what):
    if abs(dt * ISO_RATE_HZ - 1.0) <= 1e-6:
        return t, ref, cmp_, False
    grid, ref_r = resample_to_rate(t, ref, ISO_RATE_HZ, name=f"{what} reference")
    cmp_r = np.interp(grid, t, cmp_)
    if grid.size < MIN_SAMPLES:
        raise InputDataError(f"{what}: {grid.size} samples at 10 kHz, need at least {MIN_SAMPLES}")
    return grid, ref_r, cmp_r, True


def iso18571(t, reference, comparison, params: ISO18571Params | None = None,
             name: str = "channel") -> ISO18571Result:
    """Rate ``comparison`` against ``reference`` (same time base ``t``, s) per ISO/TS 18571."""
    p = params or ISO18571Params()
    what = f"ISO 18571 {name}"
    t, ref, cmp_, dt = check_pair(t, reference, comparison, what)
    t, ref, cmp_, resampled = _to_iso_rate(t, ref, cmp_, dt, what)
    dt = 1.0 / ISO_RATE_HZ if resampled else dt
    n = ref.size

    # corridor (unshifted curves)
    norm = float(np.max(np.abs(ref)))
    inner, outer = p.a0 * norm, p.b0 * norm
    scores = K.corridor_scores(ref, cmp_, inner, outer, p.kz)
    z = float(np.sum(scores) / n)

    # phase
    max_shift = round(p.eps_p, 2)
    n_shifts = int(math.floor(n * max_shift) + 1)
    shift, rho = K.iso_phase_shift(ref, cmp_, n_shifts)
    threshold = n * max_shift
    a = abs(shift)
    if a == 0:
        e_p = 1.0
    elif a >= threshold:
        e_p = 0.0
    else:
        e_p = ((threshold - a) / threshold) ** p.kp
    if shift > 0:
        t_s, ref_s, cmp_s = t[:n - shift], ref[:n - shift], cmp_[shift:]
    elif shift < 0:
        t_s, ref_s, cmp_s = t[-shift:], ref[-shift:], cmp_[:n + shift]
    else:
        t_s, ref_s, cmp_s = t, ref, cmp_
    ref_s = np.ascontiguousarray(ref_s)
    cmp_s = np.ascontiguousarray(cmp_s)

    # magnitude (DTW on the shifted curves)
    m = ref_s.size
    band = int(math.ceil(p.dtw_window * m)) - 1
    icmp, iref = K.dtw_band_path(cmp_s, ref_s, max(band, 0))
    cmp_w, ref_w = cmp_s[icmp], ref_s[iref]
    den = float(np.sum(np.abs(ref_w)))
    e_mag = float(np.sum(np.abs(cmp_w - ref_w)) / den) if den > 0 else math.inf
    if e_mag == 0:
        e_m = 1.0
    elif e_mag > p.eps_m:
        e_m = 0.0
    else:
        e_m = ((p.eps_m - e_mag) / p.eps_m) ** p.km

    # slope
    d_ref = K.iso_slope(ref_s, dt)
    d_cmp = K.iso_slope(cmp_s, dt)
    den = float(np.sum(np.abs(d_ref)))
    e_sl = float(np.sum(np.abs(d_cmp - d_ref)) / den) if den > 0 else math.inf
    if e_sl <= 0:
        e_s = 1.0
    elif e_sl >= p.e_s:
        e_s = 0.0
    else:
        e_s = (p.e_s - e_sl) / p.e_s

    total = p.w_corridor * z + p.w_phase * e_p + p.w_magnitude * e_m + p.w_slope * e_s
    return ISO18571Result(
        total=float(total), corridor=z, phase=float(e_p), magnitude=float(e_m), slope=float(e_s),
        t=t, reference=ref, comparison=cmp_,
        inner_lower=ref - inner, inner_upper=ref + inner, outer_lower=ref - outer, outer_upper=ref + outer,
        corridor_scores=scores, shift_samples=int(shift), shift_s=float(shift * dt), rho=float(rho),
        t_shifted=t_s, reference_shifted=ref_s, comparison_shifted=cmp_s,
        warp_ref_index=iref, warp_cmp_index=icmp, reference_warped=ref_w, comparison_warped=cmp_w,
        magnitude_error=e_mag, reference_slope=d_ref, comparison_slope=d_cmp, slope_error=e_sl,
        params=p, resampled=resampled)
