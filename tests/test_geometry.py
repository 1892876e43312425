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


def _inside(poly, p, tol=1e-9):
    """p inside the counter-clockwise convex polygon poly (every edge has p on its left)."""
    e = np.roll(poly, -1, axis=0) - poly
    w = p - poly
    return bool(np.all(e[:, 0] * w[:, 1] - e[:, 1] * w[:, 0] >= -tol))


# joint -> the shapes it joins (the limbs stay joined at their joint points in every frame)
JOINED = {"oc": ("head", "neck"), "shoulder": ("thorax", "arms.upper_arm"), "elbow": ("arms.upper_arm", "arms.forearm"),
          "hip": ("pelvis", "thighs"), "knee": ("thighs", "legs.shank"), "ankle": ("legs.shank", "legs.foot")}


@pytest.mark.parametrize("case", list(CASES))
def test_head_sits_on_the_neck_and_limbs_join_at_their_joints(runs, case):
    sim = runs[case]
    d = drawing(sim.geometry, sim.bodies)
    head, neck = d["segments"]["head"], d["neck"]
    for k in (0, -1):
        # the head's silhouette is around the head's body position (the drawing before the
        # silhouette put it 4.4 cm off on the nbdl rig and 10.6 cm on the seated rigs)
        gap = np.hypot(*(_area_centroid(head[k]) - sim.bodies["head"][k, :2]))
        assert gap < 0.035, f"{case}, frame {k}: head centroid {gap * 100:.1f} cm from the head CG"
        # the neck line ends on the OC joint, inside the head (bodies joined by stiff pins: < 2 mm)
        assert np.hypot(*(neck[k, -1] - d["joints"]["oc"][k])) < 0.002, case
        assert _inside(head[k], neck[k, -1]), case
        if "thorax" in d["segments"]:   # the neck starts inside the torso, at its mount
            assert _inside(d["segments"]["thorax"][k], neck[k, 0]), case
        for joint, shapes in JOINED.items():
            for shape in shapes:
                if shape in d["segments"] and shape != "neck" and joint in d["joints"]:
                    assert _inside(d["segments"][shape][k], d["joints"][joint][k], tol=1e-4), \
                        f"{case}, frame {k}: {joint} joint outside {shape}"
    # the neck line passes through the neck bodies bottom to top (7 points: mount, 5 bodies, OC)
    assert neck.shape[1] == 7 and np.all(np.diff(neck[0, :, 1]) > 0), f"{case}: {neck[0]}"


def test_seated_dummy_to_scale_in_its_seat(runs):
    """The seated silhouette: head top about the THOR-50M seated height (0.91 m) above the seat
    pan, the pelvis on the pan, the feet on the foot rest, the back against the seat back."""
    sim = runs["seated hia"]
    geo = sim.geometry
    d = drawing(geo, {n: v[:1] for n, v in sim.bodies.items()})
    seg, rig = d["segments"], d["rig"]
    pan_z = geo["seat"]["seat_pan_z"]
    seated_height = seg["head"][0, :, 1].max() - pan_z
    assert 0.85 < seated_height < 0.95, seated_height
    assert abs(seg["pelvis"][0, :, 1].min() - pan_z) < 0.01
    foot_rest_top = rig["foot_rest"][:, 1].max()
    assert abs(seg["legs.foot"][0, :, 1].min() - foot_rest_top) < 0.01
    assert {"seat_pan", "seat_back", "foot_rest", "sled_base"} <= set(rig)
    # every shape is a closed convex outline of a sensible size (m^2)
    for name, poly in seg.items():
        if name != "neck":
            assert 3e-4 < _signed_area(poly[0]) < 0.1, name   # counter-clockwise


def _signed_area(poly):
    x, z = poly[:, 0], poly[:, 1]
    return 0.5 * float((x * np.roll(z, -1) - np.roll(x, -1) * z).sum())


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
