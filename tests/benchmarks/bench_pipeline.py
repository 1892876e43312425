"""Benchmark of the lab pipeline: wall time of launch_scripts/run_lab.sh for a 200 ms test at
10 kHz (the default vdt_10g_40ms), split into phases, the CPU each node used, the message rates
reached, and N consecutive runs without a lost sample — also while another process keeps one
core busy.

    .venv/bin/python tests/benchmarks/bench_pipeline.py [--runs 10] [--busy-runs 20] [--write]

Phases (from run_lab's <bag>.logs/timing marks and the node logs, wall clock):
  setup      script start -> setup.sh done (venv and kernel-cache checks)
  resolve    -> test name and bag path known (one small interpreter)
  processes  -> the pulse generator constructed (interpreter start, imports — once, in the
             launcher that forks the five node processes, unless THOR_TWIN_FORK=0 — rclpy
             init; the other four start at the same time on the same 2 cores)
  kernels    the solver's and the rating's numba kernels loaded from the cache (in parallel, inside
             start-up)
  start-up   resolved -> pulse generator 'running' (all of the above, DDS discovery, the
             ready handshake)
  transport  'running' -> rating 'all samples received' (sled, solver lockstep, instrumentation,
             every sample to rating and recorder)
  rating     all received -> report written (record, CFC, injury criteria)
  bag        report -> recorder 'bag checked' (results recorded, bag closed and renamed, read back
             by rosbags and the mcap reader)
  exit       -> every node exited (close handshake, node shutdown)
  print      -> summary printed by run_lab.sh
CPU: user + system seconds of each node (its own exit line) and of the whole run (every process
run_lab.sh waited for).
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


CPU_RE = re.compile(r"^(\w+): exit \d+, cpu ([\d.]+) s user ([\d.]+) s system", re.M)
EVENTS = {"first": ("pulse_generator", "test "), "running": ("pulse_generator", "running"),
          "received": ("rating", "all samples received"), "report": ("rating", "report:"),
          "checked": ("recorder", "bag checked")}
KERNELS_RE = re.compile(r"loading the (solver|rating) kernels: done in ([\d.]+) s")


def one_run(runs: Path, domain: int, fork: bool = True) -> dict:
    import resource

    env = {**os.environ, "THOR_TWIN_RUNS_DIR": str(runs), "ROS_DOMAIN_ID": str(domain),
           "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "THOR_TWIN_FORK": "1" if fork else "0"}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    r = subprocess.run(["bash", str(REPO / "launch_scripts" / "run_lab.sh")], env=env, capture_output=True,
                       text=True, timeout=300)
    wall = time.time() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = {"rc": r.returncode, "wall_s": wall,
           "cpu_run_s": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)}
    if r.returncode != 0:
        out["error"] = r.stderr[-1500:]
        return out
    bag = Path(r.stdout.splitlines()[0].removeprefix("bag: "))
    marks = dict(line.split() for line in (Path(str(bag) + ".logs") / "timing").read_text().splitlines())
    marks = {k: float(v) for k, v in marks.items()}
    events = {}
    for log in Path(str(bag) + ".logs").glob("*.log"):
        text_all = log.read_text()
        for m in CPU_RE.finditer(text_all):
            out[f"cpu_{m.group(1)}_s"] = float(m.group(2)) + float(m.group(3))
        for m in KERNELS_RE.finditer(text_all):
            out[f"kernels_{m.group(1)}_s"] = float(m.group(2))
        for line in text_all.splitlines():
            m = LOG_RE.search(line)
            if m:
                t, node, text = float(m.group(1)), m.group(2), m.group(3)
                for key, (who, prefix) in EVENTS.items():
                    if node == who and text.startswith(prefix) and key not in events:
                        events[key] = t
    report = json.loads((bag.parent / (bag.name + ".rating.json")).read_text())
    tr = report["transport"]
    transport = events["received"] - events["running"]
    out.update({
        "setup_s": marks["setup_done"] - t0, "resolve_s": marks["resolved"] - marks["setup_done"],
        "processes_s": events["first"] - marks["resolved"],
        "startup_s": events["running"] - marks["resolved"],
        "transport_s": transport, "rating_s": events["report"] - events["received"],
        "bag_s": events["checked"] - events["report"], "exit_s": marks["nodes_done"] - events["checked"],
        "print_s": marks["checked"] - marks["nodes_done"],
        "samples": tr["messages"], "lost": tr["lost"], "topics": tr["topics"],
        "rate_per_consumer": tr["messages"] / transport,
    })
    return out


def series(n: int, busy: bool, runs: Path, domain: int, modes=(True,)) -> dict:
    """n runs per start mode (fork: one launcher forks the nodes; exec: one interpreter per
    node), interleaved so that both see the same load. Returns mode -> rows."""
    hog = subprocess.Popen([sys.executable, "-c", "while True: pass"]) if busy else None
    try:
        rows: dict = {m: [] for m in modes}
        for i in range(n):
            for fork in modes:
                tag = f"{'busy' if busy else 'plain'}-{'fork' if fork else 'exec'}{i}"
                row = one_run(runs / tag, domain, fork)
                row["load"] = os.getloadavg()[0]
                rows[fork].append(row)
                print(f"{tag}: rc {row['rc']} {row['wall_s']:.2f} s (load {row['load']:.1f})", file=sys.stderr,
                      flush=True)
        return rows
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
    loads = [r["load"] for r in rows if "load" in r]
    lines = [f"{title}: {len(ok)}/{len(rows)} runs ok, {lost} samples lost"
             + (f"; 1-min load average {min(loads):.1f}-{max(loads):.1f} during the runs" if loads else "")
             + (f" (failures: {[r.get('error', '')[-200:] for r in rows if r['rc'] != 0]})" if len(ok) < len(rows) else ""),
             "", "| phase | median s | min s | max s |", "|---|---|---|---|"]
    for key, name in (("wall_s", "whole run_lab.sh"), ("setup_s", "setup.sh"), ("resolve_s", "resolve"),
                      ("startup_s", "start-up (-> test running)"),
                      ("processes_s", "&nbsp;&nbsp;of it: processes up (imports, rclpy init)"),
                      ("kernels_solver_s", "&nbsp;&nbsp;of it: solver kernels loaded"),
                      ("kernels_rating_s", "&nbsp;&nbsp;of it: rating kernels loaded"),
                      ("transport_s", "transport"), ("rating_s", "rating"),
                      ("bag_s", "bag closed + read back (recorder)"), ("exit_s", "nodes exit"),
                      ("print_s", "summary printed"),
                      ("cpu_run_s", "CPU s, whole run (user + system)"),
                      *((f"cpu_{n}_s", f"CPU s, {n}") for n in ("pulse_generator", "dummy_solver", "instrumentation",
                                                                "rating", "recorder"))):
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
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--busy-runs", type=int, default=20)
    ap.add_argument("--compare-exec", action="store_true",
                    help="also run each plain run with THOR_TWIN_FORK=0 (one interpreter per node), interleaved")
    ap.add_argument("--write", action="store_true")
    args = ap.parse_args(argv)
    domain = 190 + os.getpid() % 10
    modes = (True, False) if args.compare_exec else (True,)
    with tempfile.TemporaryDirectory(prefix="bench_pipeline_") as tmp:
        plain_modes = series(args.runs, False, Path(tmp), domain, modes)
        plain = plain_modes[True]
        busy = series(args.busy_runs, True, Path(tmp), domain)[True] if args.busy_runs else []
    cpu = platform.processor() or platform.machine()
    try:
        model = next(line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                     if line.startswith("model name"))
    except (OSError, StopIteration):
        model = cpu
    lines = [SECTION, "", f"Measured {time.strftime('%Y-%m-%d %H:%M %Z')} on {os.cpu_count()} cores ({model}), "
             f"{platform.node()}; command: `.venv/bin/python tests/benchmarks/bench_pipeline.py --runs {args.runs} "
             f"--busy-runs {args.busy_runs}{' --compare-exec' if args.compare_exec else ''} --write`. Test vdt_10g_40ms (200 ms at 10 kHz: 2000 samples on each "
             "of 15 channel topics). The machine is shared: other sessions' jobs ran at the same time.", ""]
    lines += table(plain, f"{args.runs} consecutive runs")
    if args.compare_exec:
        exec_rows = plain_modes[False]
        lines += ["", *table(exec_rows, f"the same {args.runs} runs' twins with THOR_TWIN_FORK=0 (one interpreter "
                                         "per node, as before), interleaved with them")]
        ok = [r for r in plain if r["rc"] == 0], [r for r in exec_rows if r["rc"] == 0]
        if ok[0] and ok[1]:
            lines += ["", f"fork / exec, medians side by side: wall {med(ok[0], 'wall_s'):.2f} / "
                          f"{med(ok[1], 'wall_s'):.2f} s ({med(ok[1], 'wall_s') / med(ok[0], 'wall_s'):.2f}x), "
                          f"CPU {med(ok[0], 'cpu_run_s'):.1f} / {med(ok[1], 'cpu_run_s'):.1f} s."]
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
    every = [r for rows in plain_modes.values() for r in rows] + busy
    return 0 if all(r["rc"] == 0 and r.get("lost", 1) == 0 for r in every) else 1


if __name__ == "__main__":
    sys.exit(main())
