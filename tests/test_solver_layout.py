"""The kernels' data layout (issue 14): the builder's tables are in the order and have the columns
that kernels/layout.py names, the kernels unpack them in that order, and family and body-kind codes
keep their values."""
import inspect
import re

import numpy as np
import pytest

from thor_twin.solver import SolverSession
from thor_twin.solver.builder import FAMILY_ORDER
from thor_twin.solver.kernels import integrator
from thor_twin.solver.kernels import layout as L

MESHED = {"cushion": True, "cushion_model": "meshed"}


def test_table_constants_are_the_positions_of_their_names():
    assert L.N_TABLES == len(L.TABLE_NAMES) == 44
    for i, name in enumerate(L.TABLE_NAMES):
        assert getattr(L, name.upper()) == i, name


def test_column_constants_are_the_positions_of_their_names():
    for fam, (int_cols, flt_cols, _) in L.FAMILY_COLUMNS.items():
        prefix = L.COLUMN_PREFIX[fam]
        for cols in (int_cols, flt_cols):
            assert len(set(cols)) == len(cols), (fam, cols)
            for i, name in enumerate(cols):
                assert getattr(L, f"{prefix}_{name.upper()}") == i, (fam, name)
        # int and float column names of a family do not share a constant
        assert not {f"{prefix}_{n.upper()}" for n in int_cols} & {f"{prefix}_{n.upper()}" for n in flt_cols}
        # state columns: within the family's state width, each name at its position
        s_prefix, s_cols = L.STATE_COLUMNS[fam]
        assert len(s_cols) <= L.FAMILY_COLUMNS[fam][2], fam
        for i, name in enumerate(s_cols):
            assert getattr(L, f"{s_prefix}_{name.upper()}") == i, (fam, name)


def test_codes_keep_their_values():
    assert [int(f) for f in L.Family] == list(range(9))
    assert [f.name.lower() for f in L.Family][:8] == list(FAMILY_ORDER)
    assert integrator.FAMILIES[L.FAM_MESH] == "mesh" and integrator.FAMILIES[L.FAM_BODY] == "body"
    assert (L.FREE, L.PRESCRIBED, L.FIXED) == (0, 1, 2) == tuple(int(k) for k in L.BodyKind)
    for fam, tables in L.FAMILY_TABLES.items():
        name = fam.name.lower()
        assert [L.TABLE_NAMES[t] for t in tables] == [f"{name}_{p}" for p in ("ints", "flts", "state", "out")]


@pytest.mark.parametrize("test, seat", [("vdt_10g_40ms", None), ("vdt_10g_40ms", MESHED),
                                        ("neck_pendulum_flexion", None)])
def test_builder_tables_follow_the_layout(test, seat):
    from thor_twin.pulses import get_test

    spec = get_test(test) if seat is None else get_test(test).with_(seat=seat)
    asm = SolverSession(spec).asm
    t = asm.tables
    assert len(t) == L.N_TABLES
    for fam, (ints_t, flts_t, state_t, out_t) in L.FAMILY_TABLES.items():
        int_cols, flt_cols, state_w = L.FAMILY_COLUMNS[fam]
        n = len(asm.families[fam.name.lower()].names)
        assert t[ints_t].dtype == np.int64 and t[ints_t].shape == (n, len(int_cols)), fam
        assert t[flts_t].dtype == np.float64 and t[flts_t].shape == (n, len(flt_cols)), fam
        assert t[state_t].shape == (n, state_w) and t[out_t].shape == (n, L.OUT_W), fam
    nb = len(asm.body_names)
    assert t[L.SCRATCH].shape[0] == 4 and t[L.SCRATCH].shape[1] >= nb
    assert t[L.CURVE_START][-1] == t[L.CURVE_X].size and t[L.RATE_START][-1] == t[L.RATE_CURVE].size
    assert t[L.CURVE_X].shape == t[L.CURVE_Y].shape == t[L.CURVE_INTEGRAL].shape
    assert t[L.BELT_PATH_START].size == len(asm.families["belt"].names) + 1
    assert t[L.BELT_PATH_LOCAL].shape == (t[L.BELT_PATH_BODY].size, 2)
    assert (t[L.MESH_TOP_NODES].size > 0) == (seat is not None) == bool(asm.mesh_top)
    # the foam's rate-table column (float copy, for the stable step) equals its int column
    fi, ff = t[L.FOAM_INTS], t[L.FOAM_FLTS]
    assert np.array_equal(fi[:, L.FOAM_TABLE], ff[:, L.FOAM_RATE_TABLE].astype(np.int64))
    # kinds: the sled is fixed, cushion bottom nodes fixed, the rest free or prescribed
    assert asm.kind[0] == L.BodyKind.FIXED


def test_the_kernel_unpacks_the_tables_in_layout_order():
    """compute_forces unpacks the table tuple by position: its names must be the layout's."""
    src = inspect.getsource(integrator.compute_forces.py_func)
    unpack = re.search(r"\(\s*(cx, cy.*?)\) = tables", src, re.S).group(1)
    names = [n.strip() for n in unpack.replace("\n", " ").split(",") if n.strip()]
    short = {"cx": "curve_x", "cy": "curve_y", "cw": "curve_integral", "cs": "curve_start",
             "rt_start": "rate_start", "rt_lograte": "rate_log10", "rt_cid": "rate_curve",
             "bl_start": "belt_path_start", "bl_body": "belt_path_body", "bl_local": "belt_path_local",
             "scratch": "scratch", "me_nodes": "mesh_top_nodes", "me_quads": "mesh_ints"}
    fam = {"ax": "axial", "ro": "rotational", "bu": "bushing", "be": "beam", "fo": "foam",
           "co": "contact", "bl": "belt", "me": "mesh"}
    part = {"i": "ints", "f": "flts", "s": "state", "o": "out"}
    full = [short.get(n) or f"{fam[n[:2]]}_{part[n[3:]]}" for n in names]
    assert full == list(L.TABLE_NAMES)


def test_no_solver_module_sets_attributes_on_objects_it_does_not_own():
    """Issue 14: state is declared, not attached. In thor_twin/solver an attribute is assigned
    only through ``self`` (an object's own methods), never on another object (``asm.x = ...``)."""
    import ast
    from pathlib import Path

    import thor_twin.solver

    found = []
    for path in sorted(Path(thor_twin.solver.__file__).parent.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            targets = node.targets if isinstance(node, ast.Assign) else (
                [node.target] if isinstance(node, (ast.AugAssign, ast.AnnAssign)) else [])
            for target in targets:
                for sub in ast.walk(target):
                    if isinstance(sub, ast.Attribute) and isinstance(sub.ctx, ast.Store):
                        root = sub
                        while isinstance(root, ast.Attribute):
                            root = root.value
                        if not (isinstance(root, ast.Name) and root.id == "self"):
                            found.append(f"{path.name}:{node.lineno} {ast.unparse(target)}")
    assert not found, found
