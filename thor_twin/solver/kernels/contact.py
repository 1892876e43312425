"""Penalty contact with friction: circles fixed in bodies against planes fixed in bodies (the
sled / seat is body 0, fixed).

Normal force ``k p + c dp/dt`` (never pulling) for penetration ``p``; friction is elastic-slip
Coulomb (a tangential spring ``k_t`` that slips at ``mu * Fn``), so sticking holds a static load
and sliding dissipates. Both forces act at the contact point on the circle's body and, equal and
opposite, on the coincident material point of the plane's body, so the pair does no work except
through deformation. Contact energy (penalty storage, damping and friction) goes to energy[2].
"""
from __future__ import annotations

# hash of the kernel modules, so that numba recompiles this one (see kernels/__init__.py)
SOURCES_STAMP = "11c56b25354187ec"

import math

from numba import njit

from .rigid import apply_force, point_offset, store_load, to_body

CONTACT_F = ("lax", "laz", "radius", "p0x", "p0z", "nx", "nz", "stiffness", "damping", "mu",
             "k_tangential")


@njit(cache=True, inline="always")
def to_frame(q, tc, ts, s, px, pz):
    """World point -> coordinates in body s's frame."""
    return to_body(tc, ts, s, px - q[s, 0], pz - q[s, 1])


@njit(cache=True, inline="always")
def elastic_slip(st, ia, tau, fn, mu, kt):
    """Tangential force (on the circle's body, along the plane's tangent) of an elastic-slip
    Coulomb friction with its anchor in st[ia]."""
    if mu <= 0.0 or kt <= 0.0 or fn <= 0.0:
        st[ia] = tau
        return 0.0
    ft = -kt * (tau - st[ia])
    lim = mu * fn
    if ft > lim:
        ft = lim
        st[ia] = tau + ft / kt
    elif ft < -lim:
        ft = -lim
        st[ia] = tau + ft / kt
    return ft


@njit(cache=True, inline="always")
def apply_pair(q, f, tc, ts, a, s, px, pz, fn, ft, nx, nz):
    """Normal + tangential force (in body s's frame along n and t = (nz, -nx)) on body a at the
    world point (px, pz), and the reaction on body s at the same point."""
    tx, tz = nz, -nx
    fx, fz = point_offset(tc, ts, s, fn * nx + ft * tx, fn * nz + ft * tz)
    apply_force(f, a, px - q[a, 0], pz - q[a, 1], fx, fz)
    apply_force(f, s, px - q[s, 0], pz - q[s, 1], -fx, -fz)
    return fx, fz


@njit(cache=True, _nrt=False)
def contact_forces(q, f, tc, ts, ints, flts, st, out, dt, first, energy):
    """ints: (body a with the circle, body s with the plane). State: 0 p_prev, 1 Fn_el_prev,
    2 Fn_d_prev, 3 tau anchor, 4 Ft_prev, 5 tau_prev, 6 in contact."""
    bad = -1
    for e in range(ints.shape[0]):
        a = ints[e, 0]
        s = ints[e, 1]
        rx, rz = point_offset(tc, ts, a, flts[e, 0], flts[e, 1])
        cxw = q[a, 0] + rx
        czw = q[a, 1] + rz
        lx, lz = to_frame(q, tc, ts, s, cxw, czw)
        nx, nz = flts[e, 5], flts[e, 6]
        g = (lx - flts[e, 3]) * nx + (lz - flts[e, 4]) * nz
        p = flts[e, 2] - g
        # slip coordinate of the material point in contact (centre + rolling)
        tau = lx * nz - lz * nx + flts[e, 2] * (q[a, 2] - q[s, 2])
        if first:
            st[e, 0] = p
            st[e, 5] = tau
            st[e, 3] = tau
        pp = max(p, 0.0)
        pp_prev = max(st[e, 0], 0.0)
        if p > 0.0:
            fn_el = flts[e, 7] * p
            fn_d = flts[e, 8] * (pp - pp_prev) / dt
            if fn_el + fn_d < 0.0:
                fn_d = -fn_el
        else:
            fn_el = 0.0
            fn_d = 0.0
        fn = fn_el + fn_d
        if st[e, 6] == 0.0 or p <= 0.0:
            st[e, 3] = tau  # (re)gain contact: friction starts unloaded
        ft = elastic_slip(st[e], 3, tau, fn, flts[e, 9], flts[e, 10])
        if not first:
            energy[2] += (0.5 * (st[e, 1] + fn_el) * (pp - pp_prev)
                          + 0.5 * (st[e, 2] + fn_d) * (pp - pp_prev)
                          - 0.5 * (st[e, 4] + ft) * (tau - st[e, 5]))
        st[e, 0] = p
        st[e, 1] = fn_el
        st[e, 2] = fn_d
        st[e, 4] = ft
        st[e, 5] = tau
        st[e, 6] = 1.0 if p > 0.0 else 0.0
        if not (math.isfinite(fn) and math.isfinite(ft)) and bad < 0:
            bad = e
        if fn != 0.0 or ft != 0.0:
            # contact point on the circle's surface
            nwx, nwz = point_offset(tc, ts, s, nx, nz)
            px = cxw - flts[e, 2] * nwx
            pz = czw - flts[e, 2] * nwz
            fx, fz = apply_pair(q, f, tc, ts, a, s, px, pz, fn, ft, nx, nz)
        else:
            px, pz, fx, fz = cxw, czw, 0.0, 0.0
        store_load(out, e, fx, fz, 0.0, px, pz, fn)
    return bad
