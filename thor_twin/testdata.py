"""The in-memory form of one test: a uniform time base and channels keyed by ISO-MME code.

Every source (twin simulation, rosbag2 bag, ISO-MME folder, NBDL volunteer run, CSV pulse) is
turned into a :class:`TestRecord`; every consumer (rating, diagnosis, calibration, export)
takes one. Values are SI (see :mod:`thor_twin.units`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .channels import ChannelCode
from .errors import ChannelError, InputDataError, SampleRateError
from .units import SI_UNITS

# Relative tolerance on the sample interval when checking a time base for uniformity.
UNIFORM_RTOL = 1e-6


@dataclass
class Channel:
    """One channel: ISO-MME code, values (same length as the record's time base), SI unit."""

    code: str
    values: np.ndarray
    unit: str

    def __post_init__(self):
        ChannelCode.parse(self.code)
        self.values = np.asarray(self.values, dtype=np.float64)
        if self.values.ndim != 1:
            raise InputDataError(f"channel {self.code}: values must be 1-D, got shape {self.values.shape}")
        if self.unit not in SI_UNITS:
            raise InputDataError(f"channel {self.code}: unit {self.unit!r} is not SI ({sorted(SI_UNITS)})")

    @property
    def parsed(self) -> ChannelCode:
        return ChannelCode.parse(self.code)


@dataclass
class TestRecord:
    """One test: name, uniform time base ``t`` (s), channels by code, metadata.

    ``metadata`` is free-form but these keys are understood everywhere: ``test`` (matrix name),
    ``rig``, ``source`` (twin | lab | bag | isomme | nbdl | csv), ``synthetic`` (bool),
    ``effects``, ``params``, ``seed``, ``config_hash``, ``input_channels`` (codes of the rig
    input: sled acceleration or prescribed T1 motion).
    """

    __test__ = False  # not a pytest test class

    name: str
    t: np.ndarray
    channels: dict[str, Channel] = field(default_factory=dict)
    metadata: dict = field(default_factory=dict)

    def __post_init__(self):
        self.t = np.asarray(self.t, dtype=np.float64)
        if self.t.ndim != 1 or self.t.size < 2:
            raise InputDataError(f"test {self.name}: time base needs at least 2 samples")
        if not np.all(np.isfinite(self.t)):
            raise InputDataError(f"test {self.name}: time base contains NaN or Inf")
        check_uniform(self.t, what=f"test {self.name}")
        for code, ch in self.channels.items():
            if code != ch.code:
                raise ChannelError(f"test {self.name}: channel stored under {code} has code {ch.code}")
            if ch.values.size != self.t.size:
                raise InputDataError(f"test {self.name}: channel {code} has {ch.values.size} samples, "
                                     f"time base has {self.t.size}")

    @property
    def dt(self) -> float:
        return float((self.t[-1] - self.t[0]) / (self.t.size - 1))

    @property
    def duration_s(self) -> float:
        """The record's length in time, ``n`` samples of ``dt`` (the duration a replay runs)."""
        return float(self.t[-1] - self.t[0]) + self.dt

    @property
    def rate_hz(self) -> float:
        return 1.0 / self.dt

    @property
    def codes(self) -> list[str]:
        return list(self.channels)

    def add(self, code: str, values, unit: str) -> None:
        ch = Channel(code, values, unit)
        if ch.values.size != self.t.size:
            raise InputDataError(f"test {self.name}: channel {code} has {ch.values.size} samples, "
                                 f"time base has {self.t.size}")
        self.channels[code] = ch

    def values(self, code: str) -> np.ndarray:
        try:
            return self.channels[code].values
        except KeyError:
            raise ChannelError(f"test {self.name}: no channel {code} "
                               f"(has {len(self.channels)}: {', '.join(sorted(self.channels))})") from None

    def find(self, code: str) -> Channel | None:
        """The channel that matches ``code`` by location, dimension and direction (any filter
        class or test-object type), or None."""
        if code in self.channels:
            return self.channels[code]
        key = ChannelCode.parse(code).match_key
        hits = [c for c in self.channels.values() if c.parsed.match_key == key]
        if len(hits) > 1:
            raise ChannelError(f"test {self.name}: {code} matches several channels "
                               f"({', '.join(c.code for c in hits)})")
        return hits[0] if hits else None

    def check_finite(self) -> None:
        for code, ch in self.channels.items():
            bad = ~np.isfinite(ch.values)
            if bad.any():
                i = int(np.argmax(bad))
                raise InputDataError(f"test {self.name}: channel {code} has NaN/Inf at sample {i} "
                                     f"(t = {self.t[i]:.6f} s)")


def check_uniform(t: np.ndarray, what: str = "time base") -> float:
    """Raise SampleRateError unless ``t`` is strictly increasing with a constant step; return dt."""
    d = np.diff(t)
    if np.any(d <= 0):
        i = int(np.argmax(d <= 0))
        raise SampleRateError(f"{what}: time stamps not strictly increasing at sample {i + 1} "
                              f"(t = {t[i + 1]!r} after {t[i]!r})")
    dt = (t[-1] - t[0]) / (t.size - 1)
    dev = np.abs(d - dt)
    if np.any(dev > max(UNIFORM_RTOL * dt, 1e-12) + 1e-9 * abs(t[-1])):
        i = int(np.argmax(dev))
        raise SampleRateError(f"{what}: non-uniform sampling at sample {i + 1}: step {d[i]:.9g} s "
                              f"vs mean {dt:.9g} s (mixed sample rates?)")
    return float(dt)
