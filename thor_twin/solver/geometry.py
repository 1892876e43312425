"""Geometry for animation and RViz / Foxglove markers: a seated THOR-50M silhouette, the neck,
the harness, the seat and the sled frame.

Each segment is drawn as one or more rounded shapes, each the convex hull of a few circles
(centre, radius) given in the design posture of ``thor50m.yaml`` (upright, hip joint at the
origin, before the seat recline and the test's posture) and stored in body-local coordinates,
so the shapes move with the simulated bodies on every rig. Neighbouring shapes overlap around
the joint they turn about (head on the OC joint, arm on the shoulder, thigh on the hip, leg on
the knee), so the limbs stay joined at their joint points. The neck is a tube around the line
from the lower neck load cell through the neck bodies to the OC joint; belts run between their
anchors; the seat (pan, reclined back where the back contact plane is, foot rest) and a sled
frame are static in the sled frame. :func:`drawing` places everything for given body tracks.

The dimensions are those of the model (named points: the H95-scaled joint positions of
``parts.points``) and, for the flesh outline, a 50th-percentile male seated silhouette:
head 0.21 m long and 0.23 m chin to vertex, chest 0.27 m deep, thigh 0.15-0.17 m thick; the
outline dimensions are **assumed (drawing only)**: they take no part in the simulation.
"""
from __future__ import annotations

import numpy as np

from .kernels import layout as L

FRAME = ("sled frame, x forward, z up (m); theta counter-clockwise seen from the dummy's right "
         "(extension positive, rad); a body point p_local is at R(theta) p_local + (x, z)")

# Rounded shapes per segment: {part: [(point, dx, dz, radius), ...]}, the convex hull of the
# circles. A centre is a named point of parts.points (where the rig's assembly put it) offset
# by (dx, dz) m along the segment's design axes, or (None, x, z): a design-posture position (m),
# placed relative to the segment's anchor (:data:`_ANCHOR`, a joint the segment turns about).
# Drawing dimensions: assumed (50th-percentile male seated silhouette), not model parameters.
_SHAPES = {
    "lumbar": {"abdomen": [(None, -0.095, 0.170, 0.045), (None, -0.080, 0.085, 0.045),
                           (None, 0.020, 0.170, 0.060), (None, 0.040, 0.095, 0.060)]},
    "pelvis": {"pelvis": [(None, -0.085, 0.040, 0.065), (None, -0.030, -0.040, 0.060),
                          (None, 0.030, -0.030, 0.060), (None, 0.070, 0.030, 0.055)]},
    "thorax": {"torso": [(None, -0.100, 0.440, 0.060), (None, -0.030, 0.470, 0.055),
                         (None, 0.035, 0.430, 0.060), (None, 0.040, 0.340, 0.075),
                         (None, -0.105, 0.270, 0.060), (None, 0.000, 0.250, 0.070)]},
    "sternum": {"sternum": [("sternum_front", -0.015, 0.060, 0.014), ("sternum_front", -0.015, -0.060, 0.014)]},
    "head": {"head": [(None, 0.005, 0.700, 0.085), (None, 0.060, 0.690, 0.080),
                      (None, 0.055, 0.605, 0.050), (None, 0.140, 0.655, 0.014)]},
    "thighs": {"thigh": [("hip", 0.0, -0.015, 0.085), ("knee", 0.0, -0.025, 0.060)]},
    "legs": {"shank": [("knee", 0.0, -0.005, 0.055), (None, 0.545, -0.370, 0.040)],
             "foot": [(None, 0.545, -0.370, 0.032), (None, 0.540, -0.415, 0.035),
                      (None, 0.620, -0.395, 0.030), (None, 0.705, -0.430, 0.020)]},
    "arms": {"upper_arm": [("shoulder", 0.0, 0.0, 0.050), (None, -0.020, 0.150, 0.040)],
             "forearm": [(None, -0.020, 0.150, 0.038), (None, 0.195, 0.110, 0.028)],
             "hand": [(None, 0.200, 0.105, 0.028), (None, 0.270, 0.095, 0.022)]},
}
_ANCHOR = {"head": "oc_joint", "thorax": "lower_neck_load_cell", "pelvis": "lfj_bottom", "thighs": "hip",
           "legs": "knee", "arms": "shoulder", "sternum": "sternum_front", "lumbar": "ufj_bottom"}
# Joints drawn as dots: (body, point, dx, dz) as in _SHAPES (None: design-posture position).
_JOINTS = {"oc": ("head", "oc_joint", 0.0, 0.0), "shoulder": ("arms", "shoulder", 0.0, 0.0),
           "elbow": ("arms", None, -0.020, 0.150), "hip": ("thighs", "hip", 0.0, 0.0),
           "knee": ("legs", "knee", 0.0, 0.0), "ankle": ("legs", None, 0.545, -0.370)}
# Back to front as seen from the dummy's right: what a painter draws first.
DRAW_ORDER = ("lumbar", "pelvis", "thorax", "sternum", "neck", "head", "thighs", "legs", "arms")
# Colours of the drawing (animation and markers): flesh, the jacket, the metal neck, harness, seat.
PALETTE = {"head": "#f6c98e", "neck": "#a7a9ac", "thorax": "#5b7fb5", "sternum": "#3d5f91", "lumbar": "#7d9bc9",
           "pelvis": "#4f6f9f", "thighs": "#eeb673", "legs": "#f3c48a", "arms": "#f6cf9a", "joint": "#333333",
           "belt": "#c0392b", "seat": "#6d6d6d", "sled": "#9a9a9a"}
NECK_HALF_WIDTH_M = 0.035   # drawn neck (assumed, drawing only)
CIRCLE_POINTS = 20          # points per circle before the hull
# The seat and sled frame as drawn (m): lengths of the pan, back, foot rest, their thickness.
SEAT_PAN_LENGTH = 0.48
SEAT_BACK_LENGTH = 0.86
SEAT_THICKNESS = 0.04
FOOT_REST = (0.42, 0.86)    # x range of the foot rest plate
SLED_BASE_DROP = 0.14       # sled base beam below the foot rest
# The neck as drawn: from the lower neck load cell (its mount on the thorax) through the neck
# bodies, bottom to top, to the OC joint (the head's pivot).
NECK_PREFIX = "neck_"
_NECK_ENDS = ("lower_neck_load_cell", "oc_joint")


def hull(points) -> np.ndarray:
    """Convex hull of 2-D points, counter-clockwise, first point not repeated (monotone chain)."""
    pts = sorted({(round(float(x), 12), round(float(z), 12)) for x, z in np.asarray(points, float)})
    if len(pts) < 3:
        return np.asarray(pts, dtype=float)

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.asarray(lower[:-1] + upper[:-1], dtype=float)


def circle_hull(circles, n: int = CIRCLE_POINTS) -> np.ndarray:
    """The rounded shape around circles [(x, z, r), ...]: convex hull of their outlines."""
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a)], axis=1)
    return hull(np.concatenate([np.asarray(c[:2], float)[None, :] + c[2] * ring for c in circles]))


def _local(asm, body, world):
    """Body-local coordinates of a point given where the assembly has it (sled frame)."""
    return [float(v) for v in asm.local(asm.body(body), world)]


def _centre(asm, body, ref, dx, dz, design_points):
    """Body-local position of a shape centre (see _SHAPES), or None if its point is absent."""
    pts = asm.points
    if ref is not None:
        if ref not in pts:
            return None
        lx, lz = _local(asm, body, pts[ref])
        return [lx + dx, lz + dz]
    anchor = _ANCHOR[body]
    if anchor not in pts:
        return None
    ax, az = _local(asm, body, pts[anchor])
    x0, z0 = design_points[anchor]
    return [ax + dx - x0, az + dz - z0]


def _shapes(asm, body, design_points) -> dict:
    """Body-local rounded shapes of ``body``: {part: (points, 2) counter-clockwise polygon}.
    Local axes are the design-posture axes turned with the body, so design-posture offsets add
    to the local position of a named point unchanged."""
    out = {}
    for part, circles in _SHAPES.get(body, {}).items():
        placed = [(c, r) for c, r in ((_centre(asm, body, ref, dx, dz, design_points), r)
                                      for ref, dx, dz, r in circles) if c is not None]
        if len(placed) == len(circles):
            out[part] = circle_hull([(c[0], c[1], r) for c, r in placed])
    return out


def _neck_line(asm) -> list:
    lower, upper = _NECK_ENDS
    names = [n for n in asm.body_names if n.startswith(NECK_PREFIX)]
    if not names or lower not in asm.points:
        return []
    # bottom to top: by distance from the lower mount, which holds in any posture
    base = np.asarray(asm.points[lower])
    names.sort(key=lambda n: float(np.hypot(*(asm.q0[asm.body(n), :2] - base))))
    line = [{"body": n, "local": [0.0, 0.0]} for n in names]
    line.insert(0, {"body": names[0], "local": _local(asm, names[0], asm.points[lower])})
    if upper in asm.points:
        line.append({"body": names[-1], "local": _local(asm, names[-1], asm.points[upper])})
    return line


def world_points(track, local) -> np.ndarray:
    """Sled-frame points (frames, points, 2) of body-local points (points, 2) under a body
    track (frames, 3) of x, z, theta."""
    track = np.asarray(track, dtype=float).reshape(-1, 3)
    local = np.asarray(local, dtype=float).reshape(-1, 2)
    x, z, th = track[:, 0:1], track[:, 1:2], track[:, 2:3]
    c, s = np.cos(th), np.sin(th)
    lx, lz = local[:, 0][None, :], local[:, 1][None, :]
    return np.stack([x + c * lx - s * lz, z + s * lx + c * lz], axis=-1)


def tube(line: np.ndarray, half_width: float) -> np.ndarray:
    """Closed outline (frames, 2 points + 2 caps, 2) of a polyline (frames, points, 2) widened
    by ``half_width`` on each side, with flat ends (mitred joints)."""
    line = np.asarray(line, dtype=float)
    d = np.diff(line, axis=1)
    d /= np.maximum(np.linalg.norm(d, axis=-1, keepdims=True), 1e-12)
    normal_seg = np.stack([-d[..., 1], d[..., 0]], axis=-1)
    normal = np.concatenate([normal_seg[:, :1], normal_seg[:, :-1] + normal_seg[:, 1:], normal_seg[:, -1:]], axis=1)
    normal /= np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-12)
    left, right = line + half_width * normal, line - half_width * normal
    return np.concatenate([right, left[:, ::-1]], axis=1)


def _box(origin, along, across, length, thickness) -> np.ndarray:
    """A rectangle from ``origin`` ``length`` along the unit vector ``along`` and ``thickness``
    along ``across``."""
    o, a, c = (np.asarray(v, dtype=float) for v in (origin, along, across))
    return np.array([o, o + length * a, o + length * a + thickness * c, o + thickness * c])


def rig_shapes(seat: dict) -> dict:
    """Static polygons of the crew seat and the sled frame (sled frame, m): seat pan, seat back
    on the back contact plane, foot rest, and a sled: base beam and the posts that carry the
    seat and the foot rest. Empty for rigs without a seat."""
    if not seat:
        return {}
    pan_z, floor_z = seat.get("pan_z", seat["seat_pan_z"]), seat["floor_z"]
    (bpx, bpz), (nx, nz) = seat.get("back_plane", ((seat["seat_back_x"], pan_z), (1.0, 0.0)))
    up = (-nz, nx)                            # along the back plane, upwards
    s = (pan_z - bpz) / up[1]                 # where the back plane meets the pan
    heel = np.array([bpx + s * up[0], pan_z])
    back = _box(heel, up, (-nx, -nz), SEAT_BACK_LENGTH, SEAT_THICKNESS)
    pan = _box((heel[0] - SEAT_THICKNESS, pan_z), (1.0, 0.0), (0.0, -1.0), SEAT_PAN_LENGTH + SEAT_THICKNESS,
               SEAT_THICKNESS)
    foot = _box((FOOT_REST[0], floor_z), (1.0, 0.0), (0.0, -1.0), FOOT_REST[1] - FOOT_REST[0], 0.03)
    base_z = floor_z - SLED_BASE_DROP
    x0, x1 = heel[0] - 0.30, FOOT_REST[1] + 0.08
    base = _box((x0, base_z), (1.0, 0.0), (0.0, -1.0), x1 - x0, 0.05)
    post = 0.035
    shapes = {"sled_base": base,
              "seat_post_rear": _box((heel[0], base_z), (0.0, 1.0), (1.0, 0.0), pan_z - SEAT_THICKNESS - base_z, post),
              "seat_post_front": _box((heel[0] + SEAT_PAN_LENGTH - 0.06, base_z), (0.0, 1.0), (1.0, 0.0),
                                      pan_z - SEAT_THICKNESS - base_z, post),
              "foot_post": _box((FOOT_REST[0] + 0.15, base_z), (0.0, 1.0), (1.0, 0.0), floor_z - 0.03 - base_z, post)}
    # a diagonal brace from the base behind the seat to the back of the seat back
    top = heel + 0.55 * SEAT_BACK_LENGTH * np.asarray(up) - SEAT_THICKNESS * np.array([nx, nz])
    foot_b = np.array([x0 + 0.03, base_z])
    d = top - foot_b
    length = float(np.hypot(*d))
    along = d / length
    shapes["back_brace"] = _box(foot_b, along, (along[1], -along[0]), length, post)
    shapes.update({"seat_pan": pan, "seat_back": back, "foot_rest": foot})
    return shapes


def local_shapes(geo: dict) -> list:
    """[(name, body, body-local polygon (points, 2))] of the rigid shapes in :data:`DRAW_ORDER`
    (a body's shapes are named after the body, or ``body.part`` when it has several; the neck,
    which bends, is the entry ``("neck", None, None)``), then outlines of segments of other
    models."""
    out = []
    for body in DRAW_ORDER:
        if body == "neck":
            out.append(("neck", None, None))
            continue
        shapes = geo["segments"].get(body, {}).get("shapes", {})
        for part, local in shapes.items():
            out.append((body if len(shapes) == 1 else f"{body}.{part}", body, np.asarray(local, dtype=float)))
    for body, seg in geo["segments"].items():
        if body not in DRAW_ORDER and not body.startswith(NECK_PREFIX) and len(seg["outline"]) >= 3:
            out.append((body, body, np.asarray(seg["outline"], dtype=float)))
    return out


def drawing(geo: dict, tracks: dict) -> dict:
    """What is drawn, in the sled frame, from :func:`describe`'s geometry and body tracks
    ``{body: (frames, 3) x, z, theta}`` (``SimulationResult.bodies``; a body without a track,
    the sled, stays at its design position):

    - ``segments``: {name: (frames, points, 2)} closed outlines in :data:`DRAW_ORDER` (a body's
      shapes are named after the body, or ``body.part`` when it has several; ``neck``: the
      neck tube);
    - ``neck``: (frames, points, 2) the neck line from the thorax mount to the OC joint;
    - ``belts``: {name: (frames, points, 2)} (the neck cables included: callers drop them);
    - ``joints``: {name: (frames, 2)} joint points (OC, shoulder, elbow, hip, knee, ankle);
    - ``rig``: {name: (points, 2)} static seat and sled frame polygons.
    """
    tracks = {n: np.asarray(v, dtype=float).reshape(-1, 3) for n, v in tracks.items()}
    frames = next(iter(tracks.values())).shape[0] if tracks else 1
    design = geo["design_positions"]

    def track_of(body):
        if body in tracks:
            return tracks[body]
        return np.repeat(np.asarray(design[body], dtype=float)[None, :], frames, axis=0)

    def anchored(anchors):
        if not anchors:
            return np.zeros((frames, 0, 2))
        return np.stack([world_points(track_of(a["body"]), [a["local"]])[:, 0, :] for a in anchors], axis=1)

    neck = anchored(geo.get("neck_line", []))
    segments = {}
    for name, body, local in local_shapes(geo):
        if name == "neck":
            if neck.shape[1] >= 2:
                segments["neck"] = tube(neck, NECK_HALF_WIDTH_M)
        else:
            segments[name] = world_points(track_of(body), local)
    joints = {name: world_points(track_of(j["body"]), [j["local"]])[:, 0, :]
              for name, j in geo.get("joints", {}).items()}
    return {"segments": segments, "neck": neck, "joints": joints,
            "belts": {name: anchored(anchors) for name, anchors in geo["belts"].items()},
            "rig": rig_shapes(geo.get("seat") or {})}


def describe(asm, model) -> dict:
    """The drawing of an assembly of ``model`` (the model it was built from): segment outlines
    and shapes in body frames, joints, belts, neck line, seat, cushion, design positions."""
    pts = asm.points
    design_points = model.parts["points"]   # the design posture (the assembly's are posed)
    segments = {}
    for body in asm.body_names[1:]:
        if body.startswith("cushion_node"):
            continue
        shapes = {part: poly.tolist() for part, poly in _shapes(asm, body, design_points).items()}
        # the first shape is the segment's outline; neck discs and plates: a plate across the axis
        outline = next(iter(shapes.values())) if shapes else [[-0.025, 0.0], [0.025, 0.0]]
        segments[body] = {"outline": outline, "shapes": shapes, "mass_kg": float(asm.mass[asm.body(body), 0])}
    joints = {}
    for name, (body, ref, dx, dz) in _JOINTS.items():
        if body in asm.body_names:
            c = _centre(asm, body, ref, dx, dz, design_points)
            if c is not None:
                joints[name] = {"body": body, "local": c}
    joint_points = {}
    for name in ("oc_joint", "lower_neck_load_cell", "upper_neck_load_cell", "hip", "knee",
                 "shoulder", "lumbar_load_cell", "pitch_change_joint"):
        if name in pts:
            joint_points[name] = list(pts[name])
    belts = {}
    t = asm.tables
    start, body, local = t[L.BELT_PATH_START], t[L.BELT_PATH_BODY], t[L.BELT_PATH_LOCAL]
    for i, name in enumerate(asm.families["belt"].names):
        belts[name] = [{"body": asm.body_names[int(body[j])], "local": [float(local[j, 0]), float(local[j, 1])]}
                       for j in range(start[i], start[i + 1])]
    seat = {}
    if asm.seated:
        rs = asm.crew_seat
        seat = {"seat_pan_z": rs["seat_pan_z"], "seat_back_x": rs["seat_back_x"],
                "floor_z": rs["floor_z"], "shoulder_anchor": list(rs["shoulder_anchor"]),
                "lap_anchor": list(rs["lap_anchor"]), "crotch_anchor": list(rs["crotch_anchor"]),
                "back_angle_deg": float(rs["back_angle_deg"])}
        plane = asm.back_plane
        if plane is not None:   # the back contact plane the thorax and pelvis rest on
            seat["back_plane"] = [[float(v) for v in plane[0]], [float(v) for v in plane[1]]]
    cushion = None
    if asm.mesh_top:
        cushion = {"top_nodes": [asm.body_names[i] for i in asm.mesh_top],
                   "quads": [[asm.body_names[n] for n in q[:4]] for q in t[L.MESH_INTS].tolist()]}
    return {"frame": FRAME, "rig": asm.rig, "segments": segments, "joints": joints,
            "joint_points_design": joint_points, "belts": belts, "neck_line": _neck_line(asm), "seat": seat,
            "cushion": cushion, "design_positions": {n: asm.q0[i].tolist() for i, n in enumerate(asm.body_names)}}
