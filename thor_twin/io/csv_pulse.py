"""A measured sled pulse from a CSV file: two columns, time and acceleration, units declared.

Accepted: comma, semicolon, tab or whitespace separated; optional header lines (any line before
the first numeric row), whose column names may declare units (``time [ms]``, ``t_s``,
``accel (g)``, ``a_m/s^2``). The time unit must be declared, in the header or by the caller
(``time_unit``); the acceleration unit is the caller's ``unit`` (default g) and must agree with a
unit in the header. Sampling must be uniform; NaN, text in the data and absurd peaks are refused
naming the file and line. Values are returned in SI: ``(t_s, accel_m_s2)``.

The convention is that of :func:`thor_twin.pulses.sled_input` for shape ``measured``: the file
holds the pulse *magnitude* (>= 0 for a deceleration into the seat); the sign along the rig
axis is applied when the sled channels are built (:func:`pulse_record`).
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import FileFormatError, InputDataError, UnitError
from ..rig_inputs import MAX_PEAK_G, SLED_X, SLED_Z
from ..testdata import TestRecord, check_uniform
from ..units import G0, si_unit_of, to_si

_SPLIT = re.compile(r"[,;\t ]+")
_TIME_UNITS = {"s": "s", "sec": "s", "secs": "s", "second": "s", "seconds": "s", "ms": "ms", "msec": "ms",
               "millisecond": "ms", "milliseconds": "ms"}
_UNIT_IN_NAME = re.compile(r"[\[(]\s*([^\])]+?)\s*[\])]|_([A-Za-z/^*0-9]+)$")


def _cells(line: str) -> list[str]:
    return [c for c in _SPLIT.split(line.strip()) if c != ""]


def _is_numeric_row(cells: list[str]) -> bool:
    try:
        [float(c) for c in cells]
    except ValueError:
        return False
    return len(cells) >= 2


def _unit_of(name: str, known) -> str | None:
    """The unit a column name declares: ``name [unit]`` / ``name (unit)`` always, a ``name_unit``
    suffix only when it is a known unit (``sled_accel`` declares nothing)."""
    m = _UNIT_IN_NAME.search(name.strip())
    if not m:
        return None
    if m.group(1):
        return m.group(1).strip()
    return m.group(2) if known(m.group(2)) else None


def _is_time_unit(u: str) -> bool:
    return u.lower() in _TIME_UNITS


def _is_unit(u: str) -> bool:
    try:
        si_unit_of(u)
    except UnitError:
        return False
    return True


def read_pulse_csv(path, unit: str = "g", time_unit: str | None = None, column: int = 1):
    """(t in s, acceleration in m/s^2) of a measured pulse CSV (see the module docstring)."""
    path = Path(path)
    if not path.is_file():
        raise FileFormatError(f"{path}: no such CSV file")
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    start = next((i for i, line in enumerate(lines) if line.strip() and _is_numeric_row(_cells(line))), None)
    if start is None:
        raise FileFormatError(f"{path}: no numeric data rows (time, acceleration)")
    header = [c.strip() for c in re.split(r"[,;\t]", lines[start - 1])] if start > 0 else []
    if len(header) == 1 and header[0]:
        header = _cells(lines[start - 1])
    if header:
        time_unit = _header_units(header, column, unit, time_unit, f"{path}: line {start}")
    if time_unit is None:
        raise UnitError(f"{path}: the time unit is not declared: name the column 'time [s]' or 'time [ms]', "
                        "or pass time_unit (--time-unit)")
    t_key = _TIME_UNITS.get(time_unit.lower())
    if t_key is None:
        raise UnitError(f"{path}: unknown time unit {time_unit!r} (s or ms)")
    if si_unit_of(unit) != "m/s^2":
        raise UnitError(f"{path}: acceleration unit {unit!r} is not an acceleration")
    rows = _data_rows(lines, start, column, path)
    line_no = np.array([r[0] for r in rows])
    t, _ = to_si(np.array([r[1] for r in rows]), t_key)
    a, _ = to_si(np.array([r[2] for r in rows]), unit)
    try:
        check_uniform(t, what=str(path))
    except InputDataError as exc:
        m = re.search(r"sample (\d+)", str(exc))
        where = f" (line {line_no[int(m.group(1))]})" if m else ""
        raise type(exc)(f"{exc}{where}") from None
    peak = float(np.max(np.abs(a)))
    if peak > MAX_PEAK_G * G0:
        i = int(np.argmax(np.abs(a)))
        raise InputDataError(f"{path}: line {line_no[i]}: pulse peak {peak / G0:.1f} g is absurd (> {MAX_PEAK_G} g); "
                             f"wrong unit ({unit})?")
    return t, a


def _header_units(header: list[str], column: int, unit: str, time_unit: str | None, where: str) -> str | None:
    """The time unit after checking the units the header declares against the caller's
    (``where``: file and line, for the errors)."""
    if len(header) <= column:
        raise FileFormatError(f"{where}: header {header} has no column {column}")
    t_decl = _unit_of(header[0], _is_time_unit)
    if t_decl is not None:
        t_decl = _TIME_UNITS.get(t_decl.lower())
        if t_decl is None:
            raise UnitError(f"{where}: time column {header[0]!r}: unknown time unit")
        if time_unit is not None and _TIME_UNITS.get(time_unit.lower()) != t_decl:
            raise UnitError(f"{where}: header declares time in {t_decl}, caller in {time_unit}")
        time_unit = t_decl
    a_decl = _unit_of(header[column], _is_unit)
    if a_decl is not None:
        try:
            same = si_unit_of(a_decl) == si_unit_of(unit) and to_si(1.0, a_decl)[0] == to_si(1.0, unit)[0]
        except UnitError:
            raise UnitError(f"{where}: acceleration column {header[column]!r}: unknown unit "
                            f"{a_decl!r}") from None
        if not same:
            raise UnitError(f"{where}: header declares the acceleration in {a_decl}, "
                            f"the caller in {unit}; declare one unit")
    return time_unit


def _data_rows(lines: list[str], start: int, column: int, path: Path) -> list[tuple]:
    """(line number, time, value of ``column``) of the data rows from line index ``start``:
    the same width on every row, numbers only, finite, at least two."""
    rows = []
    width = None
    for i in range(start, len(lines)):
        cells = _cells(lines[i])
        if not cells:
            continue
        if width is None:
            width = len(cells)
        if len(cells) != width:
            raise FileFormatError(f"{path}: line {i + 1}: {len(cells)} columns, the data have {width}")
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            raise FileFormatError(f"{path}: line {i + 1}: not a number in {lines[i].strip()[:60]!r}") from None
        if any(v != v or v in (float("inf"), float("-inf")) for v in vals):
            raise InputDataError(f"{path}: line {i + 1}: NaN/Inf in {lines[i].strip()[:60]!r}")
        rows.append((i + 1, vals[0], vals[column] if column < len(vals) else None))
    if width is not None and column >= width:
        raise FileFormatError(f"{path}: line {start + 1}: no column {column} (the data have {width})")
    if len(rows) < 2:
        raise InputDataError(f"{path}: need at least 2 samples, got {len(rows)}")
    return rows


def pulse_record(t: np.ndarray, accel: np.ndarray, axis: str = "x", signed: bool = False, name: str = "pulse",
                 source: str = "", rig: str | None = None) -> TestRecord:
    """A TestRecord holding the two sled channels of a measured pulse (J211 signs: the magnitude
    is applied as ``-a`` along the rig axis, as :func:`thor_twin.pulses.sled_input` does)."""

    if axis not in ("x", "z"):
        raise InputDataError(f"pulse axis {axis!r} must be x or z")
    along = np.asarray(accel, dtype=np.float64) if signed else -np.asarray(accel, dtype=np.float64)
    zero = np.zeros_like(along)
    rec = TestRecord(name, t, metadata={"source": "csv", "synthetic": False, "rig": rig or ("hia" if axis == "x" else "vdt"),
                                        "input_channels": [SLED_X, SLED_Z], "pulse_file": source,
                                        "pulse_axis": axis, "pulse_signed_in_file": signed})
    rec.add(SLED_X, along if axis == "x" else zero, "m/s^2")
    rec.add(SLED_Z, along if axis == "z" else zero, "m/s^2")
    return rec
