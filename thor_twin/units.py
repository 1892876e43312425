"""Units: SI on topics and in the library; g, mm and deg only at the edges (reports, ISO-MME).

One table of conversions so that no module writes its own ``* 9.80665``.
"""
from __future__ import annotations

import numpy as np

from .errors import UnitError

NS = 1_000_000_000  # nanoseconds per second: ROS time stamps (builtin_interfaces/Time, bag log times)
G0 = 9.80665  # standard gravity, m/s^2 (ISO 80000-3; SAE J211 uses the same value)
# US customary units of FAA / NASA data, exact by definition (international yard and pound
# agreement 1959; NIST SP 811 Appendix B): 1 in = 0.0254 m, 1 ft = 0.3048 m, 1 lb = 0.45359237 kg,
# 1 lbf = 1 lb x G0 = 4.4482216152605 N. Products below are the exact values to float rounding.
INCH = 0.0254
FOOT = 0.3048
LBF = 0.45359237 * G0
_IN_LBF = INCH * LBF          # 0.11298482902761668 N*m
_FT_LBF = FOOT * LBF          # 1.3558179483314003 N*m
_PSI = LBF / (INCH * INCH)    # 6894.757293168361 Pa


def _spellings(units: tuple[str, ...], value) -> dict:
    return {u: value for u in units}


# SI unit of each ISO-MME physical dimension (code characters 13-14).
SI_UNIT_OF_DIMENSION = {
    "AC": "m/s^2",   # linear acceleration
    "AA": "rad/s^2",  # angular acceleration
    "AV": "rad/s",   # angular velocity
    "AN": "rad",     # angle
    "VE": "m/s",     # velocity
    "DS": "m",       # displacement / deflection
    "DC": "m",       # chest deflection (alias used by some labs)
    "FO": "N",       # force
    "MO": "N*m",     # moment
    "PR": "Pa",      # pressure
    "TI": "s",       # time
}

# US customary units (see INCH, FOOT, LBF), accepted in any case (FAA / NASA files write IN, LBF ...)
_US = {
    **_spellings(("in", "inch"), (INCH, "m")), "ft": (FOOT, "m"),
    "in/s": (INCH, "m/s"), "ft/s": (FOOT, "m/s"), "mph": (1609.344 / 3600.0, "m/s"),
    **_spellings(("in/s^2", "in/s2"), (INCH, "m/s^2")), **_spellings(("ft/s^2", "ft/s2"), (FOOT, "m/s^2")),
    **_spellings(("in*lbf", "in-lbf", "in·lbf", "in.lbf", "lbf*in", "lbf-in", "lbf·in", "lbf.in", "in-lb", "lb-in"),
                 (_IN_LBF, "N*m")),
    **_spellings(("ft*lbf", "ft-lbf", "ft·lbf", "ft.lbf", "lbf*ft", "lbf-ft", "lbf·ft", "lbf.ft", "ft-lb", "lb-ft"),
                 (_FT_LBF, "N*m")),
    "lbf": (LBF, "N"), "psi": (_PSI, "Pa"),
}

# Factor that turns a value in the given unit into SI, and the SI unit it becomes.
_TO_SI = {
    "m/s^2": (1.0, "m/s^2"), "m/s2": (1.0, "m/s^2"), "m/s**2": (1.0, "m/s^2"),
    "g": (G0, "m/s^2"), "G": (G0, "m/s^2"),
    "rad/s^2": (1.0, "rad/s^2"), "rad/s2": (1.0, "rad/s^2"),
    "deg/s^2": (np.pi / 180.0, "rad/s^2"), "deg/s2": (np.pi / 180.0, "rad/s^2"),
    "rad/s": (1.0, "rad/s"), "deg/s": (np.pi / 180.0, "rad/s"),
    "rad": (1.0, "rad"), "deg": (np.pi / 180.0, "rad"), "°": (np.pi / 180.0, "rad"),
    "m/s": (1.0, "m/s"), "km/h": (1.0 / 3.6, "m/s"), "mm/s": (1e-3, "m/s"),
    "m": (1.0, "m"), "mm": (1e-3, "m"), "cm": (1e-2, "m"),
    "N": (1.0, "N"), "kN": (1e3, "N"),
    "N*m": (1.0, "N*m"), "Nm": (1.0, "N*m"), "N.m": (1.0, "N*m"), "N·m": (1.0, "N*m"),
    "Pa": (1.0, "Pa"), "kPa": (1e3, "Pa"), "bar": (1e5, "Pa"),
    "s": (1.0, "s"), "ms": (1e-3, "s"),
    **_US,
}
# Spellings refused with advice instead of a guess.
_AMBIGUOUS = {"lb": "'lb' is a pound-mass or a pound-force: write 'lbf' for a force",
              "lbs": "'lbs' is a pound-mass or a pound-force: write 'lbf' for a force"}

SI_UNITS = frozenset(si for _, si in _TO_SI.values())


def _lookup(unit: str) -> tuple[float, str]:
    """(factor to SI, SI unit) of ``unit``; exact spelling first, US customary units in any case
    (in, FT/S, LBF, PSI ...: FAA / NASA files write them either way)."""
    key = unit.strip() if isinstance(unit, str) else unit
    try:
        return _TO_SI[key]
    except (KeyError, TypeError):
        pass
    low = key.lower() if isinstance(key, str) else None
    if low in _AMBIGUOUS:
        raise UnitError(f"ambiguous unit {unit!r}: {_AMBIGUOUS[low]}")
    if low in _US:
        return _US[low]
    raise UnitError(f"unknown unit {unit!r}; known: {sorted(_TO_SI)}")


def to_si(values, unit: str):
    """Convert ``values`` given in ``unit`` to SI; returns (array, si_unit)."""
    factor, si = _lookup(unit)
    return np.asarray(values, dtype=np.float64) * factor, si


def from_si(values, unit: str):
    """Convert SI ``values`` into ``unit`` (e.g. m/s^2 -> g for a report)."""
    factor, _ = _lookup(unit)
    return np.asarray(values, dtype=np.float64) / factor


def si_unit_of(unit: str) -> str:
    """The SI unit that ``unit`` converts to."""
    return _lookup(unit)[1]
