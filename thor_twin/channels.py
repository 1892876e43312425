"""ISO-MME channel codes (ISO/TS 13499) and the channel map of msg_configs/channel_map.yaml.

A code has 16 characters::

    1  test object        (1 = first test object)
    2  position           (0 = the object itself, e.g. the sled; 1 = the dummy's seat)
    3-6  main location    (HEAD, NECK, SPIN, CHST, LUSP, PELV, SLED, SEBE ...)
    7-8  fine location 1  (UP, LO, 01, 12 ...)
    9-10 fine location 2
    11-12 fine location 3 / test-object type (TH = THOR-50M, H3 = Hybrid III, HM = human)
    13-14 physical dimension (AC, FO, MO, AV, AA, AN, DS, VE ...)
    15 direction          (X, Y, Z, R = resultant, 0 = none)
    16 filter class       (0 = raw, A = CFC1000, B = CFC600, C = CFC180, D = CFC60)
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import yaml

from .errors import ChannelError, ConfigError, UnknownNameError
from .paths import config_file
from .units import SI_UNIT_OF_DIMENSION, SI_UNITS

FILTER_LETTER_TO_CFC = {"0": None, "A": 1000, "B": 600, "C": 180, "D": 60,
                        # further ISO/TS 13499 (RED B 1.6.2) filter classes that imported tests use:
                        # E-H = CFC 1000/600/180/60 of ISO 6487:1987 / SAE J211:OCT88, L = CFC 20,
                        # P/Q = prefiltered (> CFC 1000 / < CFC 60, see the channel file), S = special,
                        # V = film analysis, X = constant channel, 1 = FIR 100, 2/3 = combined classes
                        "E": 1000, "F": 600, "G": 180, "H": 60, "L": 20,
                        "P": None, "Q": None, "S": None, "V": None, "X": None, "1": None, "2": None, "3": None}
CFC_TO_FILTER_LETTER = {1000: "A", 600: "B", 180: "C", 60: "D"}
# X Y Z, R = resultant, 0 = none; 1 2 3 = axes whose signs diverge from SAE J211 (ISO/TS 13499)
DIRECTIONS = frozenset("XYZR0123")

# Body region of a main location (with fine location 1 where it matters), for gap maps.
_REGION = {
    "HEAD": "head", "NECK": "neck", "CHST": "thorax", "THSP": "thorax", "LUSP": "lumbar",
    "PELV": "pelvis", "SLED": "sled", "SEBE": "restraint", "SEAT": "seat", "FEMR": "legs",
    "TIBI": "legs", "SHLD": "thorax",
}


@dataclass(frozen=True)
class ChannelCode:
    """A parsed ISO-MME channel code."""

    code: str
    test_object: str
    position: str
    main_location: str
    fine_location_1: str
    fine_location_2: str
    fine_location_3: str
    dimension: str
    direction: str
    filter_class: str

    @classmethod
    def parse(cls, code: str) -> "ChannelCode":
        if not isinstance(code, str) or len(code) != 16 or not code.isalnum() or code.upper() != code:
            raise ChannelError(f"malformed ISO-MME channel code {code!r}: need 16 upper-case letters/digits")
        parsed = cls(code, code[0], code[1], code[2:6], code[6:8], code[8:10], code[10:12],
                     code[12:14], code[14], code[15])
        if parsed.direction not in DIRECTIONS:
            raise ChannelError(f"channel code {code!r}: unknown direction {parsed.direction!r}")
        if parsed.filter_class not in FILTER_LETTER_TO_CFC:
            raise ChannelError(f"channel code {code!r}: unknown filter class {parsed.filter_class!r} "
                               f"(known: {sorted(FILTER_LETTER_TO_CFC)})")
        return parsed

    @property
    def cfc(self) -> int | None:
        """CFC class that the filter letter states (None for raw)."""
        return FILTER_LETTER_TO_CFC[self.filter_class]

    @property
    def si_unit(self) -> str | None:
        """The SI unit of the physical dimension, or None when the dimension is not known."""
        return SI_UNIT_OF_DIMENSION.get(self.dimension)

    @property
    def region(self) -> str:
        if self.main_location == "SPIN":
            return "thorax" if self.fine_location_1 in ("01", "04", "08") else "lumbar"
        return _REGION.get(self.main_location, self.main_location.lower())

    @property
    def match_key(self) -> str:
        """Code with test-object type and filter class neutralised: a twin channel (TH, raw)
        matches the reference's (HM/TH, filtered) on location, dimension and direction."""
        return self.code[:10] + "??" + self.code[12:15] + "?"

    def with_filter(self, letter: str) -> str:
        if letter not in FILTER_LETTER_TO_CFC:
            raise ChannelError(f"unknown filter class {letter!r}")
        return self.code[:15] + letter

    def with_object_type(self, type_code: str) -> str:
        return self.code[:10] + type_code + self.code[12:]


def parse_code(code: str) -> ChannelCode:
    return ChannelCode.parse(code)


@dataclass(frozen=True)
class ChannelSpec:
    """One entry of the channel map: how a channel travels and is filtered."""

    code: str
    name: str
    topic: str
    msg_type: str
    field: str
    unit: str
    cfc: int | None
    polarity: str
    frame: str
    location: str
    sensor: str
    group: str = "daq"
    notes: str = ""

    @property
    def parsed(self) -> ChannelCode:
        return ChannelCode.parse(self.code)


@dataclass(frozen=True)
class ChannelMap:
    """The channel map: ISO-MME code <-> topic <-> message field, unit, CFC class, frame."""

    channels: tuple[ChannelSpec, ...]
    source: str = ""
    by_code: dict = field(default_factory=dict, compare=False, hash=False, repr=False)
    by_match_key: dict = field(default_factory=dict, compare=False, hash=False, repr=False)

    def __post_init__(self):
        seen = {}
        by_key: dict[str, ChannelSpec] = {}
        for spec in self.channels:
            if spec.code in seen:
                raise ConfigError(f"channel map {self.source}: code {spec.code} listed twice")
            seen[spec.code] = spec
            by_key.setdefault(spec.parsed.match_key, spec)  # the first in map order
        # frozen dataclass: the derived indexes are set once, here
        object.__setattr__(self, "by_code", seen)
        object.__setattr__(self, "by_match_key", by_key)

    def __iter__(self):
        return iter(self.channels)

    def __len__(self):
        return len(self.channels)

    def __contains__(self, code):
        return code in self.by_code

    def get(self, code: str) -> ChannelSpec:
        try:
            return self.by_code[code]
        except KeyError:
            raise UnknownNameError(f"channel {code} is not in the channel map {self.source}") from None

    def find(self, code: str) -> ChannelSpec | None:
        """The entry for ``code``: the entry of that exact code, else the first in map order with
        its ``match_key`` (a reference's HM / filtered code finds the twin's TH raw entry), or None.
        Entries sharing a match key (the belt load cells B3 / B6 / B7) share group, unit and CFC
        (tests/test_foundation.py checks it), so which one answers a foreign code does not matter."""
        spec = self.by_code.get(code)
        if spec is not None:
            return spec
        return self.by_match_key.get(ChannelCode.parse(code).match_key)

    def topics(self) -> dict[str, tuple[str, list[ChannelSpec]]]:
        """topic -> (message type, channels carried on it), in map order."""
        out: dict[str, tuple[str, list[ChannelSpec]]] = {}
        for spec in self.channels:
            msg_type, specs = out.setdefault(spec.topic, (spec.msg_type, []))
            if msg_type != spec.msg_type:
                raise ConfigError(f"channel map: topic {spec.topic} has two message types "
                                  f"({msg_type}, {spec.msg_type})")
            specs.append(spec)
        return out

    def group(self, *groups: str) -> "ChannelMap":
        return ChannelMap(tuple(s for s in self.channels if s.group in groups), self.source)


_REQUIRED = ("code", "name", "topic", "msg_type", "field", "unit", "cfc", "polarity", "frame",
             "location", "sensor")


def load_channel_map(path: str | Path | None = None) -> ChannelMap:
    """Load and validate a channel map (default: msg_configs/channel_map.yaml)."""
    path = Path(path) if path is not None else config_file("channel_map.yaml")
    if path is None or not Path(path).is_file():
        raise ConfigError(f"channel map not found: {path}")
    return _load_channel_map_cached(str(Path(path).resolve()), Path(path).stat().st_mtime_ns)


@lru_cache(maxsize=8)
def _load_channel_map_cached(path: str, _mtime: int) -> ChannelMap:
    try:
        data = yaml.safe_load(Path(path).read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"channel map {path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict) or not isinstance(data.get("channels"), list):
        raise ConfigError(f"channel map {path}: expected a mapping with a 'channels' list")
    specs = []
    for i, entry in enumerate(data["channels"]):
        missing = [k for k in _REQUIRED if k not in entry]
        if missing:
            raise ConfigError(f"channel map {path}: entry {i} ({entry.get('code')}) lacks {missing}")
        parsed = ChannelCode.parse(entry["code"])
        if entry["unit"] not in SI_UNITS:
            raise ConfigError(f"channel map {path}: {entry['code']} unit {entry['unit']!r} is not SI")
        if parsed.si_unit is not None and parsed.si_unit != entry["unit"]:
            raise ConfigError(f"channel map {path}: {entry['code']} is dimension {parsed.dimension} "
                              f"({parsed.si_unit}) but declares {entry['unit']}")
        cfc = entry["cfc"]
        if cfc is not None and (not isinstance(cfc, (int, float)) or cfc <= 0):
            raise ConfigError(f"channel map {path}: {entry['code']} has invalid cfc {cfc!r}")
        specs.append(ChannelSpec(**{k: entry[k] for k in ChannelSpec.__dataclass_fields__ if k in entry}))
    return ChannelMap(tuple(specs), source=path)
