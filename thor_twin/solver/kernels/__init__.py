"""numba kernels of the solver, one element family per module.

numba's on-disk cache (cache=True) is invalidated only when the file of the cached function
changes, not when a kernel it calls (in another file) changes. integrator.py and static.py
therefore carry ``SOURCES_STAMP``, the hash of the kernel files they call (and of
integrator.py, whose ``compute_forces`` static.py compiles in):
``tests/test_solver_kernels.py`` fails when it is stale, and updating it (``stamp()``) changes
those files so that numba recompiles them.

The kernels of the time loop allocate nothing and only borrow their arrays, so they are compiled
with ``_nrt=False`` (numba's reference counting off): with it on, every array passed to a kernel
or sliced in one (``st[e]``) cost an atomic incref/decref pair, about 60 % of a force
evaluation. A kernel that allocates (the static solve) must keep the default.

The entry points called from Python (``initialize``, ``advance``, ``static_solve``) release the
GIL (``nogil=True``), so that the caller's other threads (a ROS executor, a progress display)
keep running during a 10-30 ms kernel call.
"""
import hashlib
from pathlib import Path

_DEPENDENCIES = ("beams.py", "belts.py", "contact.py", "curves.py", "foam.py", "mesh.py",
                 "rigid.py", "springs.py")


def stamp() -> str:
    """Hash of the kernel sources that integrator.py / static.py compile in, and of
    integrator.py itself (static.py compiles its ``compute_forces`` in) without its stamp line."""
    h = hashlib.sha256()
    here = Path(__file__).parent
    for name in _DEPENDENCIES:
        h.update((here / name).read_bytes())
    lines = (here / "integrator.py").read_text().splitlines(keepends=True)
    h.update("".join(x for x in lines if not x.startswith("SOURCES_STAMP =")).encode())
    return h.hexdigest()[:16]
