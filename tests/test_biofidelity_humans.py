"""The scale of the ISO 9790 target (issue 13, docs/NBDL_WORKED_EXAMPLE.md section 0e): the rating
the twin is held to, applied to the NBDL volunteers themselves. Each volunteer run, rated exactly as a
twin run is (thor_twin.rating.biofidelity, default coverage, the point-wise k = 1 SD corridor of the
six head channels), against corridors of other volunteers."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import shared_data
from thor_twin.biofidelity import CORRIDOR_K, CORRIDOR_METHOD
from thor_twin.io.nbdl import read_nbdl
from thor_twin.rating import biofidelity as iso9790
from thor_twin.rating import characteristic_corridor
from thor_twin.rating.corridors import ACCEPTABLE

HEAD = ("11HEAD0000HMACX0", "11HEAD0000HMACZ0", "11HEAD0000HMAAY0",
        "11HEAD0000HMDSX0", "11HEAD0000HMDSZ0", "11HEAD0000HMANY0")
VALIDATION = ("1636", "1638", "1641")   # tests/benchmarks/bench_neck.py VALIDATION_RUNS


@pytest.fixture(scope="module")
def runs():
    return read_nbdl(shared_data("nbdl_15g_frontal"))


def _rate(rec, pool):
    cors = {c: characteristic_corridor([(r.t, r.values(c)) for r in pool], k=CORRIDOR_K, method=CORRIDOR_METHOD)
            for c in HEAD}
    return iso9790(cors, {c: (rec.t, rec.values(c)) for c in HEAD})


def test_volunteers_score_below_acceptable_against_each_other(runs):
    """Leave-one-out (each run against the other six) the volunteers average 0.95 / 10 and none
    reaches ACCEPTABLE (2.6); no channel of any run lies wholly inside the 1 SD corridor (no 10).
    Against the three validation runs' corridor, the one the twin's validation figure uses, every
    calibration volunteer scores 0. A corridor that contains the run itself lifts the mean to 3.1: the
    test can fail either way (a rating that counted a run inside when most of it is, or a corridor
    built with the rated run in it)."""
    loo = [_rate(r, [o for o in runs if o is not r]) for r in runs]
    assert all(res.rating < ACCEPTABLE for res in loo), [res.rating for res in loo]
    assert 0.5 < np.mean([res.rating for res in loo]) < 1.5
    assert not any(ch.rating == 10.0 for res in loo for ch in res.channels.values())
    val = [r for r in runs if r.metadata["run"] in VALIDATION]
    cal = [r for r in runs if r.metadata["run"] not in VALIDATION]
    assert len(val) == 3 and len(cal) == 4
    assert all(_rate(r, val).rating == 0.0 for r in cal)
    with_self = np.mean([_rate(r, runs).rating for r in runs])
    assert with_self > ACCEPTABLE, with_self
