"""Test bags: exact round trip, readable by other tools, raw rclpy CDR, damaged bags refused."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from thor_twin.channels import load_channel_map
from thor_twin.errors import BagError, OutputError, TransportError
from thor_twin.io.bag import (METADATA_TOPIC, generic_topic, read_bag_topics, read_test_bag,
                              typestore, write_test_bag)
from thor_twin.testdata import TestRecord

FOREIGN = "24NECKUP00P2MOZP"  # an ISO-MME channel of another dummy: not in the channel map


def make_record(n=400, t0=0.0, rate=10_000.0, seed=3) -> TestRecord:
    rng = np.random.default_rng(seed)
    t = t0 + np.arange(n) / rate
    rec = TestRecord("roundtrip", t, metadata={"test": "vdt_10g_40ms", "rig": "vdt", "synthetic": True,
                                                "seed": 7, "effects": {"neck_damping": {"c": 1.5}}})
    for spec in load_channel_map():
        rec.add(spec.code, rng.standard_normal(n) * 1e3, spec.unit)
    rec.add(FOREIGN, rng.standard_normal(n), "N*m")
    return rec


def rewrite(src: Path, dst: Path, edit) -> Path:
    """Copy a bag message by message with rosbags, letting ``edit(topic, messages)`` change a
    topic's [(log_time, raw)] list: how a lossy transport or a foreign recorder would write it."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    topics = read_bag_topics(src)
    writer = Writer(dst, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    ts = typestore()
    items = []
    for name, bt in topics.items():
        conn = writer.add_connection(name, bt.msgtype, typestore=ts, offered_qos_profiles=bt.qos)
        items += [(lt, i, conn, raw) for i, (lt, raw) in enumerate(edit(name, list(zip(bt.log_times, bt.raw))))]
    for lt, _, conn, raw in sorted(items, key=lambda x: (x[0], x[2].id, x[1])):
        writer.write(conn, lt, raw)
    writer.close()
    return dst


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    rec = make_record()
    path = write_test_bag(tmp_path_factory.mktemp("bags") / "test_bag", rec)
    return rec, path


def test_round_trip_is_exact(bag):
    rec, path = bag
    back = read_test_bag(path)
    assert back.name == rec.name
    assert set(back.codes) == set(rec.codes)
    for code in rec.codes:
        assert np.array_equal(back.values(code), rec.values(code)), code  # bit-identical
        assert back.channels[code].unit == rec.channels[code].unit
    np.testing.assert_allclose(back.t, rec.t, rtol=0, atol=1e-15)
    assert back.metadata == rec.metadata


def test_layout_metadata_qos_and_stamps(bag):
    rec, path = bag
    assert sorted(p.name for p in path.iterdir()) == ["metadata.yaml", "test_bag.mcap"]
    info = yaml.safe_load((path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    by_topic = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    cmap = load_channel_map()
    for topic in {s.topic for s in cmap}:
        assert by_topic[topic]["message_count"] == rec.t.size
        qos = by_topic[topic]["topic_metadata"]["offered_qos_profiles"][0]
        assert (qos["reliability"], qos["history"]) == ("reliable", "keep_all")
    meta_qos = by_topic[METADATA_TOPIC]["topic_metadata"]["offered_qos_profiles"][0]
    assert (meta_qos["reliability"], meta_qos["durability"]) == ("reliable", "transient_local")
    assert by_topic[generic_topic(FOREIGN)]["message_count"] == rec.t.size
    from mcap.reader import make_reader

    with open(path / "test_bag.mcap", "rb") as fh:  # the metadata comes first, in file and time order
        for order in (False, True):
            fh.seek(0)
            _, channel, message = next(make_reader(fh).iter_messages(log_time_order=order))
            assert channel.topic == METADATA_TOPIC and message.log_time == round(rec.t[0] * 1e9)
    topics = read_bag_topics(path)
    doc = json.loads(typestore().deserialize_cdr(topics[METADATA_TOPIC].raw[0], "std_msgs/msg/String").data)
    assert doc["time_base"]["n"] == rec.t.size and doc["channels"][FOREIGN]["unit"] == "N*m"


def test_mcap_tools_decode_it(bag):
    """An independent reader (mcap + mcap_ros2) sees typed messages, frames and stamps."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    rec, path = bag
    spec = load_channel_map().get("11NECKUP00THFOZ0")
    got, frames, stamps, logs = [], set(), [], []
    with open(path / "test_bag.mcap", "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        # MCAP chunk compression by default: what Foxglove and the mcap CLI open
        assert {c.compression for c in reader.get_summary().chunk_indexes} == {"zstd"}
        for schema, channel, message, msg in reader.iter_decoded_messages(topics=[spec.topic]):
            assert schema.name == "geometry_msgs/msg/WrenchStamped"
            got.append(msg.wrench.force.z)
            frames.add(msg.header.frame_id)
            stamps.append(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec)
            logs.append(message.log_time)
    assert frames == {spec.frame}
    assert np.array_equal(np.array(got), rec.values(spec.code))
    assert stamps == logs == [round(x * 1e9) for x in rec.t]


@pytest.mark.ros
def test_rclpy_serialized_bytes_read(tmp_path, bag):
    """A recorder that stores rclpy's CDR (padding bytes not zeroed) is read the same."""
    rclpy_ser = pytest.importorskip("rclpy.serialization")
    import importlib

    rec, path = bag

    def get_message(msgtype):  # "geometry_msgs/msg/AccelStamped" -> the rclpy message class
        package, _, name = msgtype.split("/")
        return getattr(importlib.import_module(f"{package}.msg"), name)

    def through_rclpy(topic, msgs):
        bt = topics[topic]
        cls = get_message(bt.msgtype)
        return [(lt, bytes(rclpy_ser.serialize_message(rclpy_ser.deserialize_message(raw, cls))))
                for lt, raw in msgs]

    topics = read_bag_topics(path)
    out = rewrite(path, tmp_path / "rclpy_bag", through_rclpy)
    back = read_test_bag(out)
    for code in rec.codes:
        assert np.array_equal(back.values(code), rec.values(code)), code


def test_extra_topics_merged_in_time_with_their_qos(tmp_path):
    """Extra topics (markers, /tf_static, results) are written among the samples in log-time
    order, with the QoS kind given or implied by the topic."""
    from mcap.reader import make_reader

    rec = make_record(n=60)
    ts = typestore()
    text = ts.types["std_msgs/msg/String"]
    stamps = [round(x * 1e9) for x in rec.t]
    extra = {"/twin/note": ("std_msgs/msg/String", [(stamps[k], text(data=str(k))) for k in (0, 17, 59)], "display"),
             "/tf_static": ("std_msgs/msg/String", [(stamps[0], text(data="tf"))]),
             "/rating/late": ("std_msgs/msg/String", [(stamps[-1] + 5_000_000, text(data="after"))])}
    path = write_test_bag(tmp_path / "extra", rec, extra_topics=extra)
    with open(path / "extra.mcap", "rb") as fh:
        logs = [m.log_time for _, _, m in make_reader(fh).iter_messages(log_time_order=False)]
    assert logs == sorted(logs)                          # the file itself is in time order
    topics = read_bag_topics(path)
    assert [deserialize_text(r) for r in topics["/twin/note"].raw] == ["0", "17", "59"]
    assert topics["/twin/note"].qos[0].reliability.name == "BEST_EFFORT"
    assert topics["/tf_static"].qos[0].durability.name == "TRANSIENT_LOCAL"
    assert topics["/rating/late"].log_times == [stamps[-1] + 5_000_000]
    assert read_test_bag(path).t.size == 60


def deserialize_text(raw):
    from thor_twin.io.bag import deserialize

    return deserialize(raw, "std_msgs/msg/String").data


def test_negative_start_time_round_trips(tmp_path):
    rec = make_record(n=50, t0=-0.1)
    back = read_test_bag(write_test_bag(tmp_path / "neg", rec))
    np.testing.assert_allclose(back.t, rec.t, rtol=0, atol=1e-15)
    assert np.array_equal(back.values(FOREIGN), rec.values(FOREIGN))


def test_file_compressed_bag(tmp_path, bag):
    rec, _ = bag
    p = write_test_bag(tmp_path / "fz", rec, compression="zstd-file")
    assert sorted(f.name for f in p.iterdir()) == ["fz.mcap.zstd", "metadata.yaml"]
    back = read_test_bag(p)
    assert all(np.array_equal(back.values(c), rec.values(c)) for c in rec.codes)
    f = p / "fz.mcap.zstd"
    f.write_bytes(f.read_bytes()[:-200])
    with pytest.raises(BagError, match=r"fz: unreadable bag .*fz\.mcap\.zstd"):
        read_test_bag(p)


def test_refuses_to_overwrite(tmp_path, bag):
    rec, _ = bag
    write_test_bag(tmp_path / "b", rec)
    with pytest.raises(OutputError, match="refusing to overwrite"):
        write_test_bag(tmp_path / "b", rec)
    write_test_bag(tmp_path / "b", rec, overwrite=True)
    assert not [p for p in tmp_path.iterdir() if "partial" in p.name]


@pytest.mark.parametrize("damage, kind, index", [
    ("drop", "lost", 120), ("duplicate", "duplicated", 121), ("swap", "reordered", 121)])
def test_transport_faults_named(tmp_path, bag, damage, kind, index):
    rec, path = bag
    victim = "/thor/lumbar/wrench"

    def edit(topic, msgs):
        if topic != victim:
            return msgs
        if damage == "drop":
            return msgs[:120] + msgs[121:]
        if damage == "duplicate":
            return msgs[:121] + [msgs[120]] + msgs[121:]
        msgs[120], msgs[121] = (msgs[121][0], msgs[120][1]), (msgs[120][0], msgs[121][1])
        return msgs

    out = rewrite(path, tmp_path / f"bad_{damage}", edit)
    with pytest.raises(TransportError, match=rf"topic {victim}: sample {index} .*{kind}"):
        read_test_bag(out)


def test_missing_metadata_yaml(tmp_path, bag):
    rec, _ = bag
    p = write_test_bag(tmp_path / "b", rec)
    (p / "metadata.yaml").unlink()
    with pytest.raises(BagError, match=r"b: no metadata.yaml"):
        read_test_bag(p)


def test_truncated_mcap(tmp_path, bag):
    rec, _ = bag
    p = write_test_bag(tmp_path / "b", rec)
    f = p / "b.mcap"
    f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])
    with pytest.raises(BagError, match=r"b: unreadable bag .*b\.mcap"):
        read_test_bag(p)


def test_partial_name_refused(tmp_path, bag):
    rec, _ = bag
    p = write_test_bag(tmp_path / "b", rec)
    partial = p.rename(tmp_path / ".b.partial-123")
    with pytest.raises(BagError, match=r"\.b\.partial-123: incomplete bag"):
        read_test_bag(partial)
    with pytest.raises(BagError, match="no such bag"):
        read_test_bag(tmp_path / "nothing")


def test_not_a_test_bag(tmp_path, bag):
    _, path = bag
    out = rewrite(path, tmp_path / "nometa", lambda topic, msgs: [] if topic == METADATA_TOPIC else msgs)
    with pytest.raises(BagError, match="no /test/metadata"):
        read_test_bag(out)


def test_nan_refused_before_writing(tmp_path):
    rec = make_record(n=20)
    rec.channels["11HEAD0000THACX0"].values[5] = np.nan
    with pytest.raises(Exception, match="11HEAD0000THACX0 has NaN/Inf at sample 5"):
        write_test_bag(tmp_path / "nan", rec)
    assert not (tmp_path / "nan").exists()
