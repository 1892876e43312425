"""The forked helpers of simulate_many / simulate_batch hand their results back in slots of
shared memory, or as files where a result does not fit a free slot (solver/forked.py): either way
each result equals the serial run's, its arrays writable and its own."""
from __future__ import annotations

import glob
import os
import tempfile
from pathlib import Path

import numpy as np
import pytest

from thor_twin.solver import forked, simulate

RUNS = [dict(test="vdt_8g_70ms", duration=0.02, params={"pelvis_flesh.qs_scale": s})
        for s in (0.9, 0.95, 1.0, 1.05, 1.1, 1.15)]


def _leftovers():
    return set(glob.glob("/dev/shm/thor_twin_batch_*")
               + glob.glob(str(Path(tempfile.gettempdir()) / "thor_twin_batch_*")))


def _check(par):
    ser = [simulate(**r) for r in RUNS]
    for p, s in zip(par, ser):
        assert p.metadata["params"] == s.metadata["params"]
        for d_p, d_s in ((p.channels, s.channels), (p.energy, s.energy), (p.bodies, s.bodies)):
            assert d_p.keys() == d_s.keys()
            for k in d_s:
                assert np.array_equal(d_p[k], d_s[k]), k
    # writable and not shared between results (a slot is reused once copied out)
    code = next(iter(par[0].channels))
    par[0].channels[code][0] += 1.0
    assert all(np.array_equal(p.channels[code], s.channels[code])
               for p, s in zip(par[1:], ser[1:]))


@pytest.mark.skipif(not hasattr(os, "fork"), reason="forked helpers need fork")
def test_results_come_back_through_the_shared_slots(monkeypatch):
    """With a slot for every run, no helper result goes as a file: the file writer is broken
    here, so a result (or an error) written as a file would lose the run."""
    before = _leftovers()
    monkeypatch.setattr(forked, "SLOTS_PER_HELPER", len(RUNS))

    def no_files(path, payload):
        raise OSError("no result files in this test")

    monkeypatch.setattr(forked, "_write_result", no_files)
    _check(forked.forked_runs(RUNS, 2))
    assert _leftovers() == before


@pytest.mark.skipif(not hasattr(os, "fork"), reason="forked helpers need fork")
@pytest.mark.parametrize("slots, size", [(4, 1024), (0, forked.SLOT_BYTES), (1, forked.SLOT_BYTES)])
def test_results_that_find_no_slot_come_back_as_files(monkeypatch, slots, size):
    """A result larger than a slot, no slots at all, or every slot taken: the result goes as a
    file, equal all the same."""
    before = _leftovers()
    monkeypatch.setattr(forked, "SLOTS_PER_HELPER", slots)
    monkeypatch.setattr(forked, "SLOT_BYTES", size)
    _check(forked.forked_runs(RUNS, 3 if slots == 1 else 2))
    assert _leftovers() == before
