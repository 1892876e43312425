"""The dummy as visualization_msgs/MarkerArray (RViz / Foxglove) in the display frame ``sled``
(x forward, y left, z up; the SAE J211 sled axes are the frame ``sled_j211``).

``bodies``: segment name -> (x, z, theta) in m / rad as :func:`thor_twin.solver.outputs.
body_tracks` gives them: sled frame, x forward, z up, theta counter-clockwise seen from the
dummy's right (a rotation about -y in a right-handed x-forward, y-left, z-up frame, as RViz has).

With ``geometry`` (:func:`thor_twin.solver.geometry.describe`, ``SolverSession.geometry()``) the
markers are the seated silhouette of :func:`thor_twin.display.marker_arrays` — the same
messages ``thor-twin simulate`` writes into its bags and the drawing of ``thor-twin animate``;
without it, a sphere at each body position and a line through them. The library builds the
messages with the rosbags typestore; here they become rclpy messages through their CDR bytes
(the same bytes on the wire).
"""
from __future__ import annotations

import numpy as np
from rclpy.serialization import deserialize_message
from visualization_msgs.msg import MarkerArray

from thor_twin.display import DISPLAY_FRAME, MarkerPainter, body_markers, serialize

_painter: list = []   # [(geometry, frame, MarkerPainter)]: the session's geometry is one object


def painter(geometry: dict, frame: str = DISPLAY_FRAME) -> MarkerPainter:
    """The MarkerPainter of ``geometry`` (built once per session geometry: ~0.2 s the first
    time, so the solver node builds it while it starts, not in the test's first block)."""
    if not _painter or _painter[0][0] is not geometry or _painter[0][1] != frame:
        _painter[:] = [(geometry, frame, MarkerPainter(geometry, frame))]
    return _painter[0][2]


def segment_marker_cdr(bodies: dict, stamp_ns: int, frame: str = DISPLAY_FRAME, geometry: dict | None = None) -> bytes:
    """The MarkerArray of ``segment_markers`` as its CDR bytes (what a publisher sends as they
    are: no rclpy message is built, ~5 of its ~9 ms)."""
    if geometry is None:
        msg = body_markers(bodies, stamp_ns, frame)
    else:
        tracks = {n: np.asarray(v, dtype=float)[None, :3] for n, v in bodies.items()}
        msg = painter(geometry, frame).arrays(tracks, [stamp_ns])[0]
    return bytes(serialize(msg))


def segment_markers(bodies: dict, stamp_ns: int, frame: str = DISPLAY_FRAME, geometry: dict | None = None) -> MarkerArray:
    return deserialize_message(segment_marker_cdr(bodies, stamp_ns, frame, geometry), MarkerArray)
