"""Test bags: a :class:`~thor_twin.testdata.TestRecord` as a rosbag2 directory with MCAP storage.

Layout (the recorder node writes the same from live messages)::

    <bag>/metadata.yaml     rosbag2 metadata, version 9, storage mcap
    <bag>/<bag>.mcap        messages, CDR, zstd-compressed chunks by default

Topics

- ``/test/metadata`` (``std_msgs/msg/String``, first message, reliable + transient-local): JSON
  ``{"format": "thor_twin.bag/1", "name", "metadata": record.metadata,
  "time_base": {"t0", "dt", "n", "stamp_offset_ns"}, "channels": {code: {"unit", "topic",
  "field"}}}``.
- sensor topics of the channel map (``msg_configs/channel_map.yaml``): one typed message per
  sample, ``header.stamp`` = sample time = log time, ``header.frame_id`` = the map's frame;
  fields of a message that the record does not carry hold NaN. Reliable, KEEP_ALL.
- ``/test/channel/ch_<CODE>`` (``std_msgs/msg/Float64``, one per sample, log time = sample
  time): every channel whose exact code is not in the map (imported ISO-MME channels of other
  dummies, NBDL volunteer channels, filtered channels); its unit is in the metadata JSON.
  (A ROS 2 name token may not start with a digit, hence ``ch_``.)
- ``extra_topics`` given to :func:`write_test_bag` (rating results: reliable + transient-local).

Time stamps are unsigned in MCAP, so a record whose time base starts before zero (ISO-MME tests
start at -0.1 s, say) is shifted by a whole number of seconds, ``stamp_offset_ns`` in the
metadata: stamp = t + offset. The reader subtracts it again.

Writing serialises one template message per topic with typestore and fills the samples into a
byte array (the CDR layout of a fixed-size message does not change between samples); each
template is checked against ``typestore.serialize_cdr`` on the first and last sample, so the
bytes are those of rosbags / rclpy. Reading does the reverse and falls back to deserialising
message by message when a topic's messages do not share one layout.
"""
from __future__ import annotations

import copy
import json
import math
import re
import struct
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..channels import ChannelMap, load_channel_map
from ..errors import BagError, ChannelError, TransportError
from ..testdata import TestRecord
from ..units import NS
from .atomic import atomic_dir

FORMAT = "thor_twin.bag/1"
METADATA_TOPIC = "/test/metadata"
GENERIC_PREFIX = "/test/channel/ch_"
GENERIC_TYPE = "std_msgs/msg/Float64"
STRING_TYPE = "std_msgs/msg/String"
# Tolerance on a header stamp against the time base (ns): a live recorder may round differently.
STAMP_TOL_NS = 2
# The body field of stamped messages: the channel map's "linear.x" of an AccelStamped is
# msg.accel.linear.x.
_BODY = {
    "geometry_msgs/msg/AccelStamped": "accel",
    "geometry_msgs/msg/WrenchStamped": "wrench",
    "geometry_msgs/msg/TwistStamped": "twist",
}
_FIELD_RE = re.compile(r"^([a-z_]+)\[([A-Za-z0-9_]+)\]$")
COMPRESSIONS = ("zstd", "zstd-file", None)


@lru_cache(maxsize=1)
def typestore():
    """The ROS 2 Jazzy typestore (message classes, CDR (de)serialisation)."""
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_JAZZY)


def rosbags_qos(history, depth: int, reliability, durability, *, deadline=(0, 0), lifespan=(0, 0),
                liveliness="automatic", liveliness_lease=(0, 0),
                avoid_ros_namespace_conventions: bool = False):
    """A rosbags ``Qos`` (the offered QoS of a connection in metadata.yaml), the one place that
    builds one. Policies by name (``"keep_last"``, ``"best_effort"``, ...) or by their rmw
    number (rclpy's enums); durations as (sec, nanosec)."""
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)

    def policy(enum, value):
        return enum[value.upper()] if isinstance(value, str) else enum(int(value))

    return Qos(policy(QosHistory, history), int(depth), policy(QosReliability, reliability),
               policy(QosDurability, durability), QosTime(*deadline), QosTime(*lifespan),
               policy(QosLiveliness, liveliness), QosTime(*liveliness_lease),
               bool(avoid_ros_namespace_conventions))


# The profiles a written bag records: (history, depth, reliability, durability).
_BAG_QOS = {
    "sensor": ("keep_all", 0, "reliable", "volatile"),
    "latched": ("keep_last", 1, "reliable", "transient_local"),
    "display": ("keep_last", 10, "best_effort", "volatile"),
}


def qos_profile(kind: str = "sensor"):
    """Offered QoS recorded per connection: ``sensor`` = reliable KEEP_ALL volatile (the
    pipeline's lossless profile), ``latched`` = reliable KEEP_LAST 1 transient-local (test
    metadata, results, /tf_static), ``display`` = best-effort KEEP_LAST 10 volatile (markers: a
    slow viewer drops frames instead of throttling the publisher; msg_configs/qos.yaml)."""
    if kind not in _BAG_QOS:
        raise ValueError(f"unknown QoS kind {kind!r} (sensor, latched, display)")
    return rosbags_qos(*_BAG_QOS[kind])


def generic_topic(code: str) -> str:
    """Topic of a channel that is not in the channel map."""
    return GENERIC_PREFIX + code


# ---------------------------------------------------------------------------------------------
# messages and their byte layout


def default_message(msgtype: str):
    """A message of ``msgtype`` with zero / empty fields (built from the typestore's fields)."""
    ts = typestore()
    try:
        cls = ts.types[msgtype]
        _consts, fields = ts.fielddefs[msgtype]
    except KeyError:
        raise ChannelError(f"message type {msgtype} is not in the ROS 2 Jazzy typestore") from None
    kwargs = {}
    for name, (nodetype, desc) in fields:
        kwargs[name] = _default_value(nodetype, desc)
    return cls(**kwargs)


def _default_value(nodetype: int, desc):
    if nodetype == 1:  # base type
        base = desc[0]
        if base == "string":
            return ""
        if base in ("float32", "float64"):
            return 0.0
        if base == "bool":
            return False
        return 0
    if nodetype == 2:  # nested message
        return default_message(desc)
    sub_type, sub_desc = desc[0]
    length = desc[1] if nodetype == 3 else 0
    if sub_type == 1 and sub_desc[0] not in ("string",):
        return np.zeros(length, dtype=np.dtype(_NUMPY_OF.get(sub_desc[0], "float64")))
    return [_default_value(sub_type, sub_desc) for _ in range(length)]


_NUMPY_OF = {"float64": "float64", "float32": "float32", "int8": "int8", "uint8": "uint8",
             "int16": "int16", "uint16": "uint16", "int32": "int32", "uint32": "uint32",
             "int64": "int64", "uint64": "uint64", "bool": "bool"}


@dataclass(frozen=True)
class FieldRef:
    """Where a channel's value lives in a message: an attribute path, or a JointState array
    element (``position[oc_joint]`` -> array ``position``, joint ``oc_joint``)."""

    path: tuple[str, ...]
    joint: str | None = None

    @classmethod
    def parse(cls, msgtype: str, text: str) -> "FieldRef":
        m = _FIELD_RE.match(text)
        if m:
            return cls((m.group(1),), m.group(2))
        parts = tuple(text.split("."))
        if not all(p.isidentifier() for p in parts):
            raise ChannelError(f"malformed message field {text!r} ({msgtype})")
        body = _BODY.get(msgtype)
        return cls(((body,) if body else ()) + parts)


def _get_parent(msg, path):
    for name in path[:-1]:
        msg = getattr(msg, name)
    return msg


def _set_value(msg, ref: FieldRef, value: float, joint_index: dict[str, int]) -> None:
    if ref.joint is not None:
        getattr(msg, ref.path[0])[joint_index[ref.joint]] = value
    else:
        setattr(_get_parent(msg, ref.path), ref.path[-1], value)


def _get_value(msg, ref: FieldRef, joint_index: dict[str, int]) -> float:
    if ref.joint is not None:
        arr = getattr(msg, ref.path[0])
        i = joint_index.get(ref.joint)
        if i is None or i >= len(arr):
            return math.nan
        return float(arr[i])
    return float(getattr(_get_parent(msg, ref.path), ref.path[-1]))


def _has_header(msg) -> bool:
    return hasattr(msg, "header")


def _set_stamp(msg, stamp_ns: int) -> None:
    sec, nsec = divmod(int(stamp_ns), NS)
    msg.header.stamp.sec = sec
    msg.header.stamp.nanosec = nsec


_SENTINEL_SEC = 0x5A3C5A3C
_SENTINEL_NSEC = 987_654_321


def _sentinel(k: int) -> float:
    return 3.141592653589793e-250 * (1.0 + (k + 1) / 4099.0)


@dataclass(kw_only=True)
class Layout:
    """Byte offsets of the float64 fields and the stamp in a fixed-size CDR message."""

    template: bytes
    value_offsets: list[int]
    sec_offset: int | None
    nsec_offset: int | None

    def encode(self, stamps_ns: np.ndarray, values: list[np.ndarray]) -> np.ndarray:
        """(n, L) uint8 rows, one CDR message per sample: the template with ``values`` (one
        array per value offset) and the header stamps filled in (``row.tobytes()`` is the
        message rosbags and rclpy serialise)."""
        stamps = np.asarray(stamps_ns, dtype=np.int64)
        n = stamps.size
        buf = np.empty((n, len(self.template)), dtype=np.uint8)
        buf[:] = np.frombuffer(self.template, dtype=np.uint8)
        for off, v in zip(self.value_offsets, values):
            buf[:, off:off + 8] = np.ascontiguousarray(v, dtype="<f8").view(np.uint8).reshape(n, 8)
        if self.sec_offset is not None:
            sec, nsec = np.divmod(stamps, NS)
            buf[:, self.sec_offset:self.sec_offset + 4] = sec.astype("<i4").view(np.uint8).reshape(n, 4)
            buf[:, self.nsec_offset:self.nsec_offset + 4] = nsec.astype("<u4").view(np.uint8).reshape(n, 4)
        return buf

    def decode(self, rows: np.ndarray) -> list[np.ndarray]:
        """The float64 columns (one per value offset) of (n, L) uint8 rows."""
        n = rows.shape[0]
        return [rows[:, off:off + 8].copy().view("<f8").reshape(n) for off in self.value_offsets]

    def decode_stamps(self, rows: np.ndarray) -> np.ndarray:
        """The header stamps (int64 ns) of (n, L) uint8 rows."""
        n = rows.shape[0]
        sec = rows[:, self.sec_offset:self.sec_offset + 4].copy().view("<i4").reshape(n).astype(np.int64)
        nsec = rows[:, self.nsec_offset:self.nsec_offset + 4].copy().view("<u4").reshape(n).astype(np.int64)
        return sec * NS + nsec

    def mask(self) -> np.ndarray:
        """True for the bytes that stay constant from sample to sample."""
        m = np.ones(len(self.template), dtype=bool)
        for off in self.value_offsets:
            m[off:off + 8] = False
        for off in (self.sec_offset, self.nsec_offset):
            if off is not None:
                m[off:off + 4] = False
        return m


def cdr_rows(messages) -> np.ndarray:
    """(n, L) uint8 rows of n CDR messages of one length L (what ``Layout.decode`` reads)."""
    return np.frombuffer(b"".join(messages), dtype=np.uint8).reshape(len(messages), -1)


def _find_once(data: bytes, needle: bytes) -> int | None:
    i = data.find(needle)
    if i < 0 or data.find(needle, i + 1) >= 0:
        return None
    return i


def message_layout(msg, refs: list[FieldRef], joint_index: dict[str, int]) -> Layout | None:
    """The byte layout of ``msg`` with ``refs`` as the varying fields, or None if it cannot be
    found unambiguously (then callers serialise message by message)."""
    ts = typestore()
    probe = copy.deepcopy(msg)
    for k, ref in enumerate(refs):
        _set_value(probe, ref, _sentinel(k), joint_index)
    if _has_header(probe):
        probe.header.stamp.sec = _SENTINEL_SEC
        probe.header.stamp.nanosec = _SENTINEL_NSEC
    data = bytes(ts.serialize_cdr(probe, probe.__msgtype__))
    offsets = []
    for k in range(len(refs)):
        off = _find_once(data, np.float64(_sentinel(k)).tobytes())
        if off is None:
            return None
        offsets.append(off)
    sec_off = nsec_off = None
    if _has_header(probe):
        sec_off = _find_once(data, np.int32(_SENTINEL_SEC).tobytes())
        nsec_off = _find_once(data, np.uint32(_SENTINEL_NSEC).tobytes())
        if sec_off is None or nsec_off is None:
            return None
    return Layout(template=bytes(ts.serialize_cdr(msg, msg.__msgtype__)), value_offsets=offsets,
                  sec_offset=sec_off, nsec_offset=nsec_off)


# ---------------------------------------------------------------------------------------------
# topics of a record


@dataclass(kw_only=True)
class TopicPlan:
    """One topic to write: message type, frame, channels (code, field) in message order."""

    topic: str
    msgtype: str
    frame: str
    codes: list[str] = field(default_factory=list)
    refs: list[FieldRef] = field(default_factory=list)
    fields: list[str] = field(default_factory=list)

    def joint_names(self) -> list[str]:
        names = []
        for ref in self.refs:
            if ref.joint is not None and ref.joint not in names:
                names.append(ref.joint)
        return names

    def template(self):
        """A message of this topic with NaN in every float field the record does not fill."""
        msg = default_message(self.msgtype)
        if _has_header(msg):
            msg.header.frame_id = self.frame
        names = self.joint_names()
        if self.msgtype == "sensor_msgs/msg/JointState":
            msg.name = list(names)
            for arr in {r.path[0] for r in self.refs}:
                setattr(msg, arr, np.full(len(names), np.nan))
        else:
            _nan_floats(msg)
            if self.msgtype == "sensor_msgs/msg/Imu":
                # REP 145 / sensor_msgs: covariance[0] = -1 means "orientation not provided"
                msg.orientation = default_message("geometry_msgs/msg/Quaternion")
                msg.orientation.w = 1.0
                msg.orientation_covariance = np.zeros(9)
                msg.orientation_covariance[0] = -1.0
                msg.angular_velocity_covariance = np.zeros(9)
                msg.linear_acceleration_covariance = np.zeros(9)
        return msg, {n: i for i, n in enumerate(names)}


def _nan_floats(msg) -> None:
    """Set every float64 scalar below ``msg`` (except the header) to NaN: not measured."""
    ts = typestore()
    _consts, fields = ts.fielddefs[msg.__msgtype__]
    for name, (nodetype, desc) in fields:
        if name == "header":
            continue
        if nodetype == 2:
            _nan_floats(getattr(msg, name))
        elif nodetype == 1 and desc[0] == "float64":
            setattr(msg, name, math.nan)


def plan_topics(codes, channel_map: ChannelMap | None = None) -> list[TopicPlan]:
    """Which topic carries each code: its channel-map topic, else a generic Float64 topic."""
    cmap = channel_map or load_channel_map()
    plans: dict[str, TopicPlan] = {}
    code_set = set(codes)
    for spec in cmap:  # map order keeps message layouts stable between records
        if spec.code in code_set:
            plan = plans.setdefault(spec.topic, TopicPlan(topic=spec.topic, msgtype=spec.msg_type, frame=spec.frame))
            plan.codes.append(spec.code)
            plan.refs.append(FieldRef.parse(spec.msg_type, spec.field))
            plan.fields.append(spec.field)
    for code in codes:
        if code not in cmap:
            topic = generic_topic(code)
            plans[topic] = TopicPlan(topic=topic, msgtype=GENERIC_TYPE, frame="", codes=[code],
                                     refs=[FieldRef(("data",))], fields=["data"])
    return list(plans.values())


# ---------------------------------------------------------------------------------------------
# writing


def time_base(t: np.ndarray) -> dict:
    """The metadata form of a uniform time base (exact float64 reprs in JSON)."""
    t0 = float(t[0])
    n = int(t.size)
    dt = float((t[-1] - t[0]) / (n - 1))
    offset = 0 if t0 >= 0 else int(math.ceil(-t0)) * NS
    return {"t0": t0, "dt": dt, "n": n, "stamp_offset_ns": offset}


def stamps_ns(t: np.ndarray, offset_ns: int) -> np.ndarray:
    return np.round(np.asarray(t, dtype=np.float64) * 1e9).astype(np.int64) + int(offset_ns)


def json_default(obj):
    """``json.dumps(default=...)`` for metadata: numpy scalars / arrays, sets, tuples, paths."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (set, frozenset, tuple)):
        return list(obj)
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"metadata value of type {type(obj).__name__} is not JSON-serialisable")


def metadata_json(record: TestRecord, plans: list[TopicPlan] | None = None) -> str:
    """The ``/test/metadata`` JSON of a record (the recorder node publishes the same)."""
    plans = plans if plans is not None else plan_topics(record.codes)
    where = {code: (plan.topic, fld) for plan in plans for code, fld in zip(plan.codes, plan.fields)}
    channels = {code: {"unit": record.channels[code].unit, "topic": where[code][0], "field": where[code][1]}
                for code in record.codes}  # record order: the reader restores it
    doc = {"format": FORMAT, "name": record.name, "metadata": record.metadata,
           "time_base": time_base(record.t), "channels": channels}
    try:
        return json.dumps(doc, default=json_default)
    except TypeError as exc:
        raise BagError(f"test {record.name}: {exc}") from None


def _serialized_samples(plan: TopicPlan, record: TestRecord, stamps: np.ndarray) -> tuple[np.ndarray, object]:
    """(n, L) uint8 array of CDR messages of one topic, and the connection's template message."""
    ts = typestore()
    msg, joint_index = plan.template()
    n = stamps.size
    values = [record.channels[c].values for c in plan.codes]
    layout = message_layout(msg, plan.refs, joint_index)

    def full(i):
        m = copy.deepcopy(msg)
        for ref, v in zip(plan.refs, values):
            _set_value(m, ref, float(v[i]), joint_index)
        if _has_header(m):
            _set_stamp(m, stamps[i])
        return bytes(ts.serialize_cdr(m, m.__msgtype__))

    if layout is None:  # no fixed layout: serialise each sample (slow, never met with the map)
        return cdr_rows([full(i) for i in range(n)]), msg
    buf = layout.encode(stamps, values)
    for i in {0, n - 1}:  # the filled bytes must be what typestore (and rclpy) would write
        if buf[i].tobytes() != full(i):
            raise BagError(f"topic {plan.topic}: CDR layout check failed at sample {i} (internal error)")
    return buf, msg


def _extra_messages(writer, extra_topics: dict) -> list[tuple]:
    """One connection per extra topic (its QoS kind given, else latched for /rating, /test and
    /tf_static, else sensor); their messages as (log time, order, connection, CDR), by time."""
    ts = typestore()
    extras = []
    for topic, spec in extra_topics.items():
        msgtype, messages = spec[0], spec[1]
        kind = spec[2] if len(spec) > 2 else (
            "latched" if topic.startswith(("/rating", "/test", "/tf_static")) else "sensor")
        conn = writer.add_connection(topic, msgtype, typestore=ts, offered_qos_profiles=[qos_profile(kind)])
        for log_time, msg in messages:
            data = msg if isinstance(msg, (bytes, bytearray, memoryview)) else ts.serialize_cdr(msg, msgtype)
            extras.append((int(log_time), len(extras), conn, data))
    extras.sort(key=lambda e: e[:2])
    return extras


def _write_interleaved(writer, stamps: np.ndarray, conns: list, arrays: list[np.ndarray], extras: list[tuple]):
    """Sample i of every channel topic (``arrays[k][i]`` on ``conns[k]``) at ``stamps[i]``, the
    extra messages merged in by log time, as a live recording interleaves them."""
    write = writer.write
    j = 0
    for i in range(stamps.size):
        ts_i = int(stamps[i])
        while j < len(extras) and extras[j][0] <= ts_i:
            write(extras[j][2], extras[j][0], extras[j][3])
            j += 1
        for conn, arr in zip(conns, arrays):
            write(conn, ts_i, arr[i].data)
    for log_time, _, conn, data in extras[j:]:
        write(conn, log_time, data)


def write_test_bag(path, record: TestRecord, extra_topics=None, overwrite: bool = False,
                   compression: str | None = "zstd", channel_map: ChannelMap | None = None) -> Path:
    """Write ``record`` as a rosbag2 (v9, MCAP) directory at ``path``; return the path.

    ``extra_topics``: ``{topic: (msgtype, [(log_time_ns, message or CDR bytes), ...])}`` or
    ``(msgtype, messages, qos_kind)`` (:func:`qos_profile`); topics under ``/rating``, ``/test``
    and ``/tf_static`` are recorded as latched (reliable + transient-local), others with the
    sensor QoS; their messages are merged into the samples by log time
    (:func:`thor_twin.display.display_topics` gives the markers and ``/tf_static``).
    ``compression``: ``"zstd"`` (MCAP chunk compression, the default: what Foxglove, the
    ``mcap`` CLI and the ``mcap`` Python reader open), ``"zstd-file"`` (rosbag2 *file*
    compression, ``<bag>.mcap.zstd``: about 0.6 x the size, because the MCAP message index —
    16 bytes per message, outside the compressed chunks — is compressed too, but only rosbag2
    readers open it; kept so that older bags can be rewritten and compared) or None. The bag is written under a temporary name and renamed
    when complete; an existing ``path`` is refused unless ``overwrite``.
    """
    from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer

    path = Path(path)
    if compression not in COMPRESSIONS:
        raise BagError(f"{path}: compression {compression!r} not supported ({', '.join(map(str, COMPRESSIONS))})")
    record.check_finite()
    ts = typestore()
    plans = plan_topics(record.codes, channel_map)
    meta_text = metadata_json(record, plans)
    tb = time_base(record.t)
    stamps = stamps_ns(record.t, tb["stamp_offset_ns"])
    if np.any(np.diff(stamps) <= 0):
        raise BagError(f"{path}: sample interval {tb['dt']!r} s is below the 1 ns stamp resolution")
    bodies = [(_serialized_samples(p, record, stamps), p) for p in plans]
    with atomic_dir(path, overwrite=overwrite) as tmp:
        inner = tmp / path.name  # rosbags names the .mcap after its directory
        writer = Writer(inner, version=9, storage_plugin=StoragePlugin.MCAP)
        if compression is not None:
            mode = CompressionMode.STORAGE if compression == "zstd" else CompressionMode.FILE
            writer.set_compression(mode, CompressionFormat.ZSTD)
        writer.open()
        try:
            latched, sensor = qos_profile("latched"), qos_profile("sensor")
            meta_conn = writer.add_connection(METADATA_TOPIC, STRING_TYPE, typestore=ts,
                                              offered_qos_profiles=[latched])
            meta_msg = ts.types[STRING_TYPE](data=meta_text)
            writer.write(meta_conn, int(stamps[0]), ts.serialize_cdr(meta_msg, STRING_TYPE))
            conns = [writer.add_connection(p.topic, p.msgtype, typestore=ts, offered_qos_profiles=[sensor])
                     for _, p in bodies]
            extras = _extra_messages(writer, extra_topics or {})
            _write_interleaved(writer, stamps, conns, [b[0] for b, _ in bodies], extras)
        except BaseException:
            writer.abort()
            raise
        writer.close()
        for item in inner.iterdir():  # <name>.mcap[.zstd] and metadata.yaml up into the bag folder
            item.rename(tmp / item.name)
        inner.rmdir()
        _check_file_name(tmp / "metadata.yaml", inner.name)
    return path


def _check_file_name(metadata_yaml: Path, name: str) -> None:
    """rosbags names the storage file after the folder it wrote: the final folder name."""
    text = metadata_yaml.read_text()
    if f"{name}.mcap" not in text:
        raise BagError(f"{metadata_yaml}: storage file {name}.mcap not listed (internal error)")


# ---------------------------------------------------------------------------------------------
# reading


@dataclass(kw_only=True)
class BagTopic:
    """The raw messages of one topic: type, offered QoS, log times (ns), CDR bytes."""

    topic: str
    msgtype: str
    qos: list
    log_times: list[int] = field(default_factory=list)
    raw: list[bytes] = field(default_factory=list)

    def messages(self):
        return [deserialize(r, self.msgtype) for r in self.raw]


def _check_bag_path(path: Path) -> None:
    if ".partial" in path.name or any(".partial" in p.name for p in path.glob("*")):
        raise BagError(f"{path}: incomplete bag (a '.partial' name: its writer did not finish)")
    if not path.exists():
        raise BagError(f"{path}: no such bag")
    if not path.is_dir():
        raise BagError(f"{path}: a bag is a rosbag2 directory, this is a file")
    if not (path / "metadata.yaml").is_file():
        raise BagError(f"{path}: no metadata.yaml (incomplete bag: the writer was killed before close?)")


def read_bag_topics(path) -> dict[str, BagTopic]:
    """Every topic of a bag with its raw CDR messages in log-time order (BagError if unreadable)."""
    from rosbags.rosbag2 import Reader

    path = Path(path)
    _check_bag_path(path)
    topics: dict[str, BagTopic] = {}
    try:
        with Reader(path) as reader:
            by_id = {}
            for conn in reader.connections:
                qos = list(getattr(conn.ext, "offered_qos_profiles", []) or [])
                by_id[conn.id] = topics.setdefault(conn.topic, BagTopic(topic=conn.topic, msgtype=conn.msgtype, qos=qos))
            for conn, log_time, raw in reader.messages():
                bt = by_id[conn.id]
                bt.log_times.append(log_time)
                bt.raw.append(bytes(raw))
            counts = {c.topic: c.msgcount for c in reader.connections}
    except BagError:
        raise
    except Exception as exc:  # noqa: BLE001 - rosbags / struct / zstd errors of a damaged file
        files = ", ".join(sorted(p.name for p in path.iterdir()))
        raise BagError(f"{path}: unreadable bag ({type(exc).__name__}: {exc}; files: {files})") from None
    for topic, bt in topics.items():
        if counts.get(topic) is not None and counts[topic] != len(bt.raw):
            raise BagError(f"{path}: topic {topic} holds {len(bt.raw)} messages, metadata.yaml says "
                           f"{counts[topic]} (truncated bag?)")
    return topics


def deserialize(raw: bytes, msgtype: str):
    """CDR bytes -> message, tolerating trailing bytes after the message: Fast CDR (rclpy,
    ``ros2 bag record``) pads some messages, JointState for one, beyond what rosbags accepts."""
    from rosbags.serde import SerdeError

    ts = typestore()
    if len(raw) < 4 or bytes(raw[:2]) not in (b"\x00\x00", b"\x00\x01"):
        raise SerdeError("invalid or unsupported CDR encapsulation")
    msgdef = ts.get_msgdef(msgtype)
    func = msgdef.deserialize_cdr_le if raw[1] else msgdef.deserialize_cdr_be
    try:
        message, _pos = func(memoryview(raw)[4:], 0, msgdef.cls, ts)
    except (struct.error, UnicodeDecodeError, ValueError, IndexError) as exc:
        raise SerdeError(f"could not deserialize {msgtype}: {exc}") from exc
    return message


def _is_padding(raw: bytes, col: int, msgtype: str) -> bool:
    """True if byte ``col`` of a CDR message is alignment padding: changing it changes nothing.
    (rclpy / Fast CDR leave padding bytes uninitialised; rosbags writes zeros.)"""
    ts = typestore()
    mutated = bytearray(raw)
    mutated[col] ^= 0xFF
    try:
        again = ts.serialize_cdr(deserialize(bytes(mutated), msgtype), msgtype)
    except Exception:  # noqa: BLE001 - the byte was a length or a string: not padding
        return False
    return bytes(again) == bytes(ts.serialize_cdr(deserialize(raw, msgtype), msgtype))


def _decode_topic(bt: BagTopic, refs: list[FieldRef], path: Path) -> tuple[np.ndarray, list[np.ndarray]]:
    """Header stamps (ns; log times for messages without a header) and the float columns."""
    n = len(bt.raw)
    if n == 0:
        return np.zeros(0, np.int64), [np.zeros(0) for _ in refs]
    try:
        first = deserialize(bt.raw[0], bt.msgtype)
    except Exception as exc:  # noqa: BLE001
        raise BagError(f"{path}: topic {bt.topic} sample 0 is not a valid {bt.msgtype} ({exc})") from None
    names = list(getattr(first, "name", []) or [])
    joint_index = {nm: i for i, nm in enumerate(names)}
    for ref in refs:
        if ref.joint is not None and ref.joint not in joint_index:
            raise ChannelError(f"{path}: topic {bt.topic} has no joint {ref.joint!r} (names: {names})")
    layout = message_layout(first, refs, joint_index)
    lengths = {len(r) for r in bt.raw}
    if layout is not None and len(lengths) == 1 and min(lengths) >= len(layout.template):
        buf = cdr_rows(bt.raw)
        mask = np.ones(buf.shape[1], dtype=bool)  # trailing bytes (Fast CDR) are checked too
        mask[:len(layout.template)] = layout.mask()
        varying = np.flatnonzero(mask & np.any(buf != buf[0], axis=0))
        if all(_is_padding(bt.raw[0], int(col), bt.msgtype) for col in varying):
            cols = layout.decode(buf)
            if layout.sec_offset is not None:
                stamps = layout.decode_stamps(buf)
            else:
                stamps = np.asarray(bt.log_times, dtype=np.int64)
            return stamps, cols
    # general path: frame ids, joint names or array sizes vary between messages
    stamps = np.empty(n, np.int64)
    cols = [np.empty(n) for _ in refs]
    for i, raw in enumerate(bt.raw):
        try:
            msg = deserialize(raw, bt.msgtype)
        except Exception as exc:  # noqa: BLE001
            raise BagError(f"{path}: topic {bt.topic} sample {i} is not a valid {bt.msgtype} ({exc})") from None
        if ref_names := list(getattr(msg, "name", []) or []):
            joint_index = {nm: j for j, nm in enumerate(ref_names)}
        for col, ref in zip(cols, refs):
            col[i] = _get_value(msg, ref, joint_index)
        stamps[i] = (msg.header.stamp.sec * NS + msg.header.stamp.nanosec) if _has_header(msg) else bt.log_times[i]
    return stamps, cols


def check_continuity(topic: str, stamps: np.ndarray, expected: np.ndarray, path=None) -> None:
    """TransportError unless ``stamps`` are exactly the expected samples: no lost, duplicated
    or reordered sample (names the topic and the sample index)."""
    where = f"{path}: " if path is not None else ""
    n = min(stamps.size, expected.size)
    d = np.diff(stamps)
    if np.any(d <= 0):
        i = int(np.argmax(d <= 0)) + 1
        kind = "duplicated" if d[i - 1] == 0 else "reordered"
        raise TransportError(f"{where}topic {topic}: sample {i} {kind} (stamp {stamps[i]} ns after "
                             f"{stamps[i - 1]} ns)")
    bad = np.abs(stamps[:n] - expected[:n]) > STAMP_TOL_NS
    if np.any(bad):
        i = int(np.argmax(bad))
        raise TransportError(f"{where}topic {topic}: sample {i} has stamp {stamps[i]} ns, expected "
                             f"{expected[i]} ns (lost sample before it?)")
    if stamps.size != expected.size:
        raise TransportError(f"{where}topic {topic}: {stamps.size} samples, the time base has "
                             f"{expected.size} (samples lost from index {n})")


def _read_meta(topics: dict[str, BagTopic], path: Path) -> dict:
    bt = topics.get(METADATA_TOPIC)
    if bt is None or not bt.raw:
        raise BagError(f"{path}: no {METADATA_TOPIC} message; not a thor_twin test bag")
    try:
        doc = json.loads(deserialize(bt.raw[0], STRING_TYPE).data)
    except Exception as exc:  # noqa: BLE001 - bad CDR or bad JSON
        raise BagError(f"{path}: {METADATA_TOPIC} is not valid JSON ({exc})") from None
    for key in ("time_base", "channels"):
        if key not in doc:
            raise BagError(f"{path}: {METADATA_TOPIC} lacks {key!r}")
    return doc


def read_test_bag(path) -> TestRecord:
    """Read a test bag written by :func:`write_test_bag` or by the recorder node."""
    path = Path(path)
    topics = read_bag_topics(path)
    doc = _read_meta(topics, path)
    tb = doc["time_base"]
    try:
        t0, dt, n, offset = float(tb["t0"]), float(tb["dt"]), int(tb["n"]), int(tb.get("stamp_offset_ns", 0))
    except (KeyError, TypeError, ValueError) as exc:
        raise BagError(f"{path}: time base {tb!r} malformed ({exc})") from None
    if n < 2 or not dt > 0:
        raise BagError(f"{path}: time base {tb!r} malformed (need n >= 2, dt > 0)")
    t = t0 + np.arange(n) * dt
    expected = stamps_ns(t, offset)
    by_topic: dict[str, list[tuple[str, str, str]]] = {}
    for code, ch in doc["channels"].items():
        by_topic.setdefault(ch["topic"], []).append((code, ch["field"], ch["unit"]))
    values = {}
    for topic, entries in by_topic.items():
        bt = topics.get(topic)
        if bt is None:
            raise BagError(f"{path}: topic {topic} (channels {', '.join(e[0] for e in entries)}) is missing")
        refs = [FieldRef.parse(bt.msgtype, f) for _, f, _ in entries]
        stamps, cols = _decode_topic(bt, refs, path)
        check_continuity(topic, stamps, expected, path)
        values.update({code: col for (code, _, _), col in zip(entries, cols)})
    record = TestRecord(doc.get("name") or path.name, t, metadata=doc.get("metadata") or {})
    for code, ch in doc["channels"].items():
        record.add(code, values[code], ch["unit"])
    return record


__all__ = ["write_test_bag", "read_test_bag", "read_bag_topics", "BagTopic", "metadata_json",
           "plan_topics", "generic_topic", "qos_profile", "check_continuity", "typestore"]
