"""The rig input channels: what drives the dummy on each rig, one table for the whole library.

A leaf module (imports nothing of thor_twin), so that the pulses, the file readers, the solver
and the diagnosis can all name the rig axes without importing each other.

- Sled rigs (hia, vdt, drop_tower, landing, neck_pendulum): the sled acceleration along the SAE
  J211 sled axes, ``SLED_X`` (forward) and ``SLED_Z`` (down), m/s^2.
- Head-neck rig (nbdl): the prescribed motion of the T1 vertebra, x and z displacement and the
  rotation about y (``T1_MOTION_KEYS``, match keys: any test-object type, any filter class).
"""
from __future__ import annotations

SLED_X = "10SLED000000ACX0"
SLED_Z = "10SLED000000ACZ0"
SLED_AXES = (SLED_X, SLED_Z)
# Anything above this is not a sled pulse (drop-tower peaks of the matrix are <= 30 g): the
# plausibility bound of a nominal or measured sled input, in g.
MAX_PEAK_G = 200.0

# T1 motion as ISO-MME match keys (ChannelCode.match_key: object type and filter class '?').
T1_MOTION_KEYS = ("11SPIN0100??DSX?", "11SPIN0100??DSZ?", "11SPIN0100??ANY?")


def t1_motion_codes(test_object: str = "TH") -> tuple[str, ...]:
    """The raw (filter class 0) T1 motion codes of a test object: ``TH`` the THOR twin, ``HM``
    a human volunteer (the NBDL runs)."""
    return tuple(key[:10] + test_object + key[12:15] + "0" for key in T1_MOTION_KEYS)


T1_MOTION = t1_motion_codes("TH")
