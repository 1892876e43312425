"""The sled input of a test: the nominal pulse of a matrix test or the sled channels of a
recorded one."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import BagError
from ..io import bag as bagio

# ---------------------------------------------------------------------------------------------
# the sled input of a test


def load_sled_input(test: str = "", source: str = "", rate_hz: float = 10_000.0):
    """The test and its sled channels: the nominal pulse of the matrix test ``test`` (the
    matrix default when empty), or the sled channel of a recorded test ``source`` (a test bag). Returns
    ``(TestSpec, t, {code: values}, source_doc)``."""
    from ..pulses import default_test_name, get_test, sled_input

    if not source:
        spec = get_test(test or default_test_name())
        t, sled = sled_input(spec, rate_hz)
        return spec, t, sled, {"kind": "matrix", "test": spec.name}
    return sled_input_of(read_recorded_test(source), source, test)


def sled_input_of(record, source, test: str = ""):
    """:func:`load_sled_input` for a recorded test already read (``record``, from the bag
    ``source``): the test (``test``, else the record's metadata) and its sled channels."""
    from ..pulses import spec_of_record
    from ..rig_inputs import SLED_X, SLED_Z

    found = {code: record.find(code) for code in (SLED_X, SLED_Z)}
    if not any(found.values()):
        raise BagError(f"{source}: no sled channel ({SLED_X} or {SLED_Z}) in the recorded test")
    spec = spec_of_record(record, test)
    sled = {code: (ch.values.copy() if ch is not None else np.zeros(record.t.size)) for code, ch in found.items()}
    return spec, record.t.copy(), sled, {"kind": "recorded", "path": str(source),
                                          "channels": {c: ch.code for c, ch in found.items() if ch}}


def read_recorded_test(source):
    """A recorded test (a rosbag2 test bag; BagError naming the path when it is not one)."""
    return bagio.read_test_bag(Path(source))
