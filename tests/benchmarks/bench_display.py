"""Cost of the viewer topics in a simulated bag (issue 15): build + write of a bag with the
dummy's markers (thor_twin.display, 500 Hz) and /tf_static against the channels alone, in one
process, alternating, median of --repeat runs; prints a markdown table (docs/BENCHMARKS.md,
"Bags a viewer opens").

    .venv/bin/python tests/benchmarks/bench_display.py [--test hia_8g_100ms] [--repeat 3]
"""
from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path


def main(argv=None) -> int:
    from thor_twin import display
    from thor_twin.io.bag import write_test_bag
    from thor_twin.solver import simulate

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--test", default="hia_8g_100ms")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    res = simulate(args.test)
    rec = res.to_record()
    times = {"channels": [], "markers": []}
    sizes = {}
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / "bag"
        for _ in range(args.repeat):
            for kind in times:
                shutil.rmtree(bag, ignore_errors=True)
                t0 = time.perf_counter()
                extra = display.display_topics(res.geometry, res.bodies, rec.t) if kind == "markers" else None
                write_test_bag(bag, rec, extra_topics=extra)
                times[kind].append(time.perf_counter() - t0)
                sizes[kind] = sum(f.stat().st_size for f in bag.iterdir())
    print(f"{args.test}: {rec.t.size} samples, {len(rec.codes)} channels; load average {os.getloadavg()[0]:.1f}")
    print("| bag | build + write s, median (min-max) | size MB |\n|---|---|---|")
    for kind, label in (("channels", "channels only, MCAP zstd chunks"),
                        ("markers", "+ /twin/markers 500 Hz + /tf_static")):
        v = times[kind]
        print(f"| {label} | {statistics.median(v):.2f} ({min(v):.2f}-{max(v):.2f}) | {sizes[kind] / 1e6:.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
