"""The names of the objective rating metrics, in one place.

``thor_twin.rating`` re-exports them as ``rating.METRICS`` (the public name). They live in this
leaf module, which imports only the errors, so that the command line can offer them as ``--metric``
choices without importing the rating itself (numba and scipy: seconds), which would make
``thor-twin --help`` slow.
"""
from __future__ import annotations

from .errors import UnknownNameError

# ISO/TS 18571:2014 and CORA (docs/RATING.md); the first is the default of rate / replay / diagnose.
METRICS = ("iso18571", "cora")


def check_metric(metric: str) -> str:
    """``metric`` when it is one of METRICS, else an UnknownNameError naming the known ones."""
    if metric not in METRICS:
        raise UnknownNameError(f"unknown metric {metric!r} (known: {', '.join(METRICS)})")
    return metric
