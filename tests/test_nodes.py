"""Nodes in-process (isolated rclpy Context, own domain id, EventsExecutor): the pulse generator
against a minimal solver-side harness, and the recorder + rating against a harness that plays a
known test record — including a lost sample, which both must name."""
from __future__ import annotations

import os
import json
import time

import numpy as np
import pytest

pytestmark = pytest.mark.ros  # rclpy / DDS
pytest.importorskip("rclpy")

from conftest import dds_domain  # noqa: E402
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, String  # noqa: E402

from thor_twin import pipeline  # noqa: E402
from thor_twin.errors import TransportError  # noqa: E402
from thor_twin.io import bag as bagio  # noqa: E402
from thor_twin.pulses import SLED_Z, get_test, sled_input  # noqa: E402
from thor_twin.testdata import TestRecord  # noqa: E402
from thor_twin_nodes import pulse_generator, rating, recorder  # noqa: E402
from thor_twin_nodes._common import LabNode, message_class, run_in_process  # noqa: E402

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
DOMAIN = dds_domain(0)  # this file's graphs: slots 0-4 (conftest.dds_domain)


class SolverHarness(LabNode):
    """Stands where dummy_solver stands: collects the sled samples, answers each block with a
    truth block (indices only), reports done at the end."""

    node_name = "harness"
    subscribes = (pipeline.SLED_TOPIC,)

    def __init__(self, context=None, **kwargs):
        super().__init__(self.node_name, context=context, **kwargs)
        self.raw, self.clock = [], []
        self.truth = self.publisher(Float64MultiArray, pipeline.TRUTH)
        self.follow_test()
        self.subscribe(message_class("geometry_msgs/msg/AccelStamped"), pipeline.SLED_TOPIC, self.on_sled, raw=True)
        self.subscribe(message_class("rosgraph_msgs/msg/Clock"), pipeline.CLOCK, self.clock.append)
        self.every(0.01, self.tick)

    def on_spec(self, doc):
        self.announce_ready(channels={}, truth_channels=[])

    def on_sled(self, raw):
        self.raw.append(raw)
        if len(self.raw) % 20 == 0 or len(self.raw) == self.spec["time_base"]["n"]:
            first = (len(self.raw) - 1) // 20 * 20
            data = np.arange(first, len(self.raw), dtype=float)
            msg = Float64MultiArray(data=data.tolist())
            msg.layout.dim = [MultiArrayDimension(label="row", size=1, stride=data.size)]
            self.truth.publish(msg)

    def tick(self):
        if self.status.get("state") == "end" and len(self.raw) == self.spec["time_base"]["n"]:
            self.finish(0)


def test_pulse_generator_publishes_the_pulse_in_lockstep():
    nodes = run_in_process([SolverHarness, pulse_generator.PulseGenerator], domain_id=DOMAIN, timeout_s=60,
                           overrides={"pulse_generator": {"test": "hia_6g_40ms", "wait_for_nodes": ["harness"]}})
    gen, harness = nodes["pulse_generator"], nodes["harness"]
    assert gen.exit_code == 0 and harness.exit_code == 0, (gen.error, harness.error)
    test = get_test("hia_6g_40ms")
    t, sled = sled_input(test, 10_000.0)
    codec = pipeline.TopicCodec.for_codes(pipeline.SLED_TOPIC, sorted(sled))
    rows = np.frombuffer(b"".join(harness.raw), np.uint8).reshape(len(harness.raw), -1)
    cols = dict(zip(codec.codes, codec.decode(rows)))
    assert rows.shape[0] == t.size == 2000
    assert np.array_equal(cols["10SLED000000ACX0"], sled["10SLED000000ACX0"])
    stamps = np.array([pipeline.stamp_of(r) for r in harness.raw])
    assert np.array_equal(stamps, bagio.stamps_ns(t, 0))
    meta = harness.meta
    assert meta["format"] == bagio.FORMAT and meta["metadata"]["rig"] == "hia"
    assert set(meta["channels"]) == set(sled) and meta["time_base"]["n"] == 2000
    assert harness.status["state"] == "closed" and harness.status["n"] == 2000  # after "end"
    assert harness.clock, "no /clock received"
    assert harness.clock[-1].clock.nanosec <= int(stamps[-1])


class Player(LabNode):
    """Plays a TestRecord as the pulse generator + instrumentation would (documents, samples of
    every channel topic, end), optionally dropping one sample of one topic."""

    node_name = "pulse_generator"
    owns_status = True

    def __init__(self, record, drop=None, context=None, **kwargs):
        super().__init__(self.node_name, context=context, **kwargs)
        self.record, self.drop = record, drop
        self.wait_for = ["rating", "recorder"]
        test = get_test(record.metadata["test"])
        self.spec = pipeline.spec_doc(test, record.t, {SLED_Z: record.values(SLED_Z)}, {"kind": "test"})
        units = {c: ch.unit for c, ch in record.channels.items()}
        self.meta = pipeline.metadata_doc(self.spec, pipeline.channel_entries(units), dict(record.metadata))
        self.docs = {t: self.publisher(String, t) for t in (pipeline.SPEC, pipeline.METADATA)}
        self.codecs = [pipeline.TopicCodec.for_codes(t, c) for t, c in pipeline.topics_of(self.meta).items()]
        self.streams = {c.plan.topic: self.publisher(c.plan.msgtype, c.plan.topic) for c in self.codecs}
        self.docs[pipeline.SPEC].publish(String(data=pipeline.dumps(self.spec)))
        self.played = False
        self.follow_test(spec=False, metadata=False, status=True)  # the consumers' aborts
        self.every(0.01, self.tick)

    def tick(self):
        if not self.played and self.matched(self.streams, self.wait_for):
            self.docs[pipeline.METADATA].publish(String(data=pipeline.dumps(self.meta)))
            self.publish_status("running", nodes=self.wait_for, n=self.record.t.size)
            stamps = pipeline.expected_stamps(self.meta["time_base"])
            for codec in self.codecs:
                rows = codec.encode(stamps, [self.record.values(c) for c in codec.codes])
                for i, row in enumerate(rows):
                    if self.drop != (codec.plan.topic, i):
                        self.streams[codec.plan.topic].publish(row.tobytes())
            self.publish_status("end", nodes=self.wait_for, n=self.record.t.size)
            self.played = True
        if self.played and self.all_done(self.wait_for):
            self.publish_status("closed", nodes=self.wait_for, n=self.record.t.size)
            self.finish(0)


def _record(n=150):
    test = get_test("vdt_10g_40ms")
    t, sled = sled_input(test, 10_000.0)
    rec = TestRecord("vdt_10g_40ms", t[:n], metadata={"test": test.name, "test_spec": test.to_dict(),
                                                     "synthetic": True})
    rec.add(SLED_Z, sled[SLED_Z][:n], "m/s^2")
    rec.add("11LUSP0000THFOZ0", 60.0 * sled[SLED_Z][:n] - 300.0, "N")
    rec.add("11HEAD0000THACZ0", 1.2 * sled[SLED_Z][:n], "m/s^2")
    return rec


def _player_factory(record, drop=None):
    class _P(Player):
        def __init__(self, context=None, **kwargs):
            super().__init__(record, drop=drop, context=context, **kwargs)
    return _P


@pytest.mark.slow
def test_recorder_and_rating_write_the_bag_layout_and_results(tmp_path):
    rec = _record()
    bag = tmp_path / "runs" / "played"
    ref = bagio.write_test_bag(tmp_path / "reference", rec)
    nodes = run_in_process([recorder.Recorder, rating.Rating, _player_factory(rec)], domain_id=dds_domain(1),
                           timeout_s=180, overrides={"recorder": {"bag_path": str(bag)},
                                                    "rating": {"reference": str(ref)}})
    assert all(n.exit_code == 0 for n in nodes.values()), {k: n.error for k, n in nodes.items()}
    back = bagio.read_test_bag(bag)
    assert set(back.codes) == set(rec.codes)
    for code in rec.codes:
        assert np.array_equal(back.values(code), rec.values(code)), code
    topics = bagio.read_bag_topics(bag)
    assert pipeline.RESULTS in topics and len(topics["/thor/lumbar/wrench"].raw) == 150
    qos = topics["/thor/lumbar/wrench"].qos[0]
    assert qos.reliability.name == "RELIABLE" and qos.durability.name == "VOLATILE"
    assert topics["/thor/lumbar/wrench"].log_times == [pipeline.stamp_of(r) for r in topics["/thor/lumbar/wrench"].raw]
    results = pipeline.diagnostics_from_cdr(topics[pipeline.RESULTS].raw[0])
    names = {d["name"]: d for d in results}
    assert float(names["rating/total"]["values"]["total"]) == pytest.approx(1.0)
    assert names["rating/transport"]["values"]["lost"] == "0"
    report = json.loads(pipeline.report_path_for(bag).read_text())
    assert report["transport"]["messages"] == 3 * 150 and "lumbar_load" in report["injury"]
    html = bag.with_name(bag.name + ".report")  # against a reference: the HTML report with plots
    assert "<title>Rating:" in (html / "index.html").read_text() and list(html.glob("channel_*.png"))
    assert not [p for p in bag.parent.iterdir() if ".partial" in p.name]


def test_lost_sample_is_named_and_leaves_no_bag(tmp_path):
    rec = _record()
    bag = tmp_path / "runs" / "lossy"
    nodes = run_in_process([recorder.Recorder, rating.Rating, _player_factory(rec, drop=("/thor/lumbar/wrench", 57))],
                           domain_id=dds_domain(2), timeout_s=180, overrides={"recorder": {"bag_path": str(bag)}})
    assert isinstance(nodes["pulse_generator"].error, TransportError)  # told by the first to fail
    for name in ("rating", "recorder"):
        err = nodes[name].error
        assert isinstance(err, TransportError) and nodes[name].exit_code == 2, (name, err)
    messages = " ".join(str(nodes[n].error) for n in ("rating", "recorder"))
    assert "topic /thor/lumbar/wrench: sample 57 lost" in messages
    assert not bag.exists() and not list(bag.parent.glob(".*partial*"))


def test_parameter_defaults_agree_with_nodes_yaml_and_have_descriptors():
    """One source: every node's declared defaults (PARAMS + COMMON_PARAMS) are what
    msg_configs/nodes.yaml states, key for key, and each has a description (numbers a range)."""
    import yaml

    from thor_twin.paths import config_file
    from thor_twin_nodes import dummy_solver, instrumentation
    from thor_twin_nodes._common import COMMON_PARAMS

    doc = yaml.safe_load(config_file("nodes.yaml").read_text())
    classes = [pulse_generator.PulseGenerator, dummy_solver.DummySolver, instrumentation.Instrumentation,
               rating.Rating, recorder.Recorder]
    assert sorted(k.removeprefix("/**/") for k in doc) == sorted(c.node_name for c in classes)
    for cls in classes:
        table = {**COMMON_PARAMS, **cls.PARAMS}
        yaml_params = dict(doc[f"/**/{cls.node_name}"]["ros__parameters"])
        assert yaml_params.pop("use_sim_time") is True
        assert set(yaml_params) == set(table), (cls.node_name, set(yaml_params) ^ set(table))
        for name, spec in table.items():
            assert yaml_params[name] == spec.default and type(yaml_params[name]) is type(spec.default), \
                (cls.node_name, name, yaml_params[name], spec.default)
            assert spec.description
            desc = spec.descriptor(name)
            if isinstance(spec.default, (int, float)) and not isinstance(spec.default, bool):
                assert desc.integer_range or desc.floating_point_range, (cls.node_name, name)


def test_a_parameter_outside_its_range_is_refused_by_name():
    from thor_twin.errors import ConfigError

    with pytest.raises(ConfigError, match="pulse_generator: parameter block_size"):
        run_in_process([pulse_generator.PulseGenerator], overrides={"pulse_generator": {"block_size": 0}},
                       domain_id=DOMAIN, timeout_s=5)


SLOW_HARNESS = """
import os, signal, sys, time
sys.path.insert(0, {tests!r})
from test_nodes import SolverHarness
from thor_twin_nodes._common import run

class Slow(SolverHarness):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        print("up", flush=True)  # the test starts the pulse generator now

    def on_spec(self, doc):
        with self.starting("compiling test kernels"):
            if {freeze}:
                time.sleep(1.5)  # a heartbeat or two, then the whole process stops answering
                os.kill(os.getpid(), signal.SIGSTOP)
            time.sleep({delay})
        super().on_spec(doc)

sys.exit(run(Slow, ["harness"]))
"""


def _slow_harness(domain, delay=0.0, freeze=False):
    import selectors
    import subprocess
    import sys
    from pathlib import Path

    code = SLOW_HARNESS.format(tests=str(Path(__file__).parent), delay=delay, freeze=freeze)
    env = {**os.environ, "ROS_DOMAIN_ID": str(domain)}
    proc = subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    # started, however slowly, but bounded: a harness that never says "up" is killed, then read
    ready = selectors.DefaultSelector()
    ready.register(proc.stdout, selectors.EVENT_READ)
    line = proc.stdout.readline().strip() if ready.select(timeout=120.0) else "(nothing within 120 s)"
    if line != "up":
        proc.kill()
        proc.wait()
        raise AssertionError(f"slow harness did not start: {line!r}; stderr: {proc.stderr.read()[-2000:]}")
    return proc


@pytest.mark.slow
def test_a_node_alive_but_compiling_is_waited_for_beyond_the_start_timeout():
    """The harness (own process, up before the pulse generator starts) spends 7 s 'compiling'
    after the spec, longer than the pulse generator's start_timeout_s of 4 s: its heartbeats
    keep the test waiting, then it runs."""
    proc = _slow_harness(dds_domain(3), delay=7.0)
    try:
        nodes = run_in_process([pulse_generator.PulseGenerator], domain_id=dds_domain(3), timeout_s=60,
                               overrides={"pulse_generator": {"test": "vdt_8g_40ms", "wait_for_nodes": ["harness"],
                                                              "start_timeout_s": 4.0}})
        assert nodes["pulse_generator"].exit_code == 0, nodes["pulse_generator"].error
        rc = proc.wait(timeout=30)
        assert rc == 0, proc.stderr.read()[-2000:]
    finally:
        proc.kill()
        proc.wait()


def test_a_node_that_stops_answering_while_compiling_is_named(monkeypatch):
    from thor_twin_nodes import _common

    monkeypatch.setattr(_common, "HEARTBEAT_LAPSE_S", 2.0)
    proc = _slow_harness(dds_domain(4), freeze=True)
    try:
        t0 = time.monotonic()
        nodes = run_in_process([pulse_generator.PulseGenerator], domain_id=dds_domain(4), timeout_s=60,
                               overrides={"pulse_generator": {"test": "vdt_8g_40ms", "wait_for_nodes": ["harness"],
                                                              "start_timeout_s": 30.0}})
        err = nodes["pulse_generator"].error
        assert isinstance(err, TransportError) and nodes["pulse_generator"].exit_code == 2
        assert "harness stopped answering" in str(err) and "compiling test kernels" in str(err), err
        assert time.monotonic() - t0 < 25.0  # named after the heartbeat lapse, not the start timeout
    finally:
        proc.kill()
        proc.wait()


def test_exit_watchdog_ends_a_process_stuck_with_the_gil_held_and_dumps_its_stacks():
    """A node process whose work is over ends within the watchdog's bound even when a thread is
    blocked in C with the GIL held (a DDS teardown stuck so: no Python-level timeout can run),
    with exit status 142 (run_lab.sh names it) and every thread's stack on stderr first."""
    import subprocess
    import sys

    code = ("import ctypes, threading\n"
            "from thor_twin_nodes._common import arm_exit_watchdog\n"
            "arm_exit_watchdog(0.5)\n"
            "threading.Thread(target=lambda: ctypes.PyDLL(None).sleep(60), daemon=True).start()\n"
            "threading.Event().wait(60)\n")
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    took = time.monotonic() - t0
    from thor_twin_nodes._common import EXIT_WATCHDOG

    assert r.returncode == -14 and EXIT_WATCHDOG == 142, (r.returncode, r.stderr[-2000:])  # SIGALRM
    assert "Timeout (0:00:00.500000)!" in r.stderr and "in <lambda>" in r.stderr, r.stderr[-2000:]
    assert took < 20, took  # the import (rclpy) plus ~1 s, not the 60 s the thread sleeps
