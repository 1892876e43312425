"""numba kernels of the solver, one element family per module.

numba's on-disk cache (cache=True) is invalidated only when the file of the cached function
changes, not when a kernel it calls or inlines from another file changes: the caller's cache
entry, the old callee compiled in, is loaded as it is (a changed ``curves.curve_eval`` reached
no simulation through the cached ``springs`` / ``foam`` kernels, even with integrator.py
recompiled). Every kernel module that compiles in kernels of another one (every module with a
relative import) therefore carries ``SOURCES_STAMP``, the hash of all kernel modules with their
stamp lines left out (:func:`stamp`): ``tests/test_solver_kernels.py`` fails when one is stale,
and :func:`write_stamp` updates them all, which changes those files so that numba recompiles
them.

The kernels of the time loop allocate nothing and only borrow their arrays, so they are compiled
with ``_nrt=False`` (numba's reference counting off): with it on, every array passed to a kernel
or sliced in one (``st[e]``) cost an atomic incref/decref pair, about 60 % of a force
evaluation. A kernel that allocates (the static solve) must keep the default.

The entry points called from Python (``initialize``, ``advance``, ``static_solve``) release the
GIL (``nogil=True``), so that the caller's other threads (a ROS executor, a progress display)
keep running during a 10-30 ms kernel call.
"""
import hashlib
import re
from pathlib import Path

_STAMP_LINE = re.compile(r'^SOURCES_STAMP = "[0-9a-f]*"$', re.M)


def _modules() -> list[Path]:
    return sorted(p for p in Path(__file__).parent.glob("*.py") if p.name != "__init__.py")


def stamp() -> str:
    """Hash of every kernel module's source without its ``SOURCES_STAMP`` line."""
    h = hashlib.sha256()
    for p in _modules():
        h.update(p.name.encode())
        h.update(_STAMP_LINE.sub("", p.read_text()).encode())
    return h.hexdigest()[:16]


def stamped_modules() -> list[Path]:
    """The kernel modules that compile in kernels of other modules (a relative import), each of
    which must carry the current ``SOURCES_STAMP``."""
    return [p for p in _modules() if re.search(r"^from \.", p.read_text(), re.M)]


def write_stamp() -> str:
    """Set ``SOURCES_STAMP`` in every stamped module to :func:`stamp` (run after editing a
    kernel); returns the stamp."""
    s = stamp()
    for p in stamped_modules():
        text = p.read_text()
        new, n = _STAMP_LINE.subn(f'SOURCES_STAMP = "{s}"', text)
        if n != 1:
            raise RuntimeError(f'{p}: needs one line SOURCES_STAMP = "..." (see kernels/__init__.py)')
        if new != text:
            p.write_text(new)
    return s
