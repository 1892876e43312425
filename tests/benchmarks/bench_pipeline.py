"""Benchmark of the lab pipeline: wall time of launch_scripts/run_lab.sh for a 200 ms test at
10 kHz (the default vdt_10g_40ms), split into phases, the message rates reached, and N
consecutive runs without a lost sample — also while another process keeps one core busy.

    .venv/bin/python tests/benchmarks/bench_pipeline.py [--runs 20] [--busy-runs 20] [--write]

Phases (from run_lab's <bag>.logs/timing marks and the node logs, wall clock):
  setup      script start -> setup.sh done (launch_scripts/setup.sh: venv check)
  start-up   setup done -> pulse generator 'running' (processes, imports, solver session +
             kernel load, DDS discovery, ready handshake)
  transport  'running' -> rating 'all samples received' (sled, solver lockstep, instrumentation,
             every sample to rating and recorder)
  rating     all received -> report written (record, CFC, injury criteria)
  close      report -> every node exited (results recorded, bag closed and renamed, close handshake)
  check      -> bag checked (rosbags + mcap reader) and summary printed
``--write`` replaces this benchmark's section of docs/BENCHMARKS.md.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SECTION = "## Lab pipeline: run_lab.sh (bench_pipeline.py)"
LOG_RE = re.compile(r"\[(\d+\.\d+)\] \[(\w+)\]: (.*)")


def one_run(runs: Path, domain: int) -> dict:
    env = {**os.environ, "THOR_TWIN_RUNS_DIR": str(runs), "ROS_DOMAIN_ID": str(domain),
           "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    t0 = time.time()
    r = subprocess.run(["bash", str(REPO / "launch_scripts" / "run_lab.sh")], env=env, capture_output=True,
                       text=True, timeout=300)
    wall = time.time() - t0
    out = {"rc": r.returncode, "wall_s": wall}
    if r.returncode != 0:
        out["error"] = r.stderr[-1500:]
        return out
    bag = Path(r.stdout.splitlines()[0].removeprefix("bag: "))
    marks = dict(line.split() for line in (Path(str(bag) + ".logs") / "timing").read_text().splitlines())
    marks = {k: float(v) for k, v in marks.items()}
    events = {}
    for log in Path(str(bag) + ".logs").glob("*.log"):
        for line in log.read_text().splitlines():
            m = LOG_RE.search(line)
            if m:
                t, node, text = float(m.group(1)), m.group(2), m.group(3)
                for key, (who, prefix) in {"running": ("pulse_generator", "running"),
                                           "received": ("rating", "all samples received"),
                                           "report": ("rating", "report:")}.items():
                    if node == who and text.startswith(prefix):
                        events[key] = t
    report = json.loads((bag.parent / (bag.name + ".rating.json")).read_text())
    tr = report["transport"]
    transport = events["received"] - events["running"]
    out.update({
        "setup_s": marks["setup_done"] - t0, "startup_s": events["running"] - marks["setup_done"],
        "transport_s": transport, "rating_s": events["report"] - events["received"],
        "close_s": marks["nodes_done"] - events["report"], "check_s": marks["checked"] - marks["nodes_done"],
        "samples": tr["messages"], "lost": tr["lost"], "topics": tr["topics"],
        "rate_per_consumer": tr["messages"] / transport,
    })
    return out


def series(n: int, busy: bool, runs: Path, domain: int) -> list[dict]:
    hog = subprocess.Popen([sys.executable, "-c", "while True: pass"]) if busy else None
    try:
        return [one_run(runs / f"{'busy' if busy else 'plain'}{i}", domain) for i in range(n)]
    finally:
        if hog is not None:
            hog.kill()
            hog.wait()


def med(rows, key):
    vals = [r[key] for r in rows if key in r]
    return statistics.median(vals) if vals else float("nan")


def table(rows: list[dict], title: str) -> list[str]:
    ok = [r for r in rows if r["rc"] == 0]
    lost = sum(r.get("lost", 0) for r in ok)
    lines = [f"{title}: {len(ok)}/{len(rows)} runs ok, {lost} samples lost"
             + (f" (failures: {[r.get('error', '')[-200:] for r in rows if r['rc'] != 0]})" if len(ok) < len(rows) else ""),
             "", "| phase | median s | min s | max s |", "|---|---|---|---|"]
    for key, name in (("wall_s", "whole run_lab.sh"), ("setup_s", "setup.sh"), ("startup_s", "start-up"),
                      ("transport_s", "transport"), ("rating_s", "rating"), ("close_s", "close"),
                      ("check_s", "bag check + summary")):
        vals = [r[key] for r in ok if key in r]
        if vals:
            lines.append(f"| {name} | {statistics.median(vals):.2f} | {min(vals):.2f} | {max(vals):.2f} |")
    if ok:
        lines += ["", f"samples per consumer and run: {ok[0]['samples']} on {ok[0]['topics']} topics "
                      f"(rating and recorder each receive all of them); median rate reached per consumer "
                      f"{med(ok, 'rate_per_consumer'):.0f} msg/s, {2 * med(ok, 'rate_per_consumer'):.0f} msg/s "
                      "delivered in total."]
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--busy-runs", type=int, default=20)
    ap.add_argument("--write", action="store_true")
    args = ap.parse_args(argv)
    domain = 190 + os.getpid() % 10
    with tempfile.TemporaryDirectory(prefix="bench_pipeline_") as tmp:
        plain = series(args.runs, False, Path(tmp), domain)
        busy = series(args.busy_runs, True, Path(tmp), domain) if args.busy_runs else []
    cpu = platform.processor() or platform.machine()
    try:
        model = next(line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                     if line.startswith("model name"))
    except (OSError, StopIteration):
        model = cpu
    lines = [SECTION, "", f"Measured {time.strftime('%Y-%m-%d %H:%M %Z')} on {os.cpu_count()} cores ({model}), "
             f"{platform.node()}; command: `.venv/bin/python tests/benchmarks/bench_pipeline.py --runs {args.runs} "
             f"--busy-runs {args.busy_runs} --write`. Test vdt_10g_40ms (200 ms at 10 kHz: 2000 samples on each "
             "of 15 channel topics). The machine is shared: other sessions' jobs ran at the same time.", ""]
    lines += table(plain, f"{args.runs} consecutive runs")
    if busy:
        lines += ["", *table(busy, f"{args.busy_runs} consecutive runs with `python -c 'while True: pass'` "
                                   "keeping one core busy")]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.write:
        path = REPO / "docs" / "BENCHMARKS.md"
        doc = path.read_text()
        start = doc.find(SECTION)
        if start >= 0:
            end = doc.find("\n## ", start + len(SECTION))
            doc = doc[:start] + text + (doc[end + 1:] if end >= 0 else "")
        else:
            doc = doc.rstrip("\n") + "\n\n" + text
        from thor_twin.io.atomic import atomic_file

        with atomic_file(path, overwrite=True) as fh:
            fh.write(doc)
    return 0 if all(r["rc"] == 0 and r.get("lost", 1) == 0 for r in plain + busy) else 1


if __name__ == "__main__":
    sys.exit(main())
