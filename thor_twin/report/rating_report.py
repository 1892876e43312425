"""The rating report of one reference test vs one twin test."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..io.atomic import atomic_dir
from ..rating.iso18571 import grade as grade_of
from . import html, plots


def _json_default(obj):
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.bool_):
        return bool(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def _clean(obj):
    """NaN / Inf -> None so that the JSON is standard."""
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, (float, np.floating)) and not math.isfinite(float(obj)):
        return None
    return obj


def rating_report_dict(rating, reference_injury: dict | None = None, candidate_injury: dict | None = None,
                       reference_source: str = "", candidate_source: str = "") -> dict:
    """The JSON content: total, per-channel scores and components, injury criteria of both."""
    d = rating.to_dict()
    d["reference_source"] = str(reference_source)
    d["candidate_source"] = str(candidate_source)
    d["injury"] = {"reference": reference_injury or {}, "candidate": candidate_injury or {}}
    return _clean(json.loads(json.dumps(d, default=_json_default)))


def _safe(code: str) -> str:
    return "".join(ch for ch in code if ch.isalnum())


def write_rating_report(path, rating, reference, candidate, reference_injury=None, candidate_injury=None,
                        overwrite: bool = False, reference_source: str = "", candidate_source: str = "") -> Path:
    """Write ``path``/ (index.html, rating.json, scores.png, injury.png, one PNG per channel)
    atomically; returns the folder."""
    path = Path(path)
    content = rating_report_dict(rating, reference_injury, candidate_injury, reference_source, candidate_source)
    # the reference library and lab/self-check records say so in their metadata
    synthetic = [r.name for r in (reference, candidate) if (r.metadata or {}).get("synthetic")]
    content["synthetic"] = {"reference": bool((reference.metadata or {}).get("synthetic")),
                            "candidate": bool((candidate.metadata or {}).get("synthetic"))}
    with atomic_dir(path, overwrite=overwrite) as tmp:
        (tmp / "rating.json").write_text(json.dumps(content, indent=1))
        labels = (f"test {reference.name}", f"twin {candidate.name}")
        scores = {code: cr.score for code, cr in rating.channels.items()}
        plots.save_png(plots.score_bars_figure(scores, rating.total, f"{rating.metric} per channel"),
                       tmp / "scores.png")
        parts = [html.paragraph(f"Reference: {reference.name} ({reference_source}); twin: {candidate.name} "
                                f"({candidate_source}); metric {rating.metric}."),
                 *([html.paragraph(f"Synthetic data: {', '.join(synthetic)} (metadata synthetic: true). "
                                   "Agreement with synthetic data is not validation against reality.",
                                   "note")] if synthetic else []),
                 html.heading("Total"),
                 html.table(["metric", "total", "channels", "unmatched reference channels"],
                            [[rating.metric, rating.total, len(rating.channels), ", ".join(rating.unmatched) or "-"]]),
                 html.image("scores.png", "scores per channel")]
        comp_names = list(next(iter(rating.channels.values())).components)
        rows = []
        for code, cr in rating.channels.items():
            rows.append([code, cr.candidate_code, (f"{cr.score:.3f}", grade_of(cr.score)), cr.weight,
                         *[float(cr.components[k]) for k in comp_names],
                         f"{cr.result.shift_s * 1e3:+.2f}", cr.cfc if cr.cfc is not None else "-"])
        parts += [html.heading("Channels"),
                  html.table(["channel", "twin channel", "score", "weight", *comp_names, "shift (ms)", "CFC"], rows)]
        if reference_injury or candidate_injury:
            ri, ci = reference_injury or {}, candidate_injury or {}
            plots.save_png(plots.injury_figure(ri, ci, labels), tmp / "injury.png")
            names = [k for k in ri if k != "skipped"] + [k for k in ci if k != "skipped" and k not in ri]
            irows = [[k, ri.get(k, {}).get("value", "-"), ci.get(k, {}).get("value", "-"),
                      (ri.get(k) or ci.get(k)).get("limit") or "-", (ri.get(k) or ci.get(k)).get("source", "")]
                     for k in names]
            parts += [html.heading("Injury criteria"),
                      html.table(["criterion", "test", "twin", "limit", "source"], irows),
                      html.image("injury.png", "injury criteria, test vs twin")]
            skipped = {**ri.get("skipped", {}), **ci.get("skipped", {})}
            if skipped:
                parts.append(html.paragraph("Not computable: " + "; ".join(f"{k}: {v}" for k, v in skipped.items()),
                                            "note"))
        parts.append(html.heading("Time histories"))
        for code, cr in rating.channels.items():
            unit = reference.channels[code].unit
            name = f"channel_{_safe(code)}.png"
            plots.save_png(plots.channel_figure(code, cr.result, unit, labels), tmp / name)
            parts.append(html.image(name, f"{code} test vs twin"))
        parts.append(html.paragraph("Corridors: ISO/TS 18571 inner / outer (or CORA) half-widths around the "
                                    "CFC-filtered test signal; shift > 0: the twin is late.", "note"))
        (tmp / "index.html").write_text(html.page(f"Rating: {reference.name} vs {candidate.name}", parts))
    return path
