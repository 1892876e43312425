"""Reference library generation (with a stand-in simulator) and the data CLI commands."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from conftest import shared_data
from thor_twin.cli import main
from thor_twin.errors import OutputError
from thor_twin.instrumentation import SensorConfig, instrument
from thor_twin.io.bag import read_test_bag
from thor_twin.io.reference import load_reference
from thor_twin.reference_library import MAX_BYTES, REFERENCE_TESTS, build_reference, config_hash, reference_seed
from thor_twin.pulses import get_test, sled_input
from thor_twin.testdata import TestRecord


class StandIn:
    """What the solver returns, made from the nominal sled pulse through the lab sensors."""

    calls = []

    def __init__(self, test, effects=None, lab=False, seed=None):
        StandIn.calls.append((test, tuple(effects or ()), lab, seed))
        spec = get_test(test)
        self.t, ch = sled_input(spec, 2_000.0)
        ch["11HEAD0000THACX0"] = 1.5 * ch["10SLED000000ACX0"]
        self.channels = instrument(self.t, ch, SensorConfig.lab(seed).with_effects(effects))

    def to_record(self, name=None):
        rec = TestRecord(name, self.t, metadata={"source": "twin"})
        for code, v in self.channels.items():
            rec.add(code, v, "m/s^2")
        return rec


EFFECTS = {"sensor_mount_resonance": {"f0_hz": 700.0, "zeta": 0.1}, "neck_damping": {"c": 1.0}}


def test_library_manifest_and_bags(tmp_path):
    tests = ["hia_6g_40ms", "drop_trapezoid_a"]
    out, manifest = build_reference(tmp_path / "ref", tests=tests, simulate=StandIn, effects=EFFECTS)
    assert manifest["synthetic"] is True and manifest["total_bytes"] <= MAX_BYTES
    on_disk = yaml.safe_load((out / "manifest.yaml").read_text())
    assert on_disk == manifest
    for entry, test in zip(manifest["bags"], tests):
        assert entry["test"] == test and entry["synthetic"] is True and entry["effects"] == EFFECTS
        assert entry["seed"] == reference_seed(test) and entry["rig"] == get_test(test).rig
        assert entry["pulse"]["shape"] in ("half_sine", "trapezoid") and len(entry["config_hash"]) == 16
        rec = read_test_bag(out / entry["bag"])
        assert rec.metadata["synthetic"] is True and rec.metadata["config_hash"] == entry["config_hash"]
        assert rec.metadata["effects"] == EFFECTS and rec.metadata["seed"] == entry["seed"]
    assert [c[2] for c in StandIn.calls[-2:]] == [True, True]  # lab=True
    assert load_reference("drop_trapezoid_a", out).metadata["test"] == "drop_trapezoid_a"
    with pytest.raises(OutputError, match="refusing to overwrite"):
        build_reference(out, tests=tests, simulate=StandIn, effects=EFFECTS)


def test_library_size_limit_and_hash():
    spec = get_test("vdt_8g_70ms").to_dict()
    h = config_hash(spec, EFFECTS, 1, "m")
    assert h == config_hash(spec, EFFECTS, 1, "m")
    assert h != config_hash(spec, EFFECTS, 2, "m") and h != config_hash(spec, {}, 1, "m")
    assert len(REFERENCE_TESTS) == 21 and len(set(map(reference_seed, REFERENCE_TESTS))) == 21


def test_size_limit_refuses(tmp_path):
    with pytest.raises(OutputError, match="above the 0 MB limit; nothing written"):
        build_reference(tmp_path / "ref", tests=["hia_6g_40ms"], simulate=StandIn, effects=EFFECTS, max_bytes=10)
    assert not (tmp_path / "ref").exists()


def test_cli_isomme_round_trip(tmp_path, capsys):
    bag, iso = tmp_path / "sample_bag", tmp_path / "iso"
    assert main(["import-isomme", str(shared_data("isomme_sample")), "--out", str(bag)]) == 0
    assert "6000 samples" in capsys.readouterr().out
    assert main(["export-isomme", str(bag), "--out", str(iso)]) == 0
    assert main(["import-isomme", str(iso), "--out", str(tmp_path / "again")]) == 0
    a, b = read_test_bag(bag), read_test_bag(tmp_path / "again")
    assert np.array_equal(a.values("24NECKUP00P2MOZP"), b.values("24NECKUP00P2MOZP"))
    assert main(["import-isomme", str(iso), "--out", str(bag)]) == 2
    assert "refusing to overwrite" in capsys.readouterr().err


def test_cli_nbdl_and_csv(tmp_path, capsys):
    assert main(["import-nbdl", str(shared_data("nbdl_15g_frontal")), "--out", str(tmp_path / "n")]) == 0
    assert "7 runs x 11 measured channels + 2 derived" in capsys.readouterr().out
    assert main(["import-nbdl", str(shared_data("nbdl_15g_frontal")), "--out", str(tmp_path / "m"),
                 "--units", "T1_XDisp=m"]) == 2
    err = capsys.readouterr().err
    assert "thor-twin import-nbdl: error:" in err and "T1_XDisp.mat" in err and "11SPIN0100HMDSX0" in err
    assert not (tmp_path / "m").exists()
    csv = tmp_path / "pulse.csv"
    t = np.arange(100) * 1e-3
    csv.write_text("time [s],accel [g]\n" + "\n".join(f"{x!r},{8 * float(np.sin(np.pi * x / 0.099))!r}"
                                                      for x in t.tolist()))
    assert main(["import-csv", str(csv), "--out", str(tmp_path / "p"), "--axis", "z"]) == 0
    rec = read_test_bag(tmp_path / "p")
    assert rec.values("10SLED000000ACZ0").min() == pytest.approx(-8 * 9.80665, rel=1e-3)


def test_committed_library_is_labelled_and_small():
    from thor_twin.io.reference import load_manifest
    from thor_twin.reference_library import MAX_BYTES, REFERENCE_TESTS
    from thor_twin.paths import reference_dir

    folder = reference_dir()
    if not (folder / "manifest.yaml").is_file():
        pytest.skip("bags/reference not generated yet (thor-twin reference)")
    manifest = load_manifest(folder)
    assert manifest["synthetic"] is True
    assert sorted(e["test"] for e in manifest["bags"]) == sorted(REFERENCE_TESTS)
    total = sum(f.stat().st_size for f in folder.rglob("*") if f.is_file())
    assert total <= MAX_BYTES
    for entry in manifest["bags"]:
        assert entry["synthetic"] is True and (folder / entry["bag"] / "metadata.yaml").is_file()
        assert entry["effects"] and entry["seed"] == reference_seed(entry["test"])
    entry = manifest["bags"][0]
    rec = read_test_bag(folder / entry["bag"])
    assert rec.metadata["synthetic"] is True and rec.metadata["config_hash"] == entry["config_hash"]


@pytest.mark.slow
def test_committed_library_opens_with_mcap_and_rosbags():
    """Every reference bag opens with the plain mcap reader (MCAP chunk compression, what
    Foxglove and the mcap CLI expect) and with rosbags; each carries the dummy's markers and the
    static transform for a viewer. The messages of the first millisecond are decoded by both
    (every chunk's index and counts checked; read_test_bag reads one bag whole above)."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.rosbag2 import Reader

    from thor_twin.display import J211_FRAME, MARKERS_TOPIC, TF_STATIC_TOPIC
    from thor_twin.io.bag import METADATA_TOPIC
    from thor_twin.io.reference import load_manifest
    from thor_twin.paths import reference_dir

    folder = reference_dir()
    if not (folder / "manifest.yaml").is_file():
        pytest.skip("bags/reference not generated yet (thor-twin reference)")
    for entry in load_manifest(folder)["bags"]:
        bag = folder / entry["bag"]
        info = yaml.load((bag / "metadata.yaml").read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
        info = info["rosbag2_bagfile_information"]
        assert info["relative_file_paths"] == [f"{entry['bag']}.mcap"] and not info["compression_format"], bag
        counts = {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]}
        assert counts[TF_STATIC_TOPIC] == 1 and counts[MARKERS_TOPIC] > 50, bag
        with open(bag / f"{entry['bag']}.mcap", "rb") as fh:
            reader = make_reader(fh, decoder_factories=[DecoderFactory()])
            summary = reader.get_summary()
            assert {c.compression for c in summary.chunk_indexes} == {"zstd"}, bag
            stats = summary.statistics
            assert {summary.channels[c].topic: n for c, n in stats.channel_message_counts.items()} == counts, bag
            assert sum(c.message_index_length > 0 for c in summary.chunk_indexes) == len(summary.chunk_indexes)
            first = {ch.topic: msg for _, ch, _, msg in reader.iter_decoded_messages(
                starting_at=stats.message_start_time, ending_before=stats.message_start_time + 1_000_000)}
        assert entry["bag"] in first[METADATA_TOPIC].data and first["/sled/accel"].header.frame_id == J211_FRAME
        assert first[TF_STATIC_TOPIC].transforms[0].child_frame_id == J211_FRAME
        assert any(m.ns == "body/head" for m in first[MARKERS_TOPIC].markers), bag
        with Reader(bag) as rb:
            assert {c.topic: c.msgcount for c in rb.connections} == counts, bag
            start = rb.start_time
            got = {c.topic for c, _, _ in rb.messages(start=start, stop=start + 1_000_000)}
        assert got == set(first), bag
