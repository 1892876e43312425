"""The lab pipeline's data plane, without ROS: topic names, QoS profiles, the test documents the
nodes exchange, per-sample CDR encoding, sample-continuity checks, and the check of a run's bag.

The nodes (``thor_twin_nodes``) are thin rclpy adapters over this module; it imports no rclpy so
that the same logic is tested without DDS and reused by replay and by the benchmark.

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

import json
import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .channels import ChannelMap, load_channel_map
from .errors import BagError, ConfigError, TransportError
from .io import bag as bagio
from .paths import config_file

CLOCK = "/clock"
SPEC = "/test/spec"
READY = "/lab/ready"
PROGRESS = "/lab/progress"
HEARTBEAT = "/lab/heartbeat"  # 'alive, loading ...' of a node not ready yet (default stream QoS)
METADATA = bagio.METADATA_TOPIC
STATUS = "/test/status"
TRUTH = "/twin/truth"
MARKERS = "/twin/markers"
RESULTS = "/rating/results"
SLED_TOPIC = "/sled/accel"
CONTROL_TOPICS = (SPEC, READY, METADATA, STATUS)
NS = 1_000_000_000
# CDR: 4-byte encapsulation header, then std_msgs/Header.stamp (int32 sec, uint32 nanosec).
_STAMP = struct.Struct("<iI")
_STAMP_OFFSET = 4

# ---------------------------------------------------------------------------------------------
# QoS profiles (msg_configs/qos.yaml)

_QOS_KEYS = {"reliability": ("reliable", "best_effort"),
             "history": ("keep_all", "keep_last"),
             "durability": ("volatile", "transient_local")}


@dataclass(frozen=True)
class QosSpec:
    """A QoS profile as the config states it (the nodes turn it into rclpy QoSProfile)."""

    name: str
    reliability: str
    history: str
    durability: str
    depth: int

    def rosbags_qos(self):
        """The rosbags Qos of this profile, as recorded in metadata.yaml (offered QoS)."""
        from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                        QosReliability, QosTime)

        zero = QosTime(0, 0)
        return Qos(QosHistory[self.history.upper()], self.depth if self.history == "keep_last" else 0,
                   QosReliability[self.reliability.upper()], QosDurability[self.durability.upper()],
                   zero, zero, QosLiveliness.AUTOMATIC, zero, False)


@dataclass(frozen=True)
class QosConfig:
    profiles: dict
    topics: dict
    default: str
    source: str = ""

    def for_topic(self, topic: str) -> QosSpec:
        name = self.topics.get(topic)
        if name is None:
            name = next((p for pre, p in self.topics.items() if pre.endswith("/*") and topic.startswith(pre[:-1])),
                        self.default)
        return self.profiles[name]


def load_qos_config(path: str | Path | None = None) -> QosConfig:
    """Read and validate msg_configs/qos.yaml (profiles, topic -> profile, default)."""
    path = Path(path) if path is not None else config_file("qos.yaml")
    if not path.is_file():
        raise ConfigError(f"QoS config missing: {path}")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"QoS config {path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict) or not isinstance(data.get("profiles"), dict):
        raise ConfigError(f"QoS config {path}: expected a mapping with 'profiles'")
    profiles = {}
    for name, entry in data["profiles"].items():
        if not isinstance(entry, dict):
            raise ConfigError(f"QoS config {path}: profile {name} must be a mapping")
        values = {}
        for key, allowed in _QOS_KEYS.items():
            v = str(entry.get(key, allowed[0])).lower()
            if v not in allowed:
                raise ConfigError(f"QoS config {path}: profile {name}: {key} {v!r} not in {allowed}")
            values[key] = v
        depth = entry.get("depth", 1)
        if not isinstance(depth, int) or depth < 1:
            raise ConfigError(f"QoS config {path}: profile {name}: depth {depth!r} must be an integer >= 1")
        profiles[name] = QosSpec(name, values["reliability"], values["history"], values["durability"], depth)
    topics = data.get("topics") or {}
    default = data.get("default")
    for topic, name in list(topics.items()) + [("default", default)]:
        if name not in profiles:
            raise ConfigError(f"QoS config {path}: {topic} uses unknown profile {name!r} (known: {sorted(profiles)})")
    return QosConfig(profiles, dict(topics), default, str(path))


# ---------------------------------------------------------------------------------------------
# the documents the nodes exchange (JSON in std_msgs/String)


def dumps(doc: dict) -> str:
    return json.dumps(doc, default=bagio.json_default)


def loads(text: str, topic: str) -> dict:
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise TransportError(f"topic {topic}: message is not JSON ({exc})") from None
    if not isinstance(doc, dict):
        raise TransportError(f"topic {topic}: expected a JSON object")
    return doc


def spec_doc(test, t: np.ndarray, sled: dict, source: dict) -> dict:
    """The /test/spec document: the test, its time base and where the sled input comes from."""
    return {"test": test.name, "test_spec": test.to_dict(), "time_base": bagio.time_base(t),
            "input_channels": sorted(sled), "source": source}


def test_spec_of(doc: dict):
    """The TestSpec of a /test/spec or /test/metadata document."""
    from .pulses import get_test

    spec = doc.get("test_spec") or (doc.get("metadata") or {}).get("test_spec")
    if not isinstance(spec, dict):
        raise TransportError("test document carries no test_spec")
    return get_test({"name": doc.get("test") or doc.get("name"), **spec})


def expected_stamps(time_base: dict) -> np.ndarray:
    t = float(time_base["t0"]) + np.arange(int(time_base["n"])) * float(time_base["dt"])
    return bagio.stamps_ns(t, int(time_base.get("stamp_offset_ns", 0)))


def channel_entries(codes_units: dict[str, str], channel_map: ChannelMap | None = None) -> dict:
    """{code: {unit, topic, field}} of the codes that travel on channel-map topics."""
    out = {}
    for plan in bagio.plan_topics(list(codes_units), channel_map):
        for code, fld in zip(plan.codes, plan.fields):
            out[code] = {"unit": codes_units[code], "topic": plan.topic, "field": fld}
    return out


def metadata_doc(spec: dict, channels: dict, metadata: dict) -> dict:
    """The /test/metadata document (format thor_twin.bag/1, what read_test_bag reads)."""
    return {"format": bagio.FORMAT, "name": spec["test"], "metadata": metadata,
            "time_base": spec["time_base"], "channels": channels}


def topics_of(doc: dict) -> dict[str, list[str]]:
    """topic -> codes of a /test/metadata document, in document order."""
    out: dict[str, list[str]] = {}
    for code, ch in doc["channels"].items():
        out.setdefault(ch["topic"], []).append(code)
    return out


# ---------------------------------------------------------------------------------------------
# per-sample messages as CDR bytes


@dataclass
class TopicCodec:
    """Turns blocks of channel values into the CDR messages of one channel-map topic."""

    plan: bagio.TopicPlan
    layout: bagio.Layout
    template: np.ndarray = field(repr=False)

    @classmethod
    def for_codes(cls, topic: str, codes: list[str], channel_map: ChannelMap | None = None) -> "TopicCodec":
        plans = [p for p in bagio.plan_topics(codes, channel_map) if p.topic == topic]
        if len(plans) != 1:
            raise ConfigError(f"channels {codes} do not all travel on {topic}")
        plan = plans[0]
        msg, joint_index = plan.template()
        layout = bagio.message_layout(msg, plan.refs, joint_index)
        if layout is None:
            raise ConfigError(f"topic {topic}: {plan.msgtype} has no fixed CDR layout")
        return cls(plan, layout, np.frombuffer(layout.template, dtype=np.uint8))

    @property
    def codes(self) -> list[str]:
        return self.plan.codes

    def encode(self, stamps: np.ndarray, values: list[np.ndarray]) -> np.ndarray:
        """(n, L) uint8 rows, one CDR message per sample (row.tobytes() is the message)."""
        n = stamps.size
        buf = np.empty((n, self.template.size), dtype=np.uint8)
        buf[:] = self.template
        for off, v in zip(self.layout.value_offsets, values):
            buf[:, off:off + 8] = np.ascontiguousarray(v, dtype="<f8").view(np.uint8).reshape(n, 8)
        sec, nsec = np.divmod(np.asarray(stamps, dtype=np.int64), NS)
        so, no = self.layout.sec_offset, self.layout.nsec_offset
        buf[:, so:so + 4] = sec.astype("<i4").view(np.uint8).reshape(n, 4)
        buf[:, no:no + 4] = nsec.astype("<u4").view(np.uint8).reshape(n, 4)
        return buf

    def decode(self, rows: np.ndarray) -> list[np.ndarray]:
        """Columns (one per code) of (n, L) uint8 rows."""
        n = rows.shape[0]
        return [rows[:, off:off + 8].copy().view("<f8").reshape(n) for off in self.layout.value_offsets]


def stamp_of(raw: bytes) -> int:
    """header.stamp (ns) of a CDR message whose first field is a std_msgs/Header."""
    sec, nsec = _STAMP.unpack_from(raw, _STAMP_OFFSET)
    return sec * NS + nsec


# ---------------------------------------------------------------------------------------------
# sample continuity


class SampleCheck:
    """Checks one topic's samples as they arrive: the k-th sample must carry the k-th stamp of
    the time base. A lost, duplicated or reordered sample raises TransportError naming the topic
    and the sample index."""

    def __init__(self, topic: str, expected: np.ndarray, where: str = ""):
        self.topic = topic
        self.expected = expected
        self.count = 0
        self.where = where

    def push(self, stamp_ns: int) -> int:
        k = self.count
        exp = self.expected
        if k >= exp.size:
            raise TransportError(f"{self.where}topic {self.topic}: sample {k} beyond the test's {exp.size} "
                                 f"samples (stamp {stamp_ns} ns; duplicated sample?)")
        e = int(exp[k])
        if abs(stamp_ns - e) > bagio.STAMP_TOL_NS:
            i = int(np.searchsorted(exp, stamp_ns - bagio.STAMP_TOL_NS))
            if i < exp.size and abs(int(exp[i]) - stamp_ns) <= bagio.STAMP_TOL_NS:
                if i < k:
                    kind = "duplicated" if i == k - 1 else "reordered"
                    raise TransportError(f"{self.where}topic {self.topic}: sample {i} {kind} (received again "
                                         f"as message {k})")
                raise TransportError(f"{self.where}topic {self.topic}: sample {k} lost (next message is sample "
                                     f"{i}, {i - k} missing)")
            raise TransportError(f"{self.where}topic {self.topic}: message {k} has stamp {stamp_ns} ns, not on "
                                 f"the time base (expected {e} ns)")
        self.count = k + 1
        return k

    @property
    def complete(self) -> bool:
        return self.count == self.expected.size

    def require_complete(self) -> None:
        if not self.complete:
            raise TransportError(f"{self.where}topic {self.topic}: {self.count} of {self.expected.size} samples "
                                 f"received (samples lost from index {self.count})")


class BlockCheck:
    """Continuity of a block stream (the solver truth): block i must start where i-1 ended."""

    def __init__(self, topic: str, n: int):
        self.topic = topic
        self.n = n
        self.count = 0

    def push(self, first_index: int, size: int) -> None:
        if first_index != self.count:
            kind = "lost" if first_index > self.count else "duplicated or reordered"
            raise TransportError(f"topic {self.topic}: block starts at sample {first_index}, expected "
                                 f"{self.count} (samples {kind})")
        if self.count + size > self.n:
            raise TransportError(f"topic {self.topic}: sample {self.n} beyond the test's {self.n} samples")
        self.count += size

    @property
    def complete(self) -> bool:
        return self.count == self.n

    def require_complete(self) -> None:
        if not self.complete:
            raise TransportError(f"topic {self.topic}: {self.count} of {self.n} samples received "
                                 f"(samples lost from index {self.count})")


def pack_truth(first_index: int, codes: list[str], block: dict[str, np.ndarray]) -> np.ndarray:
    """Solver truth of one block as a (1 + channels, n) array: row 0 the sample indices, then
    one row per code (the order of the /test/metadata ``truth_channels``)."""
    n = len(next(iter(block.values())))
    out = np.empty((1 + len(codes), n))
    out[0] = np.arange(first_index, first_index + n)
    for i, code in enumerate(codes):
        out[1 + i] = block[code]
    return out


def unpack_truth(data, rows: int, codes: list[str]) -> tuple[int, dict[str, np.ndarray]]:
    arr = np.asarray(data, dtype=np.float64)
    if rows != 1 + len(codes) or arr.size % rows:
        raise TransportError(f"topic {TRUTH}: block of {arr.size} values / {rows} rows does not fit "
                             f"{len(codes)} channels")
    arr = arr.reshape(rows, -1)
    idx = arr[0]
    if idx.size and np.any(np.diff(idx) != 1):
        i = int(np.argmax(np.diff(idx) != 1))
        raise TransportError(f"topic {TRUTH}: sample index jumps inside a block after sample {int(idx[i])}")
    return int(idx[0]), {code: arr[1 + i] for i, code in enumerate(codes)}


# ---------------------------------------------------------------------------------------------
# checking a run's bag


def check_run_bag(path, min_sensor_channels: int = 10, rate_hz: float = 10_000.0) -> dict:
    """Open a run's bag with rosbags (read_test_bag: continuity per topic) and with the mcap
    reader (every message), check the sled channel and >= ``min_sensor_channels`` sensor
    channels at ``rate_hz`` for the whole test and that rating results are present. Returns a
    summary; raises BagError / TransportError naming what is wrong."""
    from mcap.reader import make_reader

    path = Path(path)
    record = bagio.read_test_bag(path)
    doc_n = record.t.size
    if abs(record.rate_hz - rate_hz) > 1e-6 * rate_hz:
        raise BagError(f"{path}: sampled at {record.rate_hz:.6g} Hz, expected {rate_hz:g} Hz")
    duration = float((record.metadata.get("test_spec") or {}).get("duration_s", doc_n / rate_hz))
    if doc_n != int(round(duration * rate_hz)):
        raise BagError(f"{path}: {doc_n} samples for a {duration} s test at {rate_hz:g} Hz "
                       f"(expected {int(round(duration * rate_hz))})")
    cmap = load_channel_map()
    sled = [c for c in record.codes if c in cmap and cmap.get(c).group == "input"]
    sensors = [c for c in record.codes if c in cmap and cmap.get(c).group != "input"]
    if not sled:
        raise BagError(f"{path}: no sled channel")
    if len(sensors) < min_sensor_channels:
        raise BagError(f"{path}: {len(sensors)} sensor channels, at least {min_sensor_channels} expected")
    mcaps = sorted(path.glob("*.mcap"))
    if len(mcaps) != 1:
        raise BagError(f"{path}: expected one .mcap file, found {len(mcaps)}")
    counts: dict[str, int] = {}
    results = None
    try:
        with open(mcaps[0], "rb") as fh:
            for _schema, channel, message in make_reader(fh).iter_messages(log_time_order=False):
                counts[channel.topic] = counts.get(channel.topic, 0) + 1
                if channel.topic == RESULTS:
                    results = message.data
    except Exception as exc:  # noqa: BLE001 - mcap raises several kinds on a damaged file
        raise BagError(f"{mcaps[0]}: mcap reader failed ({type(exc).__name__}: {exc})") from None
    if results is None:
        raise BagError(f"{path}: no {RESULTS} message (rating results missing)")
    status = diagnostics_from_cdr(results)
    return {"bag": str(path), "test": record.name, "samples": doc_n, "rate_hz": record.rate_hz,
            "duration_s": duration, "sled_channels": sled, "sensor_channels": len(sensors),
            "messages": counts, "rating": status}


def diagnostics_from_cdr(raw: bytes) -> list[dict]:
    """The DiagnosticArray of /rating/results as [{name, level, message, values}]."""
    msg = bagio.typestore().deserialize_cdr(raw, "diagnostic_msgs/msg/DiagnosticArray")
    return [{"name": s.name, "level": int(s.level), "message": s.message,
             "values": {kv.key: kv.value for kv in s.values}} for s in msg.status]


# ---------------------------------------------------------------------------------------------
# the sled input of a test


def load_sled_input(test: str = "", source: str = "", rate_hz: float = 10_000.0):
    """The test and its sled channels: the nominal pulse of the matrix test ``test`` (the
    matrix default when empty), or the sled channel of a recorded test ``source`` (a test bag). Returns
    ``(TestSpec, t, {code: values}, source_doc)``."""
    from .pulses import default_test_name, get_test, sled_input

    if not source:
        spec = get_test(test or default_test_name())
        t, sled = sled_input(spec, rate_hz)
        return spec, t, sled, {"kind": "matrix", "test": spec.name}
    return sled_input_of(read_recorded_test(source), source, test)


def sled_input_of(record, source, test: str = ""):
    """:func:`load_sled_input` for a recorded test already read (``record``, from the bag
    ``source``): the test (``test``, else the record's metadata) and its sled channels."""
    from .pulses import SLED_X, SLED_Z, get_test

    found = {code: record.find(code) for code in (SLED_X, SLED_Z)}
    if not any(found.values()):
        raise BagError(f"{source}: no sled channel ({SLED_X} or {SLED_Z}) in the recorded test")
    meta = record.metadata or {}
    if test:
        spec = get_test(test)
    elif isinstance(meta.get("test_spec"), dict):
        spec = get_test({"name": meta.get("test") or record.name, **meta["test_spec"]})
    else:
        spec = get_test(meta.get("test") or record.name)
    sled = {code: (ch.values.copy() if ch is not None else np.zeros(record.t.size)) for code, ch in found.items()}
    return spec, record.t.copy(), sled, {"kind": "recorded", "path": str(source),
                                          "channels": {c: ch.code for c, ch in found.items() if ch}}


def read_recorded_test(source):
    """A recorded test (a rosbag2 test bag; BagError naming the path when it is not one)."""
    return bagio.read_test_bag(Path(source))


# ---------------------------------------------------------------------------------------------
# rating a collected test


def record_from_rows(meta: dict, rows_of) -> "TestRecord":
    """The TestRecord of a test collected live: ``rows_of(topic)`` gives the (n, L) CDR rows of
    a channel topic (continuity already checked by the consumer)."""
    from .testdata import TestRecord

    tb = meta["time_base"]
    t = float(tb["t0"]) + np.arange(int(tb["n"])) * float(tb["dt"])
    record = TestRecord(meta.get("name") or "test", t, metadata=dict(meta.get("metadata") or {}))
    for topic, codes in topics_of(meta).items():
        codec = TopicCodec.for_codes(topic, codes)
        for code, col in zip(codec.codes, codec.decode(rows_of(topic))):
            record.add(code, col, meta["channels"][code]["unit"])
    return record


def evaluate(record, reference=None, metric: str = "iso18571", transport: dict | None = None,
             rating=None) -> dict:
    """What the rating node reports for a test: the injury criteria, the transport check, and,
    with a reference test, the objective rating of ``record`` against it (``rating``: a
    TestRating already computed for that pair)."""
    from .injury import injury_summary

    out = {"test": record.name, "samples": int(record.t.size), "rate_hz": record.rate_hz,
           "transport": transport or {}, "injury": injury_summary(record)}
    if reference is not None:
        if rating is None:
            from .rating import rate_tests

            rating = rate_tests(reference, record, metric=metric)
        out["rating"] = {"metric": metric, "reference": reference.name, "total": float(rating.total),
                         "channels": {code: float(cr.score) for code, cr in rating.channels.items()}}
    return out


def summary_lines(evaluation: dict) -> list[str]:
    """The rating summary as printed by run_lab.sh and replay."""
    lines = [f"test {evaluation['test']}: {evaluation['samples']} samples at {evaluation['rate_hz']:g} Hz"]
    if evaluation.get("replay"):
        src = evaluation["replay"]["input"]
        src = f"{src.get('kind', '')} sled input of {src.get('path', '')}" if isinstance(src, dict) else src
        lines.append(f"twin: {evaluation['replay']['twin']} ({src})")
    tr = evaluation.get("transport") or {}
    if tr:
        lines.append(f"transport: {tr.get('topics', 0)} topics, {tr.get('messages', 0)} samples, "
                     f"{tr.get('lost', 0)} lost, {tr.get('duplicated', 0)} duplicated, "
                     f"{tr.get('reordered', 0)} reordered")
    rating = evaluation.get("rating")
    if rating:
        lines.append(f"rating ({rating['metric']} vs {rating['reference']}): total {rating['total']:.4f} "
                     f"over {len(rating['channels'])} channels")
        for code, score in sorted(rating["channels"].items()):
            lines.append(f"  {code}  {score:.4f}")
    for name, value in _injury_items(evaluation.get("injury") or {}):
        lines.append(f"injury {name}: {value}")
    return lines


def _injury_items(injury: dict):
    """(criterion, "value unit (limit L)") of an injury_summary; skipped criteria with why."""
    for name, value in injury.items():
        if name == "skipped" and isinstance(value, dict):
            if value:
                yield "skipped", "; ".join(f"{k} ({why})" for k, why in value.items())
        elif isinstance(value, dict) and "value" in value:
            unit = f" {value['unit']}" if value.get("unit") else ""
            limit = f" (limit {_fmt(value['limit'])}{unit})" if value.get("limit") is not None else ""
            yield name, f"{_fmt(value['value'])}{unit}{limit}"
        else:
            yield name, _fmt(value)


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def diagnostics(evaluation: dict) -> list[dict]:
    """The evaluation as DiagnosticStatus entries (name, level 0 OK / 1 WARN / 2 ERROR,
    message, values) for /rating/results."""
    tr = evaluation.get("transport") or {}
    out = [{"name": "rating/transport", "level": 0 if not tr.get("lost") else 2,
            "message": summary_lines({**evaluation, "rating": None, "injury": {}})[-1] if tr else "not checked",
            "values": {k: _fmt(v) for k, v in tr.items() if not isinstance(v, dict)}}]
    out.append({"name": "rating/injury", "level": 0, "message": f"{len(evaluation.get('injury') or {})} criteria",
                "values": dict(_injury_items(evaluation.get("injury") or {}))})
    rating = evaluation.get("rating")
    if rating:
        out.append({"name": "rating/total", "level": 0,
                    "message": f"{rating['metric']} total {rating['total']:.4f} vs {rating['reference']}",
                    "values": {"total": f"{rating['total']:.6f}", "metric": rating["metric"],
                               **{code: f"{s:.6f}" for code, s in rating["channels"].items()}}})
    return out


def write_report(evaluation: dict, path, overwrite: bool = False) -> Path:
    """The evaluation as JSON at ``path`` (temp-and-rename)."""
    from .io.atomic import atomic_file

    path = Path(path)
    with atomic_file(path, overwrite=overwrite) as fh:
        fh.write(json.dumps(evaluation, indent=1, default=bagio.json_default))
    return path


def rate(record, reference, metric: str = "iso18571"):
    """The objective rating of ``record`` against ``reference`` (a TestRating)."""
    from .rating import rate_tests

    return rate_tests(reference, record, metric=metric)


def write_html_report(evaluation: dict, record, reference, rating, json_path) -> Path:
    """The HTML rating report (per-channel time histories with corridors, component scores,
    injury criteria side by side) in a folder next to the JSON report: ``<bag>.report/``."""
    from .injury import injury_summary
    from .report import write_rating_report

    json_path = Path(json_path)
    folder = json_path.with_name(json_path.name.replace(".rating.json", "") + ".report")
    out = write_rating_report(folder, rating, reference, record, injury_summary(reference),
                              evaluation.get("injury"), reference_source=reference.name,
                              candidate_source="twin (lab pipeline)")
    return Path(out) / "index.html"


def report_path_for(bag) -> Path:
    """Where the rating report of a run goes: next to its bag."""
    bag = Path(bag)
    return bag.with_name(bag.name + ".rating.json")


# ---------------------------------------------------------------------------------------------
# replay


def replay(bag, against=None, metric: str = "iso18571", report_dir=None, overwrite: bool = False) -> dict:
    """Replay the sled channel of the recorded test ``bag`` through the twin (library solver,
    ``simulate(test, input=record)``) and rate the twin against the recorded channels of
    ``against`` (default: ``bag`` itself). A bag the twin recorded is replayed with the settings
    its metadata names; any other test with the baseline twin. Returns the evaluation (as the
    rating node's, with ``replay`` details); ``report_dir`` also writes the HTML rating report
    (time histories with corridors, scores, injury criteria side by side); an existing one is
    refused (unless ``overwrite``) before the replay."""
    if report_dir is not None:
        from .io.atomic import check_target

        check_target(report_dir, overwrite)
    record = read_recorded_test(bag)
    reference = read_recorded_test(against) if against else record
    from .solver import simulate

    spec, t, _, source = sled_input_of(record, str(bag))
    meta = record.metadata or {}
    # A bag the twin itself recorded is replayed with the settings it names (so it reproduces
    # itself); any other test (lab, ISO-MME, volunteer) is a real test to the twin: its effects,
    # parameters and lab nuisance are what the twin does not know, so the baseline twin replays it.
    as_recorded = meta.get("source") == "twin"
    solver = ({k: meta.get(k) for k in ("effects", "params", "lab", "seed")} if as_recorded
              else {"effects": None, "params": None, "lab": False, "seed": None})
    result = simulate(spec, effects=solver["effects"] or None, params=solver["params"] or None,
                      duration=float(t[-1] - t[0] + (t[1] - t[0])), output_rate=record.rate_hz,
                      lab=bool(solver["lab"]), seed=solver["seed"], input=record)
    # simulate applies the sensor layer (lab DAQ, sensor effects) as the instrumentation node's
    # default ("auto") does
    twin = result.to_record(name=f"{record.name} replay")
    sensors = meta.get("sensor_config", "auto")
    rating = rate(twin, reference, metric)
    evaluation = evaluate(twin, reference, metric, rating=rating)
    if report_dir is not None:
        from .injury import injury_summary
        from .report import write_rating_report

        out = write_rating_report(report_dir, rating, reference, twin, injury_summary(reference),
                                  evaluation["injury"], overwrite=overwrite,
                                  reference_source=str(against or bag), candidate_source="twin replay")
        evaluation["report"] = str(Path(out) / "index.html")
    evaluation["replay"] = {"bag": str(bag), "against": str(against or bag), "input": source,
                            "twin": "as recorded" if as_recorded else "baseline",
                            "sensor_config": sensors if as_recorded else "ideal", "solver": solver}
    return evaluation
