"""Drawn geometry (solver/geometry.py): the outlines follow the simulated bodies on every rig —
the head sits on the neck, the neck line runs from the thorax mount to the OC joint."""
from __future__ import annotations

import numpy as np
import pytest

from thor_twin.solver import simulate
from thor_twin.solver.geometry import drawing


def _area_centroid(poly):
    x, z = poly[:, 0], poly[:, 1]
    x1, z1 = np.roll(x, -1), np.roll(z, -1)
    cross = x * z1 - x1 * z
    return np.array([((x + x1) * cross).sum(), ((z + z1) * cross).sum()]) / (3 * cross.sum())


def _t1_input(duration=0.02, rate=2000.0):
    """A T1 motion for the nbdl rig: 30 mm forward and 3 deg of flexion over the run."""
    t = np.arange(int(duration * rate) + 1) / rate
    ramp = t / t[-1]
    return {"t": t, "11SPIN0100THDSX0": 0.03 * ramp, "11SPIN0100THDSZ0": np.zeros_like(t),
            "11SPIN0100THANY0": np.radians(-3.0) * ramp}


CASES = {
    "seated hia": ("hia_8g_100ms", {}),
    "seated hia, head and thorax pitched": ("hia_8g_100ms", {"effects": {"posture": {"head_pitch_deg": 10.0,
                                                                                     "thorax_pitch_deg": 5.0}}}),
    "drop tower": ("drop_trapezoid_a", {}),
    "nbdl": ("nbdl_15g_frontal", {"input": _t1_input()}),
    "neck pendulum": ("neck_pendulum_flexion", {}),
}


@pytest.fixture(scope="module")
def runs():
    return {case: simulate(test, duration=0.02, output_rate=2000, **kw) for case, (test, kw) in CASES.items()}


def _head_local(sim):
    return np.asarray(sim.geometry["segments"]["head"]["outline"])


@pytest.mark.parametrize("case", list(CASES))
def test_head_sits_on_the_neck(runs, case):
    sim = runs[case]
    d = drawing(sim.geometry, sim.bodies)
    head, neck, thorax = d["segments"]["head"], d["neck"], d["segments"]["thorax"]
    for k in (0, -1):
        # the head outline is around the head's body position (the old drawing put it 4.4 cm
        # off on the nbdl rig and 10.6 cm on the seated rigs)
        gap = np.hypot(*(_area_centroid(head[k]) - sim.bodies["head"][k, :2]))
        assert gap < 0.035, f"{case}, frame {k}: head outline centroid {gap * 100:.1f} cm from the head CG"
        # the neck line ends on the head outline's OC vertex and starts on the thorax outline's
        # lower neck mount vertex (bodies joined by stiff pins: < 2 mm)
        assert np.hypot(*(neck[k, -1] - head[k, 0])) < 0.002, case
        assert np.hypot(*(neck[k, 0] - thorax[k, 0])) < 0.002, case
    # the neck line passes through the neck bodies bottom to top (7 points: mount, 5 bodies, OC)
    assert neck.shape[1] == 7 and np.all(np.diff(neck[0, :, 1]) > 0), f"{case}: {neck[0]}"


def test_outlines_are_rigid_in_their_body_on_every_rig(runs):
    """A segment's outline is one shape in its body's frame whatever the rig, seat recline or
    posture (the old drawing left the design-posture vertices behind when the body turned)."""
    def local(case, seg):
        return np.asarray(runs[case].geometry["segments"][seg]["outline"])

    for case, sim in runs.items():
        np.testing.assert_allclose(local(case, "head"), local("nbdl", "head"), atol=1e-9, err_msg=case)
        if "pitched" not in case:   # the thoracic pitch change moves the lumbar mount on the thorax
            np.testing.assert_allclose(local(case, "thorax"), local("nbdl", "thorax"), atol=1e-9, err_msg=case)
        for seg in ("arms", "sternum", "lumbar", "pelvis", "thighs", "legs"):
            if seg in sim.geometry["segments"]:
                np.testing.assert_allclose(local(case, seg), local("seated hia", seg), atol=1e-9,
                                           err_msg=f"{case} {seg}")
