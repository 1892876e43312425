"""thor-twin animate: GIF and HTML of a re-simulated bag, frame count, bad bags, refusal."""
from __future__ import annotations

import json
import re

import numpy as np
import pytest

from thor_twin.animate import animation_json, build_animation, render_frames
from thor_twin.cli import main
from thor_twin.errors import BagError, ChannelError, ConfigError, FileFormatError, InputDataError


@pytest.fixture(scope="module")
def twin_bag(tmp_path_factory):
    from thor_twin.io.bag import write_test_bag
    from thor_twin.solver import simulate

    rec = simulate("hia_8g_100ms", duration=0.12, output_rate=2000).to_record("hia_short")
    path = tmp_path_factory.mktemp("anim") / "hia_short"
    write_test_bag(path, rec)
    return path


def test_gif_and_html(twin_bag, tmp_path, capsys):
    import imageio.v3 as iio

    gif, page = tmp_path / "a.gif", tmp_path / "a.html"
    assert main(["animate", str(twin_bag), "--out", str(gif), "--frames", "5", "--fps", "10"]) == 0
    assert "5 frames" in capsys.readouterr().out
    frames = iio.imread(gif, index=None)
    assert frames.shape[0] == 5 and frames.shape[-1] in (3, 4)
    assert not np.array_equal(frames[0], frames[-1])          # the dummy and the cursor move
    assert main(["animate", str(twin_bag), "--out", str(page), "--frames", "7",
                 "--channel", "11CHST0000THACX0"]) == 0
    html = page.read_text()
    assert "http://" not in html.replace("http://www.w3.org/2000/svg", "")  # no network
    data = json.loads(re.search(r'id="anim-data">(.*?)</script>', html, re.S).group(1))
    assert len(data["t_ms"]) == 7 and data["channel"]["label"] == "11CHST0000THACX0"
    assert {"head", "neck", "thorax", "pelvis", "thighs", "legs.shank", "legs.foot", "arms.hand"} <= set(data["order"])
    assert set(data["segments"]) == {"neck"} and len(data["segments"]["neck"]) == 7   # the neck bends
    assert all(len(data["poses"][s["body"]]) == 7 for s in data["shapes"].values())
    assert {"belt_shoulder", "belt_lap"} <= set(data["belts"])
    assert {"seat_pan", "seat_back", "foot_rest", "sled_base"} <= set(data["rig"])
    assert {"oc", "shoulder", "hip", "knee"} <= set(data["joints"]) and len(data["joints"]["knee"]) == 7
    assert data["replay_deviation"] == pytest.approx(0.0, abs=1e-9)   # a twin bag replays exactly
    # existing output refused
    assert main(["animate", str(twin_bag), "--out", str(gif)]) == 2
    assert "exists" in capsys.readouterr().err


def test_frames_follow_the_motion(twin_bag):
    from thor_twin.io.bag import read_test_bag

    anim = build_animation(read_test_bag(twin_bag), frames=4)
    assert anim.n_frames == 4 and anim.t[0] == 0.0
    head = anim.segments["head"]
    # frontal pulse: the head moves forward relative to the seat
    assert head[-1][:, 0].mean() > head[0][:, 0].mean() + 0.01
    # belts end on their anchors: the lap belt's sled anchor does not move
    lap = anim.belts["belt_lap"]
    assert np.allclose(lap[0, 0], lap[-1, 0])
    imgs = render_frames(anim, 320, 160)
    assert len(imgs) == 4 and imgs[0].shape == (160, 320, 3)
    data = animation_json(anim, 10)
    assert data["fps"] == 10
    # the player places each rigid shape by its body's pose: the same outline as the frames
    for name in data["order"]:
        for k in range(anim.n_frames):
            if name in data["shapes"]:
                x, z, th = data["poses"][data["shapes"][name]["body"]][k]
                p = np.asarray(data["shapes"][name]["local"])
                got = np.stack([x + np.cos(th) * p[:, 0] - np.sin(th) * p[:, 1],
                                z + np.sin(th) * p[:, 0] + np.cos(th) * p[:, 1]], axis=1)
            else:
                got = np.asarray(data["segments"][name][k])
            np.testing.assert_allclose(got, anim.segments[name][k], atol=2e-4, err_msg=name)


def test_bad_bags(twin_bag, tmp_path):
    from thor_twin.animate import animate_bag
    from thor_twin.io.bag import read_test_bag, write_test_bag

    with pytest.raises(FileFormatError):
        animate_bag(tmp_path / "missing", tmp_path / "x.gif")
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "metadata.yaml").write_text("not: a bag\n")
    with pytest.raises(BagError):
        animate_bag(broken, tmp_path / "x.gif")
    with pytest.raises(ConfigError, match="unknown animation format"):
        animate_bag(twin_bag, tmp_path / "x.avi")
    with pytest.raises(ChannelError, match="has no channel 11HEAD0000THXXX0"):
        animate_bag(twin_bag, tmp_path / "x.gif", channel="11HEAD0000THXXX0")
    rec = read_test_bag(twin_bag)
    rec.metadata = {"source": "bag"}
    nameless = tmp_path / "nameless"
    write_test_bag(nameless, rec)
    with pytest.raises(InputDataError, match="names no test spec"):
        animate_bag(nameless, tmp_path / "x.html")
    assert not (tmp_path / "x.gif").exists() and not (tmp_path / "x.html").exists()


def test_mp4(twin_bag, tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    import imageio.v3 as iio

    from thor_twin.animate import animate_bag

    out = tmp_path / "a.mp4"
    animate_bag(twin_bag, out, frames=3, fps=5)
    assert iio.imread(out, index=None, plugin="FFMPEG").shape[0] == 3


def test_synthetic_bag_is_labelled_synthetic(twin_bag):
    from thor_twin.animate import _Painter, animation_html
    from thor_twin.io.bag import read_test_bag

    rec = read_test_bag(twin_bag)
    assert not rec.metadata.get("synthetic")
    plain = build_animation(rec, frames=2)
    rec.metadata["synthetic"] = True     # as every bag of the reference library says
    synth = build_animation(rec, frames=2)

    def heading(anim):
        return animation_html(anim, 10).split("<h1", 1)[1].split("</h1>", 1)[0]

    assert "synthetic" not in heading(plain) and "synthetic" in heading(synth)
    assert "synthetic" in _Painter(synth).fig.axes[0].get_title()
    assert "synthetic" not in _Painter(plain).fig.axes[0].get_title()
