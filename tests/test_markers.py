"""dummy_solver's MarkerArray: with the session's geometry the segments are drawn as their
outlines on the simulated bodies (the animate drawing), the head on the neck."""
from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("visualization_msgs")

from visualization_msgs.msg import Marker  # noqa: E402

from thor_twin.solver import simulate  # noqa: E402
from thor_twin.solver.geometry import drawing  # noqa: E402
from thor_twin_nodes._markers import segment_markers  # noqa: E402


@pytest.fixture(scope="module")
def run():
    return simulate("hia_8g_100ms", duration=0.06, output_rate=1000)


def _xz(marker):
    return np.array([(p.x, p.z) for p in marker.points])


def test_outlines_on_the_bodies(run):
    k = run.t.size - 1
    bodies = {n: v[k] for n, v in run.bodies.items()}
    arr = segment_markers(bodies, 123_000_000, geometry=run.geometry)
    by_ns = {m.ns: m for m in arr.markers}
    assert len({(m.ns, m.id) for m in arr.markers}) == len(arr.markers)
    drawn = drawing(run.geometry, {n: v[k:k + 1] for n, v in run.bodies.items()})
    for name, xz in drawn["segments"].items():
        m = by_ns[f"outline/{name}"]
        assert m.type == Marker.LINE_STRIP and m.header.frame_id == "sled"
        assert (m.header.stamp.sec, m.header.stamp.nanosec) == (0, 123_000_000)
        np.testing.assert_allclose(_xz(m)[:-1], xz[0])            # closed: first point repeated
        np.testing.assert_allclose(_xz(m)[-1], xz[0, 0])
    head, neck = _xz(by_ns["outline/head"]), _xz(by_ns["neck"])
    assert np.hypot(*(neck[-1] - head[0])) < 0.002               # the head sits on the neck
    sphere = by_ns["head"]
    assert sphere.type == Marker.SPHERE
    assert np.hypot(head[:-1, 0].mean() - sphere.pose.position.x, head[:-1, 1].mean() - sphere.pose.position.z) < 0.04
    belts = {ns for ns in by_ns if ns.startswith("belt/")}
    assert {"belt/belt_shoulder", "belt/belt_lap"} <= belts and not any("neck_" in ns for ns in belts)


def test_without_geometry_spheres_and_a_chain(run):
    bodies = {n: v[0] for n, v in run.bodies.items()}
    arr = segment_markers(bodies, 0)
    assert [m.ns for m in arr.markers] == list(bodies) + ["chain"]
    assert len(arr.markers[-1].points) == len(bodies)
