"""Campaign engine: local pool vs serial vs Dask, on-disk cache, corruption, interruption."""
from __future__ import annotations

import hashlib
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from thor_twin.calibration.campaign import (CACHE_MAGIC, Campaign, ResultCache, canonical_json,
                                            config_hash)
from thor_twin.errors import ClusterError, ConfigError

REPO = Path(__file__).resolve().parents[1]


def damped_peak(context, job):
    """A small real computation: peak of a damped oscillator x'' + 2ζω x' + ω² x = 0, x'(0)=1,
    integrated by central differences (what the solver does, in miniature)."""
    omega, zeta = job["omega"], job["zeta"]
    dt, n = context["dt"], context["n"]
    x_prev, x = -dt, 0.0  # x(-dt) from x'(0) = 1
    peak = 0.0
    for _ in range(n):
        v = (x - x_prev) / dt
        x_next = 2 * x - x_prev + dt * dt * (-2 * zeta * omega * v - omega * omega * x)
        x_prev, x = x, x_next
        peak = max(peak, abs(x))
    return {"peak": peak, "omega": omega}


CONTEXT = {"dt": 1e-4, "n": 4000}
JOBS = [{"omega": float(w), "zeta": float(z)} for w in (20, 40, 80) for z in (0.05, 0.2)]


def test_pool_equals_serial_and_keeps_order():
    serial = [damped_peak(CONTEXT, j) for j in JOBS]
    with Campaign(workers=2) as c:
        par = c.map(damped_peak, JOBS, context=CONTEXT)
    assert par == serial
    # undamped-ish closed form: peak of sin(ωt)/ω is about 1/ω
    assert serial[0]["peak"] == pytest.approx(1 / 20 * np.exp(-0.05 * np.pi / 2), rel=0.02)


def test_canonical_hash_is_stable_and_sensitive():
    a = {"b": 1.0, "a": [1, 2, {"x": np.float64(0.1)}], "arr": np.arange(3.0)}
    b = {"arr": np.arange(3.0), "a": [1, 2, {"x": 0.1}], "b": 1.0}
    assert canonical_json(a) == canonical_json(b)
    assert config_hash(a) == config_hash(b)
    assert config_hash({**a, "b": 1.0000000001}) != config_hash(a)
    assert config_hash({**a, "arr": np.arange(3.0) + 1e-15}) != config_hash(a)


def test_cache_hits_and_corrupt_entry_recomputed(tmp_path):
    keys = [config_hash(j) for j in JOBS]
    with Campaign(workers=1, cache=tmp_path) as c:
        first = c.map(damped_peak, JOBS, context=CONTEXT, keys=keys)
        assert c.computed == len(JOBS)
    cache = ResultCache(tmp_path)
    assert cache.verify() == {"valid": len(JOBS), "corrupt": []}
    # corrupt two entries: flip a payload byte, truncate another
    p0, p1 = cache.path(keys[0]), cache.path(keys[1])
    blob = bytearray(p0.read_bytes())
    blob[-3] ^= 0xFF
    p0.write_bytes(bytes(blob))
    p1.write_bytes(p1.read_bytes()[: len(CACHE_MAGIC) + 10])
    assert len(cache.verify()["corrupt"]) == 2
    with Campaign(workers=1, cache=tmp_path) as c:
        again = c.map(damped_peak, JOBS, context=CONTEXT, keys=keys)
        assert c.computed == 2  # only the corrupt ones
        assert c.cache.corrupt == 2
    assert again == first
    assert cache.verify() == {"valid": len(JOBS), "corrupt": []}
    # a writer killed mid-write leaves only its temporary file: never read as an entry
    key = config_hash({"not": "computed"})
    stray = cache.path(key).parent / f".{key}.pkl.x1y2.partial"
    stray.parent.mkdir(parents=True, exist_ok=True)
    stray.write_bytes(CACHE_MAGIC + b"0" * 20)
    assert cache.get(key) == (False, None) and len(cache) == len(JOBS)


def test_bad_workers_and_key_count():
    with pytest.raises(ConfigError, match="workers"):
        Campaign(workers=0)
    with Campaign(workers=1, cache=None) as c, pytest.raises(ConfigError, match="cache keys"):
        c.map(damped_peak, JOBS, context=CONTEXT, keys=["ab"])


def test_unreachable_scheduler_is_a_clear_error_quickly():
    t0 = time.monotonic()
    with pytest.raises(ClusterError, match="cannot reach the Dask scheduler at tcp://127.0.0.1:9"):
        Campaign(scheduler="tcp://127.0.0.1:9", timeout=2)
    assert time.monotonic() - t0 < 15


@pytest.mark.slow
def test_dask_local_cluster_equals_local_pool():
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster:
        with Campaign(scheduler=cluster.scheduler_address) as c:
            dask_results = c.map(damped_peak, JOBS, context=CONTEXT)
    with Campaign(workers=2) as c:
        local = c.map(damped_peak, JOBS, context=CONTEXT)
    assert dask_results == local


def job_key(job) -> str:
    """A cache key of the job alone (config_hash also covers the code version, which changes
    while other engineers edit the tree)."""
    return hashlib.sha256(canonical_json(job).encode()).hexdigest()


_INTERRUPTIBLE = textwrap.dedent("""
    import sys, time
    sys.path.insert(0, {tests!r})
    from test_campaign import damped_peak, CONTEXT
    from thor_twin.calibration.campaign import Campaign
    from test_campaign import job_key

    def slow(context, job):
        time.sleep(0.15)
        return damped_peak(context, job)

    if __name__ == "__main__":
        jobs = [{{"omega": 10.0 + i, "zeta": 0.1}} for i in range(40)]
        with Campaign(workers=1, cache=sys.argv[1]) as c:
            out = c.map(slow, jobs, context=CONTEXT, keys=[job_key(j) for j in jobs])
        print("done", len(out), c.computed)
""")


@pytest.mark.slow
def test_killed_campaign_resumes_and_no_entry_is_corrupt(tmp_path):
    script = tmp_path / "camp.py"
    script.write_text(_INTERRUPTIBLE.format(tests=str(REPO / "tests")))
    cache_dir = tmp_path / "cache"
    env = {**os.environ, "THOR_TWIN_PROGRESS": "0"}
    proc = subprocess.Popen([sys.executable, str(script), str(cache_dir)], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline:
        if cache_dir.is_dir() and len(ResultCache(cache_dir)) >= 5:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    cache = ResultCache(cache_dir)
    state = cache.verify()
    assert state["corrupt"] == []
    assert 1 <= state["valid"] < 40, state  # killed mid-way
    done_before = state["valid"]
    out = subprocess.run([sys.executable, str(script), str(cache_dir)], env=env, capture_output=True,
                         text=True, timeout=180)
    assert out.returncode == 0, out.stderr
    _, n, computed = out.stdout.split()
    assert int(n) == 40 and int(computed) == 40 - done_before
    # resumed results equal a clean run
    jobs = [{"omega": 10.0 + i, "zeta": 0.1} for i in range(40)]
    for j in jobs:
        hit, value = cache.get(job_key(j))
        assert hit, j
        assert value == damped_peak(CONTEXT, j)


def test_edited_channel_map_is_a_cache_miss(tmp_path, monkeypatch):
    """The channel map decides which channels are rated and their CFC classes: an edit to it
    (in the folder that thor_twin.paths.config_dir chooses) must never be served from the cache."""
    from thor_twin.calibration.campaign import simulation_hash

    configs = tmp_path / "msg_configs"
    shutil.copytree(REPO / "msg_configs", configs)
    monkeypatch.setenv("THOR_TWIN_CONFIG_DIR", str(configs))
    run = {"test": "hia_8g_100ms", "seed": 0}
    keys = [config_hash(j) for j in JOBS]
    sim_key = simulation_hash(run)
    with Campaign(workers=1, cache=tmp_path / "cache") as c:
        first = c.map(damped_peak, JOBS, context=CONTEXT, keys=keys)
        assert c.computed == len(JOBS)
    with Campaign(workers=1, cache=tmp_path / "cache") as c:  # nothing edited: all hits
        c.map(damped_peak, JOBS, context=CONTEXT, keys=[config_hash(j) for j in JOBS])
        assert c.computed == 0 and c.cache.hits == len(JOBS)
    # the head accelerometers' CFC 1000 -> 180: same file size, so a stat stamp would miss it
    cmap = configs / "channel_map.yaml"
    text = cmap.read_text()
    edited = text.replace("cfc: 1000", "cfc: 0180", 1)
    assert edited != text and len(edited) == len(text)
    cmap.write_text(edited)
    assert simulation_hash(run) != sim_key
    new_keys = [config_hash(j) for j in JOBS]
    assert not set(new_keys) & set(keys)
    with Campaign(workers=1, cache=tmp_path / "cache") as c:
        again = c.map(damped_peak, JOBS, context=CONTEXT, keys=new_keys)
        assert c.computed == len(JOBS) and c.cache.hits == 0  # every job a miss
    assert again == first
    cmap.write_text(text)  # restored: the old entries are found again
    assert [config_hash(j) for j in JOBS] == keys
