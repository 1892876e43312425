"""The lab pipeline's data plane, without ROS: topic names, QoS profiles, the test documents the
nodes exchange, per-sample CDR encoding, sample-continuity checks, the check of a run's bag, the
evaluation the rating node publishes, and the replay of a recorded test.

The nodes (``thor_twin_nodes``) are thin rclpy adapters over this package; it imports no rclpy
so that the same logic is tested without DDS and reused by replay and by the benchmark. Its
modules, in the order a sample meets them:

    topics      topic names, QoS profiles (msg_configs/qos.yaml)
    documents   the JSON documents on /test/spec, /test/metadata, /lab/ready ...
    inputs      the sled input of a test (matrix pulse or recorded bag)
    codec       per-sample CDR messages of a channel-map topic; solver-truth blocks
    checks      sample continuity as messages arrive; the check of a finished run's bag
    evaluation  the record of a collected test, its rating, summary, diagnostics, reports
    bag_replay  a recorded sled input through the library twin, rated (``thor-twin replay``)

Every name is also importable from ``thor_twin.pipeline`` itself (what the nodes use).

Topics (msg_configs/qos.yaml gives each its QoS profile)::

    /clock            rosgraph_msgs/Clock   pulse_generator  sim time, one per block
    /test/spec        std_msgs/String JSON  pulse_generator  the test before it starts (latched)
    /lab/ready        std_msgs/String JSON  every node       "ready for this test" + subscriptions
    /lab/progress     std_msgs/String JSON  rating, recorder samples received (flow control)
    /lab/heartbeat    std_msgs/String JSON  a loading node  "alive, <what>" every second until ready
    /test/metadata    std_msgs/String JSON  pulse_generator  thor_twin.bag/1 document (latched)
    /test/status      std_msgs/String JSON  pulse_generator  running / end / aborted (latched)
    /sled/accel       AccelStamped          pulse_generator  the sled channels, one per sample
    /twin/truth       Float64MultiArray     dummy_solver     solver truth, one per block
    /twin/markers     MarkerArray           dummy_solver     segments at a display rate
    /thor/...         typed per sample      instrumentation  channel map topics (J211 frames)
    /rating/results   DiagnosticArray       rating           results (latched)

Sensor messages are built as CDR bytes from a template message and its byte layout
(:func:`thor_twin.io.bag.message_layout`), the same bytes that rosbags and
``rclpy.serialization.serialize_message`` produce, so a live recording equals a written bag.
"""
from __future__ import annotations

from ..errors import TransportError
from ..units import NS
from .bag_replay import replay
from .checks import BlockCheck, SampleCheck, check_run_bag, diagnostics_from_cdr
from .codec import TopicCodec, pack_truth, stamp_of, stamps_of, unpack_truth
from .documents import (channel_entries, dumps, expected_stamps, loads, metadata_doc, spec_doc,
                        test_spec_of, topics_of)
from .evaluation import (diagnostics, evaluate, rate, record_from_rows, report_path_for,
                         summary_lines, write_html_report, write_report)
from .inputs import load_sled_input, read_recorded_test, sled_input_of
from .topics import (CLOCK, CONTROL_TOPICS, HEARTBEAT, MARKERS, METADATA, PROGRESS, READY,
                     RESULTS, SLED_TOPIC, SPEC, STATUS, TRUTH, QosConfig, QosSpec,
                     load_qos_config)

__all__ = [
    "NS", "TransportError",
    "CLOCK", "CONTROL_TOPICS", "HEARTBEAT", "MARKERS", "METADATA", "PROGRESS", "READY", "RESULTS",
    "SLED_TOPIC", "SPEC", "STATUS", "TRUTH", "QosConfig", "QosSpec", "load_qos_config",
    "channel_entries", "dumps", "expected_stamps", "loads", "metadata_doc", "spec_doc",
    "test_spec_of", "topics_of",
    "load_sled_input", "read_recorded_test", "sled_input_of",
    "TopicCodec", "pack_truth", "stamp_of", "stamps_of", "unpack_truth",
    "BlockCheck", "SampleCheck", "check_run_bag", "diagnostics_from_cdr",
    "diagnostics", "evaluate", "rate", "record_from_rows", "report_path_for", "summary_lines",
    "write_html_report", "write_report",
    "replay",
]
