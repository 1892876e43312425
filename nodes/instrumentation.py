"""instrumentation: the lab's data acquisition.

Turns the solver truth (/twin/truth, one block per message) into what the DAQ records with
:mod:`thor_twin.instrumentation` (sensor dynamics, noise, quantisation where configured; the
ideal configuration is the identity), and publishes every channel of /test/metadata on its
channel-map topic: one typed message per sample (sensor_msgs/Imu, geometry_msgs/WrenchStamped,
AccelStamped, Vector3Stamped, sensor_msgs/JointState), header.stamp = sample time, frame_id =
the sensor frame, raw values (filter class 0), SAE J211 polarity, SI units.
"""
from __future__ import annotations

import sys
from typing import TYPE_CHECKING

import numpy as np

from std_msgs.msg import Float64MultiArray

from thor_twin import pipeline
from thor_twin.errors import ConfigError

from ._common import LabNode, Param, run, stream_topics

if TYPE_CHECKING:
    from thor_twin.instrumentation import SensorConfig

SENSOR_CONFIGS = ("auto", "ideal", "lab")


class Instrumentation(LabNode):
    node_name = "instrumentation"
    subscribes = (pipeline.TRUTH,)

    PARAMS = {
        "sensor_config": Param("auto", "auto: as the solver run (lab=true: the lab DAQ from its seed, plus "
                               "sensor-layer effects; else ideal = identity, streamed per block); "
                               "ideal or lab (with this node's seed) override it"),
        "seed": Param(-1, "seed of the lab DAQ for sensor_config lab; -1 = none", (-1, 2**31 - 1)),
    }

    @staticmethod
    def preload() -> None:
        LabNode.preload()
        import thor_twin.instrumentation  # noqa: F401 - sensor_config, instrument
        import thor_twin.solver.effects  # noqa: F401

    def __init__(self, context=None, **kwargs):
        super().__init__(self.node_name, context=context, **kwargs)
        self.sensor_config: str = self.params["sensor_config"]
        self.seed: int | None = None if self.params["seed"] < 0 else int(self.params["seed"])
        if self.sensor_config not in SENSOR_CONFIGS:
            raise ConfigError(f"instrumentation: sensor_config {self.sensor_config!r} not in {SENSOR_CONFIGS}")
        # every channel-map topic except the rig input exists from the start, so DDS matches
        # before the test and a rig's channel set only decides which fields are filled
        self.pubs = {topic: self.publisher(msgtype, topic)
                     for topic, msgtype in stream_topics(include_input=False).items()}
        self.blocks: list[tuple[int, object]] = []  # (rows, data) of truth blocks not yet published
        # known from /test/metadata
        self.codecs: list[pipeline.TopicCodec] | None = None
        self.check: pipeline.BlockCheck | None = None
        self.truth_codes: list[str] = []
        self.stamps: np.ndarray = np.zeros(0, dtype=np.int64)
        self.config: SensorConfig | None = None
        self.streaming = True  # ideal DAQ: block by block; else the whole record after the test
        self.truth_parts: list[dict[str, np.ndarray]] = []
        self.follow_test(spec=True, metadata=True, status=True)
        self.subscribe(Float64MultiArray, pipeline.TRUTH, self.on_truth)
        self.every(0.01, self.tick)  # publishing follows /twin/truth; this checks matching and the end

    def on_spec(self, doc):
        self.announce_ready(metadata={"sensor_config": self.sensor_config, "sensor_seed": self.seed})

    def on_metadata(self, doc):
        self.truth_codes = list(doc["metadata"]["truth_channels"])
        self.stamps = pipeline.expected_stamps(doc["time_base"])
        self.check = pipeline.BlockCheck(pipeline.TRUTH, self.stamps.size)
        self.codecs = [pipeline.TopicCodec.for_codes(topic, codes)
                       for topic, codes in pipeline.topics_of(doc).items() if topic in self.pubs]
        self.config = sensor_config(self.sensor_config, self.seed, doc["metadata"])
        # An ideal DAQ is the identity, so it streams block by block. Sensor dynamics, time
        # offsets and seeded noise act on the whole record (filters start from the first
        # sample's steady state), so a realistic DAQ publishes after the test, as a lab DAQ
        # downloads its memory after the shot; either way the channels equal instrument().
        self.streaming = self.config.is_ideal
        self.truth_parts = []
        self.flush()

    def on_truth(self, msg):
        self.blocks.append((msg.layout.dim[0].size, msg.data))
        self.flush()

    def flush(self):
        """Publish the blocks received so far once the metadata is known and every announced
        subscriber of the sensor topics is matched."""
        if self.codecs is None or not self.blocks:
            return
        if not self.matched({c.plan.topic: self.pubs[c.plan.topic] for c in self.codecs}, self.status.get("nodes", ())):
            return
        blocks, self.blocks = self.blocks, []
        for rows, data in blocks:
            first, truth = pipeline.unpack_truth(data, rows, self.truth_codes)
            size = len(truth[self.truth_codes[0]])
            self.check.push(first, size)
            self.report_progress(self.check.count)
            if self.streaming:
                self.publish(first, truth)
            else:
                self.truth_parts.append(truth)
        if not self.streaming and self.check.complete and self.truth_parts:
            from thor_twin.instrumentation import instrument

            truth = {c: np.concatenate([p[c] for p in self.truth_parts]) for c in self.truth_codes}
            self.truth_parts = []
            self.publish(0, instrument(self.stamps * 1e-9, truth, self.config))

    def publish(self, first: int, values: dict) -> None:
        size = len(values[self.truth_codes[0]])
        stamps = self.stamps[first:first + size]
        for codec in self.codecs:
            pub = self.pubs[codec.plan.topic]
            for row in codec.encode(stamps, [values[c] for c in codec.codes]):
                pub.publish(row.tobytes())

    def tick(self):
        if self.blocks:
            self.flush()
            if self.blocks:
                self.check_start_timeout("sensor topics matched")
        if self.status.get("state") == "end" and self.check is not None:
            if self.check.complete and not self.blocks and not self.truth_parts and self.delivered(self.pubs, self.check.n):
                self.get_logger().info(f"{self.check.count} samples on {len(self.codecs)} topics")
                self.finish(0)
            else:
                self.check_end_timeout([self.check])


def sensor_config(kind: str, seed, metadata: dict):
    """The DAQ of the run. ``auto`` follows the solver, as SolverSession.finish and simulate do:
    the lab's sensors drawn from the solver seed when lab=True, else ideal, plus the
    sensor-layer effects of the run; ``ideal`` / ``lab`` (with this node's seed) override it."""
    from thor_twin.instrumentation import SensorConfig
    from thor_twin.solver.effects import SENSOR_LAYER

    effects = {k: v for k, v in (metadata.get("effects") or {}).items() if k in SENSOR_LAYER}
    lab = metadata.get("lab") if kind == "auto" else kind == "lab"
    lab_seed = metadata.get("seed") if kind == "auto" else seed
    base = SensorConfig.lab(int(lab_seed or 0)) if lab else SensorConfig.ideal()
    return base.with_effects(effects or None)


def main(args=None) -> int:
    return run(Instrumentation, args)


if __name__ == "__main__":
    sys.exit(main())
