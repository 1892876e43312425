"""Sensor truth from the solver histories: ISO-MME channels (filter class 0, SI, SAE J211
polarity) at the lab's sensor sites, and body kinematics for animation.

Conventions (see docs/MODEL.md): accelerometers record the specific force of the sensor point
in the body-fixed J211 axes (x forward, z down), zeroed at t0 as a lab zeroes its channels with
the dummy seated — so a seat pushed upwards gives negative z like the sled channel. Load cells
report the load the lower structure puts on the upper one, in the load-cell frame: Fz > 0
tension, My > 0 the moment that resists flexion (J211). Rotations (angles, angular rate and
acceleration) follow SAE J211: right-hand rule about +y (y to the right), so extension (chin up)
is positive and flexion negative; NBDL volunteer data are converted to it on import.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..channels import load_channel_map
from .kernels import channels as channel_kernels
from .kernels import layout as L

# channel rotation = ROTATION_SIGN * internal angle (internal angles are extension positive)
ROTATION_SIGN = 1.0

ACCELEROMETERS = {  # code stem -> (body, point)
    "11HEAD0000TH": ("head", None),
    "11SPIN0100TH": ("thorax", "t1_accel"),
    "11SPIN1200TH": ("thorax", "t12_accel"),
    "11CHST0000TH": ("sternum", "sternum_accel"),
    "11PELV0000TH": ("pelvis", "pelvis_accel"),
}
LOAD_CELLS = {  # stem -> (cell name in element meta, frame body, point)
    "11NECKUP00TH": ("neck_upper", "neck_top", "upper_neck_load_cell"),
    "11NECKLO00TH": ("neck_lower", "neck_base", "lower_neck_load_cell"),
    "11LUSP0000TH": ("lumbar", "lumbar", "lumbar_load_cell"),
}
TENSIONS = {"11NECKSF00THFOZ0": "neck_spring_front", "11NECKSR00THFOZ0": "neck_spring_rear",
            "11SEBE0000B3FO00": "belt_shoulder", "11SEBE0000B6FO00": "belt_lap",
            "11SEBE0000B7FO00": "belt_crotch"}


def _rotate(x, z, ang):
    c, s = np.cos(ang), np.sin(ang)
    return c * x - s * z, s * x + c * z


def _local_point(asm, body, point):
    b = asm.body(body)
    if point is None:
        return b, 0.0, 0.0
    x0, z0, a0 = asm.q0[b]
    px, pz = asm.points[point]
    lx, lz = _rotate(px - x0, pz - z0, -a0)
    return b, lx, lz


def _body_kinematics(asm, hq, hv, ha, dt_out, ref):
    """q, v, a per body; prescribed bodies get v, a from backward differences of their path
    (causal, so a streamed run equals a batch run sample for sample)."""
    if not len(asm.presc_idx):
        return hq, hv, ha
    qa, va, aa = hq, hv.copy(), ha.copy()
    for b in asm.presc_idx:
        qb = np.concatenate([ref["q_prev"][:, b, :], qa[:, b, :]], axis=0)
        vb = np.diff(qb, axis=0) / dt_out
        va[:, b, :] = vb[1:]
        aa[:, b, :] = np.diff(vb, axis=0) / dt_out
    return qa, va, aa


@dataclass(kw_only=True, frozen=True)
class ChannelSites:
    """The sensor sites of an assembly: body index and body-local point of each accelerometer
    (``acc``: stem -> (body, lx, lz)), load cell (``cells``: stem -> (element rows, (frame
    body, lx, lz))) and chest deflection end, element rows of the belt tensions, and the
    channel map's order and units. Fixed for an assembly (:attr:`prepared.PreparedModel.sites`
    keeps them: the channel map lookup alone was a third of a 1-sample step)."""

    acc: dict
    cells: dict
    head: int
    neck_top: int
    oc_theta0: float
    t1: tuple
    chest: tuple | None
    tensions: dict
    order: list
    units: dict
    # the element output rows the channels read (load cells, tensions), ascending: the time
    # loop records only these (``out_cols``: column of each row in the history, -1 for none)
    out_rows: tuple = ()
    out_cols: np.ndarray = field(default=None, compare=False, repr=False)


def channel_sites(asm) -> ChannelSites:
    """The :class:`ChannelSites` of an assembly."""
    present = set(asm.body_names)
    cmap = load_channel_map()
    acc = {stem: _local_point(asm, body, point) for stem, (body, point) in ACCELEROMETERS.items()
           if body in present and (asm.seated or stem != "11SPIN1200TH")}
    cells = {}
    for stem, (cell, frame_body, point) in LOAD_CELLS.items():
        rows = [asm.rows[n] for fam in asm.families.values()
                for n, meta in zip(fam.names, fam.meta) if meta.get("load_cell") == cell]
        if rows:
            cells[stem] = (rows, _local_point(asm, frame_body, point))
    hb, ntb = asm.body("head"), asm.body("neck_top")
    tensions = {code: asm.rows[name] for code, name in TENSIONS.items() if name in asm.rows}
    out_rows = sorted({r for rows, _ in cells.values() for r in rows} | set(tensions.values()))
    out_cols = np.full(asm.n_elements, -1, dtype=np.int64)
    out_cols[out_rows] = np.arange(len(out_rows))
    return ChannelSites(
        acc=acc, cells=cells, head=hb, neck_top=ntb, oc_theta0=asm.q0[hb, 2] - asm.q0[ntb, 2],
        t1=_local_point(asm, "thorax", "t1_accel"),
        chest=((_local_point(asm, "sternum", "sternum_accel"),
                _local_point(asm, "thorax", "sternum_spine")) if asm.seated else None),
        tensions=tensions, order=[s.code for s in cmap], units={s.code: s.unit for s in cmap},
        out_rows=tuple(int(r) for r in out_rows), out_cols=out_cols)


def channel_units(sites: ChannelSites, codes) -> dict:
    """{code: SI unit} of channel-map codes."""
    return {c: sites.units[c] for c in codes}


def new_reference(hq):
    """Reference data of a run taken from its first output sample."""
    q_prev = np.repeat(hq[:1], 2, axis=0)
    return {"q0": hq[0].copy(), "q_prev": q_prev, "acc0": {}}


def _turn(x, z, c, s):
    """(x, z) turned by the angle with cosine c and sine s (as :func:`_rotate`)."""
    return c * x - s * z, s * x + c * z


def _turn_back(x, z, c, s):
    """(x, z) turned back by that angle: :func:`_rotate` by -angle, bit for bit (cos is even and
    sin odd in numpy's float64 loops, so the cos / sin of the body angle are reused)."""
    return c * x + s * z, c * z - s * x


def produced_codes(sites: ChannelSites, sled_codes) -> list:
    """The codes :func:`channels_from_history` gives for an assembly with sensor sites
    ``sites`` and the rig input channels ``sled_codes``, in the channel map's order (what
    ``channels=`` may ask for)."""
    codes = set(sled_codes) | set(sites.tensions)
    codes.update(stem + ax for stem in sites.acc for ax in ("ACX0", "ACZ0"))
    codes.update(stem + ax for stem in sites.cells for ax in ("FOX0", "FOZ0", "MOY0"))
    codes.update(("11HEAD0000THAVY0", "11HEAD0000THAAY0", "11HEAD0000THANY0", "11HEAD0000THDSX0",
                  "11HEAD0000THDSZ0", "11SPIN0100THDSX0", "11SPIN0100THDSZ0", "11SPIN0100THANY0",
                  "11NECKUP00THANY0"))
    if sites.chest is not None:
        codes.add("11CHST0000THDSX0")
    return [c for c in sites.order if c in codes]


def trig_history(hq, bodies):
    """``(n, 2, nb)`` cos (row 0) and sin (row 1) of the angles of ``bodies`` over a block
    (numpy's float64 cos / sin; the other bodies' entries are left unset): what the time loop
    records itself (``integrator._record``, equal bit for bit) when its caller gives it a trig
    history."""
    trig = np.empty((hq.shape[0], 2, hq.shape[1]))
    for b in bodies:
        phi = hq[:, b, 2]
        trig[:, 0, b] = np.cos(phi)
        trig[:, 1, b] = np.sin(phi)
    return trig


def trig_bodies(sites: ChannelSites) -> set:
    """The bodies whose angle's cos / sin the channels of ``sites`` use."""
    used = {b for b, _, _ in sites.acc.values()}
    used.update(fb for _, (fb, _, _) in sites.cells.values())
    used.add(sites.t1[0])
    if sites.chest is not None:
        used.update((sites.chest[0][0], sites.chest[1][0]))
    return used


class _BodyTrig:
    """cos / sin of body angles over a block: views of the trig history."""

    def __init__(self, trig):
        self.trig = trig

    def __call__(self, b):
        return self.trig[:, 0, b], self.trig[:, 1, b]


def channels_from_history(asm, sites: ChannelSites, hq, hv, ha, ho, field, sled, dt_out, ref,
                          want=None, trig=None):
    """All channel-map channels that this rig produces for a block of output samples:
    {code: values}; ``sites``: the assembly's :class:`ChannelSites`; ``want``: a set of codes
    to compute (None: all). ``ref`` (from :func:`new_reference` on the first block) carries the
    t0 values (zero offsets, initial positions) and the last samples of the previous block.
    ``trig``: the block's trig history from the time loop (``(n, 2, nb)``, cos / sin of the body
    angles), or None to compute it here (:func:`trig_history`, the same values). ``ho``: every
    element output row (``asm.n_elements`` columns) or only ``sites.out_rows``, in that order
    (what the time loop records with ``sites.out_cols``)."""
    q, v, a = _body_kinematics(asm, hq, hv, ha, dt_out, ref)
    if ho.shape[1] == asm.n_elements:
        col = None                        # every row (then out_cols is the identity too)
    elif ho.shape[1] == len(sites.out_rows):
        col = sites.out_cols
    else:
        raise ValueError(f"element output history with {ho.shape[1]} rows: expected "
                         f"{asm.n_elements} or {len(sites.out_rows)}")
    out = {code: np.asarray(values, dtype=np.float64) for code, values in sled.items()}
    if trig is None:
        trig = trig_history(hq, trig_bodies(sites))
    bt = _BodyTrig(trig)

    def wanted(*codes):
        return want is None or any(c in want for c in codes)

    _accelerometers(sites, v, a, field, ref, trig, wanted, out)
    _head_and_t1(sites, q, v, a, ref["q0"], bt, wanted, out)
    _load_cells(sites, q, ho, col, trig, wanted, out)
    if sites.chest is not None and wanted("11CHST0000THDSX0"):
        out["11CHST0000THDSX0"] = _chest_deflection(sites, q, ref, bt)
    for code, row in sites.tensions.items():
        if want is None or code in want:
            out[code] = ho[:, row if col is None else col[row], L.OUT_SCALAR].copy()
    ref["q_prev"] = np.concatenate([ref["q_prev"], hq[-2:]], axis=0)[-2:]
    return {c: out[c] for c in sites.order if c in out and (want is None or c in want)}


def _accelerometers(sites, v, a, field, ref, trig, wanted, out) -> None:
    """The accelerometers: specific force of the sensor point in the body-fixed J211 axes,
    zeroed at t0 (:func:`kernels.channels.accelerometers`; the numpy expressions it evaluates
    are in tests/test_solver_channels.py)."""
    stems = [stem for stem in sites.acc if wanted(stem + "ACX0", stem + "ACZ0")]
    if not stems:
        return
    bodies = np.array([sites.acc[st][0] for st in stems], dtype=np.int64)
    lx = np.array([sites.acc[st][1] for st in stems], dtype=np.float64)
    lz = np.array([sites.acc[st][2] for st in stems], dtype=np.float64)
    acc0 = ref["acc0"]
    have = np.array([st in acc0 for st in stems])
    zero = np.array([acc0.get(st, (0.0, 0.0)) for st in stems], dtype=np.float64)
    fx, fz = (np.ascontiguousarray(f, dtype=np.float64) for f in field)
    vals = np.empty((2 * len(stems), v.shape[0]))
    channel_kernels.accelerometers(v, a, trig, bodies, lx, lz, fx, fz, zero, have, vals)
    for i, stem in enumerate(stems):
        acc0.setdefault(stem, (zero[i, 0], zero[i, 1]))
        out[stem + "ACX0"] = vals[2 * i]
        out[stem + "ACZ0"] = vals[2 * i + 1]


def _head_and_t1(sites, q, v, a, q0, trig, wanted, out) -> None:
    """Head kinematics, T1 displacement and rotation, OC rotation."""
    hb = sites.head
    out["11HEAD0000THAVY0"] = ROTATION_SIGN * v[:, hb, 2]
    out["11HEAD0000THAAY0"] = ROTATION_SIGN * a[:, hb, 2]
    out["11HEAD0000THANY0"] = ROTATION_SIGN * (q[:, hb, 2] - q0[hb, 2])
    out["11HEAD0000THDSX0"] = q[:, hb, 0] - q0[hb, 0]
    out["11HEAD0000THDSZ0"] = -(q[:, hb, 1] - q0[hb, 1])
    tb, lx, lz = sites.t1
    if wanted("11SPIN0100THDSX0", "11SPIN0100THDSZ0"):
        px, pz = _turn(lx, lz, *trig(tb))
        px0, pz0 = _rotate(lx, lz, q0[tb, 2])
        out["11SPIN0100THDSX0"] = px + q[:, tb, 0] - (px0 + q0[tb, 0])
        out["11SPIN0100THDSZ0"] = -(pz + q[:, tb, 1] - (pz0 + q0[tb, 1]))
    out["11SPIN0100THANY0"] = ROTATION_SIGN * (q[:, tb, 2] - q0[tb, 2])
    # OC rotation relative to its neutral (the design posture)
    ntb = sites.neck_top
    out["11NECKUP00THANY0"] = ROTATION_SIGN * (q[:, hb, 2] - q[:, ntb, 2] - sites.oc_theta0)


def _load_cells(sites, q, ho, col, trig, wanted, out) -> None:
    """Load cells: the loads of their elements summed about the cell point, in its frame
    (:func:`kernels.channels.load_cells`; its numpy expressions are in
    tests/test_solver_channels.py)."""
    stems = [stem for stem in sites.cells
             if wanted(stem + "FOX0", stem + "FOZ0", stem + "MOY0")]
    if not stems:
        return
    frames = np.array([sites.cells[st][1][0] for st in stems], dtype=np.int64)
    lx = np.array([sites.cells[st][1][1] for st in stems], dtype=np.float64)
    lz = np.array([sites.cells[st][1][2] for st in stems], dtype=np.float64)
    rows = [sites.cells[st][0] for st in stems]
    start = np.cumsum([0] + [len(r) for r in rows]).astype(np.int64)
    flat = np.array([r for rs in rows for r in rs], dtype=np.int64)
    if col is not None:
        flat = col[flat]
    vals = np.empty((3 * len(stems), q.shape[0]))
    channel_kernels.load_cells(q, ho, trig, frames, lx, lz, start, flat, vals)
    for i, stem in enumerate(stems):
        out[stem + "FOX0"] = vals[3 * i]
        out[stem + "FOZ0"] = vals[3 * i + 1]
        out[stem + "MOY0"] = vals[3 * i + 2]


def _chest_deflection(sites, q, ref, trig):
    """Sternum to spine distance along the thorax x axis, zeroed at t0."""
    (sb, slx, slz), (thb, tlx, tlz) = sites.chest
    sx, sz = _turn(slx, slz, *trig(sb))
    tc, ts = trig(thb)
    tx, tz = _turn(tlx, tlz, tc, ts)
    dx = q[:, sb, 0] + sx - q[:, thb, 0] - tx
    dz = q[:, sb, 1] + sz - q[:, thb, 1] - tz
    dl, _ = _turn_back(dx, dz, tc, ts)
    zero = ref.setdefault("chest0", dl[0])
    return dl - zero


def body_tracks(asm, hq, skip_prefix="cushion_node"):
    """{segment: (n, 3) x, z, theta} in the sled frame (x forward, z up, theta counter-clockwise
    seen from the dummy's right, i.e. extension positive)."""
    keep = [i for i, name in enumerate(asm.body_names) if i > 0 and not name.startswith(skip_prefix)]
    if not keep:
        return {}
    lo, hi = keep[0], keep[-1] + 1
    # one copy in body-major order, each track a (contiguous) view of it: 13 strided copies of
    # (n, 3) took 0.95 ms of a run, this one 0.35 ms
    tracks = np.ascontiguousarray(hq[:, lo:hi, :].transpose(1, 0, 2))
    return {asm.body_names[i]: tracks[i - lo] for i in keep}
