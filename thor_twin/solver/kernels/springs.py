"""Discrete elements: translational springs-dampers between two body points, rotational
springs-dampers on the relative angle of two bodies, and 3-DOF bushings (pins, load-cell
mounts).

Curve-based elements take their elastic force from :func:`curves.hysteretic` (separate loading
and unloading curves, scales), add linear viscous damping and penalty stops beyond
``stop_lo`` / ``stop_hi``. Energy: the elastic part goes to ``energy[0]`` (internal), the viscous
part to ``energy[1]`` (damping), both by the trapezoidal rule on the element's deformation.

Every kernel writes, per element, the load it puts on its body ``b`` into ``out``
(:func:`rigid.store_load`): ``(Fx, Fz, pure moment, x, z of the point of application, scalar)``
in the sled frame — load cells are sums of these.
"""
from __future__ import annotations

# hash of the kernel modules, so that numba recompiles this one (see kernels/__init__.py)
SOURCES_STAMP = "11c56b25354187ec"

import math

from numba import njit

from .curves import account_work, hysteretic, mode_work
from .rigid import apply_force, point_offset, store_load, to_body

# column layouts (documented once, used by the builder)
AXIAL_F = ("lax", "laz", "lbx", "lbz", "length0", "damping", "load_scale", "unload_scale",
           "stop_lo", "stop_hi", "stop_stiffness")
ROT_F = ("theta0", "damping", "load_scale", "unload_scale", "stop_lo", "stop_hi", "stop_stiffness")
BUSH_F = ("lax", "laz", "lbx", "lbz", "kx", "kz", "cx", "cz", "kr", "cr", "theta0")
STATE_W = 10
OUT_W = 6


@njit(cache=True, inline="always")
def _stop(d, lo, hi, k):
    if d > hi:
        return k * (d - hi)
    if d < lo:
        return k * (d - lo)
    return 0.0


@njit(cache=True, _nrt=False)
def axial_forces(q, f, tc, ts, ints, flts, st, out, cx, cy, cs, dt, first, energy):
    """Translational spring-dampers along the line between two body points.

    Deformation d = length - length0 (elongation positive); the force is positive in tension.
    Returns the index of the first element with a non-finite force, or -1.
    """
    bad = -1
    for e in range(ints.shape[0]):
        a = ints[e, 0]
        b = ints[e, 1]
        rax, raz = point_offset(tc, ts, a, flts[e, 0], flts[e, 1])
        rbx, rbz = point_offset(tc, ts, b, flts[e, 2], flts[e, 3])
        dx = q[b, 0] + rbx - q[a, 0] - rax
        dz = q[b, 1] + rbz - q[a, 1] - raz
        length = math.sqrt(dx * dx + dz * dz)
        if length < 1e-12:
            ux, uz = 1.0, 0.0
        else:
            ux, uz = dx / length, dz / length
        d = length - flts[e, 4]
        fel = hysteretic(cx, cy, cs, ints[e, 2], ints[e, 3], flts[e, 6], flts[e, 7], d, st[e], 0)
        fel += _stop(d, flts[e, 8], flts[e, 9], flts[e, 10])
        if first:
            st[e, 2] = d
        rate = (d - st[e, 2]) / dt
        fd = flts[e, 5] * rate
        account_work(st, e, d, fel, fd, energy, not first)
        force = fel + fd
        if not math.isfinite(force) and bad < 0:
            bad = e
        apply_force(f, a, rax, raz, force * ux, force * uz)
        apply_force(f, b, rbx, rbz, -force * ux, -force * uz)
        store_load(out, e, -force * ux, -force * uz, 0.0, q[b, 0] + rbx, q[b, 1] + rbz, force)
    return bad


@njit(cache=True, _nrt=False)
def rotational_forces(q, f, ints, flts, st, out, cx, cy, cs, dt, first, energy):
    """Rotational spring-dampers on d = phi_b - phi_a - theta0 (rad); moment on b is -M(d)."""
    bad = -1
    for e in range(ints.shape[0]):
        a = ints[e, 0]
        b = ints[e, 1]
        d = q[b, 2] - q[a, 2] - flts[e, 0]
        mel = hysteretic(cx, cy, cs, ints[e, 2], ints[e, 3], flts[e, 2], flts[e, 3], d, st[e], 0)
        mel += _stop(d, flts[e, 4], flts[e, 5], flts[e, 6])
        if first:
            st[e, 2] = d
        md = flts[e, 1] * (d - st[e, 2]) / dt
        account_work(st, e, d, mel, md, energy, not first)
        m = mel + md
        if not math.isfinite(m) and bad < 0:
            bad = e
        f[a, 2] += m
        f[b, 2] -= m
        store_load(out, e, 0.0, 0.0, -m, q[b, 0], q[b, 1], m)
    return bad


@njit(cache=True, _nrt=False)
def bushing_forces(q, f, tc, ts, ints, flts, st, out, dt, first, energy):
    """Linear 3-DOF bushings: relative displacement of point b from point a in body a's frame
    (stiffness kx, kz, damping cx, cz) and relative rotation (kr, cr). A pin has kr = 0; a load
    cell mount is stiff in all three. The frame term (kz - kx) dlx dlz on body a keeps an
    anisotropic bushing conservative."""
    bad = -1
    for e in range(ints.shape[0]):
        a = ints[e, 0]
        b = ints[e, 1]
        rax, raz = point_offset(tc, ts, a, flts[e, 0], flts[e, 1])
        rbx, rbz = point_offset(tc, ts, b, flts[e, 2], flts[e, 3])
        dx = q[b, 0] + rbx - q[a, 0] - rax
        dz = q[b, 1] + rbz - q[a, 1] - raz
        dlx, dlz = to_body(tc, ts, a, dx, dz)
        dth = q[b, 2] - q[a, 2] - flts[e, 10]
        kx, kz, kr = flts[e, 4], flts[e, 5], flts[e, 8]
        if first:
            st[e, 0] = dlx
            st[e, 1] = dlz
            st[e, 2] = dth
        fx_el = kx * dlx
        fz_el = kz * dlz
        m_el = kr * dth
        fdx = flts[e, 6] * (dlx - st[e, 0]) / dt
        fdz = flts[e, 7] * (dlz - st[e, 1]) / dt
        mdr = flts[e, 9] * (dth - st[e, 2]) / dt
        # state: 0-2 deformations (dlx, dlz, dth), 3-5 elastic, 6-8 viscous loads
        wx, wdx = mode_work(st, e, 0, 3, 6, dlx, fx_el, fdx)
        wz, wdz = mode_work(st, e, 1, 4, 7, dlz, fz_el, fdz)
        wr, wdr = mode_work(st, e, 2, 5, 8, dth, m_el, mdr)
        if not first:
            energy[0] += wx + wz + wr
            energy[1] += wdx + wdz + wdr
        flx = fx_el + fdx
        flz = fz_el + fdz
        mr = m_el + mdr
        # force on b in the sled frame (restoring), equal and opposite on a
        fax, faz = point_offset(tc, ts, a, flx, flz)
        fbx = -fax
        fbz = -faz
        m_frame = (kz - kx) * dlx * dlz
        if not (math.isfinite(fbx) and math.isfinite(fbz) and math.isfinite(mr)) and bad < 0:
            bad = e
        apply_force(f, b, rbx, rbz, fbx, fbz)
        apply_force(f, a, rax, raz, -fbx, -fbz)
        f[b, 2] -= mr
        f[a, 2] += mr + m_frame
        store_load(out, e, fbx, fbz, -mr,
                   q[b, 0] + rbx, q[b, 1] + rbz, math.sqrt(fbx * fbx + fbz * fbz))
    return bad
