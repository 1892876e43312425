"""Rating a collected test: the record from the live rows, the evaluation the rating node
publishes (injury, transport, objective rating), its summary lines, diagnostics and reports."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..io import bag as bagio
from .codec import TopicCodec
from .documents import topics_of

# ---------------------------------------------------------------------------------------------
# rating a collected test


def record_from_rows(meta: dict, rows_of) -> "TestRecord":
    """The TestRecord of a test collected live: ``rows_of(topic)`` gives the (n, L) CDR rows of
    a channel topic (continuity already checked by the consumer)."""
    from ..testdata import TestRecord

    tb = meta["time_base"]
    t = float(tb["t0"]) + np.arange(int(tb["n"])) * float(tb["dt"])
    record = TestRecord(meta.get("name") or "test", t, metadata=dict(meta.get("metadata") or {}))
    for topic, codes in topics_of(meta).items():
        codec = TopicCodec.for_codes(topic, codes)
        for code, col in zip(codec.codes, codec.decode(rows_of(topic))):
            record.add(code, col, meta["channels"][code]["unit"])
    return record


def evaluate(record, reference=None, metric: str = "iso18571", transport: dict | None = None,
             rating=None) -> dict:
    """What the rating node reports for a test: the injury criteria, the transport check, and,
    with a reference test, the objective rating of ``record`` against it (``rating``: a
    TestRating already computed for that pair)."""
    from ..injury import injury_summary

    out = {"test": record.name, "samples": int(record.t.size), "rate_hz": record.rate_hz,
           "transport": transport or {}, "injury": injury_summary(record)}
    if reference is not None:
        if rating is None:
            from ..rating import rate_tests

            rating = rate_tests(reference, record, metric=metric)
        out["rating"] = {"metric": metric, "reference": reference.name, "total": float(rating.total),
                         "channels": {code: float(cr.score) for code, cr in rating.channels.items()}}
    return out


def summary_lines(evaluation: dict) -> list[str]:
    """The rating summary as printed by run_lab.sh and replay."""
    lines = [f"test {evaluation['test']}: {evaluation['samples']} samples at {evaluation['rate_hz']:g} Hz"]
    if evaluation.get("replay"):
        src = evaluation["replay"]["input"]
        src = f"{src.get('kind', '')} sled input of {src.get('path', '')}" if isinstance(src, dict) else src
        lines.append(f"twin: {evaluation['replay']['twin']} ({src})")
    tr = evaluation.get("transport") or {}
    if tr:
        lines.append(f"transport: {tr.get('topics', 0)} topics, {tr.get('messages', 0)} samples, "
                     f"{tr.get('lost', 0)} lost, {tr.get('duplicated', 0)} duplicated, "
                     f"{tr.get('reordered', 0)} reordered")
    rating = evaluation.get("rating")
    if rating:
        lines.append(f"rating ({rating['metric']} vs {rating['reference']}): total {rating['total']:.4f} "
                     f"over {len(rating['channels'])} channels")
        for code, score in sorted(rating["channels"].items()):
            lines.append(f"  {code}  {score:.4f}")
    for name, value in _injury_items(evaluation.get("injury") or {}):
        lines.append(f"injury {name}: {value}")
    return lines


def _injury_items(injury: dict):
    """(criterion, "value unit (limit L)") of an injury_summary; skipped criteria with why."""
    for name, value in injury.items():
        if name == "skipped" and isinstance(value, dict):
            if value:
                yield "skipped", "; ".join(f"{k} ({why})" for k, why in value.items())
        elif isinstance(value, dict) and "value" in value:
            unit = f" {value['unit']}" if value.get("unit") else ""
            limit = f" (limit {_fmt(value['limit'])}{unit})" if value.get("limit") is not None else ""
            yield name, f"{_fmt(value['value'])}{unit}{limit}"
        else:
            yield name, _fmt(value)


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def diagnostics(evaluation: dict) -> list[dict]:
    """The evaluation as DiagnosticStatus entries (name, level 0 OK / 1 WARN / 2 ERROR,
    message, values) for /rating/results."""
    tr = evaluation.get("transport") or {}
    out = [{"name": "rating/transport", "level": 0 if not tr.get("lost") else 2,
            "message": summary_lines({**evaluation, "rating": None, "injury": {}})[-1] if tr else "not checked",
            "values": {k: _fmt(v) for k, v in tr.items() if not isinstance(v, dict)}}]
    out.append({"name": "rating/injury", "level": 0, "message": f"{len(evaluation.get('injury') or {})} criteria",
                "values": dict(_injury_items(evaluation.get("injury") or {}))})
    rating = evaluation.get("rating")
    if rating:
        out.append({"name": "rating/total", "level": 0,
                    "message": f"{rating['metric']} total {rating['total']:.4f} vs {rating['reference']}",
                    "values": {"total": f"{rating['total']:.6f}", "metric": rating["metric"],
                               **{code: f"{s:.6f}" for code, s in rating["channels"].items()}}})
    return out


def write_report(evaluation: dict, path, overwrite: bool = False) -> Path:
    """The evaluation as JSON at ``path`` (temp-and-rename)."""
    from ..io.atomic import atomic_file

    path = Path(path)
    with atomic_file(path, overwrite=overwrite) as fh:
        fh.write(json.dumps(evaluation, indent=1, default=bagio.json_default))
    return path


def rate(record, reference, metric: str = "iso18571"):
    """The objective rating of ``record`` against ``reference`` (a TestRating)."""
    from ..rating import rate_tests

    return rate_tests(reference, record, metric=metric)


def write_html_report(evaluation: dict, record, reference, rating, json_path) -> Path:
    """The HTML rating report (per-channel time histories with corridors, component scores,
    injury criteria side by side) in a folder next to the JSON report: ``<bag>.report/``."""
    from ..injury import injury_summary
    from ..report import write_rating_report

    json_path = Path(json_path)
    folder = json_path.with_name(json_path.name.replace(".rating.json", "") + ".report")
    out = write_rating_report(folder, rating, reference, record, injury_summary(reference),
                              evaluation.get("injury"), reference_source=reference.name,
                              candidate_source="twin (lab pipeline)")
    return Path(out) / "index.html"


def report_path_for(bag) -> Path:
    """Where the rating report of a run goes: next to its bag."""
    bag = Path(bag)
    return bag.with_name(bag.name + ".rating.json")
