"""pulse_generator: the sled of the lab.

Loads the test (a nominal pulse of the test matrix, or the sled channel of a recorded test bag),
publishes the test latched on /test/spec, waits until every node of ``wait_for_nodes`` is ready
and matched, then publishes /test/metadata, /test/status ``running``, the sled samples on
/sled/accel (one AccelStamped per sample, header.stamp = sample time) and /clock (sim time, one
per block), and /test/status ``end``. Flow control: it runs at most ``window_blocks`` blocks
ahead of the solver truth it sees on /twin/truth (lockstep), so no queue grows without bound.
"""
from __future__ import annotations

import sys
import time

from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray, String

from thor_twin import pipeline
from thor_twin.channels import load_channel_map
from ._common import LabNode, Param, run

TICK_S = 0.01  # start / end check period (steady clock); the sled follows /twin/truth and /lab/progress


class PulseGenerator(LabNode):
    node_name = "pulse_generator"
    subscribes = (pipeline.TRUTH,)
    owns_status = True
    PARAMS = {
        "test": Param("", 'test of msg_configs/test_matrix.yaml; "" = its default_test'),
        "source": Param("", 'a recorded test bag whose sled channel to replay; "" = the nominal pulse'),
        "rate_hz": Param(10_000.0, "Hz: DAQ / solver output rate (the lab records at 10 kHz)", (100.0, 1e6)),
        "block_size": Param(20, "samples per /clock tick and per flow-control step (2 ms at 10 kHz)", (1, 10_000)),
        "window_blocks": Param(2, "flow control: blocks the sled may run ahead of the slowest consumer "
                               "(in flight <= 2 x 20 x 10 topics = 400 messages per reader, below the "
                               "512-message Fast DDS shared-memory port queue: no overrun, no 3 s "
                               "reliable repair)", (1, 1000)),
        "wait_for_nodes": Param(["dummy_solver", "instrumentation", "rating", "recorder"],
                                "nodes that must be ready (and matched) before the test starts"),
    }

    def __init__(self, context=None, **kwargs):
        super().__init__(self.node_name, context=context, **kwargs)
        p = self.params
        test, source, rate_hz = p["test"], p["source"], float(p["rate_hz"])
        self.block = int(p["block_size"])
        self.window = int(p["window_blocks"])
        self.wait_for = list(p["wait_for_nodes"])
        self.test, t, sled, source_doc = pipeline.load_sled_input(test, source, rate_hz)
        self.sled_codes = sorted(sled)
        self.values = [sled[c] for c in self.sled_codes]
        self.doc = pipeline.spec_doc(self.test, t, sled, source_doc)
        self.stamps = pipeline.expected_stamps(self.doc["time_base"])
        self.n = self.stamps.size
        self.codec = pipeline.TopicCodec.for_codes(pipeline.SLED_TOPIC, self.sled_codes)
        self.sent = 0  # sled samples published
        self.solved = 0  # samples of solver truth seen (flow control)
        self.state = "waiting"  # waiting -> running -> ended
        self.pubs = {pipeline.SLED_TOPIC: self.publisher(self.codec.plan.msgtype, pipeline.SLED_TOPIC),
                     pipeline.METADATA: self.publisher(String, pipeline.METADATA),
                     pipeline.STATUS: self._status_pub}
        self.clock_pub = self.publisher(Clock, pipeline.CLOCK)
        self.spec_pub = self.publisher(String, pipeline.SPEC)
        self.truth_check = pipeline.BlockCheck(pipeline.TRUTH, self.n)
        self.subscribe(Float64MultiArray, pipeline.TRUTH, self.on_truth)
        self.follow_test(spec=False, metadata=False, status=True)  # aborts of other nodes
        self.spec_pub.publish(String(data=pipeline.dumps(self.doc)))
        self.announce_ready()
        self.timer = self.every(TICK_S, self.tick)
        self.get_logger().info(f"test {self.test.name}: {self.n} samples at {1 / self.doc['time_base']['dt']:g} Hz, "
                               f"waiting for {', '.join(self.wait_for)}")

    # -- start ----------------------------------------------------------------------------------

    def tick(self):
        if self.state == "waiting":
            if not self.matched({pipeline.SLED_TOPIC: self.pubs[pipeline.SLED_TOPIC]}, self.wait_for):
                self.check_start_timeout("all nodes ready")
                return
            self.start()
        elif self.state == "running":
            self.pump()
        elif self.state == "ended":
            # the last to go: its latched test documents stay until every node is done
            if self.truth_check.complete and self.all_done(self.wait_for):
                self.get_logger().info("test done")
                self.publish_status("closed")
                self.finish(0)
            else:
                missing = [n for n in self.wait_for if not self.progress_docs.get(n, {}).get("done")]
                self.check_end_timeout([self.truth_check], f"waiting for {', '.join(missing)}")

    def start(self):
        cmap = load_channel_map()
        solver = self.ready_docs.get("dummy_solver", {})
        twin = {c: u for c, u in (solver.get("channels") or {}).items()
                if c in cmap and cmap.get(c).group != "input"}
        units = {c: cmap.get(c).unit for c in self.sled_codes}
        channels = pipeline.channel_entries(units, cmap)
        channels.update(pipeline.channel_entries(twin, cmap))
        metadata = {"test": self.test.name, "rig": self.test.rig, "source": "twin", "synthetic": True,
                    "pipeline": "dds", "input": self.doc["source"], "input_channels": self.sled_codes,
                    "test_spec": self.test.to_dict(), "truth_channels": solver.get("truth_channels", [])}
        for name in self.wait_for:
            metadata.update(self.ready_docs[name].get("metadata") or {})
        doc = pipeline.metadata_doc(self.doc, channels, metadata)
        self.pubs[pipeline.METADATA].publish(String(data=pipeline.dumps(doc)))
        self.publish_status("running")
        self.state = "running"
        self.get_logger().info(f"running: {len(channels)} channels")
        self.pump()

    def publish_status(self, state: str, **extra):
        super().publish_status(state, test=self.test.name, n=self.n, nodes=self.wait_for, **extra)

    # -- samples --------------------------------------------------------------------------------

    def on_truth(self, msg):
        rows = msg.layout.dim[0].size if msg.layout.dim else 0
        first = int(msg.data[0]) if len(msg.data) else -1
        size = len(msg.data) // rows if rows else 0
        self.truth_check.push(first, size)
        self.report_progress(self.truth_check.count)
        if self.state == "running":
            self.pump()

    def on_progress(self, doc):
        if self.state == "running":
            self.pump()

    def pump(self):
        # lockstep: the slowest of the solver (truth) and the consumers that report progress
        consumers = [n for n, d in self.ready_docs.items() if d.get("progress")]
        done = min([self.truth_check.count] + [int(self.progress_docs.get(n, {}).get("samples") or 0)
                                               for n in consumers])
        limit = min(self.n, done + self.window * self.block)
        sled_pub = self.pubs[pipeline.SLED_TOPIC]
        while self.sent < limit:
            a, b = self.sent, min(self.sent + self.block, self.n)
            rows = self.codec.encode(self.stamps[a:b], [v[a:b] for v in self.values])
            for row in rows:
                sled_pub.publish(row.tobytes())
            sec, nsec = divmod(int(self.stamps[b - 1]), pipeline.NS)
            clock = Clock()
            clock.clock.sec, clock.clock.nanosec = sec, nsec
            self.clock_pub.publish(clock)
            self.sent = b
        if self.sent == self.n and self.state == "running":
            self.publish_status("end", t_end_ns=int(self.stamps[-1]))
            self.end_wall = time.monotonic()
            self.state = "ended"


def main(args=None) -> int:
    return run(PulseGenerator, args)


if __name__ == "__main__":
    sys.exit(main())
