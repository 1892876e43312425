"""Checks on what a diagnosis is given: the calibration / validation split, channel sets, rig
inputs, and the test spec each twin run replays.

Every problem is an error that names the test and the channel, before any simulation runs.
"""
from __future__ import annotations

import hashlib

import numpy as np

from ..channels import ChannelCode, load_channel_map
from ..errors import ChannelError, InputDataError
from ..pulses import SLED_X, SLED_Z
from ..rig_inputs import SLED_AXES, T1_MOTION
from ..testdata import TestRecord

# Channel-map groups a test can be rated on (the rig input and model-only sensors are not).
RATED_GROUPS = ("daq", "kinematics")


def record_fingerprint(record: TestRecord) -> str:
    """A hash of a record's time base and channel values (names and metadata left out), to catch
    one test handed in twice under two names."""
    h = hashlib.sha1()
    h.update(np.ascontiguousarray(record.t).tobytes())
    for code in sorted(record.channels):
        h.update(code.encode())
        h.update(np.ascontiguousarray(record.channels[code].values).tobytes())
    return h.hexdigest()


def check_split(calibration: list[TestRecord], validation: list[TestRecord]) -> None:
    """Calibration and validation tests: both non-empty, unique names, no test in both."""
    if not calibration:
        raise InputDataError("diagnosis needs at least one calibration test")
    if not validation:
        raise InputDataError("diagnosis needs at least one validation test (fitted candidates are "
                             "scored on tests they did not see)")
    for role, recs in (("calibration", calibration), ("validation", validation)):
        names = [r.name for r in recs]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise InputDataError(f"{role} tests named twice: {', '.join(dup)}")
    both = sorted({r.name for r in calibration} & {r.name for r in validation})
    if both:
        raise InputDataError(f"calibration and validation overlap: {', '.join(both)} in both "
                             "(validation must use tests the fit did not see)")
    prints = {record_fingerprint(r): r.name for r in calibration}
    for r in validation:
        other = prints.get(record_fingerprint(r))
        if other is not None:
            raise InputDataError(f"calibration and validation overlap: validation test {r.name} holds "
                                 f"the same data as calibration test {other}")


def input_keys(record: TestRecord) -> list[str]:
    """Match keys of the rig input channels of a test: the sled acceleration, or for the
    head-neck (nbdl) rig the prescribed T1 motion. Raises ChannelError when there is none."""
    declared = record.metadata.get("input_channels")
    if declared:
        missing = [c for c in declared if record.find(c) is None]
        if missing:
            raise ChannelError(f"test {record.name}: input channel(s) {', '.join(missing)} named in its "
                               "metadata are not among its channels")
        return [ChannelCode.parse(c).match_key for c in declared]
    rig = _rig_of(record)
    wanted = T1_MOTION if rig == "nbdl" else SLED_AXES
    keys = [ChannelCode.parse(c).match_key for c in wanted if record.find(c) is not None]
    if not keys:
        what = ("T1 motion 11SPIN0100??DSX?/DSZ?/ANY?" if rig == "nbdl"
                else f"sled acceleration {SLED_X}/{SLED_Z}")
        raise ChannelError(f"test {record.name} has no input channel ({what}); the twin replays each "
                           "test's own rig input, so a test without one cannot be diagnosed")
    return keys


def _rig_of(record: TestRecord) -> str | None:
    spec = record.metadata.get("test_spec")
    if isinstance(spec, dict) and spec.get("rig"):
        return spec["rig"]
    return record.metadata.get("rig")


def rated_keys(record: TestRecord, channel_map=None) -> set[str]:
    """Match keys of the channels of a test that a diagnosis rates: those in the channel map's
    daq / kinematics groups, not the rig input."""
    cmap = channel_map or load_channel_map()
    rated = {s.parsed.match_key for s in cmap.group(*RATED_GROUPS)}
    inputs = set(input_keys(record))
    return {c.parsed.match_key for c in record.channels.values()
            if c.parsed.match_key in rated and c.parsed.match_key not in inputs}


def common_channels(records: list[TestRecord], channel_map=None) -> list[str]:
    """The rated channel codes shared by every test (codes of the first test, map order).

    Tests with different channel sets are an error: the gap of each test would be a mean over
    different channels, and the comparison of candidates across tests would not hold."""
    cmap = channel_map or load_channel_map()
    sets = [(r, rated_keys(r, cmap)) for r in records]
    first, ref = sets[0]
    if not ref:
        raise ChannelError(f"test {first.name} has no channel to rate (none of the channel map's "
                           f"{'/'.join(RATED_GROUPS)} channels)")

    def codes_of(rec, keys):
        return sorted(c.code for c in rec.channels.values() if c.parsed.match_key in keys)

    for rec, keys in sets[1:]:
        if keys != ref:
            parts = []
            if ref - keys:
                parts.append(f"lacks {', '.join(codes_of(first, ref - keys))} that {first.name} has")
            if keys - ref:
                parts.append(f"has {', '.join(codes_of(rec, keys - ref))} that {first.name} lacks")
            raise ChannelError(f"tests have different channel sets: {rec.name} {'; '.join(parts)} "
                               "(give tests with the same channels, or choose the channels)")
    order = {s.parsed.match_key: i for i, s in enumerate(cmap)}
    codes = [c.code for c in first.channels.values() if c.parsed.match_key in ref]
    return sorted(codes, key=lambda c: order.get(ChannelCode.parse(c).match_key, 1 << 30))


def check_records(records: list[TestRecord]) -> None:
    for r in records:
        if not isinstance(r, TestRecord):
            raise InputDataError(f"diagnosis takes TestRecord objects, got {type(r).__name__}")
        r.check_finite()
