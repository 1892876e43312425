"""ISO-MME (ISO/TS 13499, MME 1.6 ASCII) test folders in and out.

A test folder holds::

    <test>.mme             test file: "Name :value" lines (laboratory, test number, ...)
    Channel/<test>.chn     channel list: "Number of channels", "Name of channel 001 :<code>"
    Channel/<test>.001...  channel files: "Name :value" header lines, then one value per line

The reader also accepts the flat layout (``.chn`` and channel files beside the ``.mme`` or
without one, as in the real sample of ``../shared/data/isomme_sample``), names in any case,
ISO-8859-1 text and CRLF line ends, and ``.zip`` containers as test data is sent (one test
inside, at the top or in a folder; unsafe member names, several tests or a damaged archive are
refused naming the archive). Units: SI, the customary g / mm / deg / kN ..., and the US units of
FAA / NASA data (in, ft, in/s, ft/s, lbf, in·lbf, ft·lbf, psi; exact factors in
:mod:`thor_twin.units`). Values are converted to SI (:mod:`thor_twin.units`), codes
parsed (:class:`~thor_twin.channels.ChannelCode`: location, direction, dimension, filter class),
and the time base checked: every channel needs ``Time of first sample`` and ``Sampling
interval``, the same ones (mixed sample rates are refused, not resampled), and exactly
``Number of samples`` values.

The writer stores SI values by default, each as the shortest decimal that reads back to the
same float64 (``repr``), so a bag -> ISO-MME -> bag round trip is lossless; ``units="lab"``
writes g, mm, deg (the customary units of crash-test data) instead, to within float rounding.
"""
from __future__ import annotations

import dataclasses

import json
import math
import re
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..channels import ChannelCode
from ..errors import ChannelError, FileFormatError, SampleRateError, UnitError
from ..testdata import TestRecord
from ..units import from_si, si_unit_of, to_si
from .atomic import atomic_dir
from .bag import json_default

MME_VERSION = "1.6"
NOVALUE = "NOVALUE"
_NAME_WIDTH = 28  # "Channel code                :..." as in MME files
# ISO-MME unit spellings -> thor_twin.units spellings
_UNIT_ALIASES = {"m/s**2": "m/s^2", "rad/s**2": "rad/s^2", "deg/s**2": "deg/s^2", "1/s**2": "rad/s^2",
                 "ft/s**2": "ft/s^2", "in/s**2": "in/s^2",
                 "n": "N", "nm": "Nm", "n*m": "N*m", "kn": "kN", "°": "deg", "degree": "deg", "degrees": "deg"}
# SI unit -> the ISO-MME spelling the writer uses
_MME_SPELLING = {"m/s^2": "m/s**2", "rad/s^2": "rad/s**2", "rad/s": "rad/s", "rad": "rad", "m/s": "m/s",
                 "m": "m", "N": "N", "N*m": "Nm", "Pa": "Pa", "s": "s"}
# customary lab units for ``units="lab"``
_LAB_UNIT = {"m/s^2": "g", "rad/s^2": "rad/s^2", "rad/s": "deg/s", "rad": "deg", "m/s": "m/s", "m": "mm",
             "N": "N", "N*m": "Nm", "Pa": "kPa", "s": "ms"}
_LAB_SPELLING = {"deg/s": "deg/s", "deg": "deg", "g": "g", "mm": "mm", "kPa": "kPa", "ms": "ms"}


@dataclass
class HeaderFile:
    """A parsed "Name :value" file: fields (first occurrence), all lines with their numbers."""

    path: Path
    fields: dict[str, str] = field(default_factory=dict)
    lines: dict[str, int] = field(default_factory=dict)
    repeated: dict[str, list[str]] = field(default_factory=dict)

    def get(self, name: str) -> str | None:
        v = self.fields.get(name)
        return None if v is None or v.strip().upper() in (NOVALUE, "") else v.strip()

    def where(self, name: str) -> str:
        line = self.lines.get(name)
        return f"{self.path}: line {line}" if line else f"{self.path}"

    def number(self, name: str, what: str | None = None, required: bool = True) -> float | None:
        v = self.get(name)
        if v is None:
            if required:
                raise FileFormatError(f"{self.path}: missing {what or name!r} ({name} is absent or NOVALUE)")
            return None
        try:
            return float(v)
        except ValueError:
            raise FileFormatError(f"{self.where(name)}: {name} {v!r} is not a number") from None


def _read_text(path: Path) -> list[str]:
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("iso-8859-1")
    return text.splitlines()


def _split_field(line: str) -> tuple[str, str] | None:
    if ":" not in line:
        return None
    name, value = line.split(":", 1)
    return name.strip(), value.strip()


def parse_header_file(path: Path, lines: list[str] | None = None) -> HeaderFile:
    """Parse a test file or channel list (every non-empty line is "Name :value")."""
    lines = _read_text(path) if lines is None else lines
    hf = HeaderFile(path)
    for i, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        kv = _split_field(line)
        if kv is None:
            raise FileFormatError(f"{path}: line {i}: expected 'Name :value', got {line.strip()[:60]!r}")
        name, value = kv
        if name in hf.fields:
            hf.repeated.setdefault(name, [hf.fields[name]]).append(value)
            continue
        hf.fields[name] = value
        hf.lines[name] = i
    return hf


@dataclass
class ChannelFile:
    """One parsed channel file: header, code, SI values, time base."""

    path: Path
    header: HeaderFile
    code: str
    unit: str          # unit as written in the file
    si_unit: str
    values: np.ndarray  # SI
    t0: float
    dt: float


def _astropy_spelling(unit: str) -> str:
    """'N m' -> 'N*m', 'm / s2' -> 'm/s^2': the unit strings pyisomme (astropy) writes."""
    u = re.sub(r"\s*/\s*", "/", unit.strip())
    u = re.sub(r"\s+", "*", u)
    return re.sub(r"(?<=[A-Za-z])(\d)$", r"^\1", u)


def _parse_unit(unit: str | None, where: str, code: str) -> tuple[float, str]:
    if unit is None:
        raise UnitError(f"{where}: channel {code} has no Unit")
    for spelled in dict.fromkeys((unit.strip(), _astropy_spelling(unit))):
        key = _UNIT_ALIASES.get(spelled.lower(), _UNIT_ALIASES.get(spelled, spelled))
        try:
            factor_arr, si = to_si(np.ones(1), key)
        except UnitError:
            continue
        return float(factor_arr[0]), si
    raise UnitError(f"{where}: channel {code}: unknown unit {unit!r}")


def read_channel_file(path) -> ChannelFile:
    """Read one ISO-MME channel file (header, then one value per line)."""
    path = Path(path)
    lines = _read_text(path)
    start = None
    for i, line in enumerate(lines):
        s = line.strip()
        if s and ":" not in s:
            start = i
            break
    header = parse_header_file(path, lines[:start] if start is not None else lines)
    code = header.get("Channel code")
    if code is None:
        raise FileFormatError(f"{path}: no 'Channel code' in the header")
    try:
        parsed = ChannelCode.parse(code)
    except ChannelError as exc:
        raise ChannelError(f"{header.where('Channel code')}: unknown channel code {code!r} ({exc})") from None
    t0 = header.number("Time of first sample", "time base: Time of first sample")
    dt = header.number("Sampling interval", "time base: Sampling interval")
    if not (math.isfinite(dt) and dt > 0) or not math.isfinite(t0):
        raise SampleRateError(f"{header.where('Sampling interval')}: channel {code}: sampling interval {dt!r} s "
                              f"and first sample {t0!r} s do not make a time base")
    n_decl = header.number("Number of samples")
    if n_decl != int(n_decl) or n_decl < 2:
        raise FileFormatError(f"{header.where('Number of samples')}: Number of samples {n_decl!r} is not a count >= 2")
    n_decl = int(n_decl)
    body = lines[start:] if start is not None else []
    while body and not body[-1].strip():
        body.pop()
    first_line = (start or len(lines)) + 1
    if len(body) != n_decl:
        raise FileFormatError(
            f"{path}: header ({header.where('Number of samples').split(': ', 1)[-1]}) declares {n_decl} samples, "
            f"the file holds {len(body)} value lines (lines {first_line}-{first_line + len(body) - 1})"
            + ("; truncated?" if len(body) < n_decl else ""))
    try:
        raw = np.array(body, dtype=np.float64)
    except ValueError:
        for j, s in enumerate(body):
            try:
                float(s)
            except ValueError:
                raise FileFormatError(f"{path}: line {first_line + j}: value {s.strip()[:40]!r} is not a number "
                                      f"(channel {code})") from None
        raise
    bad = ~np.isfinite(raw)
    if bad.any():
        j = int(np.argmax(bad))
        raise FileFormatError(f"{path}: line {first_line + j}: value {body[j].strip()!r} is NaN/Inf (channel {code})")
    unit = header.get("Unit")
    factor, si = _parse_unit(unit, header.where("Unit"), code)
    if parsed.si_unit is not None and parsed.si_unit != si:
        raise UnitError(f"{header.where('Unit')}: channel {code} is dimension {parsed.dimension} "
                        f"({parsed.si_unit}) but its unit {unit!r} is {si}")
    values = raw if factor == 1.0 else raw * factor
    return ChannelFile(path, header, code, unit, si, values, float(t0), float(dt))


def _find(folder: Path, pattern: str) -> list[Path]:
    rx = re.compile(pattern, re.IGNORECASE)
    out = []
    for sub in (folder, *[p for p in folder.iterdir() if p.is_dir() and p.name.lower() == "channel"]):
        out += [p for p in sub.iterdir() if p.is_file() and rx.search(p.name)]
    return sorted(out)


def read_isomme(folder, name: str | None = None) -> TestRecord:
    """Read an ISO-MME test folder, or a ``.zip`` container of one, into a :class:`TestRecord`
    (SI units)."""
    folder = Path(folder)
    if folder.is_file() and (folder.suffix.lower() == ".zip" or zipfile.is_zipfile(folder)):
        return _read_zip(folder, name)
    if not folder.is_dir():
        raise FileFormatError(f"{folder}: not an ISO-MME test folder (no such directory)")
    mme_files = _find(folder, r"\.mme$")
    chn_files = _find(folder, r"\.chn$")
    if len(mme_files) > 1 or len(chn_files) > 1:
        raise FileFormatError(f"{folder}: several test files / channel lists "
                              f"({', '.join(p.name for p in mme_files + chn_files)}); give one test folder")
    test = parse_header_file(mme_files[0]) if mme_files else None
    chn = parse_header_file(chn_files[0]) if chn_files else None
    channel_files = [p for p in _find(folder, r"\.\d{3}$")]
    if chn_files:
        stem = chn_files[0].stem.lower()
        channel_files = [p for p in channel_files if p.stem.lower() == stem]
    if not channel_files:
        raise FileFormatError(f"{folder}: no channel files (<test>.001 ...)")
    listed = _listed_channels(chn) if chn is not None else {}
    channels = [read_channel_file(p) for p in channel_files]
    for cf in channels:
        # the file number normally is the list index; reduced test folders (the real sample's
        # test.001 holds list entry 079) keep the code, so the code is what must be listed
        if listed and cf.code not in listed.values():
            raise ChannelError(f"{cf.header.where('Channel code')}: channel code {cf.code} is not in the "
                               f"channel list {chn.path}")
    ref = channels[0]
    n = ref.values.size
    for cf in channels[1:]:
        if not math.isclose(cf.dt, ref.dt, rel_tol=1e-9):
            raise SampleRateError(f"mixed sample rates: {cf.path.name} (channel {cf.code}) samples at {cf.dt!r} s, "
                                  f"{ref.path.name} (channel {ref.code}) at {ref.dt!r} s; resample before import")
        if cf.values.size != n or not math.isclose(cf.t0, ref.t0, rel_tol=0, abs_tol=ref.dt * 1e-6):
            raise SampleRateError(f"{cf.path.name} (channel {cf.code}): {cf.values.size} samples from {cf.t0!r} s, "
                                  f"{ref.path.name} (channel {ref.code}): {n} samples from {ref.t0!r} s; "
                                  "channels must share one time base")
    codes = [cf.code for cf in channels]
    dupes = sorted({c for c in codes if codes.count(c) > 1})
    if dupes:
        raise ChannelError(f"{folder}: channel codes in several files: {', '.join(dupes)}")
    t = ref.t0 + np.arange(n) * ref.dt
    meta = _metadata_from(test, chn, channels, listed, folder)
    record = TestRecord(name or meta.get("name") or folder.name, t, metadata=meta["metadata"])
    for cf in channels:
        record.add(cf.code, cf.values, cf.si_unit)
    return record


def _listed_channels(chn: HeaderFile) -> dict[int, str]:
    """Channel number -> code of a channel list (.chn), each code checked, the count as declared."""
    listed: dict[int, str] = {}
    for key, value in chn.fields.items():
        m = re.fullmatch(r"Name of channel (\d+)", key)
        if m:
            code = value.split()[0] if value.split() else ""
            try:
                ChannelCode.parse(code)
            except ChannelError as exc:
                raise ChannelError(f"{chn.where(key)}: unknown channel code {code!r} ({exc})") from None
            listed[int(m.group(1))] = code
    declared = chn.number("Number of channels", required=False)
    if declared is not None and int(declared) != len(listed):
        raise FileFormatError(f"{chn.where('Number of channels')}: declares {int(declared)} channels, "
                              f"lists {len(listed)}")
    return listed


def _zip_members(archive: Path, zf: zipfile.ZipFile) -> list[zipfile.ZipInfo]:
    members = zf.infolist()
    for m in members:
        parts = Path(m.filename.replace("\\", "/")).parts
        if m.filename.startswith(("/", "\\")) or ".." in parts or (parts and ":" in parts[0]):
            raise FileFormatError(f"{archive}: unsafe member name {m.filename!r} (absolute or leaving the archive)")
    return [m for m in members if not m.is_dir()]


def _zip_test_folder(archive: Path, files: list[zipfile.ZipInfo]) -> str:
    """The folder inside the archive that holds its one test: where the test file (.mme) is, else
    the channel list (.chn), else the channel files (.001 ...)."""
    for pattern in (r"\.mme$", r"\.chn$", r"\.\d{3}$"):
        tests = sorted({str(Path(m.filename).parent) for m in files if re.search(pattern, m.filename, re.I)})
        if len(tests) > 1:
            raise FileFormatError(f"{archive}: the archive holds {len(tests)} ISO-MME tests "
                                  f"({', '.join(tests)}); give one test per archive")
        if tests:
            return tests[0]
    raise FileFormatError(f"{archive}: the archive holds no ISO-MME test (.mme, .chn or channel files)")


def _read_zip(archive: Path, name: str | None) -> TestRecord:
    """The one ISO-MME test inside ``archive``, extracted to a temporary folder and read; errors
    name the archive and the member (``archive.zip!folder/file``), never the temporary folder."""
    import tempfile

    damaged = (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, zlib.error, NotImplementedError)
    try:
        zf = zipfile.ZipFile(archive)
    except damaged as exc:
        raise FileFormatError(f"{archive}: damaged or unreadable zip archive ({type(exc).__name__}: {exc})") from None
    with zf, tempfile.TemporaryDirectory(prefix="thor_twin_isomme_") as tmp:
        files = _zip_members(archive, zf)
        inner = _zip_test_folder(archive, files)
        try:
            zf.extractall(tmp, members=files)
        except damaged as exc:
            raise FileFormatError(f"{archive}: damaged zip archive ({type(exc).__name__}: {exc})") from None
        folder = Path(tmp) / inner
        where = f"{archive}!{inner}" if inner != "." else f"{archive}!"
        try:
            record = read_isomme(folder, name=name)
        except (FileFormatError, ChannelError, UnitError, SampleRateError) as exc:
            raise type(exc)(str(exc).replace(str(folder), where)) from None
        if record.name == Path(tmp).name:  # test at the archive's top, without a test number
            record = dataclasses.replace(record, name=archive.stem)
    info = record.metadata.setdefault("isomme", {})
    info["folder"] = where
    info["container"] = str(archive)
    return record


def _metadata_from(test, chn, channels, listed, folder) -> dict:
    stored = None
    if test is not None:
        for comment in [test.fields.get("Comments", "")] + test.repeated.get("Comments", []):
            if comment.startswith("thor_twin-metadata-json "):
                try:
                    stored = json.loads(comment.split(" ", 1)[1])
                except json.JSONDecodeError as exc:
                    raise FileFormatError(f"{test.where('Comments')}: thor_twin metadata is not valid JSON ({exc})") from None
    present = {cf.code for cf in channels}
    info = {"folder": str(folder),
            "test_file": dict(test.fields) if test is not None else None,
            "channel_list": chn.path.name if chn is not None else None,
            "channels_listed_without_file": sorted(set(listed.values()) - present),
            "channel_headers": {cf.code: {"file": cf.path.name, "unit": cf.unit,
                                          **{k: v for k, v in cf.header.fields.items()
                                             if k in ("Name of the channel", "Channel frequency class",
                                                      "Pre-filter type", "Transducer type", "Data source",
                                                      "First global maximum value", "Time of maximum value",
                                                      "First global minimum value", "Time of minimum value")}}
                                for cf in channels}}
    if stored is not None:
        metadata = dict(stored)
        metadata.setdefault("isomme", info)
        return {"name": (test.get("Test number") if test else None), "metadata": metadata}
    metadata = {"source": "isomme", "synthetic": False, "isomme": info}
    if test is not None and test.get("Test number"):
        metadata["test_number"] = test.get("Test number")
    return {"name": test.get("Test number") if test else None, "metadata": metadata}


# -- writing -------------------------------------------------------------------------------------


def _line(name: str, value) -> str:
    return f"{name:<{_NAME_WIDTH}}:{value}"


def _num(x: float) -> str:
    return repr(float(x))


def _safe_name(name: str) -> str:
    s = re.sub(r"[^A-Za-z0-9_-]+", "_", name).strip("_")
    return s or "test"


def write_isomme(folder, record: TestRecord, units: str = "si", overwrite: bool = False,
                 laboratory: str = "thor_twin") -> Path:
    """Write ``record`` as an ISO-MME 1.6 test folder (through :func:`atomic_dir`)."""
    folder = Path(folder)
    if units not in ("si", "lab"):
        raise UnitError(f"{folder}: units {units!r} must be 'si' or 'lab'")
    record.check_finite()
    test_no = _safe_name(record.name)
    meta = record.metadata or {}
    synthetic = bool(meta.get("synthetic", False))
    try:
        meta_json = json.dumps(meta, default=json_default)
    except TypeError as exc:
        raise FileFormatError(f"{folder}: test {record.name}: {exc}") from None
    with atomic_dir(folder, overwrite=overwrite) as tmp:
        chdir = tmp / "Channel"
        chdir.mkdir()
        codes = record.codes
        if len(codes) > 999:
            raise ChannelError(f"{folder}: {len(codes)} channels; ISO-MME channel files number 001-999")
        test_lines = [
            _line("Data format edition number", MME_VERSION),
            _line("Laboratory name", laboratory),
            _line("Customer name", NOVALUE),
            _line("Customer test ref. number", NOVALUE),
            _line("Title", record.name),
            _line("Test number", test_no),
            _line("Type of test", f"{meta.get('rig', NOVALUE)}"
                  + (" (synthetic: thor_twin digital twin)" if synthetic else "")),
            _line("Number of test objects", 1),
            _line("Comments", "thor_twin-metadata-json " + meta_json),
        ]
        (tmp / f"{test_no}.mme").write_text("\n".join(test_lines) + "\n", encoding="utf-8")
        chn_lines = [_line("Instrumentation standard", "SAE J211 / ISO 6487"),
                     _line("Number of channels", len(codes))]
        for i, code in enumerate(codes, start=1):
            chn_lines.append(_line(f"Name of channel {i:03d}", code))
            _write_channel(chdir / f"{test_no}.{i:03d}", record, code, units)
        (chdir / f"{test_no}.chn").write_text("\n".join(chn_lines) + "\n", encoding="utf-8")
    return folder


def _write_channel(path: Path, record: TestRecord, code: str, units: str) -> None:
    ch = record.channels[code]
    parsed = ChannelCode.parse(code)
    if units == "lab":
        unit = _LAB_UNIT.get(ch.unit, ch.unit)
        values = from_si(ch.values, unit)
        spelled = _LAB_SPELLING.get(unit, _MME_SPELLING.get(si_unit_of(unit), unit))
    else:
        values = ch.values
        spelled = _MME_SPELLING.get(ch.unit, ch.unit)
    imax, imin = int(np.argmax(values)), int(np.argmin(values))
    header = [
        _line("Channel code", code),
        _line("Laboratory channel code", code),
        _line("Customer channel code", NOVALUE),
        _line("Reference channel", "implicit"),
        _line("Data source", "calculation" if record.metadata.get("synthetic") else "transducer"),
        _line("Test object number", parsed.test_object),
        _line("Name of the channel", code),
        _line("Location", code[2:12]),
        _line("Direction", parsed.direction),
        _line("Channel frequency class", parsed.cfc if parsed.cfc is not None else NOVALUE),
        _line("Unit", spelled),
        _line("Reference system", "local"),
        _line("Sampling interval", _num(record.dt)),
        _line("Bit resolution", NOVALUE),
        _line("Time of first sample", _num(record.t[0])),
        _line("Number of samples", record.t.size),
        _line("First global maximum value", _num(values[imax])),
        _line("Time of maximum value", _num(record.t[imax])),
        _line("First global minimum value", _num(values[imin])),
        _line("Time of minimum value", _num(record.t[imin])),
        _line("Dimension", parsed.dimension),
    ]
    body = "\n".join(map(repr, np.asarray(values, dtype=np.float64).tolist()))
    path.write_text("\n".join(header) + "\n" + body + "\n", encoding="utf-8")
