"""Issue 16: simulate_batch (variants in lockstep) equals single runs, simulate_many uses it for
variants of one test, channels= selections, warm-started seating solves, lazy geometry.

The tests that run the batch kernel are marked slow: on a cold numba cache its compile took 78 s
and the seating solves' 16 s (2026-12-17, load 6-9); from the cache the file takes about 30 s."""
import pickle

import numpy as np
import pytest

from thor_twin.errors import ConfigError, UnknownNameError
from thor_twin.solver import SolverSession, simulate, simulate_many
from thor_twin.solver.batch import simulate_batch

DUR = 0.03
DAQ = ["11HEAD0000THACZ0", "11NECKUP00THFOZ0", "11LUSP0000THFOZ0", "11SEBE0000B3FO00"]


def assert_same(a, b):
    assert a.channels.keys() == b.channels.keys()
    for da, db in ((a.channels, b.channels), (a.energy, b.energy), (a.bodies, b.bodies)):
        assert da.keys() == db.keys()
        for k in db:
            assert np.array_equal(da[k], db[k]), k
    assert a.metadata == b.metadata
    assert a.energy_balance_error == b.energy_balance_error


@pytest.mark.slow
def test_batch_equals_single_runs_across_params_effects_and_structures():
    # the 1-D cushion changes the curve tables' shapes: that variant runs in its own group
    params = [{"pelvis_flesh.qs_scale": 0.8}, None, {"neck.puck_stiffness_scale": 1.3,
                                                    "ufj.loading_scale": 0.9}, {}]
    effects = [None, ["neck_damping"], None, ["seat_cushion"]]
    batch = simulate_batch("vdt_10g_40ms", params=params, effects=effects, duration=DUR)
    assert len(batch) == 4
    for p, e, r in zip(params, effects, batch):
        assert_same(r, simulate("vdt_10g_40ms", params=p, effects=e, duration=DUR))
    # one thread gives the same
    one = simulate_batch("vdt_10g_40ms", params=params[:2], duration=DUR, threads=1)
    for p, r in zip(params, one):
        assert_same(r, simulate("vdt_10g_40ms", params=p, duration=DUR))


@pytest.mark.slow
def test_batch_lab_runs_equal_single_lab_runs():
    batch = simulate_batch("hia_8g_40ms", seeds=[3, 4], lab=True, duration=DUR)
    for seed, r in zip((3, 4), batch):
        single = simulate("hia_8g_40ms", lab=True, seed=seed, duration=DUR)
        assert_same(r, single)
        for k in single.truth:
            assert np.array_equal(r.truth[k], single.truth[k])


@pytest.mark.slow
def test_simulate_many_of_one_test_goes_through_the_batch_and_equals_serial(monkeypatch):
    from thor_twin.solver import batch as batch_mod

    calls = []
    real = batch_mod.simulate_batch

    def spy(*a, **k):
        calls.append(k)
        return real(*a, **k)

    monkeypatch.setattr(batch_mod, "simulate_batch", spy)
    runs = [dict(test="vdt_8g_70ms", duration=DUR, params={"pelvis_flesh.qs_scale": s})
            for s in (0.9, 1.1, 1.2)]
    par = simulate_many(runs, workers=2)
    assert len(calls) == 1 and calls[0]["params"] == [r["params"] for r in runs]
    for p, r in zip(par, runs):
        assert_same(p, simulate(**r))


def test_batch_errors_name_the_problem():
    with pytest.raises(ConfigError, match="one entry per variant"):
        simulate_batch("vdt_10g_40ms", params={"pelvis_flesh.qs_scale": 1.0})
    with pytest.raises(ConfigError, match="2 entries for 3 variants"):
        simulate_batch("vdt_10g_40ms", params=[None, None, None], effects=[None, None])
    with pytest.raises(ConfigError, match="give params, effects or seeds"):
        simulate_batch("vdt_10g_40ms")
    # the lowest failing variant's own error
    with pytest.raises(UnknownNameError, match="unknown model part 'no_such'"):
        simulate_batch("vdt_10g_40ms", duration=DUR,
                       params=[None, {"no_such.parameter": 1.0}, {"pelvis_flesh.qs_scale": 9.0}])
    with pytest.raises(ConfigError, match=r"pelvis_flesh.qs_scale = 9.0 .* outside its range"):
        simulate_batch("vdt_10g_40ms", duration=DUR, params=[None, {"pelvis_flesh.qs_scale": 9.0}])


def test_channels_selection_equals_the_full_run():
    full = simulate("vdt_10g_40ms", duration=DUR, lab=True, seed=2)
    some = simulate("vdt_10g_40ms", duration=DUR, lab=True, seed=2, channels=DAQ)
    assert list(some.channels) == [c for c in full.channels if c in DAQ]
    for c in DAQ:
        assert np.array_equal(some.channels[c], full.channels[c])
        assert some.units[c] == full.units[c]
    sess = SolverSession("vdt_10g_40ms", channels="11LUSP0000THFOZ0")
    assert sess.want == {"11LUSP0000THFOZ0"}
    with pytest.raises(UnknownNameError, match="produces no channel '11LUSP0000THFOZX'"):
        simulate("vdt_10g_40ms", duration=DUR, channels=["11LUSP0000THFOZX"])
    with pytest.raises(UnknownNameError, match="nbdl rig produces no channel '11LUSP0000THFOZ0'"):
        SolverSession("nbdl_15g_frontal", channels=["11LUSP0000THFOZ0"])
    with pytest.raises(ConfigError, match="empty selection"):
        simulate("vdt_10g_40ms", duration=DUR, channels=[])


@pytest.mark.slow
def test_warm_started_seating_is_an_equilibrium_near_the_cold_one():
    p = {"pelvis_flesh.qs_scale": 1.15, "oc_joint.stiffness_scale": 0.9}
    cold = SolverSession("vdt_10g_40ms", params=p)
    warm = SolverSession("vdt_10g_40ms", params=p, warm_start=True)
    assert warm.asm is not cold.asm
    ws, cs = warm.prepared.seated, cold.prepared.seated
    assert ws.residual_n <= 1e-3 and cs.residual_n <= 1e-3
    assert ws.iterations < cs.iterations
    free = cold.asm.static_dof_mask
    assert np.max(np.abs(ws.q - cs.q)[free]) < 1e-3
    # the nominal configuration itself is never warm-started: identical to a cold run
    assert SolverSession("vdt_10g_40ms", warm_start=True).asm is SolverSession("vdt_10g_40ms").asm
    # and the batch with warm_start equals its single warm runs
    r = simulate_batch("vdt_10g_40ms", params=[p], duration=DUR, warm_start=True)[0]
    assert_same(r, simulate("vdt_10g_40ms", params=p, duration=DUR, warm_start=True))


def test_warm_started_seating_converges_without_the_full_solve(monkeypatch):
    """The warm start (chord Newton steps from the nominal's seating displacement, the
    Jacobian taken afresh when a step converges slowly) settles parameter draws on its own: the
    full re-anchored solve is never needed (the chord iteration with the nominal's Jacobian of
    the first session stalled on 7 of 20 draws and fell back to it)."""
    from thor_twin.solver import seating
    from thor_twin.solver.model import shared_model

    SolverSession("vdt_10g_40ms")   # the nominal (cold) seated state first

    def no_full_solve(*args, **kwargs):
        raise AssertionError("warm-started seating fell back to the full static solve")

    monkeypatch.setattr(seating, "static_solve", no_full_solve)
    m = shared_model()
    rng = np.random.default_rng(21)
    names = sorted(m.calibration)
    for _ in range(4):
        p = {k: float(rng.uniform(m.specs[k].lo, m.specs[k].hi)) for k in names}
        seated = SolverSession("vdt_10g_40ms", params=p, warm_start=True).prepared.seated
        assert seated.residual_n <= seating.STATIC_TOL_N
        assert seated.iterations <= seating.WARM_MAX_ITER


def test_geometry_is_described_on_first_use_and_pickles():
    from thor_twin.solver.geometry import describe

    r = simulate("vdt_10g_40ms", duration=0.01)
    assert "geometry" not in r.__dict__
    back = pickle.loads(pickle.dumps(r))
    sess = SolverSession("vdt_10g_40ms")
    assert back.geometry == describe(sess.asm, sess.prepared.model)
    assert r.geometry is simulate("vdt_10g_40ms", duration=0.01).geometry  # one per assembly


def test_a_pickled_result_carries_its_configuration_not_its_drawing(monkeypatch):
    from thor_twin.errors import SimulationError
    from thor_twin.solver import prepared
    from thor_twin.solver.geometry import describe

    p = {"pelvis_flesh.qs_scale": 0.93}
    r = simulate("vdt_10g_40ms", duration=0.01, params=p)
    blob = pickle.dumps(r)
    assert "geometry" not in r.__dict__      # pickling described nothing
    back = pickle.loads(blob)
    assert isinstance(back._describe, prepared.LazyDrawing) and back._describe._prepared is None
    sess = SolverSession("vdt_10g_40ms", params=p)
    assert back.geometry == describe(sess.asm, sess.prepared.model)
    # once drawn, the drawing itself is pickled
    assert pickle.loads(pickle.dumps(back)).__dict__["geometry"] == back.geometry
    # drawn in a process whose model differs: a named error, not another model's drawing
    other = pickle.loads(blob)
    monkeypatch.setattr(prepared, "model_key", lambda model: "another-model")
    with pytest.raises(SimulationError, match="needs the model it was simulated with"):
        other.geometry


@pytest.mark.slow
def test_batch_on_two_cores_runs_forked_single_runs_equal_to_simulate(monkeypatch):
    import numba

    from thor_twin.solver import batch as batch_mod

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one core: simulate_batch allows threads=1 only")

    calls = []
    real = batch_mod.forked_runs
    monkeypatch.setattr(batch_mod, "forked_runs", lambda runs, w: calls.append(w) or real(runs, w))
    params = [{"pelvis_flesh.qs_scale": s} for s in (0.85, 1.0, 1.12)]
    two = simulate_batch("vdt_10g_40ms", params=params, duration=DUR, threads=2, warm_start=True)
    assert calls == [2]
    for p, r in zip(params, two):
        assert_same(r, simulate("vdt_10g_40ms", params=p, duration=DUR, warm_start=True))
        assert r.geometry == simulate("vdt_10g_40ms", params=p, duration=DUR, warm_start=True).geometry


@pytest.mark.slow
def test_batch_in_lockstep_threads_where_there_is_no_fork_equals_simulate(monkeypatch):
    """Without fork (threads > 1), the variants are set up in threads and integrated together by
    the lockstep kernel (kernels.batch.run_variants), in chunks whose history buffers are
    reused: still each equal to its single run."""
    import numba

    from thor_twin.solver import batch as batch_mod
    from thor_twin.solver.kernels import batch as kernel_mod

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one core: simulate_batch allows threads=1 only")
    calls = []
    real = kernel_mod.run_variants
    monkeypatch.setattr(batch_mod, "_can_fork", lambda: False)
    monkeypatch.setattr(batch_mod, "CHUNK", 2)
    monkeypatch.setattr(batch_mod, "run_variants", lambda *a: calls.append(a[0].shape[0]) or real(*a))
    params = [{"pelvis_flesh.qs_scale": s} for s in (0.85, 1.0, 1.12)]
    res = simulate_batch("vdt_10g_40ms", params=params, duration=DUR, threads=2)
    assert calls == [2, 1]
    for p, r in zip(params, res):
        assert_same(r, simulate("vdt_10g_40ms", params=p, duration=DUR))


@pytest.mark.slow
def test_batch_on_one_core_reuses_the_histories_and_equals_simulate():
    """One core: variants one after the other through the single run's kernels, history buffers
    kept from one variant to the next (a result must not hold a view of them); a variant of
    another structure (the 1-D cushion) takes buffers of its own shape."""
    params = [{"pelvis_flesh.qs_scale": 0.8}, {"neck.puck_stiffness_scale": 1.3}, None, {}]
    effects = [None, None, ["seat_cushion"], None]
    res = simulate_batch("vdt_10g_40ms", params=params, effects=effects, duration=DUR, threads=1)
    for p, e, r in zip(params, effects, res):
        assert_same(r, simulate("vdt_10g_40ms", params=p, effects=e, duration=DUR))
