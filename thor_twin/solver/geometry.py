"""Geometry for animation and RViz markers: segment outlines, the neck line and belt anchors in
body-local coordinates (they move with the simulated bodies on every rig), seat planes in the
sled frame; :func:`drawing` places them for given body tracks."""
from __future__ import annotations

import numpy as np

FRAME = ("sled frame, x forward, z up (m); theta counter-clockwise seen from the dummy's right "
         "(extension positive, rad); a body point p_local is at R(theta) p_local + (x, z)")

# Outline vertices per segment, in the design posture of thor50m.yaml (upright, before the seat
# recline and the test's posture), a closed polygon drawn with the body. A vertex is
# (point, dx, dz): a named point of parts.points, offset by (dx, dz) m along the segment's design
# axes; or (None, x, z): a design-posture position (m), placed relative to the segment's anchor
# (its first named point: a joint the segment turns about, so the outline stays on that joint
# in every posture). Named points are taken where the rig's assembly put them (attachment points
# of the elements), so neighbouring outlines meet where their bodies are joined.
_OUTLINE_POINTS = {
    "head": [("oc_joint", 0, 0), ("chin", 0, 0), (None, 0.12, 0.60), (None, 0.13, 0.64),
             (None, 0.11, 0.74), (None, 0.02, 0.78), (None, -0.07, 0.73), (None, -0.08, 0.63),
             ("oc_joint", -0.02, 0.0)],
    "thorax": [("lower_neck_load_cell", 0, 0), ("shoulder_belt_guide", 0, 0), ("thorax_back", 0, 0),
               ("t12_accel", -0.03, -0.02), ("ufj_top", 0, 0), (None, 0.06, 0.22),
               ("sternum_front", -0.01, -0.08), ("upper_chest", 0, 0)],
    "pelvis": [("lfj_bottom", 0, 0), ("pelvis_back", 0, 0), ("ischium", 0, 0), ("hip", 0.02, -0.06),
               ("lap_belt_pelvis", 0, 0), ("buckle", 0, 0.05)],
    "thighs": [("hip", 0, 0), ("thigh_top", 0, 0), ("knee", 0.02, 0.03), ("knee", 0.02, -0.05),
               ("thigh_flesh", 0, 0)],
    "legs": [("knee", 0, 0.0), ("heel", 0, 0), ("toe", 0, 0), ("knee", 0.05, -0.02)],
    "arms": [("shoulder", 0, 0), (None, -0.02, 0.22), ("hands", 0, 0), (None, 0.05, 0.27)],
    "sternum": [("sternum_front", 0, 0.06), ("sternum_front", 0, -0.06), ("sternum_accel", 0, -0.06),
                ("sternum_accel", 0, 0.06)],
    "lumbar": [("ufj_bottom", 0.02, 0), ("lfj_top", 0.02, 0), ("lfj_top", -0.02, 0),
               ("ufj_bottom", -0.02, 0)],
}
# The neck as drawn: from the lower neck load cell (its mount on the thorax) through the neck
# bodies, bottom to top, to the OC joint (the head's pivot); the ends are the points the
# head and thorax outlines start from.
NECK_PREFIX = "neck_"
_NECK_ENDS = ("lower_neck_load_cell", "oc_joint")


def _local(asm, body, world):
    """Body-local coordinates of a point given where the assembly has it (sled frame)."""
    return list(asm.local(asm.body(body), world))


def _outline(asm, body, vertices, design_points):
    """Body-local outline of ``body``. Local axes are the design-posture axes turned with the
    body, so design-posture offsets add to the local position of a named point unchanged."""
    pts = asm.points
    named = [ref for ref, _, _ in vertices if ref is not None and ref in pts]
    if not named:
        return []
    anchor = named[0]
    anchor_local = _local(asm, body, pts[anchor])
    ax, az = design_points[anchor]
    outline = []
    for ref, dx, dz in vertices:
        if ref is None:
            outline.append([anchor_local[0] + dx - ax, anchor_local[1] + dz - az])
        elif ref in pts:
            lx, lz = _local(asm, body, pts[ref])
            outline.append([lx + dx, lz + dz])
    return outline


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


def drawing(geo: dict, tracks: dict) -> dict:
    """What is drawn, in the sled frame, from :func:`describe`'s geometry and body tracks
    ``{body: (frames, 3) x, z, theta}`` (``SimulationResult.bodies``; a body without a track,
    the sled, stays at its design position): {"segments": {name: (frames, points, 2)} closed
    outlines (neck plates left out), "neck": (frames, points, 2) polyline from the thorax mount
    to the OC joint, "belts": {name: (frames, points, 2)}}."""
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

    segments = {name: world_points(track_of(name), seg["outline"]) for name, seg in geo["segments"].items()
                if not name.startswith(NECK_PREFIX) and len(seg["outline"]) >= 3}
    return {"segments": segments, "neck": anchored(geo.get("neck_line", [])),
            "belts": {name: anchored(anchors) for name, anchors in geo["belts"].items()}}


def describe(asm) -> dict:
    pts = asm.points
    design_points = asm.model.parts["points"]   # the design posture (the assembly's are posed)
    segments = {}
    for body in asm.body_names[1:]:
        if body.startswith("cushion_node"):
            continue
        outline = _outline(asm, body, _OUTLINE_POINTS.get(body, []), design_points)
        if not outline:  # neck discs and plates: a small plate across the neck axis
            outline = [[-0.025, 0.0], [0.025, 0.0]]
        segments[body] = {"outline": outline, "mass_kg": float(asm.mass[asm.body(body), 0])}
    joint_points = {}
    for name in ("oc_joint", "lower_neck_load_cell", "upper_neck_load_cell", "hip", "knee",
                 "shoulder", "lumbar_load_cell", "pitch_change_joint"):
        if name in pts:
            joint_points[name] = list(pts[name])
    belts = {}
    t = asm.tables
    start, body, local = t[35], t[36], t[37]
    for i, name in enumerate(asm.families["belt"].names):
        belts[name] = [{"body": asm.body_names[int(body[j])], "local": [float(local[j, 0]), float(local[j, 1])]}
                       for j in range(start[i], start[i + 1])]
    seat = {}
    if asm.seated:
        rs = asm.model.rigs["crew_seat"]
        seat = {"seat_pan_z": rs["seat_pan_z"], "seat_back_x": rs["seat_back_x"],
                "floor_z": rs["floor_z"], "shoulder_anchor": list(rs["shoulder_anchor"]),
                "lap_anchor": list(rs["lap_anchor"]), "crotch_anchor": list(rs["crotch_anchor"])}
    cushion = None
    info = getattr(asm.builder, "cushion_info", None)
    if info:
        cushion = {"top_nodes": [asm.body_names[i] for i in asm.builder.mesh_top],
                   "quads": [[asm.body_names[n] for n in q[:4]] for q in t[40].tolist()]}
    return {"frame": FRAME, "rig": asm.rig, "segments": segments, "joint_points_design": joint_points,
            "belts": belts, "neck_line": _neck_line(asm), "seat": seat, "cushion": cushion,
            "design_positions": {n: asm.q0[i].tolist() for i, n in enumerate(asm.body_names)}}
