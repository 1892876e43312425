"""What a viewer (Foxglove, RViz) shows of a test: the dummy as ``visualization_msgs/MarkerArray``
on ``/twin/markers`` and the static transform between the display frame and the SAE J211 sled
axes on ``/tf_static`` (``tf2_msgs/TFMessage``), built with the rosbags typestore (no rclpy), so
that ``thor-twin simulate``, the reference library and the solver node write the same messages.

Frames

- ``sled`` (:data:`DISPLAY_FRAME`): the display frame, REP 103 axes: x forward, y to the dummy's
  left, z up. The solver's sagittal plane is its x-z plane; the markers are in it.
- ``sled_j211`` (:data:`J211_FRAME`): the SAE J211 sled axes of the sled accelerometer
  channels (x forward, y right, z down): the display frame turned 180 deg about x. The static
  transform ``sled`` -> ``sled_j211`` says so; the body sensor frames (``thor_head`` ...) move
  with their bodies and have no transform here.

Markers (one MarkerArray per display frame, every marker re-sent each time with the same ns/id):
each body shape (:func:`thor_twin.solver.geometry.describe`) as a filled ``TRIANGLE_LIST`` and its
outline as a ``LINE_STRIP``, both in body-local coordinates with the body's pose (so the points
are the same bytes in every frame and compress to almost nothing in the MCAP chunks); the neck
and the harness belts as ``LINE_STRIP`` in the display frame; the joints as a ``SPHERE_LIST``; the
seat and sled frame as static ``TRIANGLE_LIST``. The shapes lie in planes of constant y
(:data:`LAYER_Y`), the dummy's right side nearest a viewer at -y, so that overlapping shapes do
not flicker in a 3-D view.
"""
from __future__ import annotations

import copy
import math

import numpy as np

from .units import NS

DISPLAY_FRAME = "sled"
J211_FRAME = "sled_j211"
MARKERS_TOPIC = "/twin/markers"
TF_STATIC_TOPIC = "/tf_static"
MARKER_TYPE = "visualization_msgs/msg/MarkerArray"
TF_TYPE = "tf2_msgs/msg/TFMessage"
# Display rate of the markers written into bags (Hz): 1 frame per 2 ms, 100-150 frames a test.
MARKER_RATE_HZ = 500.0
# y of each drawn plane (m, + = the dummy's left): far side first, the near (right) arm in front.
LAYER_Y = {"rig": 0.12, "lumbar": 0.02, "pelvis": 0.015, "thorax": 0.0, "sternum": -0.01, "neck": 0.0,
           "head": 0.0, "thighs": -0.05, "legs": -0.06, "arms": -0.15, "belt": -0.20, "joint": -0.22}
OUTLINE_WIDTH_M = 0.004
NECK_WIDTH_M = 0.07
BELT_WIDTH_M = 0.02
JOINT_DIAMETER_M = 0.024
SPHERE_DIAMETER_M = 0.08


def _ts():
    from .io.bag import typestore

    return typestore()


def _msg(msgtype):
    from .io.bag import default_message

    return default_message(msgtype)


def rgba(hex_color: str, alpha: float = 1.0) -> tuple:
    h = hex_color.lstrip("#")
    return tuple(int(h[i:i + 2], 16) / 255.0 for i in (0, 2, 4)) + (alpha,)


def _stamp(msg, stamp_ns: int) -> None:
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(stamp_ns), NS)


def static_transforms(stamp_ns: int = 0):
    """``tf2_msgs/TFMessage``: ``sled`` (display, z up) -> ``sled_j211`` (SAE J211, z down),
    a 180 deg rotation about x (quaternion x = 1, w = 0), no translation."""
    tf = _msg("geometry_msgs/msg/TransformStamped")
    tf.header.frame_id = DISPLAY_FRAME
    _stamp(tf, stamp_ns)
    tf.child_frame_id = J211_FRAME
    q = tf.transform.rotation
    q.x, q.y, q.z, q.w = 1.0, 0.0, 0.0, 0.0
    out = _msg(TF_TYPE)
    out.transforms = [tf]
    return out


class _Builder:
    """Markers of one frame, ids counted from 0."""

    def __init__(self, frame: str, stamp_ns: int):
        self.frame, self.stamp_ns, self.markers = frame, stamp_ns, []
        ts = _ts()
        self.Point = ts.types["geometry_msgs/msg/Point"]
        self.kinds = ts.types["visualization_msgs/msg/Marker"]
        self._types = ts.types

    def header(self, stamp_ns: int):
        sec, nsec = divmod(int(stamp_ns), NS)
        t = self._types
        return t["std_msgs/msg/Header"](stamp=t["builtin_interfaces/msg/Time"](sec=sec, nanosec=nsec),
                                        frame_id=self.frame)

    def pose(self, x, z, theta):
        """Pose of a body: at (x, z); theta counter-clockwise seen from the right (-y), so a
        rotation about -y."""
        t = self._types
        return t["geometry_msgs/msg/Pose"](
            position=self.Point(x=float(x), y=0.0, z=float(z)),
            orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=math.sin(-float(theta) / 2), z=0.0,
                                                          w=math.cos(-float(theta) / 2)))

    def add(self, ns, kind, color, points, width=None, pose=None, scale=None):
        m = _msg("visualization_msgs/msg/Marker")
        m.header.frame_id = self.frame
        _stamp(m, self.stamp_ns)
        m.ns, m.id, m.type, m.action = ns, len(self.markers), kind, self.kinds.ADD
        m.pose = self.pose(*(pose if pose is not None else (0.0, 0.0, 0.0)))
        m.scale.x = m.scale.y = m.scale.z = 1.0
        if width is not None:
            m.scale.x = float(width)
        if scale is not None:
            m.scale.x = m.scale.y = m.scale.z = float(scale)
        m.color.r, m.color.g, m.color.b, m.color.a = color
        m.points = points
        self.markers.append(m)
        return m

    def pts(self, xz, y):
        P = self.Point
        return [P(x=float(a), y=float(y), z=float(b)) for a, b in np.asarray(xz, dtype=float).reshape(-1, 2)]

    def fan(self, poly, y):
        """Triangles of a convex polygon (a fan from its first vertex), counter-clockwise seen
        from the dummy's right (-y), so that a viewer culling back faces shows them from there."""
        p = np.asarray(poly, dtype=float)
        if np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]) < 0:
            p = p[::-1]
        tri = np.stack([np.repeat(p[:1], len(p) - 2, axis=0), p[1:-1], p[2:]], axis=1).reshape(-1, 2)
        return self.pts(tri, y)


class MarkerPainter:
    """Marker arrays of one geometry: the static rig and the body shapes' points are built once
    and copied into every frame; only stamps, body poses, neck, belts and joints change."""

    def __init__(self, geo: dict, frame: str = DISPLAY_FRAME):
        from .solver.geometry import PALETTE, local_shapes, rig_shapes

        self.geo, self.frame = geo, frame
        self.shapes = [(n, b, local) for n, b, local in local_shapes(geo) if b is not None]
        b = _Builder(frame, 0)
        rig = rig_shapes(geo.get("seat") or {})
        for name, poly in rig.items():
            color = PALETTE["seat"] if name.startswith(("seat", "foot")) else PALETTE["sled"]
            b.add(f"rig/{name}", b.kinds.TRIANGLE_LIST, rgba(color), b.fan(poly, LAYER_Y["rig"]))
        edge = rgba("#333333")
        for name, body, local in self.shapes:
            y = LAYER_Y.get(body, 0.0)
            b.add(f"body/{name}", b.kinds.TRIANGLE_LIST, rgba(PALETTE.get(body, "#dddddd")), b.fan(local, y))
            b.add(f"outline/{name}", b.kinds.LINE_STRIP, edge, b.pts(np.vstack([local, local[:1]]), y - 0.001),
                  width=OUTLINE_WIDTH_M)
        self.template, self.n_rig = b.markers, len(rig)

    def arrays(self, tracks: dict, stamps_ns) -> list:
        """One ``visualization_msgs/MarkerArray`` (typestore message) per frame: ``tracks``
        {body: (frames, 3) x, z, theta}, ``stamps_ns`` the frames' stamps."""
        from .solver.geometry import NECK_PREFIX, PALETTE, drawing

        geo = self.geo
        tracks = {n: np.asarray(v, dtype=float).reshape(-1, 3) for n, v in tracks.items()}
        drawn = drawing(geo, tracks)
        out = []
        for k, stamp in enumerate(int(s) for s in np.atleast_1d(stamps_ns)):
            b = _Builder(self.frame, stamp)
            b.markers = [copy.copy(m) for m in self.template]
            for m in b.markers:
                m.header = b.header(stamp)
            for j, (_name, body, _local) in enumerate(self.shapes):   # each body's fill and outline
                pose = tracks[body][k] if body in tracks else geo["design_positions"][body]
                for m in b.markers[self.n_rig + 2 * j:self.n_rig + 2 * j + 2]:
                    m.pose = b.pose(*pose[:3])
            if drawn["neck"].shape[1] >= 2:
                b.add("neck", b.kinds.LINE_STRIP, rgba(PALETTE["neck"]),
                      b.pts(drawn["neck"][k], LAYER_Y["neck"] - 0.002), width=NECK_WIDTH_M)
            for name, line in drawn["belts"].items():
                if not name.startswith(NECK_PREFIX):   # the neck cables run inside the neck
                    b.add(f"belt/{name}", b.kinds.LINE_STRIP, rgba(PALETTE["belt"]), b.pts(line[k], LAYER_Y["belt"]),
                          width=BELT_WIDTH_M)
            if drawn["joints"]:
                b.add("joints", b.kinds.SPHERE_LIST, rgba(PALETTE["joint"]),
                      b.pts(np.array([p[k] for p in drawn["joints"].values()]), LAYER_Y["joint"]),
                      scale=JOINT_DIAMETER_M)
            arr = _msg(MARKER_TYPE)
            arr.markers = b.markers
            out.append(arr)
        return out


def marker_arrays(geo: dict, tracks: dict, stamps_ns, frame: str = DISPLAY_FRAME) -> list:
    """One ``visualization_msgs/MarkerArray`` (typestore message) per frame: ``tracks`` {body:
    (frames, 3) x, z, theta}, ``stamps_ns`` the frames' stamps (:class:`MarkerPainter`)."""
    return MarkerPainter(geo, frame).arrays(tracks, stamps_ns)


def body_markers(bodies: dict, stamp_ns: int, frame: str = DISPLAY_FRAME):
    """Without geometry: a sphere at each body position and a line through them."""
    b = _Builder(frame, stamp_ns)
    for name, (x, z, theta) in ((n, tuple(float(v) for v in p[:3])) for n, p in bodies.items()):
        b.add(name, b.kinds.SPHERE, rgba("#e69a1a"), [], pose=(x, z, theta), scale=SPHERE_DIAMETER_M)
    b.add("chain", b.kinds.LINE_STRIP, rgba("#ffffff"), b.pts([np.asarray(p)[:2] for p in bodies.values()], 0.0),
          width=0.01)
    arr = _msg(MARKER_TYPE)
    arr.markers = b.markers
    return arr


def serialize(msg) -> bytes:
    """CDR bytes of a typestore message (what rclpy would publish)."""
    return bytes(_ts().serialize_cdr(msg, msg.__msgtype__))


def display_frames(t: np.ndarray, rate_hz: float = MARKER_RATE_HZ) -> np.ndarray:
    """Sample indices of the display frames: every 1/rate_hz and the last sample."""
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        return np.arange(t.size)
    step = max(1, int(round(1.0 / (rate_hz * float(t[1] - t[0])))))
    return np.unique(np.append(np.arange(0, t.size, step), t.size - 1))


def display_topics(geometry: dict, bodies: dict, t, rate_hz: float = MARKER_RATE_HZ) -> dict:
    """``extra_topics`` for :func:`thor_twin.io.bag.write_test_bag`: the markers at ``rate_hz``
    (best effort, ``display`` QoS) and the static transform (latched), stamped on the bag's
    time base (``t``: the record's time, s)."""
    from .io.bag import stamps_ns, time_base

    t = np.asarray(t, dtype=float)
    stamps = stamps_ns(t, time_base(t)["stamp_offset_ns"])
    idx = display_frames(t, rate_hz)
    arrays = marker_arrays(geometry, {n: np.asarray(v)[idx] for n, v in bodies.items()}, stamps[idx])
    return {TF_STATIC_TOPIC: (TF_TYPE, [(int(stamps[0]), serialize(static_transforms(int(stamps[0]))))], "latched"),
            MARKERS_TOPIC: (MARKER_TYPE, [(int(s), serialize(a)) for s, a in zip(stamps[idx], arrays)], "display")}


__all__ = ["MarkerPainter", "DISPLAY_FRAME", "J211_FRAME", "MARKERS_TOPIC", "TF_STATIC_TOPIC", "MARKER_RATE_HZ", "static_transforms",
           "marker_arrays", "body_markers", "display_topics", "display_frames", "serialize"]
