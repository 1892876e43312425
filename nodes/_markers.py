"""The dummy's segments as visualization_msgs/MarkerArray (RViz / Foxglove), in the sled frame.

``bodies``: segment name -> (x, z, theta) in m / rad as :func:`thor_twin.solver.outputs.
body_tracks` gives them: sled frame, x forward, z up, theta counter-clockwise seen from the
dummy's right (a rotation about -y in a right-handed x-forward, y-left, z-up frame, as RViz has).

With ``geometry`` (:func:`thor_twin.solver.geometry.describe`, ``SolverSession.geometry()``) the
segments are drawn as their outlines, the neck line and the belts — the same drawing as
``thor-twin animate`` (:func:`thor_twin.solver.geometry.drawing`) — beside a sphere at each body
position; without it, spheres and a line through the body positions.
"""
from __future__ import annotations

import math

import numpy as np
from geometry_msgs.msg import Point
from visualization_msgs.msg import Marker, MarkerArray

SEGMENT_RADIUS_M = 0.04
OUTLINE_WIDTH_M = 0.006
NECK_WIDTH_M = 0.015
BELT_WIDTH_M = 0.008


def _marker(frame, sec, nsec, ns, mid, kind, rgba):
    m = Marker()
    m.header.frame_id = frame
    m.header.stamp.sec, m.header.stamp.nanosec = sec, nsec
    m.ns, m.id, m.type, m.action = ns, mid, kind, Marker.ADD
    m.pose.orientation.w = 1.0
    m.color.r, m.color.g, m.color.b, m.color.a = rgba
    return m


def _strip(frame, sec, nsec, ns, mid, xz, width, rgba, closed=False):
    m = _marker(frame, sec, nsec, ns, mid, Marker.LINE_STRIP, rgba)
    m.scale.x = width
    pts = [Point(x=float(x), z=float(z)) for x, z in xz]
    m.points = pts + pts[:1] if closed else pts
    return m


def segment_markers(bodies: dict, stamp_ns: int, frame: str = "sled", geometry: dict | None = None) -> MarkerArray:
    sec, nsec = divmod(int(stamp_ns), 1_000_000_000)
    out = MarkerArray()
    names = list(bodies)
    for i, name in enumerate(names):
        x, z, pitch = (float(v) for v in bodies[name][:3])
        m = _marker(frame, sec, nsec, name, i, Marker.SPHERE, (0.9, 0.6, 0.1, 1.0))
        m.pose.position.x, m.pose.position.z = x, z
        m.pose.orientation.y, m.pose.orientation.w = math.sin(-pitch / 2), math.cos(-pitch / 2)
        m.scale.x = m.scale.y = m.scale.z = 2 * SEGMENT_RADIUS_M
        out.markers.append(m)
    mid = len(names)
    if geometry is None:
        chain = _strip(frame, sec, nsec, "chain", mid, [(bodies[n][0], bodies[n][1]) for n in names],
                       0.01, (1.0, 1.0, 1.0, 1.0))
        out.markers.append(chain)
        return out
    from thor_twin.solver.geometry import NECK_PREFIX, drawing

    drawn = drawing(geometry, {n: np.asarray(v, dtype=float)[None, :3] for n, v in bodies.items()})
    for name, xz in drawn["segments"].items():
        out.markers.append(_strip(frame, sec, nsec, f"outline/{name}", mid, xz[0], OUTLINE_WIDTH_M,
                                  (0.2, 0.4, 0.8, 1.0), closed=True))
        mid += 1
    if drawn["neck"].shape[1]:
        out.markers.append(_strip(frame, sec, nsec, "neck", mid, drawn["neck"][0], NECK_WIDTH_M,
                                  (0.3, 0.3, 0.3, 1.0)))
        mid += 1
    for name, xz in drawn["belts"].items():
        if name.startswith(NECK_PREFIX):   # the neck cables run inside the neck line
            continue
        out.markers.append(_strip(frame, sec, nsec, f"belt/{name}", mid, xz[0], BELT_WIDTH_M,
                                  (0.55, 0.0, 0.0, 1.0)))
        mid += 1
    return out
