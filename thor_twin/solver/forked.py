"""Runs in the calling process and forked helpers that take the next run from one shared
counter, results handed back in reused slots of memory shared with the helpers, or as files
where a result does not fit a free slot (issue 7, issue 16 part D); used by
:func:`parallel.simulate_many` for runs of different tests and by :func:`batch.simulate_batch`
for variants of one test on more than one core (issue 16)."""
from __future__ import annotations

import mmap
import multiprocessing as mp
import os
import pickle
import shutil
import struct
import tempfile

from ..errors import SimulationError
from .api import SimulationResult, simulate

# byte alignment of the arrays in a result file (so that they map without a copy)
_ALIGN = 64
# result slots per helper in the memory shared with it, and their size: a 200 ms full-dummy
# result at 10 kHz is 1.3 MB; a larger one (or one finding every slot taken) goes as a file
SLOTS_PER_HELPER = 4
SLOT_BYTES = 4 << 20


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


class _Slots:
    """Result slots in anonymous shared memory mapped before the fork (so the caller and its
    helpers see the same pages): a helper copies a result into a free slot, the caller copies it
    out into memory of its own and frees the slot. Why not only files in /dev/shm: each 1.3 MB
    result file's tmpfs pages were allocated and zeroed by the helper and written through ~100
    write calls (1.2-1.5 ms of the helper's CPU per result), and the caller's results kept
    their files' pages as long as they lived (63 MB of /dev/shm for the 48 helper results of a
    100-variant batch: a container's 64 MB /dev/shm would have failed a 200-variant batch); a
    reused slot's pages stay mapped. The caller now pays the copy and its own fresh pages: in
    total no faster measured here (12.59 vs 12.56 ms CPU per variant, 100 warm variants on 2
    cores, 6 alternated rounds, load 6). ``state[j]``:
    -1 free, -2 being written, else the index of the run it holds (``used[j]`` bytes)."""

    def __init__(self, ctx, n: int, size: int):
        self.n, self.size = n, size
        self.mem = mmap.mmap(-1, n * size) if n else None
        self.state = ctx.Array("q", [-1] * n)
        self.used = ctx.RawArray("q", n)

    def put(self, i: int, payload) -> bool:
        """Run ``i``'s result into a free slot; False when it does not fit or none is free (the
        caller then writes it as a file)."""
        if not self.n:
            return False
        parts, total = _encode(payload)
        if total > self.size:
            return False
        with self.state.get_lock():
            state = self.state.get_obj()
            j = next((j for j in range(self.n) if state[j] == -1), -1)
            if j < 0:
                return False
            state[j] = -2
        view = memoryview(self.mem)
        pos = j * self.size
        for p in parts:
            size = p.nbytes if isinstance(p, memoryview) else len(p)
            view[pos:pos + size] = p
            pos += size
        view.release()
        self.used[j] = total
        with self.state.get_lock():
            self.state.get_obj()[j] = i
        return True

    def take(self, results: list) -> None:
        """Copy the results the slots hold into ``results`` and free their slots."""
        with self.state.get_lock():
            full = [(j, i) for j, i in enumerate(self.state.get_obj()) if i >= 0]
        for j, i in full:
            start = j * self.size
            with memoryview(self.mem) as view:
                data = bytearray(view[start:start + self.used[j]])
            with self.state.get_lock():
                self.state.get_obj()[j] = -1
            results[i] = _decode(memoryview(data))[1]


def _helper(runs: list[dict], counter: _RunCounter, folder: str, slots: _Slots) -> None:
    """A forked helper: runs until the counter is spent, each result in a slot or a file, an
    error as a file."""
    while (i := counter.claim()) < counter.n:
        try:
            payload = (True, simulate(**runs[i]))
        except BaseException as exc:  # handed to the caller, which raises it
            counter.stop_all()
            payload = (False, exc)
        part = os.path.join(folder, f"{i}.part")
        try:
            if payload[0] and slots.put(i, payload):
                continue
            _write_result(part, payload)
        except Exception as exc:  # a result or error that does not pickle or fit: say so
            counter.stop_all()
            what = "its result" if payload[0] else f"its error {payload[1]!r}"
            _write_result(part, (False, SimulationError(
                f"simulate_many: run {i}: {what} could not be handed back by the helper ({exc!r})")))
        os.replace(part, os.path.join(folder, f"{i}.pkl"))


def _collect(folder: str, results: list, errors: dict, slots: _Slots) -> None:
    """Load the helpers' finished results (and errors) from their slots and ``folder``."""
    slots.take(results)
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
    counter; helpers leave each result in a slot of shared memory (:class:`_Slots`) or, when it
    does not fit a free one, as a file in a private temporary folder (in memory where /dev/shm
    exists), which the caller loads between its own runs.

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
    slots = _Slots(ctx, SLOTS_PER_HELPER * (workers - 1), SLOT_BYTES)
    procs = [ctx.Process(target=_helper, args=(runs, counter, folder, slots),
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
            _collect(folder, results, errors, slots)
        for proc in procs:
            proc.join()
        _collect(folder, results, errors, slots)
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
        if slots.mem is not None:
            slots.mem.close()
        shutil.rmtree(folder, ignore_errors=True)


def _encode(payload) -> tuple[list, int]:
    """A result as bytes: pickle protocol 5 with the arrays out of band, each at a 64-byte
    aligned offset (so that a file of them maps without a copy). Returns the pieces (header,
    pickle, padding and array buffers, in order) and their total size."""
    buffers: list = []
    head = pickle.dumps(payload, protocol=5, buffer_callback=buffers.append)
    raws = [b.raw() for b in buffers]
    parts = [struct.pack(f"<QQ{len(raws)}Q", len(head), len(raws), *(r.nbytes for r in raws)),
             head]
    pos = len(parts[0]) + len(head)
    for r in raws:
        pad = -pos % _ALIGN
        if pad:
            parts.append(bytes(pad))
        parts.append(r)
        pos += pad + r.nbytes
    return parts, pos


def _decode(view: memoryview):
    """Inverse of :func:`_encode`: the payload, its arrays views of ``view``."""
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


def _write_result(path: str, payload) -> None:
    """One helper result as a file (:func:`_encode`)."""
    parts, _ = _encode(payload)
    with open(path, "wb") as fh:
        fh.writelines(parts)


def _read_result(path: str):
    """Inverse of :func:`_write_result`: the file read into memory of this process and removed
    (a result's arrays in a mapping of the file kept its tmpfs pages for as long as the result
    lived: 63 MB of /dev/shm for 48 results of a 100-variant batch)."""
    with open(path, "rb") as fh:
        data = bytearray(os.fstat(fh.fileno()).st_size)
        fh.readinto(data)
    os.unlink(path)
    return _decode(memoryview(data))
