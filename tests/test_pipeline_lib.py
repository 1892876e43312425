"""The pipeline's data plane without DDS: continuity checks, CDR encoding (equal to rclpy's and
rosbags'), truth blocks, QoS config, the run-bag check, and bad input to run_lab / replay."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from thor_twin import pipeline
from thor_twin.errors import BagError, ConfigError, TransportError
from thor_twin.io import bag as bagio
from thor_twin.pulses import SLED_X, SLED_Z, get_test, sled_input
from thor_twin.testdata import TestRecord

REPO = Path(__file__).resolve().parents[1]
PY = sys.executable


def _stamps(n=50, rate=10_000.0):
    return bagio.stamps_ns(np.arange(n) / rate, 0)


def test_sample_check_names_lost_duplicated_reordered_and_missing_samples():
    exp = _stamps()
    ok = pipeline.SampleCheck("/thor/x", exp)
    for s in exp:
        ok.push(int(s))
    ok.require_complete()

    lost = pipeline.SampleCheck("/thor/x", exp)
    lost.push(int(exp[0]))
    with pytest.raises(TransportError, match=r"topic /thor/x: sample 1 lost \(next message is sample 3, 2 missing\)"):
        lost.push(int(exp[3]))

    dup = pipeline.SampleCheck("/thor/x", exp)
    for s in exp[:3]:
        dup.push(int(s))
    with pytest.raises(TransportError, match=r"topic /thor/x: sample 2 duplicated"):
        dup.push(int(exp[2]))

    reord = pipeline.SampleCheck("/thor/x", exp)
    for s in exp[:5]:
        reord.push(int(s))
    with pytest.raises(TransportError, match=r"sample 1 reordered"):
        reord.push(int(exp[1]))

    short = pipeline.SampleCheck("/thor/y", exp)
    for s in exp[:10]:
        short.push(int(s))
    with pytest.raises(TransportError, match=r"topic /thor/y: 10 of 50 samples received \(samples lost from index 10\)"):
        short.require_complete()

    off = pipeline.SampleCheck("/thor/z", exp)
    with pytest.raises(TransportError, match="not on the time base"):
        off.push(int(exp[0]) + 33_333)


def test_sample_check_push_many_names_the_same_samples_as_push():
    """The batch check of the consumers (StreamBuffers.poll) raises what the per-message
    check raises, for the first bad message of the batch."""
    exp = _stamps()
    ok = pipeline.SampleCheck("/thor/x", exp)
    assert ok.push_many(exp[:20]) == 20 and ok.push_many(exp[20:]) == 50 and ok.complete
    cases = {  # received stamps -> the error push names
        "lost": (np.r_[exp[:10], exp[13:20]], r"topic /thor/x: sample 10 lost \(next message is sample 13, 3 missing\)"),
        "duplicated": (np.r_[exp[:10], exp[9:20]], r"topic /thor/x: sample 9 duplicated \(received again as message 10\)"),
        "reordered": (np.r_[exp[:10], exp[4:5], exp[10:20]], r"topic /thor/x: sample 4 reordered"),
        "off the time base": (np.r_[exp[:5], exp[5:6] + 33_333], "message 5 has stamp .* not on the time base"),
        "beyond the test": (np.r_[exp, exp[-1:] + 100_000], "sample 50 beyond the test's 50 samples"),
    }
    for name, (stamps, message) in cases.items():
        for split in (0, 3):  # one batch, or an earlier clean batch first
            check = pipeline.SampleCheck("/thor/x", exp)
            check.push_many(stamps[:split])
            with pytest.raises(TransportError, match=message):
                check.push_many(stamps[split:])
            one = pipeline.SampleCheck("/thor/x", exp)
            with pytest.raises(TransportError, match=message):
                for s in stamps:
                    one.push(int(s))
            assert check.count == one.count, name  # both stopped at the same message


def test_stamps_of_reads_every_header_stamp():
    codec = pipeline.TopicCodec.for_codes("/thor/lumbar/wrench", ["11LUSP0000THFOZ0"])
    exp = _stamps(30) + 5 * pipeline.NS  # seconds above zero too
    rows = codec.encode(exp, [np.linspace(0.0, 1.0, 30)])
    messages = [r.tobytes() for r in rows]
    assert np.array_equal(pipeline.stamps_of(messages), exp)
    assert np.array_equal(pipeline.stamps_of(messages[:3] + [messages[3] + b"\0" * 4]), exp[:4])  # lengths differ
    assert pipeline.stamps_of([]).size == 0


def test_block_check_and_truth_blocks():
    codes = ["11HEAD0000THACX0", "11LUSP0000THFOZ0"]
    block = {codes[0]: np.arange(5.0), codes[1]: -np.arange(5.0)}
    packed = pipeline.pack_truth(10, codes, block)
    first, back = pipeline.unpack_truth(packed.ravel().tolist(), packed.shape[0], codes)
    assert first == 10 and np.array_equal(back[codes[1]], block[codes[1]])
    with pytest.raises(TransportError, match="does not fit"):
        pipeline.unpack_truth(packed.ravel()[:-1], packed.shape[0], codes)
    check = pipeline.BlockCheck(pipeline.TRUTH, 20)
    check.push(0, 10)
    with pytest.raises(TransportError, match=r"block starts at sample 15, expected 10 \(samples lost\)"):
        check.push(15, 5)
    with pytest.raises(TransportError, match="duplicated or reordered"):
        check.push(0, 10)


@pytest.mark.ros
def test_codec_bytes_equal_rclpy_and_rosbags_serialisation():
    from geometry_msgs.msg import WrenchStamped
    from rclpy.serialization import deserialize_message, serialize_message

    codes = ["11NECKUP00THFOX0", "11NECKUP00THFOZ0", "11NECKUP00THMOY0"]
    codec = pipeline.TopicCodec.for_codes("/thor/neck_upper/wrench", codes)
    stamps = _stamps(3)
    values = [np.array([1.5, -2.0, 3.25]), np.array([100.0, 200.0, -300.0]), np.array([0.1, 0.2, 0.3])]
    rows = codec.encode(stamps, values)
    for i in range(3):
        msg = deserialize_message(rows[i].tobytes(), WrenchStamped)
        assert msg.header.frame_id == "thor_neck_upper_load_cell"
        assert (msg.wrench.force.x, msg.wrench.force.z, msg.wrench.torque.y) == tuple(v[i] for v in values)
        assert msg.header.stamp.nanosec == stamps[i]
        # rclpy writes the same bytes except the 2 alignment bytes after frame_id, which Fast CDR
        # leaves uninitialised (ours are rosbags' zeros)
        theirs, ours = np.frombuffer(serialize_message(msg), np.uint8), rows[i]
        pad_start = 4 + 12 + len(msg.header.frame_id) + 1
        pad = set(range(pad_start, 4 + -(-(pad_start - 4) // 8) * 8))
        assert theirs.size == ours.size and set(np.flatnonzero(theirs != ours)) <= pad
        ts = bagio.typestore()
        assert bytes(ts.serialize_cdr(ts.deserialize_cdr(rows[i].tobytes(), codec.plan.msgtype),
                                      codec.plan.msgtype)) == rows[i].tobytes()
        assert pipeline.stamp_of(rows[i].tobytes()) == stamps[i]
    assert all(np.array_equal(a, b) for a, b in zip(codec.decode(rows), values))


def test_qos_config_profiles_and_errors(tmp_path):
    cfg = pipeline.load_qos_config()
    assert cfg.for_topic("/clock").reliability == "best_effort" and cfg.for_topic("/clock").depth == 1
    assert cfg.for_topic("/thor/head/imu").history == "keep_all"
    assert cfg.for_topic("/rating/results").durability == "transient_local"
    bad = tmp_path / "qos.yaml"
    bad.write_text("profiles: {a: {reliability: sometimes}}\ndefault: a\n")
    with pytest.raises(ConfigError, match="reliability 'sometimes'"):
        pipeline.load_qos_config(bad)
    bad.write_text("profiles: {a: {}}\ntopics: {/x: nope}\ndefault: a\n")
    with pytest.raises(ConfigError, match="/x uses unknown profile 'nope'"):
        pipeline.load_qos_config(bad)
    with pytest.raises(ConfigError, match="QoS config missing"):
        pipeline.load_qos_config(tmp_path / "none.yaml")


def _record(n=400):
    test = get_test("vdt_10g_40ms")
    t, sled = sled_input(test, 10_000.0)
    t, sled = t[:n], {c: v[:n] for c, v in sled.items()}
    rec = TestRecord("vdt_10g_40ms", t, metadata={"test": test.name, "test_spec": test.to_dict()})
    for code, v in sled.items():
        rec.add(code, v, "m/s^2")
    rec.add("11LUSP0000THFOZ0", 50.0 * sled[SLED_Z], "N")
    return rec


def test_check_run_bag_requires_full_test_sensor_channels_and_results(tmp_path):
    rec = _record()
    path = bagio.write_test_bag(tmp_path / "short", rec)
    with pytest.raises(BagError, match=r"400 samples for a 0.2 s test at 10000 Hz \(expected 2000\)"):
        pipeline.check_run_bag(path)


def test_load_sled_input_matrix_and_bag(tmp_path):
    spec, t, sled, src = pipeline.load_sled_input("hia_6g_40ms")
    assert spec.rig == "hia" and t.size == 2000 and src["kind"] == "matrix" and sled[SLED_X].min() < 0
    rec = _record()
    path = bagio.write_test_bag(tmp_path / "rec", rec)
    spec, t, sled, src = pipeline.load_sled_input("", str(path))
    assert spec.name == "vdt_10g_40ms" and t.size == 400 and np.array_equal(sled[SLED_Z], rec.values(SLED_Z))
    with pytest.raises(BagError, match="no such bag"):
        pipeline.load_sled_input("", str(tmp_path / "missing"))


def test_existing_outputs_are_refused_before_the_simulation(tmp_path, monkeypatch, capsys):
    import thor_twin.solver
    from thor_twin.cli import main
    from thor_twin.errors import OutputError

    def simulate(*args, **kwargs):
        raise AssertionError("simulated before the output was checked")

    monkeypatch.setattr(thor_twin.solver, "simulate", simulate)
    (tmp_path / "bag").mkdir()
    assert main(["simulate", "vdt_10g_40ms", "--out", str(tmp_path / "bag")]) == 2
    assert f"{tmp_path / 'bag'} exists" in capsys.readouterr().err
    recorded = bagio.write_test_bag(tmp_path / "rec", _record())
    (tmp_path / "html").mkdir()
    with pytest.raises(OutputError, match="html exists"):
        pipeline.replay(recorded, report_dir=tmp_path / "html")
    (tmp_path / "r.json").write_text("{}")
    assert main(["replay", str(recorded), "--report", str(tmp_path / "r.json")]) == 2
    assert "r.json exists" in capsys.readouterr().err


def _run(cmd, env=None, **kw):
    full = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", **(env or {})}
    return subprocess.run(cmd, cwd=REPO, env=full, capture_output=True, text=True, timeout=120, **kw)


@pytest.mark.slow
def test_run_lab_unknown_test_is_a_clear_error(tmp_path):
    r = _run(["bash", "launch_scripts/run_lab.sh", "vdt_10g_40m"], env={"THOR_TWIN_RUNS_DIR": str(tmp_path)})
    assert r.returncode == 2
    assert "unknown test 'vdt_10g_40m'; did you mean vdt_10g_40ms" in r.stderr
    assert "bag:" not in r.stdout and not any(tmp_path.iterdir())


def test_run_lab_unwritable_output_folder_is_a_clear_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    r = _run(["bash", "launch_scripts/run_lab.sh"], env={"THOR_TWIN_RUNS_DIR": str(blocker / "runs")})
    assert r.returncode == 2
    assert f"cannot create the runs folder {blocker / 'runs'}" in r.stderr


def test_replay_bad_bags_are_clear_errors(tmp_path):
    rec = _record()
    good = bagio.write_test_bag(tmp_path / "good", rec)
    r = _run([PY, "-m", "thor_twin", "replay", str(tmp_path / "missing")])
    assert r.returncode == 2 and f"{tmp_path / 'missing'}: no such bag" in r.stderr
    truncated = tmp_path / "truncated"
    subprocess.run(["cp", "-r", str(good), str(truncated)], check=True)
    (truncated / "good.mcap").rename(truncated / "truncated.mcap")
    mcap = truncated / "truncated.mcap"
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    r = _run(["bash", "launch_scripts/replay.sh", str(truncated)])
    assert r.returncode == 2 and "unreadable bag" in r.stderr and str(truncated) in r.stderr
    corrupt = tmp_path / "corrupt"
    corrupt.mkdir()
    (corrupt / "metadata.yaml").write_text("rosbag2_bagfile_information: [not, a, bag\n")
    r = _run([PY, "-m", "thor_twin", "replay", str(corrupt)])
    assert r.returncode == 2 and "thor-twin replay: error:" in r.stderr and str(corrupt) in r.stderr
    r = _run(["bash", "launch_scripts/replay.sh"])
    assert r.returncode == 2 and "usage: replay.sh BAG" in r.stderr


def test_node_with_missing_config_is_a_clear_error(tmp_path):
    r = _run([PY, "-m", "thor_twin_nodes.recorder"], env={"THOR_TWIN_CONFIG_DIR": str(tmp_path)})
    assert r.returncode == 2 and f"configuration file missing: {tmp_path / 'nodes.yaml'}" in r.stderr
    r = _run([PY, "-m", "thor_twin_nodes.rating", "--ros-args", "--params-file", str(tmp_path / "none.yaml")])
    assert r.returncode == 2 and f"parameter file missing: {tmp_path / 'none.yaml'}" in r.stderr
