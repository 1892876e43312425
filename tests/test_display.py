"""What a viewer opens: `thor-twin simulate` bags carry the dummy as markers and the static
transform between the z-up display frame and the SAE J211 sled axes; MCAP chunk compression,
readable by the plain mcap reader and by rosbags."""
from __future__ import annotations

import glob

import numpy as np
import pytest

from thor_twin.cli import main
from thor_twin.display import (DISPLAY_FRAME, J211_FRAME, MARKERS_TOPIC, TF_STATIC_TOPIC, display_frames,
                               static_transforms)
from thor_twin.io.bag import read_bag_topics, read_test_bag, stamps_ns


@pytest.fixture(scope="module")
def sim_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp("display") / "sim"
    assert main(["simulate", "hia_8g_100ms", "--duration", "0.05", "--rate", "2000", "--out", str(out)]) == 0
    return out


def _mcap(bag):
    return glob.glob(str(bag / "*.mcap"))[0]


def test_simulated_bag_opens_with_the_mcap_reader_markers_and_tf(sim_bag):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with open(_mcap(sim_bag), "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert {c.compression for c in summary.chunk_indexes} == {"zstd"}    # chunk compression
        topics = {ch.topic: summary.schemas[ch.schema_id].name for ch in summary.channels.values()}
        assert topics[MARKERS_TOPIC] == "visualization_msgs/msg/MarkerArray"
        assert topics[TF_STATIC_TOPIC] == "tf2_msgs/msg/TFMessage"
        markers, tfs, n = [], [], 0
        for _schema, channel, message, decoded in reader.iter_decoded_messages():
            n += 1
            if channel.topic == MARKERS_TOPIC:
                markers.append((message.log_time, decoded))
            elif channel.topic == TF_STATIC_TOPIC:
                tfs.append(decoded)
    assert n == summary.statistics.message_count
    # 0.05 s at 2 kHz: 100 samples, a frame every 2 ms (25) and the last sample
    assert len(markers) == 26 and len(tfs) == 1
    tf = tfs[0].transforms[0]
    assert (tf.header.frame_id, tf.child_frame_id) == (DISPLAY_FRAME, J211_FRAME)
    assert (tf.transform.rotation.x, tf.transform.rotation.w) == (1.0, 0.0)
    # filled shapes face the viewer at the dummy's right: counter-clockwise in (x, z)
    for m in markers[0][1].markers:
        if m.type == 11:   # TRIANGLE_LIST
            for a, b, c in zip(m.points[0::3], m.points[1::3], m.points[2::3]):
                assert (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x) >= -1e-12, m.ns
    # the markers move: the head's pose differs between the first and the last frame
    head = [next(m for m in arr.markers if m.ns == "body/head") for _, arr in markers]
    assert head[0].header.frame_id == DISPLAY_FRAME
    assert head[-1].pose.position.x > head[0].pose.position.x + 0.005   # frontal pulse: forward
    stamps = [lt for lt, _ in markers]
    assert stamps == sorted(stamps) and all(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec == lt
                                            for (lt, arr), m in zip(markers, head))


def test_simulated_bag_opens_with_rosbags_and_keeps_its_channels(sim_bag):
    from rosbags.rosbag2 import Reader

    with Reader(sim_bag) as reader:
        conns = {c.topic: c for c in reader.connections}
        assert conns[MARKERS_TOPIC].msgtype == "visualization_msgs/msg/MarkerArray"
        assert conns[TF_STATIC_TOPIC].msgcount == 1 and conns[MARKERS_TOPIC].msgcount == 26
        # display topics best effort, /tf_static latched (transient local), sensors reliable
        qos = {t: c.ext.offered_qos_profiles[0] for t, c in conns.items()}
        assert qos[MARKERS_TOPIC].reliability.name == "BEST_EFFORT"
        assert qos[TF_STATIC_TOPIC].durability.name == "TRANSIENT_LOCAL"
        assert qos["/sled/accel"].reliability.name == "RELIABLE"
    topics = read_bag_topics(sim_bag)
    sled = topics["/sled/accel"].messages()[0]
    assert sled.header.frame_id == J211_FRAME      # the J211 axes have their own frame
    rec = read_test_bag(sim_bag)                   # the extra topics do not disturb the record
    assert rec.t.size == 100 and "11HEAD0000THACX0" in rec.codes


def test_marker_frames_and_static_transform():
    t = np.arange(1001) / 10_000.0
    idx = display_frames(t, 500.0)
    assert idx[0] == 0 and idx[-1] == 1000 and np.all(np.diff(idx) == 20)
    assert len(display_frames(t[:2], 500.0)) == 2
    q = static_transforms().transforms[0].transform.rotation
    # 180 deg about x: J211 y (right) and z (down) are the display frame's -y and -z
    r = np.array([[1 - 2 * (q.y ** 2 + q.z ** 2), 2 * (q.x * q.y - q.z * q.w), 2 * (q.x * q.z + q.y * q.w)],
                  [2 * (q.x * q.y + q.z * q.w), 1 - 2 * (q.x ** 2 + q.z ** 2), 2 * (q.y * q.z - q.x * q.w)],
                  [2 * (q.x * q.z - q.y * q.w), 2 * (q.y * q.z + q.x * q.w), 1 - 2 * (q.x ** 2 + q.y ** 2)]])
    np.testing.assert_allclose(r, np.diag([1.0, -1.0, -1.0]))
    assert stamps_ns(t, 0)[20] == 2_000_000


def test_simulate_marker_rate_option(tmp_path, capsys):
    from thor_twin.errors import ConfigError

    out = tmp_path / "plain"
    assert main(["simulate", "hia_8g_100ms", "--duration", "0.01", "--rate", "2000", "--marker-rate", "0",
                 "--out", str(out)]) == 0
    assert MARKERS_TOPIC not in read_bag_topics(out)
    assert main(["simulate", "hia_8g_100ms", "--duration", "0.01", "--rate", "2000", "--marker-rate", "5000",
                 "--out", str(tmp_path / "x")]) == 2
    assert "--marker-rate 5000" in capsys.readouterr().err and not (tmp_path / "x").exists()


def _field_exists(msgtype: str, fields: list[str]) -> bool:
    from thor_twin.io.bag import typestore

    ts = typestore()
    for name in fields:
        defs = dict(ts.fielddefs[msgtype][1])
        if name not in defs:
            return False
        nodetype, desc = defs[name]
        msgtype = desc if nodetype == 2 else None
        if msgtype is None:
            return name == fields[-1]
    return True


def test_foxglove_layout_paths_exist_in_the_bags(sim_bag):
    """The shipped Foxglove layout (README, docs/foxglove/thor_twin.json) names topics and
    fields that simulated bags hold, and looks at the display frame."""
    import json
    from pathlib import Path

    layout = json.loads((Path(__file__).resolve().parents[1] / "docs" / "foxglove" / "thor_twin.json").read_text())
    topics = {t: bt.msgtype for t, bt in read_bag_topics(sim_bag).items()}
    panels = layout["configById"]
    paths = [p["value"] for cfg in panels.values() for p in cfg.get("paths", [])]
    paths += [cfg["topicPath"] for cfg in panels.values() if "topicPath" in cfg]
    assert len(paths) >= 8
    for path in paths:
        topic = next(t for t in sorted(topics, key=len, reverse=True) if path.startswith(t + "."))
        assert _field_exists(topics[topic], path[len(topic) + 1:].split(".")), path
    view = panels["3D!dummy"]
    assert view["followTf"] == DISPLAY_FRAME and set(view["topics"]) <= set(topics)
    assert not _field_exists("geometry_msgs/msg/AccelStamped", ["accel", "linear", "w"])   # the check can fail
