"""The two corridor methods on the NBDL 15 g frontal volunteer family (real data, 7 runs). Not
collected by pytest; run by path:

    .venv/bin/python tests/benchmarks/bench_corridors.py            # print the table
    .venv/bin/python tests/benchmarks/bench_corridors.py --write    # also update docs/RATING.md

Per channel: how far the point-wise corridor (mean -/+ 1 SD) lies from the shipped
``*_PointWiseAvg.mat`` files (max |difference| / signal range), and how the arc-length corridor
(ARCGen with registration, n_points 400, 2 warp points) differs from the point-wise one: max and
mean |average difference| / range over the span both cover, the ratio of median half-widths,
the registration's correlation before -> after, and the time it took.
"""
from __future__ import annotations

import argparse
import datetime
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests"))

START = "<!-- bench_corridors:start -->"
END = "<!-- bench_corridors:end -->"


def main(argv=None) -> int:
    import scipy.io

    from test_rating_corridors import NBDL_CHANNELS
    from thor_twin.rating.corridors import characteristic_corridor

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="update the table in docs/RATING.md")
    ap.add_argument("--data", default=str(REPO.parent / "shared" / "data" / "nbdl_15g_frontal"))
    args = ap.parse_args(argv)
    base = Path(args.data)
    rows = []
    for ch in NBDL_CHANNELS:
        runs = scipy.io.loadmat(base / f"{ch}.mat", squeeze_me=True, struct_as_record=False)["responseCurves"]
        shipped = scipy.io.loadmat(base / f"{ch}_PointWiseAvg.mat")
        curves = [(r.data[:, 0] * 1e-3, r.data[:, 1]) for r in runs]
        span = max(y.max() for _, y in curves) - min(y.min() for _, y in curves)
        pw = characteristic_corridor(curves, method="point-wise")
        repro = max(np.max(np.abs(a - shipped[k][:, 1])) for a, k in
                    ((pw.average, "pointAvg"), (pw.lower, "innerCorr"), (pw.upper, "outerCorr"))) / span
        t0 = time.perf_counter()
        arc = characteristic_corridor(curves, method="arc-length")
        dt_s = time.perf_counter() - t0
        sel = (pw.t >= arc.t[0]) & (pw.t <= arc.t[-1])
        d = np.abs(np.interp(pw.t[sel], arc.t, arc.average) - pw.average[sel]) / span
        hw_ratio = np.median(np.interp(pw.t[sel], arc.t, arc.half_width)) / np.median(pw.half_width[sel])
        reg = arc.registration
        rows.append((ch, repro, d.max(), d.mean(), hw_ratio, reg["correlation_before"], reg["correlation_after"],
                     dt_s))
    load = os.getloadavg()[0]
    lines = [f"Measured {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC on {platform.node()} "
             f"({os.cpu_count()} cores, load average {load:.1f}) by `tests/benchmarks/bench_corridors.py`; "
             "real data (NBDL 15 g frontal, 7 volunteer runs, as distributed with ARCGen).", "",
             "| channel | point-wise vs shipped file (/range) | arc-length vs point-wise average: max / mean (/range) "
             "| half-width ratio arc/point (median) | registration correlation | arc-length time (s) |",
             "|---|---|---|---|---|---|"]
    for ch, repro, dmax, dmean, hw, c0, c1, dt_s in rows:
        lines.append(f"| {ch} | {repro:.1e} | {100 * dmax:.1f} % / {100 * dmean:.1f} % | {hw:.2f} | "
                     f"{c0:.3f} -> {c1:.3f} | {dt_s:.1f} |")
    text = "\n".join(lines)
    print(text)
    if args.write:
        doc = REPO / "docs" / "RATING.md"
        s = doc.read_text()
        if START not in s or END not in s:
            print(f"{doc}: markers {START} / {END} missing; nothing written", file=sys.stderr)
            return 1
        i, j = s.index(START) + len(START), s.index(END)
        doc.write_text(s[:i] + "\n" + text + "\n" + s[j:])
        print(f"written: {doc}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
