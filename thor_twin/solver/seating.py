"""The static seating solve: the assembled dummy settled at 1 g on its rig, straps tightened to
their pretension and neck cables at their preload, as a test engineer sets a dummy up.

Cold: Newton from the design posture (:func:`kernels.static.static_solve`). Warm (parameter
variants, ``warm_start``): the nominal configuration's seating displacement applied to the
variant's design posture and solved with the nominal's last Jacobian (chord iterations, one
force evaluation each), a full solve from there if that stalls.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import SimulationError
from .builder import Assembly
from .kernels import layout as L
from .kernels.static import chord_solve, static_solve

STATIC_TOL_N = 1e-3
STATIC_MAX_ITER = 400  # Newton iterations of one anchored solve
CHORD_MAX_ITER = 60    # chord iterations of a warm-started seating solve before a full solve


@dataclass(kw_only=True, frozen=True)
class SeatedState:
    """The seated state of an assembly: positions ``q`` solved from the design posture
    ``q_design``, the solve's last Jacobian, its iterations and final max residual (N)."""

    q: np.ndarray
    q_design: np.ndarray
    jacobian: np.ndarray
    iterations: int
    residual_n: float


def seat(asm: Assembly, warm_from: SeatedState | None = None) -> SeatedState:
    """Solve the seated state of ``asm`` and set its belts' free lengths for the run (the neck
    cables at their preload in the design posture, the straps at their pretension or slack in
    the seated one: the belt tables of ``asm`` change). ``warm_from``: the nominal
    configuration's seated state, to start from (its assembly's design posture is ``asm``'s)."""
    belt_i, belt_f = asm.tables[L.BELT_INTS], asm.tables[L.BELT_FLTS]
    tighten = [i for i, m in enumerate(asm.families["belt"].meta) if "cable" not in m]
    for i, m in enumerate(asm.families["belt"].meta):
        if "cable" in m:   # neck cables: springs at their preload in the design posture
            belt_f[i, L.BELT_LENGTH0] = belt_f[i, L.BELT_LENGTH0] - _curve_inverse(
                asm, belt_i[i, L.BELT_LOAD], belt_f[i, L.BELT_PRETENSION])
    for i in tighten:
        belt_i[i, L.BELT_MODE] = L.BELT_MODE_PRETENSION   # static solve: straps pull with their pretension
    q, jac, it, res = _solve(asm, warm_from)
    if not (res <= max(STATIC_TOL_N * 100, 1e-2)):
        raise SimulationError(f"static seating solve did not converge for rig {asm.rig} "
                              f"(max residual {res:.3g} N after {it} iterations)")
    # straps: after seating they hold the pretension (or hang slack)
    for i in tighten:
        length = _belt_length(asm, q, i)
        k = belt_f[i, L.BELT_STIFFNESS]
        pre = asm.belt_pretension[i]
        slack = asm.belt_slack[i]
        belt_f[i, L.BELT_LENGTH0] = length + slack if slack > 0 else length - pre / k
        belt_i[i, L.BELT_MODE] = L.BELT_MODE_RUN
    return SeatedState(q=q, q_design=asm.q0, jacobian=jac, iterations=it, residual_n=res)


def _solve(asm: Assembly, warm_from: SeatedState | None):
    """(q, Jacobian, iterations, max residual) of the static solve, warm or cold."""
    t = asm.tables
    q = asm.q0.copy()
    gx, gz = asm.gravity
    dofs = np.argwhere(asm.static_dof_mask).astype(np.int64)
    jac = np.zeros((len(dofs), len(dofs)))
    it = -1
    if (warm_from is not None and warm_from.q_design.shape == q.shape
            and warm_from.jacobian.shape == jac.shape):
        q = q + (warm_from.q - warm_from.q_design)
        it, res = chord_solve(q, asm.inv_mass, asm.kind, t, gx, gz, dofs, STATIC_TOL_N,
                              CHORD_MAX_ITER, warm_from.jacobian)
        if res <= STATIC_TOL_N:
            jac = warm_from.jacobian
        else:
            it = -1
    if it < 0:
        it, res = static_solve(q, asm.inv_mass, asm.kind, t, gx, gz, dofs, STATIC_TOL_N,
                               STATIC_MAX_ITER, jac)
    return q, jac, it, res


def _curve_inverse(asm: Assembly, cid: int, y: float) -> float:
    """The abscissa where load curve ``cid`` reaches ``y`` (0 for y <= 0 or no curve)."""
    if y <= 0 or cid < 0:
        return 0.0
    cx, cy, cs = asm.tables[L.CURVE_X], asm.tables[L.CURVE_Y], asm.tables[L.CURVE_START]
    return float(np.interp(y, cy[cs[cid]:cs[cid + 1]], cx[cs[cid]:cs[cid + 1]]))


def _belt_length(asm: Assembly, q: np.ndarray, i: int) -> float:
    """Length of belt ``i``'s path at state ``q``."""
    t = asm.tables
    start, body, local = t[L.BELT_PATH_START], t[L.BELT_PATH_BODY], t[L.BELT_PATH_LOCAL]
    pts = []
    for j in range(start[i], start[i + 1]):
        b = body[j]
        c, s = math.cos(q[b, 2]), math.sin(q[b, 2])
        lx, lz = local[j]
        pts.append((q[b, 0] + c * lx - s * lz, q[b, 1] + s * lx + c * lz))
    return sum(math.dist(pts[k], pts[k + 1]) for k in range(len(pts) - 1))
