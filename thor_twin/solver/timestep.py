"""Stable time step of the assembled model: for each element the highest frequency it can
excite between the bodies it connects (the element's largest tangent stiffness over its load
curves, effective masses including the lever arms of rotating bodies, viscous damping reducing
the limit as in LS-DYNA), dt_e = 2 / omega * (sqrt(1 + zeta^2) - zeta). The limit is the
smallest dt_e; the element that sets it is named."""
from __future__ import annotations

import math

import numpy as np

from .builder import Assembly


def _slope_max(asm: Assembly, cid: int) -> float:
    if cid < 0:
        return 0.0
    cx, cy, cs = asm.tables[0], asm.tables[1], asm.tables[3]
    x = cx[cs[cid]:cs[cid + 1]]
    y = cy[cs[cid]:cs[cid + 1]]
    if x.size < 2:
        return 0.0
    return float(np.max(np.abs(np.diff(y) / np.diff(x))))


def _inv_m(asm, b, lx=0.0, lz=0.0):
    """1 / effective translational mass of body b at a point (lever arm through the inertia)."""
    if asm.kind[b] != 0:
        return 0.0
    im = asm.inv_mass[b]
    return float(im[0] + (lx * lx + lz * lz) * im[2])


def _dt(k, inv_m, c=0.0):
    if k <= 0 or inv_m <= 0:
        return math.inf
    w = math.sqrt(k * inv_m)
    zeta = c * inv_m / (2 * w) if c > 0 else 0.0
    return 2.0 / w * (math.sqrt(1 + zeta * zeta) - zeta)


def element_time_steps(asm: Assembly) -> dict[str, float]:
    t = asm.tables
    out = {}
    fam = asm.families
    ai, af = t[7], t[8]
    for e, name in enumerate(fam["axial"].names):
        a, b = ai[e, 0], ai[e, 1]
        k = max(_slope_max(asm, ai[e, 2]) * af[e, 6], _slope_max(asm, ai[e, 3]) * af[e, 7]) + af[e, 10]
        im = _inv_m(asm, a, af[e, 0], af[e, 1]) + _inv_m(asm, b, af[e, 2], af[e, 3])
        out[f"axial {name}"] = _dt(k, im, af[e, 5])
    ri, rf = t[11], t[12]
    for e, name in enumerate(fam["rotational"].names):
        a, b = ri[e, 0], ri[e, 1]
        k = max(_slope_max(asm, ri[e, 2]) * rf[e, 2], _slope_max(asm, ri[e, 3]) * rf[e, 3]) + rf[e, 6]
        im = sum(float(asm.inv_mass[x, 2]) for x in (a, b) if asm.kind[x] == 0)
        out[f"rotational {name}"] = _dt(k, im, rf[e, 1])
    bi, bf = t[15], t[16]
    for e, name in enumerate(fam["bushing"].names):
        a, b = bi[e, 0], bi[e, 1]
        im = _inv_m(asm, a, bf[e, 0], bf[e, 1]) + _inv_m(asm, b, bf[e, 2], bf[e, 3])
        out[f"bushing {name}"] = _dt(max(bf[e, 4], bf[e, 5]), im, max(bf[e, 6], bf[e, 7]))
        imr = sum(float(asm.inv_mass[x, 2]) for x in (a, b) if asm.kind[x] == 0)
        out[f"bushing {name} (rotation)"] = _dt(bf[e, 8], imr, bf[e, 9])
    ei, ef = t[19], t[20]
    for e, name in enumerate(fam["beam"].names):
        a, b = ei[e, 0], ei[e, 1]
        sc = ef[e, 17]
        length = ef[e, 4]
        im = _inv_m(asm, a, ef[e, 0], ef[e, 1]) + _inv_m(asm, b, ef[e, 2], ef[e, 3])
        k_ax = sc * max(ef[e, 8], ef[e, 9])
        k_lat = sc * ef[e, 11] / (length * length)
        kb = sc * (max(_slope_max(asm, ei[e, 2]) * ef[e, 15], _slope_max(asm, ei[e, 3]) * ef[e, 16])
                   if ei[e, 2] >= 0 else ef[e, 10])
        imr = sum(float(asm.inv_mass[x, 2]) for x in (a, b) if asm.kind[x] == 0)
        out[f"beam {name} (axial)"] = _dt(k_ax, im, ef[e, 12])
        out[f"beam {name} (shear)"] = _dt(k_lat, im, ef[e, 14] / (length * length))
        out[f"beam {name} (bending)"] = _dt(kb + 0.25 * sc * ef[e, 11], imr, ef[e, 13])
    fi, ff = t[23], t[24]
    rt_start, rt_cid = t[4], t[6]
    for e, name in enumerate(fam["foam"].names):
        a, s = fi[e, 0], fi[e, 1]
        tab = int(ff[e, 21])
        slope = max(_slope_max(asm, rt_cid[i]) for i in range(rt_start[tab], rt_start[tab + 1]))
        k = ff[e, 7] * slope * ff[e, 8] * max(1.0, ff[e, 9]) / ff[e, 6] + ff[e, 19]
        im = _inv_m(asm, a, ff[e, 0], ff[e, 1]) + (_inv_m(asm, s) if fi[e, 3] == 0 else 0.0)
        if fi[e, 3] == 1:
            im += max(float(asm.inv_mass[n, 1]) for n in t[39])
        out[f"foam {name}"] = _dt(k, im)
    ci, cf = t[27], t[28]
    for e, name in enumerate(fam["contact"].names):
        a, s = ci[e, 0], ci[e, 1]
        im = _inv_m(asm, a, cf[e, 0], cf[e, 1]) + _inv_m(asm, s)
        out[f"contact {name}"] = _dt(max(cf[e, 7], cf[e, 10]), im, cf[e, 8])
    li, lf = t[31], t[32]
    bl_start, bl_body = t[35], t[36]
    for e, name in enumerate(fam["belt"].names):
        k = max(lf[e, 1], _slope_max(asm, li[e, 0]))
        bodies = bl_body[bl_start[e]:bl_start[e + 1]]
        im = max(_inv_m(asm, int(x)) for x in bodies)
        out[f"belt {name}"] = _dt(2.0 * k, im, lf[e, 2])
    mq, mf = t[40], t[41]
    if len(fam["mesh"].names):
        share = np.zeros(len(asm.kind))
        for e in range(mq.shape[0]):
            share[mq[e, :4]] += 1.0
    for e, name in enumerate(fam["mesh"].names):
        out[f"mesh {name}"] = _mesh_dt(asm, mq[e], mf[e], share)
    return out


def _mesh_dt(asm: Assembly, ints, flts, share) -> float:
    """Stable step of one foam quad: the highest frequency of its 8x8 stiffness (one-point
    strain with the largest tangent modulus of its curves, shear modulus E/2 as for zero
    Poisson's ratio, plus the hourglass stiffness) on its share of the node masses (each node's
    mass split evenly between the quads that hold it, so that no assembled frequency exceeds the
    largest element one), over the degrees of freedom that move (free nodes, free components)."""
    slope = max(_slope_max(asm, ints[4]), _slope_max(asm, ints[5]))
    e_t = max(slope * flts[17] * max(1.0, flts[18]), flts[21])
    vol = flts[16]
    grad = flts[8:16].reshape(4, 2)
    gam = flts[25:29]
    bmat = np.zeros((3, 8))
    for i in range(4):
        bmat[0, 2 * i] = grad[i, 0]
        bmat[1, 2 * i + 1] = grad[i, 1]
        bmat[2, 2 * i] = grad[i, 1]
        bmat[2, 2 * i + 1] = grad[i, 0]
    k = vol * bmat.T @ np.diag([e_t, e_t, 0.5 * e_t]) @ bmat
    hg = np.zeros((8, 8))
    hg[0::2, 0::2] = np.outer(gam, gam)
    hg[1::2, 1::2] = np.outer(gam, gam)
    k = k + flts[22] * hg
    inv_m = np.zeros(8)
    for i in range(4):
        n = int(ints[i])
        if asm.kind[n] == 0:
            inv_m[2 * i:2 * i + 2] = asm.inv_mass[n, :2] * share[n]
    live = inv_m > 0
    if not live.any():
        return math.inf
    sq = np.sqrt(inv_m[live])
    a = sq[:, None] * k[np.ix_(live, live)] * sq[None, :]
    w2 = float(np.max(np.linalg.eigvalsh(a)))
    if w2 <= 0:
        return math.inf
    w = math.sqrt(w2)
    # hourglass viscosity (coefficient khg * damping_time on the hourglass mode)
    c_hg = flts[22] * flts[23]
    zeta = c_hg * float(np.sum((hg[np.ix_(live, live)].diagonal()) * inv_m[live])) / (2 * w)
    return 2.0 / w * (math.sqrt(1 + zeta * zeta) - zeta)


def stable_time_step(asm: Assembly) -> tuple[float, str]:
    steps = element_time_steps(asm)
    name = min(steps, key=steps.get)
    return steps[name], name
