"""Runs in the calling process and forked helpers that take the next run from one shared
counter, results handed back as memory-mapped files (issue 7); used by
:func:`parallel.simulate_many` for runs of different tests and by :func:`batch.simulate_batch`
for variants of one test on more than one core (issue 16)."""
from __future__ import annotations

import multiprocessing as mp
import os
import shutil
import tempfile

from ..errors import SimulationError
from .api import SimulationResult, simulate

# byte alignment of the arrays in a result file (so that they map without a copy)
_ALIGN = 64


class _RunCounter:
    """The index of the next run to take, shared by the caller and its forked helpers."""

    def __init__(self, ctx, n: int):
        self.n = n
        self.value = ctx.Value("q", 0)

    def claim(self) -> int:
        with self.value.get_lock():
            i = self.value.value
            self.value.value = i + 1
        return i

    def stop_all(self) -> None:
        with self.value.get_lock():
            self.value.value = self.n


def _helper(runs: list[dict], counter: _RunCounter, folder: str) -> None:
    """A forked helper: runs until the counter is spent, each result (or error) as a file."""
    while (i := counter.claim()) < counter.n:
        try:
            payload = (True, simulate(**runs[i]))
        except BaseException as exc:  # handed to the caller, which raises it
            counter.stop_all()
            payload = (False, exc)
        part = os.path.join(folder, f"{i}.part")
        try:
            _write_result(part, payload)
        except Exception as exc:  # a result or error that does not pickle or fit: say so
            counter.stop_all()
            what = "its result" if payload[0] else f"its error {payload[1]!r}"
            _write_result(part, (False, SimulationError(
                f"simulate_many: run {i}: {what} could not be handed back by the helper ({exc!r})")))
        os.replace(part, os.path.join(folder, f"{i}.pkl"))


def _collect(folder: str, results: list, errors: dict) -> None:
    """Load the helpers' finished results (and errors) from ``folder``."""
    for name in os.listdir(folder):
        if name.endswith(".pkl"):
            ok, value = _read_result(os.path.join(folder, name))
            i = int(name[:-4])
            if ok:
                results[i] = value
            else:
                errors[i] = value


def forked_runs(runs: list[dict], workers: int) -> list[SimulationResult]:
    """The calling process and ``workers - 1`` forked helpers take the next run from one shared
    counter; helpers leave each result as a file in a private temporary folder (in memory where
    /dev/shm exists) which the caller loads between its own runs.

    Why not a process pool: with the caller working too, its executor threads waited for the GIL
    to hand out runs and read back results (1.3 MB each through a pipe), the helper stalled on
    them and a 200-run batch on 2 cores was only 1.3-1.7x the serial one. Here nothing is passed
    while the batch runs except one locked integer."""
    n = len(runs)
    ctx = mp.get_context("fork")
    counter = _RunCounter(ctx, n)
    shm = "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else None
    folder = tempfile.mkdtemp(prefix="thor_twin_batch_", dir=shm)
    results: list = [None] * n
    errors: dict[int, BaseException] = {}
    procs = [ctx.Process(target=_helper, args=(runs, counter, folder),
                         name=f"thor_twin batch helper {k + 1}", daemon=True)
             for k in range(workers - 1)]
    try:
        for proc in procs:
            proc.start()
        while (i := counter.claim()) < n:
            try:
                results[i] = simulate(**runs[i])
            except Exception as exc:
                counter.stop_all()
                errors[i] = exc
            _collect(folder, results, errors)
        for proc in procs:
            proc.join()
        _collect(folder, results, errors)
        if errors:
            raise errors[min(errors)]
        lost = [i for i, r in enumerate(results) if r is None]
        if lost:
            codes = ", ".join(str(p.exitcode) for p in procs)
            raise SimulationError(f"simulate_many: a helper process ended without the results of "
                                  f"run(s) {lost[:10]}{' ...' if len(lost) > 10 else ''} "
                                  f"(helper exit codes {codes})")
        return results
    finally:
        for proc in procs:
            if proc.is_alive():
                proc.terminate()
                proc.join()
        shutil.rmtree(folder, ignore_errors=True)


def _write_result(path: str, payload) -> None:
    """One helper result as a file: pickle protocol 5 with the arrays out of band, each at a
    64-byte aligned offset, so that :func:`_read_result` maps them instead of copying them."""
    import pickle
    import struct

    buffers: list = []
    head = pickle.dumps(payload, protocol=5, buffer_callback=buffers.append)
    raws = [b.raw() for b in buffers]
    with open(path, "wb") as fh:
        fh.write(struct.pack("<QQ", len(head), len(raws)))
        fh.write(struct.pack(f"<{len(raws)}Q", *(r.nbytes for r in raws)))
        fh.write(head)
        for r in raws:
            fh.write(b"\0" * (-fh.tell() % _ALIGN))
            fh.write(r)


def _read_result(path: str):
    """Inverse of :func:`_write_result`. The file is mapped copy-on-write and removed at once: the
    result's arrays live in the mapping (writable, private), which goes when they do. Loading a
    1.3 MB result this way costs no copy and no page zeroing (about 5 % of a 2-worker batch)."""
    import mmap
    import os
    import pickle
    import struct

    with open(path, "rb") as fh:
        mm = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_COPY)
    os.unlink(path)
    view = memoryview(mm)
    n_head, n_buf = struct.unpack_from("<QQ", view, 0)
    sizes = struct.unpack_from(f"<{n_buf}Q", view, 16)
    pos = 16 + 8 * n_buf
    head = view[pos:pos + n_head]
    pos += n_head
    buffers = []
    for size in sizes:
        pos += -pos % _ALIGN
        buffers.append(view[pos:pos + size])
        pos += size
    return pickle.loads(head, buffers=buffers)
