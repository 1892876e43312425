"""Sample continuity as messages arrive (a lost, duplicated or reordered sample is named), and
the check of a finished run's bag."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..channels import load_channel_map
from ..errors import BagError, TransportError
from ..io import bag as bagio
from .topics import RESULTS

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

    def push_many(self, stamps_ns: np.ndarray) -> int:
        """Check the next ``len(stamps_ns)`` messages at once (one numpy comparison instead of a
        Python call per message); the first bad one raises the TransportError that ``push``
        would have raised for it. Returns the count of samples checked so far."""
        stamps = np.asarray(stamps_ns, dtype=np.int64)
        k, n = self.count, stamps.size
        exp = self.expected[k:k + n]
        bad = np.abs(stamps[:exp.size] - exp) > bagio.STAMP_TOL_NS
        if bad.any():
            first_bad = int(np.argmax(bad))
        elif exp.size == n:
            self.count = k + n
            return self.count
        else:  # more messages than the test has samples: push names the first one beyond
            first_bad = exp.size
        self.count = k + first_bad
        for stamp in stamps[first_bad:]:
            self.push(int(stamp))  # raises, naming the sample
        raise AssertionError("unreachable: push accepted a message the vector check refused")  # pragma: no cover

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


# ---------------------------------------------------------------------------------------------
# checking a run's bag


def check_run_bag(path, min_sensor_channels: int = 10, rate_hz: float = 10_000.0) -> dict:
    """Open a run's bag with rosbags (read_test_bag: every message, continuity per topic) and
    with the mcap reader (its summary: every channel topic holds the whole test; the rating
    results through the chunk index), check the sled channel and >= ``min_sensor_channels``
    sensor channels at ``rate_hz`` for the whole test and that rating results are present.
    Returns a summary (``messages``: the MCAP summary's count per topic); raises BagError /
    TransportError naming what is wrong."""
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
    # the mcap reader: the file's summary (channels, message counts) and the results message,
    # read through the chunk index; rosbags above read every message already (continuity)
    counts: dict[str, int] = {}
    results = None
    try:
        with open(mcaps[0], "rb") as fh:
            reader = make_reader(fh)
            summary = reader.get_summary()
            if summary is None or summary.statistics is None:
                raise BagError(f"{mcaps[0]}: no MCAP summary with statistics (writer not closed?)")
            topic_of = {cid: ch.topic for cid, ch in summary.channels.items()}
            counts = {topic_of[cid]: n for cid, n in summary.statistics.channel_message_counts.items()}
            for _schema, _channel, message in reader.iter_messages(topics=[RESULTS]):
                results = message.data
    except BagError:
        raise
    except Exception as exc:  # noqa: BLE001 - mcap raises several kinds on a damaged file
        raise BagError(f"{mcaps[0]}: mcap reader failed ({type(exc).__name__}: {exc})") from None
    topics = [p.topic for p in bagio.plan_topics(record.codes, cmap)]
    short = {t: counts.get(t, 0) for t in topics if counts.get(t, 0) != doc_n}
    if short:
        raise BagError(f"{mcaps[0]}: the MCAP summary counts {short} messages on these topics, "
                       f"rosbags read {doc_n} samples each")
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
