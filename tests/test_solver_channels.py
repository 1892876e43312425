"""The channel assembly kernels (kernels/channels.py, issue 16 part C) against the numpy
expressions they replaced (solver/outputs.py before them), bit for bit, on random histories
and on a simulated run; and the time loop's trig history against numpy's cos / sin."""
import numpy as np
import pytest

from thor_twin.solver import SolverSession, simulate
from thor_twin.solver.kernels import channels as K
from thor_twin.solver.kernels import layout as L
from thor_twin.solver.outputs import (body_tracks, channels_from_history, new_reference,
                                     trig_history)


def _bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.int64)


def _turn(x, z, c, s):
    return c * x - s * z, s * x + c * z


def _turn_back(x, z, c, s):
    return c * x + s * z, c * z - s * x


def _acc_numpy(v, a, q, b, lx, lz, fx, fz, zero=None):
    """outputs._accelerometers as it was (numpy, one accelerometer)."""
    w = v[:, b, 2]
    al = a[:, b, 2]
    phi = q[:, b, 2]
    c, s = np.cos(phi), np.sin(phi)
    rx, rz = _turn(lx, lz, c, s)
    apx = a[:, b, 0] - al * rz - w * w * rx
    apz = a[:, b, 1] + al * rx - w * w * rz
    sfx, sfz = apx - fx, apz - fz
    lxs, lzs = _turn_back(sfx, sfz, c, s)
    zero = (lxs[0], lzs[0]) if zero is None else zero
    return lxs - zero[0], -(lzs - zero[1])


def _cell_numpy(q, ho, rows, fb, lx, lz):
    """outputs._load_cells as it was (numpy, one cell)."""
    phi = q[:, fb, 2]
    c, s = np.cos(phi), np.sin(phi)
    rx, rz = _turn(lx, lz, c, s)
    cx = q[:, fb, 0] + rx
    cz = q[:, fb, 1] + rz
    fx_, fz_, m_, x_, z_ = L.OUT_FX, L.OUT_FZ, L.OUT_M, L.OUT_X, L.OUT_Z
    Fx = sum(ho[:, r, fx_] for r in rows)
    Fz = sum(ho[:, r, fz_] for r in rows)
    M = sum(ho[:, r, m_] + (ho[:, r, x_] - cx) * ho[:, r, fz_] - (ho[:, r, z_] - cz) * ho[:, r, fx_]
            for r in rows)
    flx, flz = _turn_back(Fx, Fz, c, s)
    return flx, -flz, M


@pytest.fixture(scope="module")
def hist():
    rng = np.random.default_rng(16)
    n, nb, ne = 500, 6, 7
    q = rng.normal(0.0, 0.5, (n, nb, 3))
    q[:, :, 2] = rng.uniform(-3.5, 3.5, (n, nb))
    v = rng.normal(0.0, 10.0, (n, nb, 3))
    a = rng.normal(0.0, 300.0, (n, nb, 3))
    ho = rng.normal(0.0, 100.0, (n, ne, 6))
    ho[::7, 2, L.OUT_FX] = -0.0   # the sum from 0 turns -0.0 into +0.0
    fx = rng.normal(0.0, 50.0, n)
    fz = rng.normal(-9.8, 50.0, n)
    return q, v, a, ho, fx, fz


def test_accelerometers_kernel_equals_numpy(hist):
    q, v, a, ho, fx, fz = hist
    trig = trig_history(q, range(q.shape[1]))
    bodies = np.array([1, 3, 5, 3], dtype=np.int64)
    lx = np.array([0.1, -0.02, 0.0, 0.3])
    lz = np.array([-0.05, 0.2, 0.0, -0.1])
    zero = np.zeros((4, 2))
    zero[3] = (0.25, -1.5)
    have = np.array([False, False, False, True])
    out = np.empty((8, q.shape[0]))
    K.accelerometers(v, a, trig, bodies, lx, lz, fx, fz, zero, have, out)
    for i, b in enumerate(bodies):
        ax, az = _acc_numpy(v, a, q, b, lx[i], lz[i], fx, fz, (0.25, -1.5) if i == 3 else None)
        assert np.array_equal(_bits(out[2 * i]), _bits(ax))
        assert np.array_equal(_bits(out[2 * i + 1]), _bits(az))
    assert have.all() and zero[3].tolist() == [0.25, -1.5]
    assert out[0, 0] == 0.0 and out[1, 0] == 0.0


def test_load_cells_kernel_equals_numpy(hist):
    q, v, a, ho, fx, fz = hist
    trig = trig_history(q, [0, 2, 4])   # the frame bodies' (the others unset)
    cells = [([0, 2, 4], 2, 0.01, 0.03), ([1], 0, 0.0, 0.0), ([2, 3, 5, 6], 4, -0.02, 0.05)]
    frames = np.array([c[1] for c in cells], dtype=np.int64)
    lx = np.array([c[2] for c in cells])
    lz = np.array([c[3] for c in cells])
    start = np.cumsum([0] + [len(c[0]) for c in cells]).astype(np.int64)
    rows = np.array([r for c in cells for r in c[0]], dtype=np.int64)
    out = np.empty((9, q.shape[0]))
    K.load_cells(q, ho, trig, frames, lx, lz, start, rows, out)
    for i, (rs, fb, x, z) in enumerate(cells):
        for j, ref in enumerate(_cell_numpy(q, ho, rs, fb, x, z)):
            assert np.array_equal(_bits(out[3 * i + j]), _bits(ref))


def test_channels_with_loop_trig_equal_channels_without():
    """A run's channels from the time loop's trig history equal those from numpy's trig of the
    recorded angles (the batch path's), bit for bit, and the history is numpy's cos / sin."""
    s = SolverSession("vdt_10g_40ms", channels=None)
    res = simulate("vdt_10g_40ms", duration=0.02)
    sess = SolverSession("vdt_10g_40ms")
    hist = {}
    orig = sess._collect

    def grab(fx, fz, presc, sled, hq, hv, ha, ho, he, ht=None, owned=False):
        hist.update(fx=fx, fz=fz, sled=sled, hq=hq, hv=hv, ha=ha, ho=ho, ht=ht)
        return orig(fx, fz, presc, sled, hq, hv, ha, ho, he, ht, owned)

    sess._collect = grab
    from thor_twin.pulses import sled_input

    _, block = sled_input(sess.spec, sess.output_rate, t=np.arange(200) / sess.output_rate)
    ch = sess.step(block)
    hq, ht = hist["hq"], hist["ht"]
    for b in range(hq.shape[1]):
        assert np.array_equal(_bits(ht[:, 0, b]), _bits(np.cos(hq[:, b, 2])))
        assert np.array_equal(_bits(ht[:, 1, b]), _bits(np.sin(hq[:, b, 2])))
    again = channels_from_history(sess.asm, sess.prepared.sites, hq, hist["hv"], hist["ha"],
                                  hist["ho"], (hist["fx"], hist["fz"]), hist["sled"],
                                  1.0 / sess.output_rate, new_reference(hq), None, None)
    assert list(again) == list(ch)
    for code in ch:
        assert np.array_equal(_bits(again[code]), _bits(ch[code])), code
        assert np.array_equal(_bits(res.channels[code]), _bits(ch[code])), code
    assert s.channel_codes == list(ch)


def test_body_tracks_on_first_use_equal_eager_ones():
    """simulate() describes ``bodies`` on first use (from the run's own position history);
    the tracks equal those described at once from a streamed session's histories, also after a
    pickle."""
    import pickle

    res = simulate("vdt_10g_40ms", duration=0.01)
    assert "bodies" not in res.__dict__
    back = pickle.loads(pickle.dumps(res))
    assert "bodies" in back.__dict__ and back._tracks is None
    sess = SolverSession("vdt_10g_40ms")
    from thor_twin.pulses import sled_input

    _, block = sled_input(sess.spec, sess.output_rate, t=np.arange(100) / sess.output_rate)
    sess.step({c: v[:40] for c, v in block.items()})
    sess.step({c: v[40:] for c, v in block.items()})
    eager = body_tracks(sess.asm, np.concatenate([b[1] for b in sess._blocks]))
    for tracks in (res.bodies, back.bodies, sess.finish().bodies):
        assert tracks.keys() == eager.keys() and len(tracks) > 5
        for name, xzt in eager.items():
            assert np.array_equal(_bits(tracks[name]), _bits(xzt)), name


def test_compact_histories_give_the_channels_of_full_ones():
    """The time loop records only the element output rows the channels read
    (ChannelSites.out_rows); recording every row (as kernels/batch.py does, without a trig
    history) gives the same channels bit for bit, on a rig with a prescribed body too (nbdl: T1
    moved by the input)."""
    from thor_twin.pulses import sled_input
    from thor_twin.solver.kernels import integrator as integ

    from thor_twin.rig_inputs import T1_MOTION

    for test in ("vdt_10g_40ms", "neck_pendulum_flexion", "nbdl_15g_frontal"):
        sess = SolverSession(test)
        t = np.arange(150) / sess.output_rate
        if sess.asm.rig == "nbdl":
            # a synthetic T1 motion (x, z in m, angle in rad; labelled: test input only)
            block = {c: a * np.sin(2 * np.pi * 20 * t) for c, a in zip(T1_MOTION, (0.01, 0.002, 0.05))}
            assert len(sess.asm.presc_idx)
        else:
            _, block = sled_input(sess.spec, sess.output_rate, t=t)
        ch = sess.step(block)
        full = SolverSession(test)
        asm, sites = full.asm, full.prepared.sites
        fx, fz, presc, sled = full._input_arrays(block, 150)
        nb, ne = full.q.shape[0], asm.n_elements
        assert len(sites.out_rows) < ne
        hq, hv, ha = (np.empty((150, nb, 3)) for _ in range(3))
        ho, he = np.empty((150, ne, 6)), np.empty((150, 5))
        args = (np.zeros((0, 2, nb)), np.arange(ne))
        if len(asm.presc_idx):
            full.q[asm.presc_idx] = presc[0]
        assert integ.initialize(full.q, full.v, full.f, asm.inv_mass, asm.kind, full.tables,
                                full.dt, full.energy, fx[0], fz[0], full.status, hq, hv, ha, ho,
                                he, *args)
        assert integ.advance(full.q, full.v, full.f, asm.inv_mass, asm.kind, full.tables, full.dt,
                             full.n_sub, full.energy, full.fprev, fx, fz, asm.presc_idx, presc, 1,
                             full.first_step, full.status, hq, hv, ha, ho, he, *args) == 149
        again = channels_from_history(asm, sites, hq, hv, ha, ho, (fx, fz), sled,
                                      1.0 / full.output_rate, new_reference(hq))
        assert list(again) == list(ch)
        for code in ch:
            assert np.array_equal(_bits(again[code]), _bits(ch[code])), (test, code)
