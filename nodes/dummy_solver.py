"""dummy_solver: the THOR-50M model, advanced in lockstep with the sled samples it receives.

On /test/spec it opens a :class:`thor_twin.solver.SolverSession` for the test and announces the
channels it produces (/lab/ready). Every ``block_size`` sled samples received on /sled/accel
(continuity-checked) it steps the session by exactly those samples and publishes the block's
truth on /twin/truth (one std_msgs/Float64MultiArray per block: row 0 the sample indices, then
one row per channel in the order of ``truth_channels``). At a display rate it publishes the
segments as visualization_msgs/MarkerArray on /twin/markers (outlines, neck line, belts: the
drawing of ``thor-twin animate``).
"""
from __future__ import annotations

import json
import sys
from typing import TYPE_CHECKING

from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from visualization_msgs.msg import MarkerArray

from thor_twin import pipeline
from thor_twin.channels import load_channel_map
from thor_twin.errors import ConfigError, TransportError
from thor_twin.io import bag as bagio
from thor_twin.io.bag import cdr_rows

from ._common import LabNode, Param, message_class, numba_ready, run
from ._markers import painter, segment_marker_cdr

if TYPE_CHECKING:
    from thor_twin.pulses import TestSpec
    from thor_twin.solver import SolverSession


class DummySolver(LabNode):
    node_name = "dummy_solver"
    subscribes = (pipeline.SLED_TOPIC,)

    PARAMS = {
        "block_size": Param(20, "sled samples per SolverSession.step (the pulse generator's block)", (1, 10_000)),
        "effects": Param("", 'JSON {effect: {param: value}} or [names]; "" = the baseline model'),
        "params": Param("", 'JSON {"part.param": value}; "" = the model file values'),
        "lab": Param(False, 'lab configuration of the model (the synthetic "physical lab")'),
        "seed": Param(-1, "seed of the lab's nuisance draws; -1 = none", (-1, 2**31 - 1)),
        "marker_rate_hz": Param(50.0, "Hz: /twin/markers display rate (sim time); 0 = off", (0.0, 10_000.0)),
    }

    @staticmethod
    def preload() -> None:
        LabNode.preload()
        numba_ready()
        import thor_twin.solver  # noqa: F401 - the SolverSession of on_spec

        ts = bagio.typestore()  # rosbags' serialiser of the /twin/markers frames
        ts.serialize_cdr(bagio.default_message("visualization_msgs/msg/MarkerArray"), "visualization_msgs/msg/MarkerArray")

    def __init__(self, context=None, **kwargs):
        super().__init__(self.node_name, context=context, **kwargs)
        p = self.params
        self.block = int(p["block_size"])
        self.effects = _json_param("effects", p["effects"])
        self.model_params = _json_param("params", p["params"])
        self.lab = bool(p["lab"])
        self.seed = None if p["seed"] < 0 else int(p["seed"])
        self.marker_rate_hz = float(p["marker_rate_hz"])
        # known from /test/spec
        self.test: TestSpec | None = None
        self.n = 0  # samples of the test
        self.sled_codes: list[str] = []
        self.codec: pipeline.TopicCodec | None = None
        self.check: pipeline.SampleCheck | None = None
        self.session: SolverSession | None = None
        self.codes: list[str] = []  # the truth channels, in /twin/truth row order
        self.marker_every = 0  # samples between /twin/markers frames; 0 = off
        self.finished_session = False
        self.pending: list[bytes] = []  # sled messages of the block being collected
        self.outbox: list[Float64MultiArray] = []  # truth blocks waiting for matched subscribers
        self.done_samples = 0
        self.next_marker = 0
        self.truth_pub = self.publisher(Float64MultiArray, pipeline.TRUTH)
        self.marker_pub = self.publisher(MarkerArray, pipeline.MARKERS)
        self.follow_test(spec=True, metadata=False, status=True)
        self.subscribe(message_class("geometry_msgs/msg/AccelStamped"), pipeline.SLED_TOPIC, self.on_sled, raw=True)
        self.every(0.01, self.tick)

    def on_spec(self, doc):
        self.test = pipeline.test_spec_of(doc)
        tb = doc["time_base"]
        self.n = int(tb["n"])
        rate = 1.0 / float(tb["dt"])
        self.sled_codes = list(doc["input_channels"])
        self.codec = pipeline.TopicCodec.for_codes(pipeline.SLED_TOPIC, self.sled_codes)
        self.check = pipeline.SampleCheck(pipeline.SLED_TOPIC, pipeline.expected_stamps(tb), "dummy_solver: ")
        def session():
            from thor_twin.solver import SolverSession  # numba and the solver: inside starting()

            return SolverSession(self.test, effects=self.effects, params=self.model_params, lab=self.lab,
                                 seed=self.seed, output_rate=rate)

        with self.starting("loading the solver kernels"):
            self.session = session()
            self.session.load_kernels()   # numba loads them now, not in the test's first block
            self.codes = self.session.channel_codes
            if self.marker_rate_hz > 0:
                painter(self.session.geometry())  # the display's outlines, before the first block
        cmap = load_channel_map()
        self.marker_every = max(1, int(round(rate / self.marker_rate_hz))) if self.marker_rate_hz > 0 else 0
        s = self.session
        self.announce_ready(channels={c: cmap.get(c).unit for c in self.codes}, truth_channels=self.codes,
                            metadata={"effects": s.effects, "params": s.params, "lab": self.lab, "seed": self.seed,
                                      "config_hash": s.config_hash(), "posture": s.posture,
                                      "trigger_offset_s": s.trigger_s, "model": "thor50m"})
        self.get_logger().info(f"session for {self.test.name}: {len(self.codes)} channels at {rate:g} Hz")

    def on_sled(self, raw: bytes):
        if self.check is None:
            raise TransportError("dummy_solver: sled sample before /test/spec")
        self.check.push(pipeline.stamp_of(raw))
        self.pending.append(raw)
        if self.check.complete:
            self.report_progress(self.check.count)
        if len(self.pending) >= self.block:
            self.advance()

    def advance(self):
        rows = cdr_rows(self.pending)
        self.pending = []
        cols = self.codec.decode(rows)
        first = self.done_samples
        out = self.session.step(dict(zip(self.sled_codes, cols)))
        size = rows.shape[0]
        self.done_samples += size
        truth = pipeline.pack_truth(first, self.codes, out)
        msg = Float64MultiArray()
        msg.layout.dim = [MultiArrayDimension(label="row", size=truth.shape[0], stride=truth.size),
                          MultiArrayDimension(label="sample", size=size, stride=size)]
        msg.data = truth.ravel().tolist()
        self.outbox.append(msg)
        self.flush()
        self.publish_markers(first, size)

    def flush(self):
        """Publish the truth blocks once every announced subscriber of /twin/truth is matched."""
        if self.outbox and self.matched({pipeline.TRUTH: self.truth_pub}, self.status.get("nodes", ())):
            for msg in self.outbox:
                self.truth_pub.publish(msg)
            self.outbox = []

    def publish_markers(self, first, size):
        """Segments at the display rate, from the body histories of the block just solved, drawn
        with the session's geometry."""
        if not self.marker_every or self.next_marker >= first + size:
            return
        tracks = self.session.last_block_tracks()
        while self.next_marker < first + size:
            k = self.next_marker
            bodies = {name: xzt[k - first] for name, xzt in tracks.items()}
            self.marker_pub.publish(segment_marker_cdr(bodies, int(self.check.expected[k]),
                                                       geometry=self.session.geometry()))
            self.next_marker += self.marker_every

    def tick(self):
        self.flush()
        if self.outbox:
            self.check_start_timeout("/twin/truth matched")
        if self.status.get("state") != "end" or self.check is None:
            return
        if self.check.complete:
            if self.pending:
                self.advance()
            if self.outbox:
                return
            if self.session is not None and not self.finished_session:
                result = self.session.finish()
                self.finished_session = True
                self.get_logger().info(f"energy balance error {result.energy_balance_error:.2e}")
            if self.delivered({pipeline.TRUTH: self.truth_pub}, self.n):
                self.get_logger().info(f"{self.done_samples} samples solved")
                self.finish(0)
        else:
            self.check_end_timeout([self.check])
        if self.check.complete and self.session is not None:
            self.check_end_timeout([], "truth not delivered")


def _json_param(name: str, text: str):
    if not text:
        return None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ConfigError(f"dummy_solver: parameter {name} is not JSON ({exc}): {text!r}") from None


def main(args=None) -> int:
    return run(DummySolver, args)


if __name__ == "__main__":
    sys.exit(main())
