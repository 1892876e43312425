"""simulate_many: several independent runs in parallel processes (the calling process and forked
helpers sharing one run counter, results handed back as memory-mapped files: :mod:`forked`).
Variants of one test go to :func:`batch.simulate_batch` instead."""
from __future__ import annotations

import multiprocessing as mp
import os

from ..errors import ConfigError
from . import batch
from .api import SimulationResult, simulate
from .forked import forked_runs


def _run_one(kwargs):
    return simulate(**kwargs)


def simulate_many(runs: list[dict], workers: int | None = None) -> list[SimulationResult]:
    """Run several simulate(**kwargs) in parallel processes; results equal the serial ones
    (each run is deterministic and independent), in the order of ``runs``. ``workers`` None: one
    per CPU; 1: serial. A run that fails raises its error (the one of the lowest run index)."""
    runs = list(runs)
    for i, r in enumerate(runs):
        if not isinstance(r, dict):
            raise ConfigError(f"simulate_many: run {i} must be a dict of simulate arguments")
    # no more processes than runs (a helper without a run would only be forked and joined)
    workers = min(len(runs), (os.cpu_count() or 1) if workers is None else workers)
    common = batch.batch_arguments(runs)
    if common is not None:
        # variants of one test: integrated in lockstep, one kernel call per 16 (simulate_batch)
        import numba

        return batch.simulate_batch(**common,
                                    threads=max(1, min(workers, numba.config.NUMBA_NUM_THREADS)))
    if workers <= 1:
        return [simulate(**r) for r in runs]
    if hasattr(os, "fork"):
        return forked_runs(runs, workers)
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn")) as ex:
        return list(ex.map(_run_one, runs))
