"""simulate_batch: N variants of one test, on several cores as forked single runs, on one core
one after the other with reused history buffers, in lockstep (one kernel call per group of
variants) where threads > 1 cannot fork.

More than one core (``threads`` > 1, where the platform forks): every variant is a single
``simulate`` call, taken from one shared counter by the caller and ``threads - 1`` forked helpers
(:mod:`forked`); processes share nothing while they run, where threads serialised on the GIL in
every set-up, channel and result assembly (issue 16). One core: each variant is set up as a
single run is (:class:`api.SolverSession`: model copy, assembly, static seating solve, stable
step — cached per configuration), integrated by the single run's kernels
(:func:`integrator.initialize`, :func:`integrator.advance`) into history buffers kept from the
previous variant of the same shape, and its channels and result are assembled at once (issue 16
part D: on one core the lockstep kernel ran each variant as fast as the single run's loop and only
cost the load of a second compiled copy of it, about 70 ms per process). More than one thread
without fork: set-ups in threads (the seating solve releases the GIL), then the variants whose
assemblies have the same structure (bodies, table shapes, prescribed bodies) are integrated
together by :func:`kernels.batch.run_variants` (structure of arrays across variants, ``prange``
over them). Every variant runs the arithmetic of its single run, so results are bit-identical to
``simulate`` with the same arguments (tests/test_solver_batch.py).
"""
from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..errors import ConfigError
from ..pulses import get_test
from .api import SimulationResult, SolverSession, _freeze, _input_block, check_duration
from .forked import forked_runs
from .kernels import integrator as integ
from .kernels.batch import run_variants

# variants integrated per kernel call: bounds the history buffers (about 4.5 MB per variant of
# a 200 ms full-dummy test at 10 kHz)
CHUNK = 16


# the simulate arguments that simulate_batch takes per variant (as lists)
_PER_VARIANT = {"params": "params", "effects": "effects", "seed": "seeds"}


def batch_arguments(runs: list[dict]) -> dict | None:
    """simulate_batch arguments for ``runs`` (dicts of simulate arguments) when they are
    variants of one test (the same arguments but params / effects / seed, no measured input),
    else None."""
    if len(runs) < 2:
        return None
    try:
        others = [_freeze({k: v for k, v in r.items() if k not in _PER_VARIANT}) for r in runs]
    except TypeError:
        return None
    if len(set(others)) != 1 or "input" in runs[0] or "test" not in runs[0]:
        return None
    common = {k: v for k, v in runs[0].items() if k not in _PER_VARIANT and k != "seed"}
    for key, name in _PER_VARIANT.items():
        if any(key in r for r in runs):
            common[name] = [r.get(key) for r in runs]
    if not any(name in common for name in _PER_VARIANT.values()):
        common["params"] = [None] * len(runs)
    return common


def _can_fork() -> bool:
    """Whether the variants can go to forked helpers (:mod:`forked`; else threads in lockstep)."""
    return hasattr(os, "fork")


def _per_variant(name, values, n):
    if values is None:
        return [None] * n
    if not isinstance(values, (list, tuple)):
        raise ConfigError(f"simulate_batch: {name} must be a list with one entry per variant, "
                          f"got {type(values).__name__}")
    if len(values) != n:
        raise ConfigError(f"simulate_batch: {name} has {len(values)} entries for {n} variants")
    return list(values)


def simulate_batch(test, params=None, effects=None, *, seeds=None, lab=False, duration=None,
                   output_rate=10_000, input=None, dt=None, channels=None, warm_start=False,
                   threads=None) -> list[SimulationResult]:
    """Simulate N variants of one test: ``params`` (a list of parameter dicts), ``effects`` (a
    list of per-variant effects: None, {name: {param: value}} or a list of names) and ``seeds``
    (a list, for lab runs) give one entry per variant (the lists given must have the same
    length); the other arguments are those of :func:`api.simulate` and hold for every variant.
    Returns the SimulationResults in variant order, each bit-identical to
    ``simulate(test, effects=effects[i], params=params[i], seed=seeds[i], ...)``. A failing
    variant raises its error (the lowest failing index). ``threads``: processes (or, without
    fork, threads) for the variants (default: numba's thread count, one per core)."""
    import numba

    spec = get_test(test)
    sizes = {k: len(v) for k, v in (("params", params), ("effects", effects), ("seeds", seeds))
             if isinstance(v, (list, tuple))}
    if not sizes:
        raise ConfigError("simulate_batch: give params, effects or seeds as a list with one entry "
                          "per variant")
    n_var = max(sizes.values())
    params = _per_variant("params", params, n_var)
    effects = _per_variant("effects", effects, n_var)
    seeds = _per_variant("seeds", seeds, n_var)
    dur = check_duration(spec, duration, output_rate)
    threads = numba.config.NUMBA_NUM_THREADS if threads is None else int(threads)
    if not 1 <= threads <= numba.config.NUMBA_NUM_THREADS:
        raise ConfigError(f"simulate_batch: threads {threads} outside 1 .. "
                          f"{numba.config.NUMBA_NUM_THREADS}")
    if threads > 1 and n_var > 1 and _can_fork():
        common = dict(lab=lab, duration=duration, output_rate=output_rate, input=input, dt=dt,
                      channels=channels, warm_start=warm_start)
        return _forked(spec, params, effects, seeds, common, min(threads, n_var))

    def setup(i):
        sess = SolverSession(spec, effects=effects[i], params=params[i], lab=lab, seed=seeds[i],
                             output_rate=output_rate, dt=dt, channels=channels,
                             warm_start=warm_start)
        n = int(round(dur * sess.output_rate))
        t = np.arange(n) / sess.output_rate
        block = _input_block(spec, t, input, sess.output_rate, sess.trigger_s)
        return sess, sess._block_input(block)

    if threads == 1 or n_var == 1:
        histories: dict = {}
        return [_run_one(*setup(i), histories) for i in range(n_var)]
    results: list = [None] * n_var
    errors: dict[int, BaseException] = {}
    prepared = {}
    with ThreadPoolExecutor(threads) as ex:
        futures = [ex.submit(setup, i) for i in range(n_var)]
        for i, fut in enumerate(futures):
            try:
                prepared[i] = fut.result()
            except Exception as exc:
                errors[i] = exc
    if errors:
        raise errors[min(errors)]
    # group by structure (sessions with other effects may have other tables), then chunks
    groups: dict = {}
    for i, (sess, _) in prepared.items():
        groups.setdefault(_signature(sess), []).append(i)
    old_threads = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        for members in groups.values():
            histories: dict = {}   # the group's history arrays, reused by its chunks
            for c in range(0, len(members), CHUNK):
                chunk = members[c:c + CHUNK]
                _run_chunk([prepared[i] for i in chunk], chunk, results, errors, histories)
    finally:
        numba.set_num_threads(old_threads)
    if errors:
        raise errors[min(errors)]
    return results


def _forked(spec, params, effects, seeds, common, workers) -> list[SimulationResult]:
    """The variants as single runs in this process and ``workers - 1`` forked helpers
    (:func:`forked.forked_runs`): each variant is ``simulate`` with its arguments, so identical to
    it by construction. Threads were the earlier design: the set-ups, the channel and the result
    assembly (a fifth of a run's CPU) hold the GIL, which serialised them (docs/BENCHMARKS.md,
    Solver)."""
    runs = [dict(test=spec, params=params[i], effects=effects[i], seed=seeds[i], **common)
            for i in range(len(params))]
    if common["warm_start"] and not common["lab"]:
        # the nominal configurations the variants start their seating solves from, prepared
        # (cached) here once instead of once in every helper, which inherits them
        done = set()
        for i, e in enumerate(effects):
            key = _freeze(e)
            if key not in done:
                done.add(key)
                try:
                    SolverSession(spec, effects=e, seed=seeds[i], output_rate=common["output_rate"],
                                  dt=common["dt"])
                except Exception:   # the variant's own run raises it, with its index
                    pass
    return forked_runs(runs, workers)


def _run_one(sess: SolverSession, block_input, histories: dict) -> SimulationResult:
    """One variant's run on one core: what ``simulate`` does after its set-up (the first
    :meth:`SolverSession.step` of a whole run: the prescribed bodies at their first input,
    :func:`integrator.initialize`, :func:`integrator.advance`, the channels, the result), with
    the position, velocity, acceleration and element-output histories kept in ``histories`` for
    the next variant of the same shape (as :func:`_run_chunk` keeps them; 4.5 MB of a 200 ms
    run). The energy history is fresh: the result's energies are views of it."""
    fx, fz, presc, sled, n = block_input
    asm = sess.asm
    nb = sess.q.shape[0]
    # the element output rows the channels read and the trig history, as SolverSession.step
    # records them (issue 16 part C)
    sites = sess.prepared.sites
    nr = len(sites.out_rows)
    key = (n, nb, nr)
    if key not in histories:
        histories.clear()
        histories[key] = (np.empty((n, nb, 3)), np.empty((n, nb, 3)), np.empty((n, nb, 3)),
                          np.empty((n, nr, 6)), np.empty((n, 2, nb)))
    hq, hv, ha, ho, ht = histories[key]
    he = np.empty((n, 5))
    if len(asm.presc_idx):
        sess.q[asm.presc_idx] = presc[0]
    if not integ.initialize(sess.q, sess.v, sess.f, asm.inv_mass, asm.kind, sess.tables, sess.dt,
                            sess.energy, fx[0], fz[0], sess.status, hq, hv, ha, ho, he, ht,
                            sites.out_cols):
        sess._raise(0)
    done = 1 + integ.advance(sess.q, sess.v, sess.f, asm.inv_mass, asm.kind, sess.tables, sess.dt,
                             sess.n_sub, sess.energy, sess.fprev, fx, fz, asm.presc_idx, presc, 1,
                             sess.first_step, sess.status, hq, hv, ha, ho, he, ht, sites.out_cols)
    if done < n:
        sess._raise(done)
    sess._collect(fx, fz, presc, sled, hq, hv, ha, ho, he, ht)
    return sess._finish(take=True)


def _signature(sess: SolverSession) -> tuple:
    asm = sess.asm
    return (tuple((a.shape, a.dtype.str) for a in sess.tables), sess.q.shape,
            asm.kind.tobytes(), asm.presc_idx.tobytes())


def _run_chunk(items, index, results, errors, histories: dict) -> None:
    """Integrate the sessions of ``items`` ((session, block input) of one structure) in one
    kernel call and finish each one into ``results``; a failure goes to ``errors``.
    ``histories``: position, velocity, acceleration and element-output histories kept from the
    group's previous chunk (CHUNK variants of a 200 ms run are 78 MB: freshly mapped, its page
    faults cost a tenth of the chunk). The kernel writes every row of them before anything reads
    it and each result copies what it keeps of them (body tracks; channels are computed from
    them), so reusing them changes no result. The energy histories are fresh per chunk: a
    result's energies are views of them."""
    sessions = [s for s, _ in items]
    inputs = [b for _, b in items]
    m = len(items)
    s0 = sessions[0]
    n = inputs[0][4]
    nb = s0.q.shape[0]
    ne = s0.asm.n_elements
    presc_idx = s0.asm.presc_idx
    for sess, (_, _, presc, _, _) in zip(sessions, inputs):
        if len(presc_idx):
            sess.q[presc_idx] = presc[0]
    q = np.stack([s.q for s in sessions])
    v = np.stack([s.v for s in sessions])
    f = np.stack([s.f for s in sessions])
    fprev = np.stack([s.fprev for s in sessions])
    inv_mass = np.stack([s.asm.inv_mass for s in sessions])
    tabs = tuple(np.stack([s.tables[j] for s in sessions]) for j in range(len(s0.tables)))
    dt = np.array([s.dt for s in sessions])
    n_sub = np.array([s.n_sub for s in sessions], dtype=np.int64)
    energy = np.stack([s.energy for s in sessions])
    field_x = np.stack([b[0] for b in inputs])
    field_z = np.stack([b[1] for b in inputs])
    presc_q = np.stack([b[2] for b in inputs])
    first = np.stack([s.first_step for s in sessions])
    status = np.stack([s.status for s in sessions])
    key = (n, nb, ne)
    if key not in histories:
        # (the group's first chunk is its largest)
        histories[key] = (np.empty((m, n, nb, 3)), np.empty((m, n, nb, 3)),
                          np.empty((m, n, nb, 3)), np.empty((m, n, ne, 6)))
    hq, hv, ha, ho = (h[:m] for h in histories[key])
    he = np.empty((m, n, 5))
    done = np.zeros(m, dtype=np.int64)
    run_variants(q, v, f, fprev, inv_mass, s0.asm.kind, tabs, dt, n_sub, energy, field_x, field_z,
                 presc_idx, presc_q, first, status, hq, hv, ha, ho, he, done)
    for k, (i, sess, (fx, fz, presc, sled, _)) in enumerate(zip(index, sessions, inputs)):
        # the session continues from the variant's final state, as after its own step()
        sess._resume_from(q=q[k], v=v[k], f=f[k], fprev=fprev[k], energy=energy[k],
                          first_step=first[k], status=status[k], tables=tuple(t[k] for t in tabs))
        try:
            if done[k] < n:
                sess._raise(int(done[k]))
            sess._collect(fx, fz, presc, sled, hq[k], hv[k], ha[k], ho[k], he[k])
            results[i] = sess._finish(take=True)
        except Exception as exc:
            errors[i] = exc
