"""recorder: writes every topic of the test to a rosbag2 bag (metadata.yaml version 9 + MCAP,
typestore Jazzy) under bags/runs/ — the layout of :func:`thor_twin.io.bag.write_test_bag`, so
:func:`~thor_twin.io.bag.read_test_bag` reads both.

Subscriptions are raw: the CDR bytes that rclpy receives are written as they are (they equal
rosbags' serialisation). Log time = sample time (header.stamp; /clock its clock; messages
without a header get the latest sample time seen). The offered QoS of each topic's publishers
is recorded. The bag is written under a temporary hidden name and renamed when complete: after
the end of the test, every channel topic holds its whole time base and the rating results are
in. An interrupted or failed run removes the partial bag; a killed one leaves only a hidden
``.NAME.partial-PID`` folder without metadata.yaml, which no reader takes for a bag.
"""
from __future__ import annotations

import sys
import time
from contextlib import ExitStack
from pathlib import Path
from typing import TYPE_CHECKING

from thor_twin import pipeline
from thor_twin.display import TF_STATIC_TOPIC, TF_TYPE, serialize, static_transforms
from thor_twin.errors import OutputError
from thor_twin.io import bag as bagio
from thor_twin.io.atomic import atomic_dir
from thor_twin.paths import runs_dir

from ._common import LabNode, Param, StreamBuffers, message_class, run, stream_topics

if TYPE_CHECKING:
    from rosbags.rosbag2 import Writer

# Message types whose CDR starts with a std_msgs/Header or builtin_interfaces/Time (the log time).
_STAMPED_PREFIXES = ("geometry_msgs/msg/", "sensor_msgs/msg/", "diagnostic_msgs/msg/DiagnosticArray",
                     "rosgraph_msgs/msg/Clock")
OTHER_TOPICS = {pipeline.SPEC: "std_msgs/msg/String", pipeline.READY: "std_msgs/msg/String",
                pipeline.METADATA: "std_msgs/msg/String", pipeline.STATUS: "std_msgs/msg/String",
                pipeline.CLOCK: "rosgraph_msgs/msg/Clock", pipeline.TRUTH: "std_msgs/msg/Float64MultiArray",
                pipeline.MARKERS: "visualization_msgs/msg/MarkerArray",
                pipeline.RESULTS: "diagnostic_msgs/msg/DiagnosticArray", pipeline.PROGRESS: "std_msgs/msg/String"}


class Recorder(LabNode):
    node_name = "recorder"
    PARAMS = {
        "bag_path": Param("", '"" = bags/runs/<test>_<date-time> (thor_twin.paths.runs_dir())'),
        "wait_for_rating": Param(True, "close the bag once /rating/results is in"),
        "compression": Param("zstd", 'MCAP chunk compression: zstd or ""'),
        "summary_path": Param("", "once the bag is complete: read it back (rosbags and the mcap reader: "
                              "continuity, rates, rating results) and write the run summary here "
                              "(run_lab.sh prints it); \"\" = no check"),
    }

    def __init__(self, context=None, **kwargs):
        self.stream_types: dict[str, str] = stream_topics()  # topic -> message type
        self.subscribes = tuple(self.stream_types) + (pipeline.TRUTH, pipeline.RESULTS)
        super().__init__(self.node_name, context=context, **kwargs)
        self.bag_path: str = self.params["bag_path"]
        self.wait_for_rating = bool(self.params["wait_for_rating"])
        self.compression: str | None = self.params["compression"] or None
        if self.compression not in (None, "zstd"):
            raise OutputError(f"recorder: compression {self.compression!r} not supported (zstd or '')")
        self.types = {**self.stream_types, **OTHER_TOPICS}
        self.buffers = StreamBuffers(self.node_name, self.stream_types, self.report_progress)
        self.stack = ExitStack()
        self.writer: Writer | None = None  # open from the test's metadata to the bag's end
        self.path: Path | None = None  # the bag, once the test is known
        self.inner: Path | None = None
        self.conns: dict[str, object] = {}
        self.backlog: list[tuple[str, bytes]] = []
        self.last_stamp = 0  # ns, of the latest message written
        self.results = 0  # /rating/results messages written
        self.truth = 0  # /twin/truth messages written
        self.written = 0  # samples of every channel topic written to the bag
        for topic, msgtype in self.types.items():
            if topic in self.stream_types:  # appended as they come, written by write_samples
                self.subscribe(message_class(msgtype), topic, self.buffers.appender(topic, self.guard(self.on_batch)),
                               raw=True, guarded=False)
            else:
                self.subscribe(message_class(msgtype), topic, lambda raw, t=topic: self.on_message(t, raw), raw=True)
        self.follow_test()
        self.every(0.01, self.tick)

    # -- opening --------------------------------------------------------------------------------

    def on_spec(self, doc):
        name = doc["test"]
        path = Path(self.bag_path) if self.bag_path else runs_dir() / f"{name}_{time.strftime('%Y%m%d-%H%M%S')}"
        self.open(path)
        self.last_stamp = int(pipeline.expected_stamps(doc["time_base"])[0])
        self.announce_ready(bag=str(self.path), progress=True)
        # the static transform display frame -> SAE J211 sled axes (thor_twin.display): tf2_msgs
        # has no rclpy wheel here, so nobody publishes it; the bag gets it for a viewer
        self.types[TF_STATIC_TOPIC] = TF_TYPE
        self.write(TF_STATIC_TOPIC, serialize(static_transforms(self.last_stamp)))
        backlog, self.backlog = self.backlog, []
        for topic, raw in backlog:
            self.write(topic, raw)

    def open(self, path: Path) -> None:
        from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer

        self.path = path
        tmp = self.stack.enter_context(atomic_dir(path))
        self.inner = tmp / path.name  # rosbags names the .mcap after its folder
        writer = Writer(self.inner, version=9, storage_plugin=StoragePlugin.MCAP)
        if self.compression == "zstd":
            writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        writer.open()
        self.writer = writer
        self.get_logger().info(f"recording to {path} (under {tmp.name} until complete)")

    # -- messages -------------------------------------------------------------------------------

    def on_message(self, topic: str, raw: bytes):
        """A message of a topic other than the channel topics (documents, clock, truth,
        markers, results): written as it comes."""
        if topic == pipeline.RESULTS:
            self.results += 1
        if self.writer is None:
            self.backlog.append((topic, raw))
        else:
            self.write(topic, raw)

    def connection(self, topic: str):
        conn = self.conns.get(topic)
        if conn is None:
            conn = self.conns[topic] = self.writer.add_connection(
                topic, self.types[topic], typestore=bagio.typestore(), offered_qos_profiles=self.offered_qos(topic))
        return conn

    def write(self, topic: str, raw: bytes) -> None:
        msgtype = self.types[topic]
        stamp = pipeline.stamp_of(raw) if msgtype.startswith(_STAMPED_PREFIXES) else self.last_stamp
        self.writer.write(self.connection(topic), stamp, raw)

    def write_samples(self) -> None:
        """Write the channel samples checked since the last call, sample by sample across the
        topics (the order a live recording interleaves them in), log time = header.stamp."""
        a, b = self.written, self.buffers.received
        if self.writer is None or b <= a:
            return
        columns = []
        for topic in self.buffers.checks:
            raws = self.buffers.raw[topic][a:b]
            columns.append((self.connection(topic), raws, pipeline.stamps_of(raws).tolist()))
        write = self.writer.write
        for i in range(b - a):
            for conn, raws, stamps in columns:
                write(conn, stamps[i], raws[i])
        self.last_stamp = max([self.last_stamp] + [stamps[-1] for _, _, stamps in columns])
        self.written = b

    def offered_qos(self, topic: str) -> list:
        """The QoS its publishers offer (from the ROS graph), else the configured profile."""
        infos = self.get_publishers_info_by_topic(topic)
        if not infos:
            return [self.qos.for_topic(topic).rosbags_qos()]
        return [_rosbags_qos(info.qos_profile) for info in infos]

    def on_metadata(self, doc):
        self.buffers.start(doc)

    # -- closing --------------------------------------------------------------------------------

    def on_batch(self) -> None:
        self.buffers.poll()
        self.write_samples()

    def tick(self):
        self.on_batch()
        if self.status.get("state") != "end" or self.meta is None or self.writer is None:
            return
        if not self.buffers.complete or (self.wait_for_rating and not self.results):
            self.check_end_timeout(self.buffers.checks.values())
            return
        self.writer.close()
        self.writer = None
        tmp = self.inner.parent
        for item in self.inner.iterdir():
            item.rename(tmp / item.name)
        self.inner.rmdir()
        self.stack.close()  # renames the folder into place
        self.get_logger().info(f"bag complete: {self.path}")
        # done for the others: they close the test and exit while this node reads the bag back
        # (a bag that fails the check still fails this node, and with it the run)
        self.report_done()
        if self.params["summary_path"]:
            self.write_summary(Path(self.params["summary_path"]))
        self.finish(0)

    def write_summary(self, target: Path) -> None:
        """The bag check of run_lab.sh, done here where rosbags and mcap are loaded already
        instead of in a new interpreter after the run (~1.4 s CPU). It reads the completed bag
        from disk like any other reader; a bag that fails it fails the run (exit 2)."""
        from thor_twin.io.atomic import atomic_file
        from thor_twin.pipeline_cli import check

        lines = check(str(self.path))
        with atomic_file(target, overwrite=True) as fh:
            fh.write("\n".join(lines) + "\n")
        self.get_logger().info(f"bag checked: {len(lines)} summary lines in {target}")

    def abort(self, reason: str) -> None:
        if self.writer is not None:
            self.writer.abort() if hasattr(self.writer, "abort") else None
            self.writer = None
        exc = OutputError(f"recording of {self.path or '?'} abandoned: {reason}")
        try:
            self.stack.__exit__(type(exc), exc, None)
        except OutputError:
            pass
        self.get_logger().warning(f"partial bag removed ({reason})")


def _rosbags_qos(profile):
    """The rosbags Qos of an rclpy QoSProfile (a publisher's offered QoS)."""
    def t(d):
        ns = d.nanoseconds
        return divmod(ns, pipeline.NS) if ns < 2**63 - 1 else (0x7FFFFFFF, 0xFFFFFFFF)

    return bagio.rosbags_qos(profile.history, profile.depth, profile.reliability, profile.durability,
                             deadline=t(profile.deadline), lifespan=t(profile.lifespan),
                             liveliness=profile.liveliness,
                             liveliness_lease=t(profile.liveliness_lease_duration),
                             avoid_ros_namespace_conventions=profile.avoid_ros_namespace_conventions)


def main(args=None) -> int:
    return run(Recorder, args)


if __name__ == "__main__":
    sys.exit(main())
