"""Compile (or load from numba's on-disk cache) every numba kernel that the nodes and the command
line use, ahead of the first run, so that no node of ``run_lab.sh`` sits silently in the
compiler while the others wait for it.

The kernels are compiled by the real code paths, not by hand-written signatures: one short run
per rig of the test matrix (the streamed :class:`~thor_twin.solver.SolverSession` path of the
solver node, the whole-run :func:`~thor_twin.solver.simulate` path, the lab configuration with
its sensor layer, a cushioned seat), then ISO/TS 18571 and CORA ratings, CFC filtering and the
injury criteria on the result, and a characteristic corridor (biofidelity). numba then keeps the
machine code in its cache (``cache=True``: ``__pycache__`` next to the sources, or
``$NUMBA_CACHE_DIR``), and every later process loads it in milliseconds.

:func:`dispatchers` lists every numba dispatcher of the library; :func:`warmup` reports those
still without a compiled signature, so that a kernel added later and missed here shows up.

``launch_scripts/setup.sh`` runs this (``python -m thor_twin.pipeline_cli warmup``) when the
kernel cache is cold, with a progress line per step; ``thor-twin warmup`` does the same by hand.
"""
from __future__ import annotations

import importlib
import os
import re
import sys
import time
from pathlib import Path

# A module defines numba kernels when a line decorates with njit / jit (launch_scripts/setup.sh
# finds the same files with the same pattern to decide whether the kernel cache is warm).
KERNEL_DECORATOR = re.compile(r"^\s*@(numba\.)?n?jit", re.M)
SHORT_S = 0.012  # simulated time per warm-up run: enough samples for every rating and filter


def kernel_modules() -> list[str]:
    """Dotted names of the library's modules that define numba kernels."""
    root = Path(__file__).resolve().parent
    names = []
    for path in sorted(root.rglob("*.py")):
        if KERNEL_DECORATOR.search(path.read_text(encoding="utf-8", errors="replace")):
            rel = path.relative_to(root.parent).with_suffix("")
            names.append(".".join(rel.parts))
    return names


def dispatchers() -> dict[str, object]:
    """``module.function`` -> numba dispatcher, for every jitted function of the library."""
    from numba.core.registry import CPUDispatcher

    found = {}
    for name in kernel_modules():
        mod = importlib.import_module(name)
        for attr, obj in vars(mod).items():
            if isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == name:
                found[f"{name}.{attr}"] = obj
    return found


def rating_kernels() -> None:
    """Load (compiling if the cache is cold) the kernels that the rating node runs at the end of
    a test — CFC filters, HIC, DRI / Brinkley, ISO/TS 18571 and CORA — on a short made-up
    signal, so that the node does this while it waits for the test, not after it."""
    import numpy as np

    from . import injury
    from .rating import cora, iso18571
    from .signals import cfc_filter

    dt = 1e-4
    t = np.arange(300) * dt
    a = np.sin(60.0 * t) * np.exp(-10.0 * t)
    for cfc in (60, 180, 600, 1000):
        cfc_filter(a, dt, cfc)
    for window in injury.HIC_WINDOWS.values():
        injury.hic(t, 10.0 * np.abs(a), window)
    injury.dri(t, 10.0 * a)
    iso18571(t, a, 1.1 * a)
    cora(t, a, 1.1 * a)


def _streamed(test):
    """Warm-up step: the solver node's path, a session advanced in blocks."""
    def run():
        from .pulses import sled_input
        from .solver import SolverSession

        sess = SolverSession(test)
        t, sled = sled_input(sess.spec, sess.output_rate)
        n = int(SHORT_S * sess.output_rate)
        for a in range(0, n, n // 3):
            sess.step({c: v[a:a + n // 3] for c, v in sled.items()})
        sess.finish()
    return run


def _simulated(matrix, state: dict, test: str, key=None, **kw):
    """Warm-up step: one short ``simulate`` of ``test`` (its result kept in ``state``)."""
    def run():
        import numpy as np

        from .solver import simulate as sim

        if matrix[test].rig == "nbdl":  # driven by T1 motion: the head-neck at rest
            from .io.nbdl import INPUT_CODES

            t = np.arange(int(SHORT_S * 10_000) + 1) / 10_000
            kw["input"] = {"t": t, **{c: np.zeros_like(t) for c in INPUT_CODES}}
        state[key or test] = sim(test, duration=SHORT_S, **kw)
    return run


def _variants(test):
    """Warm-up step: parameter variants of one test through simulate_batch (on one core the
    single run's kernels with reused histories) and warm-started seating solves
    (kernels/static.warm_solve). The lockstep batch kernel serves only threads without fork and
    is not compiled here; the campaigns (calibrate, sensitivity, diagnose) run one job per
    parameter point with single ``simulate`` calls."""
    def run():
        from .solver import simulate_batch
        from .solver.effects import calibration_parameters

        name, spec = next(iter(calibration_parameters().items()))
        values = [spec.nominal, spec.nominal + 0.25 * (spec.hi - spec.nominal)]
        simulate_batch(test, params=[{name: v} for v in values], duration=SHORT_S,
                       warm_start=True, threads=1)
    return run


def _ratings(state: dict, first: str):
    """Warm-up step: ISO/TS 18571 and CORA of the lab run against the nominal one."""
    def run():
        import numpy as np

        from .rating import METRICS, rate_tests

        base, lab = state[first].to_record(), state["lab"].to_record()
        # channels still at rest this early (all zero) have no rating: rate the moving ones
        moving = [c for c in base.codes if np.ptp(base.values(c)) > 0 and c in lab.codes]
        for metric in METRICS:
            rate_tests(base, lab, metric=metric, channels=moving)
    return run


def _injuries(state: dict):
    """Warm-up step: the injury criteria of every warm-up result."""
    def run():
        from .injury import injury_summary

        for res in state.values():
            injury_summary(res.to_record())
    return run


def _signals() -> None:
    """Warm-up step: CFC filters, both methods."""
    import numpy as np

    from .signals import cfc_filter

    x = np.sin(np.linspace(0.0, 20.0, 400))
    for cfc in (60, 180, 600, 1000):
        for method in ("SAE-J211", "ISO-6487"):
            cfc_filter(x, 1e-4, cfc, method=method)


def _corridors() -> None:
    """Warm-up step: a characteristic corridor (biofidelity)."""
    import numpy as np

    from .rating.corridors import characteristic_corridor

    t = np.linspace(0.0, 0.1, 200)
    curves = [(t, np.sin(40.0 * t) * (1.0 + 0.1 * k)) for k in range(3)]
    characteristic_corridor(curves)


def _steps():
    """(description, callable) of every warm-up step, in order."""
    from .pulses import load_test_matrix

    matrix = load_test_matrix()
    by_rig: dict[str, str] = {}
    for name, spec in matrix.items():
        by_rig.setdefault(spec.rig, name)
    state: dict = {}
    first = by_rig.get("vdt") or next(iter(by_rig.values()))
    steps = [(f"solver, streamed blocks ({first})", _streamed(first))]
    for rig, test in by_rig.items():
        steps.append((f"solver, {rig} rig ({test})", _simulated(matrix, state, test)))
    steps.append((f"solver, lab configuration ({first})",
                  _simulated(matrix, state, first, "lab", lab=True, seed=1)))
    steps.append((f"solver, cushioned seat ({first})",
                  _simulated(matrix, state, first, "cushion", effects=["seat_cushion"])))
    steps.append((f"solver, batch of parameter variants ({first})", _variants(first)))
    steps += [("ratings: ISO/TS 18571 and CORA", _ratings(state, first)),
              ("injury criteria", _injuries(state)), ("CFC filters", _signals),
              ("the rating node's kernels", rating_kernels), ("biofidelity corridors", _corridors)]
    return steps


def _covered(disp) -> bool:
    """Compiled in this process, or in numba's cache from an earlier compile (an inline="always"
    function is compiled only as part of its callers)."""
    if disp.signatures or disp.targetoptions.get("inline") == "always":
        return True
    cache_file = getattr(getattr(disp, "_cache", None), "_cache_file", None)
    index = getattr(cache_file, "_index_path", None)
    return bool(index) and os.path.exists(index)


def warmup(log=None, tick_s: float = 20.0) -> dict:
    """Run every warm-up step, each with a progress line on ``log`` (stderr by default) and a
    'still compiling' line every ``tick_s`` seconds of a long step. Returns {"seconds",
    "kernels", "compiled": kernels compiled in this process (not loaded from the cache),
    "missing": kernels that no step compiled (listed only after a compile: a warm process
    loads callers from the cache without touching their callees)}."""
    import threading

    log = log or (lambda line: print(line, file=sys.stderr, flush=True))
    t0 = time.monotonic()
    steps = _steps()
    for i, (what, run) in enumerate(steps, 1):
        ts = time.monotonic()
        log(f"[warmup] {i}/{len(steps)} {what} ...")
        done = threading.Event()

        def ticker(what=what, ts=ts, done=done):
            while not done.wait(tick_s):
                log(f"[warmup] {i}/{len(steps)} {what}: still compiling, {time.monotonic() - ts:.0f} s")

        thread = threading.Thread(target=ticker, daemon=True)
        thread.start()
        try:
            run()
        finally:
            done.set()
            thread.join()
        log(f"[warmup] {i}/{len(steps)} {what}: {time.monotonic() - ts:.1f} s")
    found = dispatchers()
    compiled = sorted(n for n, d in found.items() if sum(d._cache_misses.values()))
    missing = sorted(n for n, d in found.items() if not _covered(d)) if compiled else []
    seconds = time.monotonic() - t0
    log(f"[warmup] {len(found)} numba kernels ready in {seconds:.1f} s, {len(compiled)} of them compiled now "
        f"(cache: {os.environ.get('NUMBA_CACHE_DIR') or '__pycache__ next to the sources'})"
        + (f"; compiled by no step: {', '.join(missing)}" if missing else ""))
    return {"seconds": seconds, "kernels": len(found), "compiled": compiled, "missing": missing}
