"""The metric names have one home (thor_twin.metrics.METRICS, re-exported as rating.METRICS):
every command's --metric offers exactly those, and the library refuses any other."""
from __future__ import annotations

import argparse

import pytest

from thor_twin.cli import build_parser
from thor_twin.errors import UnknownNameError
from thor_twin.metrics import METRICS


def _metric_choices(parser: argparse.ArgumentParser) -> dict[str, tuple]:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    out = {}
    for name, p in sub.choices.items():
        for a in p._actions:
            if "--metric" in a.option_strings:
                out[name] = a.choices
    return out


def test_every_metric_option_offers_the_metrics():
    from thor_twin import rating

    assert rating.METRICS is METRICS
    choices = _metric_choices(build_parser())
    assert set(choices) == {"rate", "replay", "diagnose", "calibrate"}
    assert all(tuple(c) == METRICS for c in choices.values()), choices


def test_unknown_metric_is_refused(capsys):
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["replay", "some_bag", "--metric", "corra"])
    assert exc.value.code == 2 and "invalid choice: 'corra'" in capsys.readouterr().err
    from thor_twin.calibration.objective import ReplayObjective
    from thor_twin.rating import rate_tests

    with pytest.raises(UnknownNameError, match=r"unknown metric 'corra' \(known: iso18571, cora\)"):
        rate_tests(None, None, metric="corra")
    with pytest.raises(UnknownNameError, match="unknown metric 'corra'"):
        ReplayObjective([object()], metric="corra")
