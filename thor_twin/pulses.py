"""Sled pulses and the lab test matrix (msg_configs/test_matrix.yaml).

A test names a rig and a pulse. The pulse is the acceleration of the sled / seat in the sled
frame, SAE J211 axes (x forward, z down). Every rig here loads the occupant by decelerating it
into the seat, so the nominal input is negative along the rig axis: the HIA pulse is
``ax = -a(t)`` (frontal, -Gx "eyeballs out" for a forward-facing seat), the VDT / drop tower
pulse ``az = -a(t)`` (the seat pushed headward: spinal +Gz "eyeballs down"); the combined
landing rig splits ``a(t)`` between the two by ``direction_deg`` (angle from the spinal axis).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

from .errors import ConfigError, InputDataError, UnknownNameError, did_you_mean
from .paths import config_file
from .rig_inputs import MAX_PEAK_G, SLED_X, SLED_Z
from .units import G0

RIGS = ("hia", "vdt", "drop_tower", "landing", "nbdl", "neck_pendulum")
SHAPES = ("half_sine", "haversine", "trapezoid", "triangle", "measured", "t1_motion")


@dataclass(frozen=True)
class PulseSpec:
    """A nominal or measured pulse. Times in s, peak in g (magnitude, >= 0)."""

    shape: str
    peak_g: float = 0.0
    rise_s: float = 0.0          # time from onset to peak
    plateau_s: float = 0.0       # trapezoid only
    fall_s: float = 0.0          # trapezoid / triangle: time from peak back to zero
    onset_s: float = 0.0         # time of pulse onset after test start
    direction_deg: float = 0.0   # landing rig: angle of the pulse from the spinal axis toward -x
    delta_v_mps: float | None = None  # stated velocity change (14 CFR 2x.562), for checks
    file: str | None = None      # measured pulse: CSV (time, acceleration) or bag
    unit: str = "g"              # unit of a measured file's acceleration column
    source: str = ""

    def __post_init__(self):
        if self.shape not in SHAPES:
            raise ConfigError(f"unknown pulse shape {self.shape!r} (known: {', '.join(SHAPES)})")
        for name in ("peak_g", "rise_s", "plateau_s", "fall_s", "onset_s"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise InputDataError(f"pulse {name} = {v!r}: must be a finite number >= 0")
        if self.peak_g > MAX_PEAK_G:
            raise InputDataError(f"pulse peak {self.peak_g} g is absurd (> {MAX_PEAK_G} g)")
        if self.shape in ("half_sine", "haversine", "trapezoid", "triangle"):
            if self.peak_g <= 0 or self.rise_s <= 0:
                raise InputDataError(f"{self.shape} pulse needs peak_g > 0 and rise_s > 0")
        if self.shape in ("trapezoid", "triangle") and self.fall_s <= 0:
            raise InputDataError(f"{self.shape} pulse needs fall_s > 0")
        if self.shape == "measured" and not self.file:
            raise InputDataError("measured pulse needs a file")

    @property
    def length_s(self) -> float:
        """Duration of the nominal pulse from onset to its end."""
        if self.shape in ("half_sine", "haversine"):
            return 2.0 * self.rise_s
        if self.shape == "trapezoid":
            return self.rise_s + self.plateau_s + self.fall_s
        if self.shape == "triangle":
            return self.rise_s + self.fall_s
        return 0.0

    def magnitude(self, t: np.ndarray) -> np.ndarray:
        """Pulse magnitude a(t) >= 0 in m/s^2 at times ``t`` (s) for a nominal shape."""
        t = np.asarray(t, dtype=np.float64)
        tau = t - self.onset_s
        a = np.zeros_like(t)
        peak = self.peak_g * G0
        if self.shape == "half_sine":
            on = (tau >= 0) & (tau <= 2 * self.rise_s)
            a[on] = peak * np.sin(np.pi * tau[on] / (2 * self.rise_s))
        elif self.shape == "haversine":
            on = (tau >= 0) & (tau <= 2 * self.rise_s)
            a[on] = peak * 0.5 * (1 - np.cos(np.pi * tau[on] / self.rise_s))
        elif self.shape in ("trapezoid", "triangle"):
            plateau = self.plateau_s if self.shape == "trapezoid" else 0.0
            r, p, f = self.rise_s, plateau, self.fall_s
            up = (tau >= 0) & (tau < r)
            top = (tau >= r) & (tau < r + p)
            down = (tau >= r + p) & (tau <= r + p + f)
            a[up] = peak * tau[up] / r
            a[top] = peak
            a[down] = peak * (1 - (tau[down] - r - p) / f)
        else:
            raise ConfigError(f"pulse shape {self.shape!r} has no closed form; load its file")
        return a


@dataclass(frozen=True)
class TestSpec:
    """One entry of the test matrix (or a user-built test)."""

    __test__ = False  # not a pytest test class

    name: str
    rig: str
    pulse: PulseSpec
    duration_s: float
    posture: dict = field(default_factory=lambda: {"head_pitch_deg": 0.0, "thorax_pitch_deg": 0.0})
    harness_pretension_n: float = 89.0
    seat: dict = field(default_factory=lambda: {"cushion": False})
    impact_velocity_mps: float = 0.0
    description: str = ""
    source: str = ""

    def __post_init__(self):
        if self.rig not in RIGS:
            raise ConfigError(f"test {self.name}: unknown rig {self.rig!r} (known: {', '.join(RIGS)})")
        if not (isinstance(self.duration_s, (int, float)) and 0 < self.duration_s <= 5.0):
            raise InputDataError(f"test {self.name}: duration {self.duration_s!r} s must be in (0, 5]")
        if not (0 <= self.harness_pretension_n <= 2000):
            raise InputDataError(f"test {self.name}: harness pretension {self.harness_pretension_n} N "
                                 "outside 0..2000 N")

    def with_(self, **changes) -> "TestSpec":
        return replace(self, **changes)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["pulse"] = {k: v for k, v in d["pulse"].items() if v not in (None, "", 0.0) or k == "shape"}
        return d


def sled_input(test: TestSpec, rate_hz: float = 10_000.0, t: np.ndarray | None = None):
    """Time base and the sled acceleration channels (J211 signs, m/s^2) of a nominal test.

    Returns ``(t, {code: values})``; the HIA gives x, the VDT and drop tower z, landing both.
    """
    if t is None:
        n = int(round(test.duration_s * rate_hz)) 
        t = np.arange(n) / rate_hz
    p = test.pulse
    if p.shape == "measured":
        from .io.csv_pulse import read_pulse_csv  # measured pulses come from files

        tm, am = read_pulse_csv(p.file, unit=p.unit)
        a = np.interp(t, tm + p.onset_s, am, left=0.0, right=0.0)
    elif p.shape == "t1_motion":
        raise ConfigError(f"test {test.name}: the {test.rig} rig is driven by a prescribed T1 motion; "
                          "give a volunteer/test bag (thor-twin import-nbdl) instead of a sled pulse")
    else:
        a = p.magnitude(t)
    zero = np.zeros_like(t)
    if test.rig == "hia":
        return t, {SLED_X: -a, SLED_Z: zero}
    if test.rig in ("vdt", "drop_tower", "neck_pendulum"):
        return t, {SLED_X: zero, SLED_Z: -a}
    if test.rig == "landing":
        th = math.radians(p.direction_deg)
        return t, {SLED_X: -a * math.sin(th), SLED_Z: -a * math.cos(th)}
    raise ConfigError(f"test {test.name}: rig {test.rig} has no sled pulse")


def _pulse_from(entry: dict, where: str) -> PulseSpec:
    known = set(PulseSpec.__dataclass_fields__)
    extra = set(entry) - known
    if extra:
        raise ConfigError(f"{where}: unknown pulse keys {sorted(extra)}")
    return PulseSpec(**entry)


def spec_from_dict(name: str, entry: dict, where: str = "test") -> TestSpec:
    """Build a TestSpec from a matrix-style mapping (validates keys)."""
    entry = dict(entry)
    known = set(TestSpec.__dataclass_fields__) - {"name"}
    extra = set(entry) - known
    if extra:
        raise ConfigError(f"{where} {name}: unknown keys {sorted(extra)}")
    if "pulse" not in entry or "rig" not in entry or "duration_s" not in entry:
        raise ConfigError(f"{where} {name}: needs rig, pulse and duration_s")
    entry["pulse"] = _pulse_from(entry["pulse"], f"{where} {name}")
    return TestSpec(name=name, **entry)


def load_test_matrix(path: str | Path | None = None) -> dict[str, TestSpec]:
    """All tests of the matrix by name."""
    path = Path(path) if path is not None else config_file("test_matrix.yaml")
    if not path.is_file():
        raise ConfigError(f"test matrix not found: {path}")
    return _load_matrix_cached(str(path.resolve()), path.stat().st_mtime_ns)


@lru_cache(maxsize=4)
def _load_matrix_cached(path: str, _mtime: int) -> dict[str, TestSpec]:
    try:
        data = yaml.safe_load(Path(path).read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"test matrix {path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict) or not isinstance(data.get("tests"), dict):
        raise ConfigError(f"test matrix {path}: expected a mapping with a 'tests' mapping")
    return {name: spec_from_dict(name, entry, f"test matrix {path}: test") for name, entry in data["tests"].items()}


def default_test_name() -> str:
    data = yaml.safe_load(config_file("test_matrix.yaml").read_text())
    return data.get("default_test", "vdt_10g_40ms")


def get_test(test: "str | TestSpec | dict") -> TestSpec:
    """A matrix name, a TestSpec, or a dict with a 'name' -> TestSpec (clear error if unknown)."""
    if isinstance(test, TestSpec):
        return test
    if isinstance(test, dict):
        d = dict(test)
        return spec_from_dict(d.pop("name", "custom"), d)
    matrix = load_test_matrix()
    try:
        return matrix[test]
    except KeyError:
        raise UnknownNameError(f"unknown test {test!r}{did_you_mean(test, matrix)} "
                               f"(thor-twin tests lists {len(matrix)})") from None


def spec_of_record(record, test: str = "") -> TestSpec:
    """The TestSpec a recorded test (a TestRecord) was made on, the one answer for every replay:
    the matrix test ``test`` when given, else what its metadata names (:func:`spec_of_metadata`).
    The spec keeps its own duration: a replay runs over the record's (``TestRecord.duration_s``),
    which ``simulate`` bounds like a spec's. Raises InputDataError naming the test when the
    metadata names no test."""
    if test:
        return get_test(test)
    spec = spec_of_metadata(record.metadata or {}, record.name)
    if spec is None:
        raise InputDataError(f"test {record.name}: its metadata names no test spec ('test_spec') or matrix "
                             "test ('test'), so the twin does not know the rig to replay it on")
    return spec


def spec_of_metadata(meta: dict, name: str) -> TestSpec | None:
    """The TestSpec that test metadata (a record's, or a /test/metadata document's) names: its
    ``test_spec`` (a dict, named by its own ``name``, else the metadata's ``test``, else ``name``;
    or a TestSpec), else its matrix ``test``; None when it names neither."""
    spec = meta.get("test_spec")
    if isinstance(spec, TestSpec):
        return spec
    if isinstance(spec, dict) and spec:
        return get_test({"name": meta.get("test") or name, **spec})
    if meta.get("test"):
        return get_test(meta["test"])
    return None
