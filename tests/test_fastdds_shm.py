"""The clean-up of dead Fast DDS participants' shared-memory files (thor_twin_nodes.fastdds_shm)."""
from __future__ import annotations

import fcntl

from thor_twin_nodes import fastdds_shm


def test_only_files_without_a_live_lock_holder_are_removed(tmp_path):
    def touch(name):
        (tmp_path / name).write_bytes(b"x")
        return tmp_path / name

    live_segment, dead_segment = "fastrtps_0123456789abcdef", "fastrtps_fedcba9876543210"
    for name in (live_segment, dead_segment, "fastrtps_port7411", "fastrtps_port45163"):
        touch(name)
        touch(name + "_el")
    touch("sem.fastrtps_port45163_mutex")
    touch("sem.fastrtps_port7411_mutex")
    touch("unrelated_file")
    holders = []
    for name in (live_segment + "_el", "fastrtps_port7411_el"):  # a live participant holds these
        fd = open(tmp_path / name, "rb")
        fcntl.flock(fd, fcntl.LOCK_SH)
        holders.append(fd)
    try:
        report = fastdds_shm.clean_stale(str(tmp_path))
    finally:
        for fd in holders:
            fd.close()
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == sorted([live_segment, live_segment + "_el", "fastrtps_port7411", "fastrtps_port7411_el",
                           "sem.fastrtps_port7411_mutex", "unrelated_file"])
    assert sorted(p.rsplit("/", 1)[1] for p in report.removed) == sorted(
        [dead_segment, dead_segment + "_el", "fastrtps_port45163", "fastrtps_port45163_el",
         "sem.fastrtps_port45163_mutex"])
    assert (report.segments_in_use, report.ports_in_use) == (1, 1)


def test_a_missing_folder_is_nothing_to_clean(tmp_path):
    assert fastdds_shm.clean_stale(str(tmp_path / "absent")).removed == []
    assert fastdds_shm.main([str(tmp_path / "absent")]) == 0
    assert fastdds_shm.main(["--help"]) == 2
