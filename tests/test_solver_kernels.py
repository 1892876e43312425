"""Solver kernels against plain Python versions and closed forms (issue 7)."""
import math

import numpy as np
import pytest

from thor_twin.solver.builder import Builder
from thor_twin.solver.kernels import integrator as integ
from thor_twin.solver.kernels.curves import (curve_eval, curve_eval_py, curve_integral, cumulative,
                                             hysteretic, pack_curves)
from thor_twin.solver.kernels import layout
from thor_twin.solver.kernels.layout import FREE
from thor_twin.solver.model import load_model
from thor_twin.units import G0

RNG = np.random.default_rng(42)


def _builder():
    return Builder(load_model(), "custom", {}, {})


def _arrays(b):
    """(tables, inverse masses, kinds, energy, status) of a built model, as the kernels take them."""
    mass = np.array(b.masses, dtype=float)
    inv = np.where(mass > 0, 1.0 / np.where(mass > 0, mass, 1.0), 0.0)
    return b.tables(), inv, np.array(b.kinds, dtype=np.int64), np.zeros(4), np.zeros(5, dtype=np.int64)


def _forces(b, q, first=True, dt=1e-4):
    t, inv, kind, e, st = _arrays(b)
    f = np.zeros_like(q)
    ok = integ.compute_forces(q, f, inv, kind, t, dt, first, e, 0.0, 0.0, st)
    assert ok
    return f, t


def _num_grad(energy, q, bodies, h=1e-7):
    g = np.zeros_like(q)
    for b in bodies:
        for c in range(3):
            qp = q.copy()
            qm = q.copy()
            qp[b, c] += h
            qm[b, c] -= h
            g[b, c] = (energy(qp) - energy(qm)) / (2 * h)
    return g


def _rot(v, a):
    c, s = math.cos(a), math.sin(a)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


# ---------------------------------------------------------------- curves
def test_curve_eval_matches_python_reference():
    xs, ys = [-1.0, -0.2, 0.0, 0.3, 1.5], [-50.0, -4.0, 0.0, 7.0, 90.0]
    cx, cy, cs = pack_curves([([0.0], [3.0]), (xs, ys)])
    for x in RNG.uniform(-3, 3, 200):
        assert curve_eval(cx, cy, cs, 1, x) == pytest.approx(curve_eval_py(xs, ys, x), abs=1e-12)
    assert curve_eval(cx, cy, cs, 0, 12.0) == 3.0
    cw = cumulative(cx, cy, cs)
    for x in (0.1, 0.7, 2.0):
        ref = np.trapezoid([curve_eval_py(xs, ys, u) for u in np.linspace(-1, x, 20001)],
                           np.linspace(-1, x, 20001))
        assert curve_integral(cx, cy, cw, cs, 1, x) == pytest.approx(ref, rel=1e-6)


def _hysteretic_py(L, U, ls, us, d, hist):
    """Plain reference: load on the envelope, unload on U shifted to leave the envelope point."""
    f = lambda c, x: curve_eval_py(c[0], c[1], x)  # noqa: E731
    def inv(c, y):  # inverse with linear extrapolation, as the curves extend
        xs, ys = c
        i = 0 if y <= ys[0] else (len(xs) - 2 if y >= ys[-1] else max(k for k in range(len(xs) - 1) if ys[k] <= y))
        return xs[i] + (y - ys[i]) * (xs[i + 1] - xs[i]) / (ys[i + 1] - ys[i])
    fl = ls * f(L, d)
    if d >= 0:
        if d >= hist[0]:
            hist[0] = d
            return fl
        fm = ls * f(L, hist[0])
        fu = us * f(U, d - (hist[0] - inv(U, fm / us)))
        return min(max(fu, 0.0), fl)
    if d <= hist[1]:
        hist[1] = d
        return fl
    fm = ls * f(L, hist[1])
    fu = us * f(U, d - (hist[1] - inv(U, fm / us)))
    return max(min(fu, 0.0), fl)


def test_hysteretic_loading_unloading_matches_reference():
    L = ([-1.0, 0.0, 0.4, 1.0], [-300.0, 0.0, 50.0, 400.0])
    U = ([-0.5, 0.0, 0.2, 0.5], [-300.0, 0.0, 50.0, 400.0])
    cx, cy, cs = pack_curves([L, U])
    hist = np.zeros(2)
    hist_py = [0.0, 0.0]
    path = np.concatenate([np.linspace(0, 0.8, 30), np.linspace(0.8, -0.6, 50), np.linspace(-0.6, 0.9, 60)])
    forces = []
    elastic = []
    hist_el = np.zeros(2)
    for d in path:
        a = hysteretic(cx, cy, cs, 0, 1, 1.3, 0.9, d, hist, 0)
        b = _hysteretic_py(L, U, 1.3, 0.9, d, hist_py)
        assert a == pytest.approx(b, abs=1e-9)
        forces.append(a)
        elastic.append(hysteretic(cx, cy, cs, 0, -1, 1.3, 0.9, d, hist_el, 0))
    # the loops dissipate: the path ends on the loading curve, so the work done beyond that of the
    # nonlinear elastic element (no unloading curve) is what the loops kept (about 19 against 140)
    def work(fs):
        return np.sum(0.5 * (np.array(fs[1:]) + fs[:-1]) * np.diff(path))
    assert work(forces) - work(elastic) > 0.1 * work(elastic)


# ---------------------------------------------------------------- closed forms
def _spring_mass(k=2.0e4, m=3.0, x0=0.01, dt=2e-5, n_out=4000, rate=10_000.0):
    b = _builder()
    body = b.add_body("mass", FREE, mass=m, inertia=1.0, cg=(0.5, 0.0))
    cid = b.curve([(-1.0, -k), (0.0, 0.0), (1.0, k)])
    b.axial("spring", 0, body, (0.0, 0.0), (0.5, 0.0), cid)
    t, inv, kind, e, st = _arrays(b)
    q = np.array(b.q0, dtype=float)
    q[body, 0] += x0
    v = np.zeros_like(q)
    f = np.zeros_like(q)
    nb = q.shape[0]
    ne = 1
    hq, hv, ha = (np.zeros((n_out, nb, 3)) for _ in range(3))
    ho = np.zeros((n_out, ne, 6))
    he = np.zeros((n_out, 5))
    n_sub = round(1 / (rate * dt))
    no_trig = np.zeros((0, 2, nb))   # no trig history (as kernels/batch.py)
    integ.initialize(q, v, f, inv, kind, t, dt, e, 0.0, 0.0, st, hq, hv, ha, ho, he, no_trig,
                     np.arange(ne))
    done = integ.advance(q, v, f, inv, kind, t, dt, n_sub, e, np.zeros_like(q), np.zeros(n_out),
                         np.zeros(n_out), np.zeros(0, dtype=np.int64), np.zeros((n_out, 0, 3)), 1,
                         np.array([True]), st, hq, hv, ha, ho, he, no_trig, np.arange(ne))
    assert done == n_out - 1
    return np.arange(n_out) / rate, hq[:, body, 0] - 0.5, he


def test_spring_mass_period_and_amplitude_match_closed_form():
    k, m, x0 = 2.0e4, 3.0, 0.01
    t, x, he = _spring_mass(k, m, x0)
    period = 2 * math.pi * math.sqrt(m / k)
    # upward zero crossings, interpolated
    i = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
    tc = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    measured = np.mean(np.diff(tc))
    assert measured == pytest.approx(period, rel=1e-3)
    assert np.max(np.abs(x)) == pytest.approx(x0, rel=1e-3)
    assert np.min(x) == pytest.approx(-x0, rel=1e-3)
    # energy: kinetic energy gained = elastic energy released (internal counts from t0)
    e0 = 0.5 * k * x0 ** 2
    assert np.max(he[:, 0]) == pytest.approx(e0, rel=1e-3)
    assert np.max(np.abs(he[:, 0] + he[:, 1])) < 1e-3 * e0


def test_free_flight_conserves_energy():
    b = _builder()
    body = b.add_body("ball", FREE, mass=2.0, inertia=0.05, cg=(0.0, 0.0))
    t, inv, kind, e, st = _arrays(b)
    q = np.array(b.q0, dtype=float)
    v = np.zeros_like(q)
    v[body] = (3.0, 5.0, 12.0)
    f = np.zeros_like(q)
    n = 3000
    hq, hv, ha = (np.zeros((n, 2, 3)) for _ in range(3))
    ho = np.zeros((n, 0, 6))
    he = np.zeros((n, 5))
    ht = np.full((n, 2, 2), np.nan)
    g = -G0
    no_rows = np.zeros(0, dtype=np.int64)
    integ.initialize(q, v, f, inv, kind, t, 5e-5, e, 0.0, g, st, hq, hv, ha, ho, he, ht, no_rows)
    integ.advance(q, v, f, inv, kind, t, 5e-5, 2, e, np.zeros_like(q), np.zeros(n), np.full(n, g),
                  np.zeros(0, dtype=np.int64), np.zeros((n, 0, 3)), 1, np.array([True]), st,
                  hq, hv, ha, ho, he, ht, no_rows)
    # the trig history: cos / sin of every recorded body angle, bit for bit
    for b_ in range(2):
        phi = hq[:, b_, 2]
        assert np.array_equal(ht[:, 0, b_].view(np.int64), np.cos(phi).view(np.int64))
        assert np.array_equal(ht[:, 1, b_].view(np.int64), np.sin(phi).view(np.int64))
        assert np.array_equal(ht[:, 0, b_], [math.cos(x) for x in phi])
    ke, w = he[:, 0], he[:, 4]
    err = np.max(np.abs(ke - ke[0] - w)) / np.max(np.abs(ke))
    assert err < 1e-6
    # the trajectory is the parabola
    tt = np.arange(n) / 1e4
    assert np.allclose(hq[:, body, 1], 5.0 * tt + 0.5 * g * tt ** 2, atol=1e-9)
    assert np.allclose(hq[:, body, 2], 12.0 * tt, atol=1e-9)


# ---------------------------------------------------------------- element forces vs energy gradients
@pytest.mark.slow
def test_beam_forces_are_the_gradient_of_the_beam_energy():
    b = _builder()
    a = b.add_body("a", FREE, mass=1.0, inertia=0.01, cg=(0.0, 0.0), angle=0.1)
    c = b.add_body("c", FREE, mass=1.0, inertia=0.01, cg=(0.05, 0.3), angle=-0.2)
    kt, kc, kb, ks = 2e5, 4e5, 300.0, 3600.0
    b.beam("beam", a, c, (0.01, 0.05), (0.03, 0.25), kt, kc, kb, ks, 0.0, 0.0, 0.0, scale=1.3)
    q0 = np.array(b.q0, dtype=float)
    fl = b.fam["beam"].flts[0]
    la = np.array(fl[layout.BEAM_LAX:layout.BEAM_LAZ + 1])
    lb = np.array(fl[layout.BEAM_LBX:layout.BEAM_LBZ + 1])

    def energy(q):  # plain Python beam energy
        pa = q[a, :2] + _rot(la, q[a, 2])
        pb = q[c, :2] + _rot(lb, q[c, 2])
        d = pb - pa
        length = np.hypot(*d)
        dbeta = math.atan2(d[1], d[0]) - fl[layout.BEAM_BETA0]
        ta = q[a, 2] - fl[layout.BEAM_PHIA0] - dbeta
        tb = q[c, 2] - fl[layout.BEAM_PHIB0] - dbeta
        dl = length - fl[layout.BEAM_LENGTH0]
        kax = kt if dl > 0 else kc
        return 1.3 * (0.5 * kax * dl ** 2 + 0.5 * kb * (tb - ta) ** 2 + 0.5 * ks * (0.5 * (ta + tb)) ** 2)

    for _ in range(5):
        q = q0.copy()
        q[1:, :2] += RNG.normal(0, 0.004, (2, 2))
        q[1:, 2] += RNG.normal(0, 0.05, 2)
        f, _ = _forces(b, q)
        g = _num_grad(energy, q, (a, c))
        assert np.allclose(f[1:], -g[1:], rtol=1e-5, atol=1e-4)


def test_bushing_and_belt_forces_are_energy_gradients():
    b = _builder()
    a = b.add_body("a", FREE, mass=1.0, inertia=0.01, cg=(0.0, 0.0), angle=0.3)
    c = b.add_body("c", FREE, mass=1.0, inertia=0.01, cg=(0.1, 0.05))
    kx, kz, kr = 1e5, 3e5, 50.0
    b.bushing("bush", a, c, (0.05, 0.02), kx, kz, 0.0, 0.0, kr, 0.0)
    b.belt("strap", [(0, (-0.2, 0.3)), (a, (0.0, 0.1)), (c, (0.2, -0.1))], 5e4, 0.0)
    q0 = np.array(b.q0, dtype=float)
    bf = b.fam["bushing"].flts[0]
    length0 = b.fam["belt"].flts[0][layout.BELT_LENGTH0]
    pts = b.belt_pts[0]

    def energy(q):
        pa = q[a, :2] + _rot(bf[layout.BUSH_LAX:layout.BUSH_LAZ + 1], q[a, 2])
        pb = q[c, :2] + _rot(bf[layout.BUSH_LBX:layout.BUSH_LBZ + 1], q[c, 2])
        dl = _rot(pb - pa, -q[a, 2])
        dth = q[c, 2] - q[a, 2] - bf[layout.BUSH_THETA0]
        e = 0.5 * kx * dl[0] ** 2 + 0.5 * kz * dl[1] ** 2 + 0.5 * kr * dth ** 2
        w = [q[bb, :2] + _rot((lx, lz), q[bb, 2]) for bb, lx, lz in pts]
        length = sum(np.hypot(*(w[i + 1] - w[i])) for i in range(len(w) - 1))
        d = length - length0
        return e + (0.5 * 5e4 * d ** 2 if d > 0 else 0.0)

    for _ in range(5):
        q = q0.copy()
        # c pulled 14 mm along the strap (straight through a's point at q0): taut in every draw
        q[1:, :2] += RNG.normal(0, 0.003, (2, 2)) + np.array([[0.0, -0.004], [0.01, -0.01]])
        q[1:, 2] += RNG.normal(0, 0.05, 2)
        f, t = _forces(b, q)
        assert t[layout.BELT_OUT][0, layout.OUT_SCALAR] > 0.0   # the strap's tension (its output row), else it goes unchecked
        g = _num_grad(energy, q, (a, c))
        assert np.allclose(f[1:], -g[1:], rtol=1e-5, atol=2e-3)


def test_foam_quasi_static_force_matches_reference_and_unloads_with_hu():
    b = _builder()
    a = b.add_body("pelvis", FREE, mass=20.0, inertia=0.1, cg=(0.0, 0.1))
    b.foam("flesh", a, 0, (0.0, 0.0), (0.0, -0.03), (0.0, 1.0), "pelvis_flesh")
    fp = load_model().parts["pelvis_flesh"]
    xs = [x for x, _ in fp["curves"][0]]
    ys = [y for _, y in fp["curves"][0]]
    q = np.array(b.q0, dtype=float)
    for comp in (0.003, 0.009, 0.015, 0.021):
        q[a, 1] = 0.1 - comp
        f, _ = _forces(b, q)
        ref = fp["area"] * fp["qs_scale"] * curve_eval_py(xs, ys, comp / fp["thickness"])
        assert f[a, 1] == pytest.approx(ref, rel=1e-9)
    # slow load to 0.6 strain, then unload: below the loading curve, by the HU rule
    t, inv, kind, e, st = _arrays(b)
    f = np.zeros_like(q)
    first = True
    unloading = []
    path = np.concatenate([np.linspace(0, 0.018, 400), np.linspace(0.018, 0.006, 300)])
    for comp in path:
        q[a, 1] = 0.1 - comp
        integ.compute_forces(q, f, inv, kind, t, 1.0, first, e, 0.0, 0.0, st)
        first = False
        unloading.append((comp, f[a, 1]))
    comp, force = unloading[-1]
    eps = comp / fp["thickness"]
    sig0 = curve_eval_py(xs, ys, eps)
    w = lambda x: np.trapezoid([curve_eval_py(xs, ys, u) for u in np.linspace(0, x, 4001)], np.linspace(0, x, 4001))  # noqa: E731
    ratio = w(eps) / w(0.6)
    ref = fp["area"] * sig0 * (1 - (1 - fp["hu"]) * (1 - ratio ** fp["shape"]))
    assert force == pytest.approx(ref, rel=2e-3)
    # internal energy = the work done on the foam along the path (trapezoids of the reference
    # forces: loading curve up to 0.6, HU unloading below it), about 5x what the loading curve
    # stores at the end strain: the loop kept the rest
    h0, area = fp["thickness"], fp["area"] * fp["qs_scale"]
    ref_f = [area * curve_eval_py(xs, ys, c / h0) for c in path[:400]]
    wm = _curve_area_py(xs, ys, 0.6)
    ref_f += [area * curve_eval_py(xs, ys, c / h0)
              * (1 - (1 - fp["hu"]) * (1 - (_curve_area_py(xs, ys, c / h0) / wm) ** fp["shape"]))
              for c in path[400:]]
    ref_w = np.sum(0.5 * (np.array(ref_f[1:]) + ref_f[:-1]) * np.diff(path))
    assert e[0] == pytest.approx(ref_w, rel=1e-6)


def test_contact_penalty_and_elastic_slip_friction_reference():
    b = _builder()
    a = b.add_body("ball", FREE, mass=1.0, inertia=0.01, cg=(0.0, 0.05))
    b.p["back_contact"] = dict(b.p["back_contact"], friction=0.5, stiffness=1e5, damping=0.0, radius=0.06)
    b.contact("c", a, 0, (0.0, 0.05), "back_contact", (0.0, 0.0), (0.0, 1.0), k_t=1e5)
    t, inv, kind, e, st = _arrays(b)
    q = np.array(b.q0, dtype=float)
    f = np.zeros_like(q)
    integ.compute_forces(q, f, inv, kind, t, 1e-4, True, e, 0.0, 0.0, st)
    assert f[a, 1] == pytest.approx(1e5 * 0.01)  # 10 mm penetration
    anchor = 0.0
    for dx in np.linspace(0, 0.02, 41)[1:]:
        q[a, 0] = dx
        integ.compute_forces(q, f, inv, kind, t, 1e-4, False, e, 0.0, 0.0, st)
        # Python reference of elastic-slip Coulomb friction
        ft = -1e5 * (dx - anchor)
        if abs(ft) > 0.5 * 1000.0:
            ft = math.copysign(500.0, ft)
            anchor = dx + ft / 1e5
        assert f[a, 0] == pytest.approx(ft, rel=1e-9, abs=1e-9)
    # contact work: the tangential spring stores 0.5 * 500 N * 5 mm while sticking, sliding the
    # other 15 mm at 500 N dissipates 7.5 J (the penetration does not change)
    assert e[2] == pytest.approx(0.5 * 500.0 * 0.005 + 500.0 * 0.015, rel=1e-9)


def test_numba_cache_stamp_is_current():
    """Every kernel module that compiles in kernels of another module must change whenever any
    kernel changes (numba's cache only watches the file of the cached function)."""
    import importlib

    from thor_twin.solver.kernels import stamp, stamped_modules

    stamped = stamped_modules()
    assert {"integrator.py", "static.py", "springs.py", "foam.py"} <= {p.name for p in stamped}
    for p in stamped:
        mod = importlib.import_module(f"thor_twin.solver.kernels.{p.stem}")
        assert getattr(mod, "SOURCES_STAMP", None) == stamp(), (
            f"stale SOURCES_STAMP in kernels/{p.name}: run python -c "
            "'from thor_twin.solver.kernels import write_stamp; write_stamp()'")


# ---------------------------------------------------------------- meshed cushion
def _curve_area_py(xs, ys, x):
    """Exact integral from 0 to x >= 0 of the piecewise-linear curve (trapezoids between its
    points, so that the energy's derivative is the curve itself)."""
    u = [0.0] + [p for p in xs if 0.0 < p < x] + [x]
    return sum(0.5 * (curve_eval_py(xs, ys, a) + curve_eval_py(xs, ys, b)) * (b - a)
               for a, b in zip(u, u[1:]))


def _bumpy_surface(n=7, seed=3):
    rng = np.random.default_rng(seed)
    xs = np.cumsum(rng.uniform(0.03, 0.05, n)) - 0.1
    zs = np.clip(rng.normal(0.0, 0.004, n), -0.008, 0.008)
    return xs, zs


def test_surface_gap_matches_python_reference_and_its_gradient():
    from thor_twin.solver.kernels.mesh import surface_gap, surface_gap_py

    xs, zs = _bumpy_surface()
    q = np.zeros((len(xs), 3))
    q[:, 0], q[:, 1] = xs, zs
    nodes = np.arange(len(xs), dtype=np.int64)
    pts = list(zip(xs, zs))
    h = 1e-7
    for px in np.concatenate([RNG.uniform(xs[0] - 0.02, xs[-1] + 0.02, 60), xs,
                              0.5 * (xs[1:] + xs[:-1])]):
        pz = 0.02 + RNG.normal(0, 0.01)
        g, m, i0, w0, w1, w2 = surface_gap(q, nodes, px, pz)
        assert g == pytest.approx(surface_gap_py(pts, (px, pz)), abs=1e-12)
        assert 0.0 <= min(w0, w1, w2) and max(w0, w1, w2) <= 1.0 and w0 + w1 + w2 == pytest.approx(1.0)
        if min(abs(px - xs[0]), abs(px - xs[-1])) < 1e-6:
            continue   # at an end node the slope changes to the flat extension
        # dg/dp = (-m, 1); dg/dx_n = w_n (m, -1) for the three nodes, 0 for the others
        gx = (surface_gap_py(pts, (px + h, pz)) - surface_gap_py(pts, (px - h, pz))) / (2 * h)
        assert gx == pytest.approx(-m, abs=1e-5)
        w = np.zeros(len(xs))
        w[i0:i0 + 3] = (w0, w1, w2)
        for k in range(len(xs)):
            for c, ref in ((0, w[k] * m), (1, -w[k])):
                qp = [list(p) for p in pts]
                qm = [list(p) for p in pts]
                qp[k][c] += h
                qm[k][c] -= h
                num = (surface_gap_py(qp, (px, pz)) - surface_gap_py(qm, (px, pz))) / (2 * h)
                assert num == pytest.approx(ref, abs=1e-5)
    # a flat, evenly meshed surface is flat exactly
    q[:, 1] = -0.099
    for px in np.linspace(xs[0], xs[-1], 37):
        assert surface_gap(q, nodes, px, 0.0)[:2] == pytest.approx((0.099, 0.0), abs=1e-15)


def test_flesh_on_the_mesh_surface_forces_are_the_foam_energy_gradient():
    b = _builder()
    xs, zs = _bumpy_surface()
    nodes = [b.add_body(f"cushion_node_{i}_1", FREE, mass=0.02, inertia=1e-6, cg=(x, z))
             for i, (x, z) in enumerate(zip(xs, zs))]
    b.mesh_top = nodes
    a = b.add_body("pelvis", FREE, mass=20.0, inertia=0.1, cg=(0.02, 0.06), angle=0.2)
    b.foam("flesh", a, 0, (0.03, 0.025), (0.0, 0.0), (0.0, 1.0), "pelvis_flesh", surface_kind=1)
    fp = load_model().parts["pelvis_flesh"]
    xc = [x for x, _ in fp["curves"][0]]
    yc = [y for _, y in fp["curves"][0]]
    la = b.fam["foam"].flts[0][layout.FOAM_LAX:layout.FOAM_LAZ + 1]
    from thor_twin.solver.kernels.mesh import surface_gap_py

    def energy(q):  # plain Python: quasi-static loading curve over the gap along z
        p = q[a, :2] + _rot(la, q[a, 2])
        c = fp["thickness"] - surface_gap_py([tuple(q[n, :2]) for n in nodes], p)
        if c <= 0:
            return 0.0
        return fp["area"] * fp["qs_scale"] * fp["thickness"] * _curve_area_py(xc, yc, c / fp["thickness"])

    q0 = np.array(b.q0, dtype=float)
    for k in range(6):
        q = q0.copy()
        q[a, 0] += -0.1 + 0.04 * k    # along the surface, over several spans and an end
        q[a, 1] -= 0.004 * (k % 3)
        f, _ = _forces(b, q)
        assert 0 < f[a, 1] < 2e4   # loaded, not bottomed out
        g = _num_grad(energy, q, nodes + [a], h=1e-7)
        assert np.allclose(f[1:], -g[1:], rtol=1e-5, atol=1e-4 * f[a, 1])
        assert np.allclose(f[1:, :2].sum(axis=0), 0.0, atol=1e-9)   # action = reaction


def test_mesh_forces_are_the_gradient_of_the_quad_energy():
    from thor_twin.solver.assemble import _build_cushion

    b = _builder()
    _build_cushion(b, load_model(), -0.099, {"thickness": 0.04, "stiffness_scale": 1.0})
    cp = load_model().parts["seat_cushion"]
    xc = [x for x, _ in cp["curves"][0]]
    yc = [y for _, y in cp["curves"][0]]
    mesh = b.fam["mesh"]
    e0 = yc[1] / xc[1]

    def w_dir(e):  # strain energy density of one principal direction, quasi-static loading
        if e >= 0:
            return 0.5 * e0 * e * e
        return _curve_area_py(xc, yc, -e)

    def energy(q):  # plain Python: one-point quads (principal stretches of F) + hourglass
        total = 0.0
        for ints, fl in zip(mesh.ints, mesh.flts):
            xn = q[ints[:4], :2]
            grad = np.array(fl[layout.MESH_BX0:layout.MESH_BZ3 + 1]).reshape(4, 2)
            F = xn.T @ grad
            s1, s2 = np.linalg.svd(F, compute_uv=False)
            total += fl[layout.MESH_VOLUME] * (w_dir(s1 - 1) + w_dir(s2 - 1))
            hg = np.array(fl[layout.MESH_GX0:layout.MESH_GX3 + 1]) @ xn
            total += 0.5 * fl[layout.MESH_HOURGLASS] * float(hg @ hg)
        return total

    q0 = np.array(b.q0, dtype=float)
    free = [i for i, k in enumerate(b.kinds) if k == FREE]
    q = q0.copy()
    q[free, :2] += RNG.normal(0, 0.0008, (len(free), 2))
    top = b.mesh_top[3:7]
    q[top, 1] -= np.array([0.002, 0.005, 0.008, 0.004])   # a dent: compression beyond the plateau
    f, _ = _forces(b, q)
    g = _num_grad(energy, q, free, h=1e-8)
    assert np.allclose(f[free, :2], -g[free, :2], rtol=1e-4, atol=2e-3)
    assert np.max(np.abs(f[free, :2])) > 1.0


def _column_by_column_jacobian():
    """The finite-difference Jacobian of the static solve as it was before the colouring (issue
    16): one column at a time (jitted here, not cached)."""
    from numba import njit

    from thor_twin.solver.kernels.static import _residual

    @njit
    def jacobian(q, f, inv_mass, kind, tables, gx, gz, dofs, jac, r2, energy, status):
        n = dofs.shape[0]
        for j in range(n):
            b, c = dofs[j, 0], dofs[j, 1]
            h = 1e-7 if c < 2 else 1e-6
            q0 = q[b, c]
            q[b, c] = q0 + h
            _residual(q, f, inv_mass, kind, tables, gx, gz, dofs, r2, energy, status)
            q[b, c] = q0 - h
            _residual(q, f, inv_mass, kind, tables, gx, gz, dofs, jac[:, j], energy, status)
            q[b, c] = q0
            for i in range(n):
                jac[i, j] = (r2[i] - jac[i, j]) / (2 * h)
    return jacobian


@pytest.mark.slow
def test_coloured_static_jacobian_is_bit_identical_to_column_by_column():
    from thor_twin.solver import SolverSession
    from thor_twin.solver.kernels.static import _fd_jacobian
    from thor_twin.solver.seating import element_bodies, jacobian_colouring

    reference = _column_by_column_jacobian()
    from thor_twin.pulses import get_test

    configs = [("vdt_10g_40ms", None), ("hia_8g_100ms", {"cushion": True, "cushion_model": "meshed"}),
               ("nbdl_15g_frontal", None), ("drop_trapezoid_b", None)]
    for test, seat in configs:
        spec = get_test(test)
        if seat is not None:
            spec = spec.with_(seat=seat)
        asm = SolverSession(spec).asm
        assert len(element_bodies(asm)) == asm.n_elements
        dofs = np.argwhere(asm.static_dof_mask).astype(np.int64)
        colouring = jacobian_colouring(asm, dofs)
        start, cols, row_col = colouring
        assert sorted(cols) == list(range(len(dofs)))
        for g in range(len(start) - 1):   # a row sees at most one column of a group
            members = set(cols[start[g]:start[g + 1]])
            assert set(row_col[g][row_col[g] >= 0]) <= members
        gx, gz = asm.gravity
        # near the seated state, one belt mode of the static solve, a few states
        for shift in (0.0, 2e-3, -4e-3):
            q = asm.q0.copy()
            q[dofs[:, 0], dofs[:, 1]] += shift * np.sin(np.arange(len(dofs)))
            n = len(dofs)
            out = []
            for fn, extra in ((reference, ()), (_fd_jacobian, (colouring, np.zeros((2, n))))):
                tables = tuple(np.array(a, copy=True) for a in asm.tables)
                jac = np.zeros((n, n))
                fn(q.copy(), np.zeros_like(q), asm.inv_mass, asm.kind, tables, gx, gz, dofs, jac,
                   np.zeros(n), np.zeros(layout.ENERGY_W), np.zeros(layout.STATUS_W, dtype=np.int64), *extra)
                out.append(jac)
            assert np.array_equal(out[0], out[1]), (test, shift)
            assert np.count_nonzero(out[0]) > n    # (not a trivially empty Jacobian)
        if asm.seated:
            assert len(start) - 1 < 0.6 * len(dofs)   # far fewer evaluations than columns


def test_sincos_equals_math_sin_and_cos_bitwise():
    """The body angles' sin / cos come from one libc ``sincos`` call (rigid.body_trig, issue 16):
    it must give exactly math.sin / math.cos, or every output would change."""
    from numba import njit

    from thor_twin.solver.kernels.rigid import body_trig

    @njit
    def trig(q, tc, ts):
        body_trig(q, tc, ts)

    x = np.concatenate([RNG.uniform(-7.0, 7.0, 150_000), RNG.normal(0.0, 0.3, 50_000),
                        [0.0, -0.0, math.pi, -math.pi / 2, 1e-300, 1e6, math.inf, math.nan]])
    q = np.zeros((x.size, 3))
    q[:, 2] = x
    tc = np.empty(x.size)
    ts = np.empty(x.size)
    trig(q, tc, ts)
    assert np.array_equal(tc, [math.cos(v) if math.isfinite(v) else math.nan for v in x], equal_nan=True)
    assert np.array_equal(ts, [math.sin(v) if math.isfinite(v) else math.nan for v in x], equal_nan=True)
