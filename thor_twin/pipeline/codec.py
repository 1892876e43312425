"""Per-sample messages as CDR bytes (one channel-map topic at a time) and the solver-truth
blocks of /twin/truth."""
from __future__ import annotations

import struct
from dataclasses import dataclass

import numpy as np

from ..channels import ChannelMap
from ..errors import ConfigError, TransportError
from ..io import bag as bagio
from ..units import NS
from .topics import TRUTH

# CDR: 4-byte encapsulation header, then std_msgs/Header.stamp (int32 sec, uint32 nanosec).
_STAMP = struct.Struct("<iI")
_STAMP_OFFSET = 4


# ---------------------------------------------------------------------------------------------
# per-sample messages as CDR bytes


@dataclass
class TopicCodec:
    """Turns blocks of channel values into the CDR messages of one channel-map topic."""

    plan: bagio.TopicPlan
    layout: bagio.Layout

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
        return cls(plan, layout)

    @property
    def codes(self) -> list[str]:
        return self.plan.codes

    def encode(self, stamps: np.ndarray, values: list[np.ndarray]) -> np.ndarray:
        """(n, L) uint8 rows, one CDR message per sample (row.tobytes() is the message)."""
        return self.layout.encode(stamps, values)

    def decode(self, rows: np.ndarray) -> list[np.ndarray]:
        """Columns (one per code) of (n, L) uint8 rows."""
        return self.layout.decode(rows)


def stamp_of(raw: bytes) -> int:
    """header.stamp (ns) of a CDR message whose first field is a std_msgs/Header."""
    sec, nsec = _STAMP.unpack_from(raw, _STAMP_OFFSET)
    return sec * NS + nsec


def stamps_of(messages: list[bytes]) -> np.ndarray:
    """header.stamp (int64 ns) of each CDR message (each starting with a std_msgs/Header): one
    numpy pass when they all have one length (the fixed-layout sample messages), else one
    ``stamp_of`` per message."""
    n = len(messages)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    size = len(messages[0])
    data = b"".join(messages)
    if size >= _STAMP_OFFSET + _STAMP.size and len(data) == n * size:
        rows = np.frombuffer(data, dtype=np.uint8).reshape(n, size)
        sec = rows[:, _STAMP_OFFSET:_STAMP_OFFSET + 4].copy().view("<i4").reshape(n).astype(np.int64)
        nsec = rows[:, _STAMP_OFFSET + 4:_STAMP_OFFSET + 8].copy().view("<u4").reshape(n).astype(np.int64)
        return sec * NS + nsec
    return np.array([stamp_of(m) for m in messages], dtype=np.int64)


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
