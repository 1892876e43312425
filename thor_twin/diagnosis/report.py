"""The diagnosis report: an HTML page with the gap map, the ranked candidates and before/after
overlays of the worst channels, plus the JSON, written into one folder through ``atomic_dir``.

Figures (PNG, in the folder):

- ``gap_map.png``: channel × time window heat map of the baseline gap (each row shares the
  channel's gap among the windows by residual energy, so a row sums to the channel's gap), with
  the channel's gap and dominant rating component beside it;
- ``gap_bands.png``: channel × octave band share of the residual energy;
- ``candidates.png``: validation shrink of every candidate (best first), the noise floor, the
  fitted parameters in the labels;
- ``overlay_<channel>.png``: test, baseline twin and the twin with the best candidate for the
  worst channels, on each validation test (CFC-filtered as rated).
"""
from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np

from ..io.atomic import atomic_dir
from .result import Diagnosis

WORST_CHANNELS = 4


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _label(code: str) -> str:
    from ..channels import load_channel_map

    cmap = load_channel_map()
    return f"{cmap.get(code).name} ({code})" if code in cmap else code


def plot_gap_map(d: Diagnosis, path: Path) -> None:
    plt = _plt()
    b = d.baseline
    rows = np.array([c.gap_by_window for c in b.channels])
    edges = b.window_edges * 1e3
    fig, ax = plt.subplots(figsize=(11, 0.32 * len(b.channels) + 1.8))
    im = ax.pcolormesh(edges, np.arange(len(b.channels) + 1), rows, cmap="magma_r", shading="flat")
    ax.set_yticks(np.arange(len(b.channels)) + 0.5)
    ax.set_yticklabels([f"{c.channel} {c.region}" for c in b.channels], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("time (ms)")
    ax.set_title(f"gap map ({d.metric}): baseline gap per channel shared over {edges[1] - edges[0]:.0f} ms "
                 "windows by residual energy")
    for i, c in enumerate(b.channels):
        ax.plot([c.window_s[0] * 1e3, c.window_s[1] * 1e3], [i + 0.5, i + 0.5], color="tab:cyan", lw=1.2)
        ax.text(edges[-1] * 1.01, i + 0.5, f"{c.gap:.3f} {c.component or ''}", va="center", fontsize=6.5)
    fig.colorbar(im, ax=ax, pad=0.12, label="gap share")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_gap_bands(d: Diagnosis, path: Path) -> None:
    plt = _plt()
    b = d.baseline
    energy = np.array([c.band_energy for c in b.channels])
    share = energy / np.maximum(energy.sum(axis=1, keepdims=True), 1e-300)
    fig, ax = plt.subplots(figsize=(9, 0.32 * len(b.channels) + 1.8))
    im = ax.imshow(share, aspect="auto", cmap="viridis", interpolation="nearest")
    labels = [f"{b.band_edges[i]:g}-{b.band_edges[i + 1]:g}" for i in range(b.band_edges.size - 1)]
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, rotation=60, fontsize=7)
    ax.set_yticks(range(len(b.channels)))
    ax.set_yticklabels([c.channel for c in b.channels], fontsize=7)
    ax.set_xlabel("octave band (Hz)")
    ax.set_title("share of each channel's residual energy per frequency band")
    fig.colorbar(im, ax=ax, label="share")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_candidates(d: Diagnosis, path: Path) -> None:
    plt = _plt()
    cands = [c for c in d.candidates if c.validated]  # the screened-only ones have no validation shrink
    fig, ax = plt.subplots(figsize=(10, 0.34 * len(cands) + 1.6))
    y = np.arange(len(cands))
    shrink = np.array([c.shrink * 100 for c in cands])
    colors = ["tab:green" if (d.verdict.explained and c.name == d.verdict.name)
              else ("tab:blue" if c.fitted else "tab:gray") for c in cands]
    ax.barh(y, shrink, color=colors)
    floor = 100 * d.noise_floor / d.baseline.gap_validation if d.baseline.gap_validation > 0 else 0
    ax.axvline(floor, color="tab:red", ls="--", lw=1, label=f"noise floor ({floor:.1f} %)")
    ax.axvline(0, color="k", lw=0.6)
    labels = []
    for c in cands:
        ps = ", ".join(f"{k}={v:.3g}" for k, v in c.params.items())
        labels.append(f"{c.name}  [{ps}]" if len(ps) < 60 else f"{c.name}  [{ps[:57]}...]")
    ax.set_yticks(y)
    ax.set_yticklabels(labels, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("validation gap shrink (%)  (blue: fitted, grey: screened only; "
                  f"{len(d.candidates) - len(cands)} more screened out)")
    lo = min(-5.0, float(np.nanmin(shrink)) - 5) if shrink.size else -5
    ax.set_xlim(max(lo, -100), 105)
    ax.set_title(f"candidates, fitted on {len(d.calibration_tests)} calibration tests, scored on "
                 f"{len(d.validation_tests)} validation tests")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_overlay(d: Diagnosis, code: str, path: Path) -> None:
    from ..channels import ChannelCode, load_channel_map
    from ..signals import cfc_filter, feasible_cfc

    plt = _plt()
    cmap = load_channel_map()
    cfc = cmap.get(code).cfc if code in cmap else ChannelCode.parse(code).cfc
    tests = list(d.overlays)
    fig, axes = plt.subplots(1, len(tests), figsize=(5.2 * len(tests), 3.4), squeeze=False)
    after_name = d.verdict.best or "best candidate"
    for ax, name in zip(axes[0], tests):
        ref, base, after = d.overlays[name]
        for rec, label, style in ((ref, "test", dict(color="k", lw=1.6)),
                                  (base, "twin baseline", dict(color="tab:red", lw=1.0, ls="--")),
                                  (after, f"twin + {after_name}", dict(color="tab:green", lw=1.0))):
            if rec is None:
                continue
            ch = rec.find(code)
            if ch is None:
                continue
            slowest = max(r.dt for r in (ref, base, after) if r is not None)
            y = cfc_filter(ch.values, rec.dt, feasible_cfc(cfc, slowest)) if cfc else ch.values
            ax.plot(rec.t * 1e3, y, label=label, **style)
        ax.set_title(f"{name}", fontsize=9)
        ax.set_xlabel("time (ms)")
        ax.set_ylabel(f"{code} ({ChannelCode.parse(code).si_unit or ''})", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"{_label(code)}: validation tests before / after", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def worst_channels(d: Diagnosis, n: int = WORST_CHANNELS) -> list[str]:
    return [c.channel for c in sorted(d.baseline.channels, key=lambda c: -c.gap_validation)[:n]]


def write_report(d: Diagnosis, folder, overwrite: bool = False) -> Path:
    """Write ``index.html``, ``diagnosis.json`` and the PNGs into ``folder`` (atomically)."""
    folder = Path(folder)
    with atomic_dir(folder, overwrite=overwrite) as tmp:
        plot_gap_map(d, tmp / "gap_map.png")
        plot_gap_bands(d, tmp / "gap_bands.png")
        plot_candidates(d, tmp / "candidates.png")
        overlays = []
        if d.overlays:
            for code in worst_channels(d):
                name = f"overlay_{code}.png"
                plot_overlay(d, code, tmp / name)
                overlays.append((code, name))
        (tmp / "diagnosis.json").write_text(d.dumps())
        (tmp / "index.html").write_text(_html(d, overlays))
    return folder


def _html(d: Diagnosis, overlays) -> str:
    e = html.escape
    v = d.verdict
    b = d.baseline
    if v.steps:
        frac = "" if v.explained_fraction is None else f", {v.explained_fraction * 100:.0f} % of the explainable gap"
        head = (f"<p class=verdict>Verdict ({e(v.kind)}): <b>{e(v.name)}</b>"
                f"{' explains the gap' if v.explained else ' is a compensation, not an explanation'}: validation gap "
                f"{v.gap_before:.4f} &rarr; {v.gap_after:.4f} after {len(v.steps)} step(s) (shrink "
                f"{v.shrink * 100:.1f} %{frac}).</p>")
        head += "<table><tr><th>step</th><th>candidate</th><th>kind</th><th>parts</th><th>parameters</th>" \
                "<th>at bound</th><th>gap after</th><th>shrink</th><th>why</th></tr>" + "".join(
                    f"<tr><td>{i}</td><td>{e(st.name)}</td><td>{e(st.kind)}</td><td>{e(', '.join(st.parts))}</td>"
                    f"<td>{e(', '.join(f'{k} = {x:.4g}' for k, x in st.params.items()))}</td>"
                    f"<td>{e(', '.join(st.at_bound))}</td><td>{st.gap_after:.4f}</td><td>{st.shrink * 100:.1f} %</td>"
                    f"<td>{e(st.reason)}</td></tr>" for i, st in enumerate(v.steps, 1)) + "</table>"
    else:
        head = f"<p class=verdict>Verdict: <b>unexplained</b> &mdash; {e(v.reason)}</p>"
    if v.residual:
        head += "<p>What is left lies in:</p><table><tr><th>channel</th><th>region</th><th>gap</th>" \
                "<th>component</th><th>window</th><th>band</th></tr>" + "".join(
                    f"<tr><td>{e(r['channel'])}</td><td>{e(r['region'])}</td><td>{r['gap']:.4f}</td>"
                    f"<td>{e(str(r['component']))}</td><td>{r['window_s'][0] * 1e3:.0f}&ndash;"
                    f"{r['window_s'][1] * 1e3:.0f} ms</td><td>{r['band_hz'][0]:g}&ndash;{r['band_hz'][1]:g} Hz</td></tr>"
                    for r in v.residual) + "</table>"
    rows = "".join(
        f"<tr><td>{e(c.channel)}</td><td>{e(c.region)}</td><td>{c.gap:.4f}</td><td>{c.gap_validation:.4f}</td>"
        f"<td>{e(c.component or '')}</td><td>{c.window_s[0] * 1e3:.0f}&ndash;{c.window_s[1] * 1e3:.0f} ms</td>"
        f"<td>{c.band_hz[0]:g}&ndash;{c.band_hz[1]:g} Hz</td></tr>"
        for c in sorted(b.channels, key=lambda c: -c.gap))
    regions = "".join(f"<tr><td>{e(k)}</td><td>{g:.4f}</td></tr>"
                      for k, g in sorted(b.regions.items(), key=lambda kv: -kv[1]))
    comps = "".join(f"<tr><td>{e(k)}</td><td>{g:.4f}</td></tr>"
                    for k, g in sorted(b.components.items(), key=lambda kv: -kv[1]))
    cand_rows = "".join(
        f"<tr><td>{i + 1}</td><td>{e(c.name)}</td><td>{e(c.kind)}</td>"
        f"<td>{e(', '.join(f'{k} = {val:.4g}' for k, val in c.params.items()))}</td>"
        f"<td>{c.gap_calibration:.4f}</td><td>{c.gap_validation:.4f}</td><td>{c.shrink * 100:.1f} %</td>"
        f"<td>{'fitted' if c.fitted else 'screened'}</td>"
        f"<td>{c.improvement.get('p_improve', float('nan')) * 100:.0f} %</td></tr>"
        for i, c in enumerate(x for x in d.candidates if x.validated))
    per_channel = "".join(
        f"<tr><td>{e(c['channel'])}</td><td>{c['gap_before']:.4f}</td><td>{c['gap_after']:.4f}</td></tr>"
        for c in v.channels)
    imgs = "".join(f"<h3>{e(_label(code))}</h3><img src='{e(name)}'>" for code, name in overlays)
    synthetic = ""
    if d.synthetic:
        synthetic = "<p class=warn>Synthetic lab data: agreement here is not validation against reality.</p>"
    return f"""<!doctype html><html><head><meta charset="utf-8"><title>thor-twin diagnosis</title>
<style>body{{font-family:sans-serif;max-width:1150px;margin:auto}} table{{border-collapse:collapse;font-size:13px}}
td,th{{border:1px solid #ccc;padding:2px 6px}} .verdict{{font-size:18px}} .warn{{color:#a00}} img{{max-width:100%}}</style>
</head><body><h1>Sim-to-real gap diagnosis</h1>{synthetic}
<p>metric {e(d.metric)}; calibration tests: {e(', '.join(d.calibration_tests))}; validation tests:
{e(', '.join(d.validation_tests))}.</p>
<p>Baseline gap: calibration {b.gap_calibration:.4f}, validation {b.gap_validation:.4f}. Noise floor
{d.noise_floor:.4f} ({e(d.noise_method)}).</p>{head}
<h2>Where</h2><img src="gap_map.png"><img src="gap_bands.png">
<table><tr><th>channel</th><th>region</th><th>gap</th><th>gap (validation)</th><th>component</th>
<th>window</th><th>band</th></tr>{rows}</table>
<h3>by region</h3><table><tr><th>region</th><th>mean gap</th></tr>{regions}</table>
<h3>by rating component</h3><table><tr><th>component</th><th>mean gap share</th></tr>{comps}</table>
<h2>Which effect</h2><img src="candidates.png">
<table><tr><th>#</th><th>candidate</th><th>kind</th><th>fitted parameters</th><th>gap cal.</th>
<th>gap val.</th><th>shrink</th><th></th><th>bootstrap P(improves)</th></tr>{cand_rows}</table>
<h2>How far</h2><p>validation gap per channel, baseline and with {e(v.best or '-')}:</p>
<table><tr><th>channel</th><th>before</th><th>after</th></tr>{per_channel}</table>{imgs}
<h2>Run</h2><pre>{e(json.dumps({k: round(x, 2) for k, x in d.timing_s.items()}))}
simulations: {d.simulations}</pre></body></html>"""
