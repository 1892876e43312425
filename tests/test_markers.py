"""dummy_solver's MarkerArray (rclpy): the seated silhouette of thor_twin.display on the
simulated bodies — the animate drawing — in the z-up display frame, the head on the neck."""
from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.ros
pytest.importorskip("visualization_msgs")

from visualization_msgs.msg import Marker  # noqa: E402

from thor_twin.solver import simulate  # noqa: E402
from thor_twin.solver.geometry import drawing  # noqa: E402
from thor_twin_nodes._markers import segment_markers  # noqa: E402


@pytest.fixture(scope="module")
def run():
    return simulate("hia_8g_100ms", duration=0.06, output_rate=1000)


def _world(marker):
    """Marker points in the display frame: pose (x, z, rotation about y) applied."""
    p = np.array([(q.x, q.z) for q in marker.points])
    o = marker.pose.orientation
    theta = -2.0 * np.arctan2(o.y, o.w)          # a rotation about -y by theta
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([marker.pose.position.x + c * p[:, 0] - s * p[:, 1],
                     marker.pose.position.z + s * p[:, 0] + c * p[:, 1]], axis=1)


def test_silhouette_on_the_bodies(run):
    k = run.t.size - 1
    bodies = {n: v[k] for n, v in run.bodies.items()}
    arr = segment_markers(bodies, 123_000_000, geometry=run.geometry)
    by_ns = {m.ns: m for m in arr.markers}
    assert len({(m.ns, m.id) for m in arr.markers}) == len(arr.markers)
    drawn = drawing(run.geometry, {n: v[k:k + 1] for n, v in run.bodies.items()})
    for name, xz in drawn["segments"].items():
        if name == "neck":
            continue
        fill, edge = by_ns[f"body/{name}"], by_ns[f"outline/{name}"]
        assert fill.type == Marker.TRIANGLE_LIST and len(fill.points) == 3 * (xz.shape[1] - 2)
        assert edge.type == Marker.LINE_STRIP and fill.header.frame_id == "sled"
        assert (fill.header.stamp.sec, fill.header.stamp.nanosec) == (0, 123_000_000)
        np.testing.assert_allclose(_world(edge)[:-1], xz[0], atol=1e-9)     # closed: first point repeated
        np.testing.assert_allclose(_world(edge)[-1], xz[0, 0], atol=1e-9)
    neck = np.array([(p.x, p.z) for p in by_ns["neck"].points])
    np.testing.assert_allclose(neck[-1], drawn["joints"]["oc"][0], atol=0.002)   # the head sits on the neck
    belts = {ns for ns in by_ns if ns.startswith("belt/")}
    assert {"belt/belt_shoulder", "belt/belt_lap"} <= belts and not any("neck_" in ns for ns in belts)
    assert {"rig/seat_pan", "rig/seat_back", "rig/sled_base"} <= set(by_ns)
    assert len(by_ns["joints"].points) == len(drawn["joints"])


def test_without_geometry_spheres_and_a_chain(run):
    bodies = {n: v[0] for n, v in run.bodies.items()}
    arr = segment_markers(bodies, 0)
    assert [m.ns for m in arr.markers] == list(bodies) + ["chain"]
    assert len(arr.markers[-1].points) == len(bodies)
    head = arr.markers[0]
    assert head.type == Marker.SPHERE and head.pose.position.x == pytest.approx(bodies["head"][0])
