"""Where the gap lies: time windows, frequency bands and rating components of each channel.

The rating says *how large* a channel's gap is (1 - score); these functions say *where* in the
signal it sits. Both work on the residual between the test and the twin, as the rating sees
them (CFC-filtered, on the test's time base), normalised by the test's peak so that channels of
different units share one scale:

- time: the residual energy per window of a fixed grid; the channel's gap is shared among the
  windows in proportion to their residual energy (the gap map: rows sum to the channel's gap),
  and the shortest contiguous span holding at least half of the residual energy is "the window
  that carries it";
- frequency: the residual energy per octave band (periodogram of the residual, Parseval), and the
  shortest contiguous run of bands holding at least half of it;
- rating component: the channel's gap split into the weighted deficits ``w_k (1 - s_k)`` of the
  metric's components (ISO/TS 18571 corridor / phase / magnitude / slope, or CORA's); they sum to
  the channel's gap.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputDataError

# Share of the residual energy that the reported window / band span must hold.
CARRY_FRACTION = 0.5
# Width of the gap-map time windows (s); 10 ms resolves the phases of a 40-100 ms rise pulse.
WINDOW_S = 0.010
# Lowest octave band edge (Hz); the band below it holds DC..1 Hz (offsets, drift).
OCTAVE_LOW_HZ = 1.0


@dataclass(kw_only=True)
class Localisation:
    """Where one channel's residual sits on one test (or aggregated over tests)."""

    window_edges: np.ndarray   # (W+1,) s
    window_energy: np.ndarray  # (W,) normalised residual energy per window
    band_edges: np.ndarray     # (B+1,) Hz
    band_energy: np.ndarray    # (B,) normalised residual energy per band

    @property
    def window_s(self) -> tuple[float, float]:
        i, j = shortest_span(self.window_energy, CARRY_FRACTION)
        return float(self.window_edges[i]), float(self.window_edges[j + 1])

    @property
    def band_hz(self) -> tuple[float, float]:
        i, j = shortest_span(self.band_energy, CARRY_FRACTION)
        return float(self.band_edges[i]), float(self.band_edges[j + 1])

    def gap_by_window(self, gap: float) -> np.ndarray:
        """The channel's gap shared among the windows by residual energy (sums to ``gap``)."""
        total = float(self.window_energy.sum())
        if total <= 0.0:
            return np.zeros_like(self.window_energy)
        return gap * self.window_energy / total

    def __add__(self, other: "Localisation") -> "Localisation":
        if not (np.array_equal(self.window_edges, other.window_edges)
                and np.array_equal(self.band_edges, other.band_edges)):
            raise InputDataError("cannot add localisations on different window / band grids")
        return Localisation(window_edges=self.window_edges,
                            window_energy=self.window_energy + other.window_energy, band_edges=self.band_edges,
                            band_energy=self.band_energy + other.band_energy)


def shortest_span(energy: np.ndarray, fraction: float = CARRY_FRACTION) -> tuple[int, int]:
    """Indices ``(i, j)`` of the shortest contiguous run ``energy[i..j]`` whose sum is at least
    ``fraction`` of the total (the earliest one among equally short runs). All-zero energy gives
    the whole range."""
    e = np.asarray(energy, dtype=np.float64)
    if e.ndim != 1 or e.size == 0:
        raise InputDataError("shortest_span needs a non-empty 1-D energy array")
    if np.any(e < 0) or not np.all(np.isfinite(e)):
        raise InputDataError("shortest_span: energies must be finite and >= 0")
    total = e.sum()
    if total <= 0:
        return 0, e.size - 1
    need = fraction * total * (1.0 - 1e-12)
    best = (0, e.size - 1)
    acc, i = 0.0, 0
    for j in range(e.size):  # two pointers: e >= 0, so the sum grows with j and shrinks with i
        acc += e[j]
        while i < j and acc - e[i] >= need:
            acc -= e[i]
            i += 1
        if acc >= need and (j - i) < (best[1] - best[0]):
            best = (i, j)
    return best


def window_grid(t_end: float, width: float = WINDOW_S, t_start: float = 0.0) -> np.ndarray:
    """Window edges t_start, t_start + width, ... covering [t_start, t_end]."""
    if not (t_end > t_start and width > 0):
        raise InputDataError(f"window grid needs t_end > t_start and width > 0 "
                             f"(got {t_start}, {t_end}, {width})")
    n = int(np.ceil((t_end - t_start) / width - 1e-9))
    return t_start + np.arange(n + 1) * width


def octave_edges(rate_hz: float) -> np.ndarray:
    """Band edges 0, 1, 2, 4, ... Hz up to the Nyquist frequency (last edge = Nyquist)."""
    nyq = rate_hz / 2.0
    edges = [0.0]
    f = OCTAVE_LOW_HZ
    while f < nyq:
        edges.append(f)
        f *= 2.0
    edges.append(nyq)
    return np.asarray(edges)


def localise(t: np.ndarray, reference: np.ndarray, comparison: np.ndarray,
             window_edges: np.ndarray | None = None, band_edges: np.ndarray | None = None,
             scale: float | None = None) -> Localisation:
    """Residual energy of ``comparison - reference`` per time window and per octave band.

    ``scale`` normalises the residual (default: the reference's peak magnitude), so that the
    energies of different channels are comparable. Times are those of ``t`` (s, uniform).
    """
    t = np.asarray(t, dtype=np.float64)
    ref = np.asarray(reference, dtype=np.float64)
    cmp_ = np.asarray(comparison, dtype=np.float64)
    if not (t.shape == ref.shape == cmp_.shape) or t.ndim != 1 or t.size < 4:
        raise InputDataError(f"localise: t, reference and comparison must be 1-D of one length >= 4 "
                             f"(got {t.shape}, {ref.shape}, {cmp_.shape})")
    if not (np.all(np.isfinite(ref)) and np.all(np.isfinite(cmp_))):
        raise InputDataError("localise: reference or comparison contains NaN/Inf")
    dt = float((t[-1] - t[0]) / (t.size - 1))
    if scale is None:
        scale = float(np.max(np.abs(ref)))
    if not scale > 0:
        scale = max(float(np.max(np.abs(cmp_))), 1e-300)
    r = (cmp_ - ref) / scale
    if window_edges is None:
        window_edges = window_grid(t[-1] + dt, t_start=min(0.0, float(t[0])))
    if band_edges is None:
        band_edges = octave_edges(1.0 / dt)
    # time: residual energy per window (integral of r^2 dt)
    idx = np.searchsorted(window_edges, t, side="right") - 1
    inside = (idx >= 0) & (idx < window_edges.size - 1)
    w_energy = np.bincount(idx[inside], weights=r[inside] ** 2 * dt, minlength=window_edges.size - 1)
    # frequency: one-sided periodogram, scaled so that its sum equals the time-domain energy
    spec = np.fft.rfft(r)
    f = np.fft.rfftfreq(r.size, dt)
    power = np.abs(spec) ** 2
    power[1:] *= 2.0
    if r.size % 2 == 0:
        power[-1] /= 2.0
    power *= dt / r.size
    bidx = np.clip(np.searchsorted(band_edges, f, side="right") - 1, 0, band_edges.size - 2)
    b_energy = np.bincount(bidx, weights=power, minlength=band_edges.size - 1)
    return Localisation(window_edges=np.asarray(window_edges, dtype=np.float64), window_energy=w_energy,
                        band_edges=np.asarray(band_edges, dtype=np.float64), band_energy=b_energy)


def component_gaps(components: dict[str, float], weights: dict[str, float]) -> dict[str, float]:
    """A channel's gap split by rating component: ``w_k (1 - s_k) / sum(w)`` per component.

    With the metric's own weights these sum to 1 - total score of the channel."""
    missing = [k for k in weights if k not in components]
    if missing:
        raise InputDataError(f"rating components {sorted(components)} lack {missing}")
    wsum = float(sum(weights.values()))
    if wsum <= 0:
        raise InputDataError(f"rating component weights must sum to > 0 (got {weights})")
    return {k: float(w) * (1.0 - float(components[k])) / wsum for k, w in weights.items()}


def dominant(parts: dict[str, float]) -> str | None:
    """The key with the largest value (None for an empty mapping)."""
    return max(parts, key=parts.get) if parts else None
