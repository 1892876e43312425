"""thor-twin biofidelity: the twin's head-neck against the NBDL 15 g volunteer family."""
from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from conftest import shared_data
from thor_twin.biofidelity import input_frame_acceleration, load_volunteers, rate_biofidelity
from thor_twin.cli import main
from thor_twin.errors import ChannelError, FileFormatError, InputDataError
from thor_twin.testdata import TestRecord

CHANNELS = ["11HEAD0000HMACX0", "11HEAD0000HMANY0"]


@pytest.fixture(scope="module")
def volunteers(tmp_path_factory):
    from thor_twin.io.nbdl import import_nbdl

    return import_nbdl(shared_data("nbdl_15g_frontal"), tmp_path_factory.mktemp("nbdl") / "runs")


@pytest.mark.slow
def test_cli_rates_twin_against_family(volunteers, tmp_path, capsys):
    out_json, report = tmp_path / "bio.json", tmp_path / "report"
    rc = main(["biofidelity", "--volunteers", str(volunteers), "--channels", *CHANNELS,
               "--json", str(out_json), "--report", str(report)])
    assert rc == 0
    doc = json.loads(out_json.read_text())
    assert doc["synthetic"] is False and len(doc["runs"]) == 7
    assert set(doc["channels"]) == set(CHANNELS)
    for key in ("iso18571_total", "cora_total", "biofidelity_rating"):
        assert key in doc
    for code, ch in doc["channels"].items():
        assert ch["twin_code"] == code.replace("HM", "TH")
        # the NBDL head accelerations are in the sled axes: the twin's is turned into them
        assert ch["axes"] == ("sled" if code == "11HEAD0000HMACX0" else "body")
        assert 0.0 <= ch["iso18571"] <= 1.0 and 0.0 <= ch["cora"] <= 1.0
        assert len(ch["iso18571_runs"]) == 7 and set(ch["biofidelity_runs"]) <= {0.0, 5.0, 10.0}
        assert ch["iso18571"] == pytest.approx(np.mean(ch["iso18571_runs"]))
    assert doc["iso18571_total"] == pytest.approx(np.mean([c["iso18571"] for c in doc["channels"].values()]))
    assert doc["biofidelity_rating"] == pytest.approx(np.mean([c["biofidelity"] for c in doc["channels"].values()]))
    # the volunteers' T1 displacements are sled-relative: the frame accelerates at about the sled pulse
    assert doc["input_frame_check"]["family_mean_80_180ms_g"] < -5.0
    for name in ["index.html", "biofidelity.json", "overview.png", "input_frame.png",
                 *[f"channel_{c}.png" for c in CHANNELS]]:
        assert (report / name).is_file(), name
    assert "characteristic average" in (report / "index.html").read_text()
    out = capsys.readouterr().out
    assert "ISO/TS 18571 total" in out and "corridor: point-wise (default), k = 1 SD" in out
    # which corridor, and why: the default point-wise corridor is the one distributed with the data
    cm = doc["corridor_method"]
    assert cm["name"] == "point-wise" and cm["chosen_by"] == "default" and cm["shared_time_base"] is True
    assert "PointWiseAvg" in cm["why"] and "599 samples at 2000 Hz" in cm["time_base"]
    assert "Corridor method: point-wise" in (report / "index.html").read_text()
    # existing outputs are refused before any work
    assert main(["biofidelity", "--volunteers", str(volunteers), "--json", str(out_json)]) == 2
    assert "exists" in capsys.readouterr().err


def test_family_member_beats_twin(volunteers):
    """A volunteer run, taken out of the family and rated like the twin, lies closer to the family
    than the twin does (the method separates a member of the family from a non-member). Measured
    with the neck model of 2026-12-17: member 0.907, twin 0.745 (ISO/TS 18571, head rotation)."""
    from thor_twin.rating import characteristic_corridor, iso18571

    fam = load_volunteers(volunteers)
    res = rate_biofidelity(fam, channels=["11HEAD0000HMANY0"])
    ch = res.channels["11HEAD0000HMANY0"]
    member = fam.records[0]
    rest = [(r.t, r.find("11HEAD0000HMANY0").values) for r in fam.records[1:]]
    cor = characteristic_corridor(rest)
    y = np.interp(cor.t, member.t, member.find("11HEAD0000HMANY0").values)
    member_score = iso18571(cor.t, cor.average, y).total
    assert member_score > 0.85 and member_score > ch.iso18571_score + 0.05
    assert ch.twin.shape == (7, ch.corridor.t.size)


def test_input_frame_acceleration_is_zero_for_inertial_data():
    t = np.arange(600) / 2000.0
    x = 0.1 * np.sin(2 * np.pi * 3 * t)
    acc = -(2 * np.pi * 3) ** 2 * x
    rec = TestRecord("inertial", t)
    rec.add("11SPIN0100HMDSX0", x, "m")
    rec.add("11SPIN0100HMACX0", acc, "m/s^2")
    _, a = input_frame_acceleration(rec)
    assert np.max(np.abs(a[20:-20])) < 0.02 * np.max(np.abs(acc))


# ------------------------------------------------------------------------------- bad input
def _write_family(folder, records):
    from thor_twin.io.bag import write_test_bag

    folder.mkdir()
    for r in records:
        write_test_bag(folder / r.name, r)
    (folder / "manifest.yaml").write_text(yaml.safe_dump({"runs": [{"bag": r.name} for r in records]}))
    return folder


def _run(name, drop=()):
    t = np.arange(200) / 2000.0
    rec = TestRecord(name, t, metadata={"test": "nbdl_15g_frontal", "rig": "nbdl", "synthetic": True})
    for code, unit in (("11HEAD0000HMANY0", "rad"), ("11SPIN0100HMDSX0", "m"),
                       ("11SPIN0100HMDSZ0", "m"), ("11SPIN0100HMANY0", "rad")):
        if code not in drop:
            rec.add(code, 0.01 * np.sin(20 * t), unit)
    return rec


def test_bad_volunteer_folders(tmp_path):
    with pytest.raises(FileFormatError, match="no such volunteer folder"):
        load_volunteers(tmp_path / "nothing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputDataError, match="empty"):
        load_volunteers(tmp_path / "empty")
    (tmp_path / "nomanifest").mkdir()
    (tmp_path / "nomanifest" / "run.txt").write_text("x")
    with pytest.raises(FileFormatError, match="no manifest.yaml"):
        load_volunteers(tmp_path / "nomanifest")
    mixed = _write_family(tmp_path / "mixed", [_run("a"), _run("b", drop=("11HEAD0000HMANY0",))])
    with pytest.raises(ChannelError, match=r"different channel sets: b lacks 11HEAD0000HMANY0"):
        load_volunteers(mixed)
    no_t1 = _write_family(tmp_path / "no_t1", [_run("a", drop=("11SPIN0100HMANY0",)),
                                               _run("b", drop=("11SPIN0100HMANY0",))])
    with pytest.raises(ChannelError, match=r"run a has no T1 input channel 11SPIN0100HMANY0"):
        load_volunteers(no_t1)
    one = _write_family(tmp_path / "one", [_run("a")])
    with pytest.raises(InputDataError, match="at least 2"):
        load_volunteers(one)
    fam = load_volunteers(_write_family(tmp_path / "ok", [_run("a"), _run("b")]))
    with pytest.raises(ChannelError, match="T1 input"):
        rate_biofidelity(fam, channels=["11SPIN0100HMDSX0"])
    with pytest.raises(ChannelError, match="not among the volunteers"):
        rate_biofidelity(fam, channels=["11HEAD0000HMACX0"])
    # made-up runs say so in their metadata, and the result says so too (the NBDL family: False)
    assert rate_biofidelity(fam, channels=["11HEAD0000HMANY0"]).to_json()["synthetic"] is True


def test_corridor_method_by_name(volunteers):
    """The default corridor is the shipped one (read_nbdl_corridors, SI, J211 signs) to 1e-12;
    the arc-length method is used when asked for and says so; an unknown name is refused."""
    from thor_twin.errors import UnknownNameError
    from thor_twin.io.nbdl import read_nbdl_corridors

    code = "11HEAD0000HMANY0"
    shipped = read_nbdl_corridors(shared_data("nbdl_15g_frontal"))[code]
    fam = load_volunteers(volunteers)
    res = rate_biofidelity(fam, channels=[code])
    cor = res.channels[code].corridor
    span = np.ptp(shipped.outer)
    for ours, theirs in ((cor.average, shipped.average), (cor.lower, shipped.lower), (cor.upper, shipped.upper)):
        assert np.max(np.abs(ours - theirs)) <= 1e-12 * span
    arc = rate_biofidelity(fam, channels=[code], corridor_method="arc-length")
    doc = arc.to_json()
    assert doc["corridor_method"]["name"] == "arc-length" and doc["corridor_method"]["chosen_by"] == "caller"
    assert arc.channels[code].corridor.method == "arc-length" and "ARCGen" in doc["corridor_method"]["why"]
    with pytest.raises(UnknownNameError, match="point-wise, arc-length"):
        rate_biofidelity(fam, channels=[code], corridor_method="ellipses")
