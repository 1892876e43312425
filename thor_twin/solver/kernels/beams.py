"""Planar co-rotational beams (neck pucks, lumbar flex joints).

A two-node beam between a point of body a and a point of body b (its ends rigidly attached).
In the chord frame it has three deformation modes, the exact split of the Euler-Bernoulli
stiffness: axial ``d = L - L0``, symmetric bending ``kappa = theta_b - theta_a`` (stiffness EI/L,
or a loading/unloading moment curve for rubber flex joints) and antisymmetric shear-bending
``psi = (theta_a + theta_b) / 2`` (stiffness 12 EI/L), where theta are the end rotations
relative to the chord. The generalised forces follow from the deformation energy, so the
element is conservative up to its damping and hysteresis.
"""
from __future__ import annotations

# hash of the kernel modules, so that numba recompiles this one (see kernels/__init__.py)
SOURCES_STAMP = "11c56b25354187ec"

import math

from numba import njit

from .curves import hysteretic, mode_work
from .rigid import apply_force, point_offset, store_load

BEAM_F = ("lax", "laz", "lbx", "lbz", "length0", "beta0", "phia0", "phib0", "k_tension",
          "k_compression", "k_bend", "k_shear", "c_axial", "c_bend", "c_shear", "load_scale",
          "unload_scale", "stiffness_scale")
BEAM_STATE_W = 14


@njit(cache=True, _nrt=False)
def beam_forces(q, f, tc, ts, ints, flts, st, out, cx, cy, cs, dt, first, energy):
    bad = -1
    for e in range(ints.shape[0]):
        a = ints[e, 0]
        b = ints[e, 1]
        sc = flts[e, 17]
        rax, raz = point_offset(tc, ts, a, flts[e, 0], flts[e, 1])
        rbx, rbz = point_offset(tc, ts, b, flts[e, 2], flts[e, 3])
        dx = q[b, 0] + rbx - q[a, 0] - rax
        dz = q[b, 1] + rbz - q[a, 1] - raz
        l2 = dx * dx + dz * dz
        length = math.sqrt(l2)
        ux, uz = dx / length, dz / length
        dbeta = math.atan2(dz, dx) - flts[e, 5]
        if dbeta > math.pi:
            dbeta -= 2.0 * math.pi
        elif dbeta < -math.pi:
            dbeta += 2.0 * math.pi
        th_a = q[a, 2] - flts[e, 6] - dbeta
        th_b = q[b, 2] - flts[e, 7] - dbeta
        d = length - flts[e, 4]
        kappa = th_b - th_a
        psi = 0.5 * (th_a + th_b)
        n_el = sc * (flts[e, 8] if d > 0.0 else flts[e, 9]) * d
        if ints[e, 2] >= 0:
            mb_el = sc * hysteretic(cx, cy, cs, ints[e, 2], ints[e, 3], flts[e, 15], flts[e, 16],
                                    kappa, st[e], 0)
        else:
            mb_el = sc * flts[e, 10] * kappa
        mp_el = sc * flts[e, 11] * psi
        if first:
            st[e, 2] = d
            st[e, 3] = kappa
            st[e, 4] = psi
        n_d = flts[e, 12] * (d - st[e, 2]) / dt
        mb_d = flts[e, 13] * (kappa - st[e, 3]) / dt
        mp_d = flts[e, 14] * (psi - st[e, 4]) / dt
        # state: 0-1 bending envelope, 2-4 deformations (d, kappa, psi), 5-7 elastic, 8-10
        # viscous loads
        wn, wnd = mode_work(st, e, 2, 5, 8, d, n_el, n_d)
        wb, wbd = mode_work(st, e, 3, 6, 9, kappa, mb_el, mb_d)
        wp, wpd = mode_work(st, e, 4, 7, 10, psi, mp_el, mp_d)
        if not first:
            energy[0] += wn + wb + wp
            energy[1] += wnd + wbd + wpd
        n = n_el + n_d
        mb = mb_el + mb_d
        mp = mp_el + mp_d
        # -dV/dx: axial along the chord, the shear mode through the chord angle
        gx = -dz / l2
        gz = dx / l2
        fbx = -n * ux + mp * gx
        fbz = -n * uz + mp * gz
        m_b = -mb - 0.5 * mp
        m_a = mb - 0.5 * mp
        if not (math.isfinite(fbx) and math.isfinite(fbz) and math.isfinite(m_b)) and bad < 0:
            bad = e
        apply_force(f, b, rbx, rbz, fbx, fbz)
        apply_force(f, a, rax, raz, -fbx, -fbz)
        f[b, 2] += m_b
        f[a, 2] += m_a
        store_load(out, e, fbx, fbz, m_b, q[b, 0] + rbx, q[b, 1] + rbz, n)
    return bad
