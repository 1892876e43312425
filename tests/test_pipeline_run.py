"""The whole graph: in one process (isolated Context, own domain id), and as run_lab.sh runs
it — five processes over DDS — with the bag checked by rosbags and the mcap reader, replay of
that bag rated >= 0.99 against itself, and SIGINT mid-test leaving no complete-looking bag."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.ros  # rclpy / DDS
pytest.importorskip("rclpy")

from conftest import dds_domain  # noqa: E402
from thor_twin import pipeline  # noqa: E402
from thor_twin.io import bag as bagio  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
DOMAIN = dds_domain(5)  # this file's graphs: slots 5-9 (conftest.dds_domain)


def _env(runs, domain):
    return {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_DOMAIN_ID": str(domain),
            "THOR_TWIN_RUNS_DIR": str(runs)}


@pytest.mark.slow
def test_whole_graph_in_one_process(tmp_path, monkeypatch):
    from thor_twin_nodes import dummy_solver, instrumentation, pulse_generator, rating, recorder
    from thor_twin_nodes._common import run_in_process

    monkeypatch.setenv("THOR_TWIN_RUNS_DIR", str(tmp_path))
    bag = tmp_path / "graph"
    nodes = run_in_process([recorder.Recorder, rating.Rating, instrumentation.Instrumentation,
                            dummy_solver.DummySolver, pulse_generator.PulseGenerator],
                           overrides={"recorder": {"bag_path": str(bag)},
                                      "pulse_generator": {"test": "vdt_8g_40ms"}},
                           domain_id=DOMAIN, timeout_s=120)
    assert all(n.exit_code == 0 for n in nodes.values()), {k: n.error for k, n in nodes.items()}
    summary = pipeline.check_run_bag(bag)
    assert summary["sled_channels"] and summary["sensor_channels"] >= 10
    # the live pipeline equals the library solver sample for sample (ideal DAQ)
    from thor_twin.solver import simulate

    ref = simulate("vdt_8g_40ms")
    rec = bagio.read_test_bag(bag)
    for code in ("11HEAD0000THACX0", "11NECKUP00THFOX0", "11LUSP0000THFOZ0", "11CHST0000THACX0"):
        np.testing.assert_array_equal(rec.values(code), ref.channels[code], err_msg=code)
    assert summary["messages"][pipeline.MARKERS] >= 10  # 50 Hz display rate over 0.2 s


@pytest.mark.slow
@pytest.mark.timeout(1200)  # setup.sh compiles the kernels first when a kernel source changed
def test_run_lab_records_a_complete_bag_and_replay_rates_it(tmp_path):
    runs = tmp_path / "runs"
    r = subprocess.run(["bash", "launch_scripts/run_lab.sh"], cwd=REPO, env=_env(runs, DOMAIN + 1),
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    lines = r.stdout.splitlines()
    bag = Path(lines[0].removeprefix("bag: "))
    assert lines[0].startswith("bag: ") and bag.parent == runs
    assert any(line.startswith("injury lumbar_load:") for line in lines)
    assert any("0 lost, 0 duplicated, 0 reordered" in line for line in lines)
    # rosbags: continuity per topic; sled + >= 10 sensor channels at 10 kHz for the whole test
    rec = bagio.read_test_bag(bag)
    assert rec.name == "vdt_10g_40ms" and rec.t.size == 2000 and rec.rate_hz == pytest.approx(10_000.0)
    assert np.allclose(np.diff(rec.t), 1e-4)
    assert sum(1 for c in rec.codes if not c.startswith("10SLED")) >= 10 and "10SLED000000ACZ0" in rec.codes
    # the mcap reader: every sensor topic holds duration x rate messages with uniform stamps
    from mcap_ros2.reader import read_ros2_messages

    stamps: dict[str, list[int]] = {}
    results = []
    for m in read_ros2_messages(str(next(bag.glob("*.mcap")))):
        if m.channel.topic.startswith(("/thor/", "/sled/")):
            stamps.setdefault(m.channel.topic, []).append(m.ros_msg.header.stamp.sec * 10**9 + m.ros_msg.header.stamp.nanosec)
        elif m.channel.topic == pipeline.RESULTS:
            results.append(m.ros_msg)
    assert len(stamps) >= 10
    for topic, s in stamps.items():
        s = np.sort(np.array(s))
        assert s.size == 2000 and np.all(np.diff(s) == 100_000), topic
    assert results and {st.name for st in results[0].status} >= {"rating/transport", "rating/injury"}
    assert not [p for p in runs.iterdir() if ".partial" in p.name]
    # replay through the library solver: the twin is deterministic
    r2 = subprocess.run(["bash", "launch_scripts/replay.sh", str(bag), "--min-score", "0.99"], cwd=REPO,
                        env=_env(runs, DOMAIN + 1), capture_output=True, text=True, timeout=180)
    assert r2.returncode == 0, r2.stderr[-2000:]
    total = next(line for line in r2.stdout.splitlines() if line.startswith("rating ("))
    assert float(total.split("total ")[1].split()[0]) >= 0.99


@pytest.mark.slow
def test_sigint_mid_test_stops_every_node_and_leaves_no_bag(tmp_path):
    runs = tmp_path / "runs"
    env = _env(runs, DOMAIN + 2)
    env["THOR_TWIN_NODE_ARGS"] = "-p end_timeout_s:=60.0"
    # SIGINT at its default in the script: a shell started with it ignored (a background job of a
    # non-interactive shell, as CI may start the suite) cannot trap it, and would finish the run
    proc = subprocess.Popen(["bash", "launch_scripts/run_lab.sh", "vdt_12g_100ms"], cwd=REPO, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=_default_interrupt_signals)
    deadline = time.monotonic() + 60
    logs = None
    while time.monotonic() < deadline:  # wait until the recorder has opened its partial bag
        if runs.is_dir() and [p for p in runs.iterdir() if ".partial" in p.name]:
            logs = next(runs.glob("*.logs"))
            break
        time.sleep(0.05)
    assert logs is not None, "the run never started recording"
    pids = _node_pids(proc.pid, logs)
    assert len(pids) == 5, pids
    t0 = time.monotonic()
    os.kill(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    stopped = time.monotonic() - t0
    assert proc.returncode == 130, err[-2000:]
    assert stopped < 5.0, stopped
    assert not [p for p in pids if _alive(p)]
    assert "bag:" not in out and "interrupted" in err
    assert not [p for p in runs.iterdir() if p.is_dir() and (p / "metadata.yaml").exists()]
    assert not [p for p in runs.iterdir() if ".partial" in p.name]


# Injected into the forked node processes of one run (sitecustomize on PYTHONPATH, after the
# fork): the named nodes' DDS teardown blocks in C with the GIL held -- the way a teardown stuck
# in DDS freezes a whole node process, so that no Python-level timeout in it can run.
_STUCK_TEARDOWN = """
import os

def _stick():
    import ctypes, faulthandler, signal, sys
    common = sys.modules.get("thor_twin_nodes._common")
    if common is None:
        return
    stuck = os.environ.get("TEST_STUCK_NODES", "").split(",")
    deaf = os.environ.get("TEST_DEAF_NODES", "").split(",")  # ... and their exit watchdog is off
    teardown = common._bounded_teardown
    def bounded_teardown(name, *args, **kwargs):
        if name in deaf:
            signal.setitimer(signal.ITIMER_REAL, 0)
            faulthandler.cancel_dump_traceback_later()
        if name in stuck:
            print(f"{name}: test: teardown stuck with the GIL held", file=sys.stderr, flush=True)
            ctypes.PyDLL(None).sleep(600)
        return teardown(name, *args, **kwargs)
    common._bounded_teardown = bounded_teardown

os.register_at_fork(after_in_child=_stick)
"""


@pytest.mark.slow
def test_a_node_stuck_after_its_work_is_ended_and_named_and_the_run_succeeds(tmp_path):
    """A finished node that never exits (seen: ~1 run_lab.sh in 10, a node stuck leaving the DDS
    graph, and run_lab.sh failed after its 120 s timeout) holds the run up for seconds, not
    minutes: the recorder ends itself by its exit watchdog (exit 142, its threads' stacks in its
    log), the rating node, whose watchdog is switched off here, is stopped by run_lab.sh
    EXIT_BOUND_S after the test's close; both are named with their last log line, and the run,
    whose bag is complete and checked, exits 0."""
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(_STUCK_TEARDOWN)
    runs = tmp_path / "runs"
    env = {**_env(runs, DOMAIN + 4), "TEST_STUCK_NODES": "recorder,rating", "TEST_DEAF_NODES": "rating",
           "PYTHONPATH": os.pathsep.join(p for p in (str(hook), os.environ.get("PYTHONPATH", "")) if p)}
    t0 = time.monotonic()
    r = subprocess.run(["bash", "launch_scripts/run_lab.sh"], cwd=REPO, env=env, capture_output=True, text=True,
                       timeout=300)
    took = time.monotonic() - t0
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.startswith("bag: ") and "0 lost, 0 duplicated, 0 reordered" in r.stdout
    logs = Path(r.stdout.splitlines()[0].removeprefix("bag: ") + ".logs")
    recorder_log = (logs / "recorder.log").read_text()
    assert "test: teardown stuck" in recorder_log and "Timeout (" in recorder_log  # the stacks
    assert (logs / "recorder.rc").read_text().strip() == "142"
    assert "warning: node recorder did not exit after its part of the test; ended by its exit watchdog" in r.stderr
    assert "its last log line: recorder: test: teardown stuck" in r.stderr
    assert "warning: node rating did not exit within 10 s of the test's close and the bag check; stopping it; its last log " \
           "line: rating: test: teardown stuck" in r.stderr, r.stderr[-3000:]
    assert took < 90, took  # a normal run plus the ~10 s bound and the 4 s stop, not 120 s more


def _default_interrupt_signals():
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _node_pids(parent: int, logs: Path) -> list[int]:
    """The node processes: forked by thor_twin_nodes.lab (it lists them in <logs>/pids), or
    run_lab's own children (``python -m thor_twin_nodes.NODE`` / ``ros2 run``)."""
    deadline = time.monotonic() + 30
    while not (logs / "pids").exists() and (logs / "lab.log").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    if (logs / "pids").exists():
        return [int(line.split()[1]) for line in (logs / "pids").read_text().splitlines()]
    out = subprocess.run(["ps", "-o", "pid=,args=", "--ppid", str(parent)], capture_output=True, text=True).stdout
    return [int(line.split()[0]) for line in out.splitlines() if "thor_twin_nodes." in line or "ros2 run" in line]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    state = Path(f"/proc/{pid}/stat").read_text().split()[2] if Path(f"/proc/{pid}/stat").exists() else "X"
    return state not in ("Z", "X")


@pytest.mark.slow
@pytest.mark.timeout(2400)  # a cold compile of every kernel: ~3 min on 2 idle cores, 13 min seen at load 10
def test_first_run_from_a_fresh_clone_with_a_cold_kernel_cache(tmp_path):
    """What a new user does first: run_lab.sh in a fresh clone with nothing compiled (empty
    NUMBA_CACHE_DIR; the existing environment reused read-only through THOR_TWIN_VENV, the
    clone's code first on PYTHONPATH). setup.sh compiles the kernels with progress lines, the run
    then records a complete bag, and the nodes compile nothing the warm-up missed."""
    if not (REPO / ".git").exists():
        pytest.skip("not a git checkout")
    clone = tmp_path / "clone"
    r = subprocess.run(["git", "clone", "--quiet", "--no-hardlinks", str(REPO), str(clone)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    nodes_pkg = tmp_path / "pkgs" / "thor_twin_nodes"  # the installed name of the clone's nodes/
    nodes_pkg.parent.mkdir()
    nodes_pkg.symlink_to(clone / "nodes")
    cache = tmp_path / "numba_cache"
    cache.mkdir()
    venv = Path(os.environ.get("VIRTUAL_ENV") or Path(sys.executable).parents[1])
    env = {**_env(tmp_path / "runs", DOMAIN + 3), "NUMBA_CACHE_DIR": str(cache), "THOR_TWIN_VENV": str(venv),
           "PYTHONPATH": f"{clone}:{nodes_pkg.parent}"}
    env.pop("THOR_TWIN_CONFIG_DIR", None)
    # from outside both trees: the clone's code comes from PYTHONPATH, not from the working folder
    r = subprocess.run(["bash", str(clone / "launch_scripts" / "setup.sh")], env=env, capture_output=True,
                       text=True, timeout=1500, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "[warmup] 1/" in r.stderr and "numba kernels ready in" in r.stderr, r.stderr[-3000:]
    compiled = {p.relative_to(cache) for p in cache.rglob("*.nb[ic]")}
    assert compiled
    r = subprocess.run([str(venv / "bin" / "python"), "-c", "import thor_twin, thor_twin_nodes; "
                        "print(thor_twin.__file__, thor_twin_nodes.__file__)"], env=env, capture_output=True,
                       text=True, timeout=60, cwd=tmp_path)
    assert r.stdout.split() == [str(clone / "thor_twin" / "__init__.py"), str(nodes_pkg / "__init__.py")], r.stdout
    r = subprocess.run(["bash", str(clone / "launch_scripts" / "run_lab.sh")], env=env, capture_output=True,
                       text=True, timeout=600, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "[warmup]" not in r.stderr  # warm now: the marker matches
    lines = r.stdout.splitlines()
    assert lines[0].startswith("bag: "), r.stdout
    rec = bagio.read_test_bag(lines[0].removeprefix("bag: "))
    assert rec.name == "vdt_10g_40ms" and rec.t.size == 2000
    assert any("0 lost, 0 duplicated, 0 reordered" in line for line in lines)
    new = {p.relative_to(cache) for p in cache.rglob("*.nb[ic]")} - compiled
    assert not new, f"kernels compiled by the nodes that the warm-up missed: {sorted(new)}"
