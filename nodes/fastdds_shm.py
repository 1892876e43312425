"""Remove the shared-memory files that dead Fast DDS participants left in /dev/shm.

Fast DDS (the default RMW of the ROS wheels) moves every message between processes of one
machine through shared-memory segments and ports in /dev/shm. A participant that ends cleanly
removes its files; one that is killed (SIGKILL after a stop timeout, a crash, a frozen process
killed later) leaves them, and a port left with its lock taken can block the next participant
of the same domain that opens it: a node graph that hangs in DDS code, where no Python timeout
reaches (seen in CI: a test graph waited 75 min). Each segment and port has a lock file
(``<name>_el`` / ``_sl``) that its live users hold with ``flock``; a lock file that can be
locked exclusively has no live user, and then the segment or port it guards is dead. This is
the rule of Fast DDS's own ``fastdds shm clean`` (eProsima Fast-DDS, tools/fastdds/shm/clean.py),
which the ROS wheels do not ship.

    python -m thor_twin_nodes.fastdds_shm [DIR]     (default /dev/shm; prints what it removed)

``launch_scripts/run_lab.sh`` runs it before starting the nodes; no rclpy is imported.
"""
from __future__ import annotations

import fcntl
import os
import re
import sys
from dataclasses import dataclass, field

SHM_DIR = "/dev/shm"
#: lock files of segments (16 hex digits) and of ports (``fastrtps_port<N>``)
_SEGMENT_LOCK = re.compile(r"^fastrtps_[0-9a-z]{16}(_el|_sl)$")
_PORT_LOCK = re.compile(r"^fastrtps_port\d{1,5}(_el|_sl)$")


@dataclass(frozen=True, kw_only=True)
class CleanReport:
    """What a clean found: the files it removed, and how many segments / ports are in use."""
    removed: list[str] = field(default_factory=list)
    segments_in_use: int = 0
    ports_in_use: int = 0


def _locked(path: str) -> bool:
    """True when a live process holds the lock file (an exclusive non-blocking flock fails)."""
    try:
        with open(path, "ab") as fd:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # released when fd closes
        return False
    except OSError:
        return True


def _remove(path: str, removed: list[str]) -> None:
    """Remove ``path`` if it is there and ours to remove (another user's is left as it is)."""
    try:
        os.remove(path)
        removed.append(path)
    except OSError:
        pass


def clean_stale(directory: str = SHM_DIR) -> CleanReport:
    """Remove the Fast DDS segments and ports in ``directory`` that no live process uses.

    A missing or unreadable directory is nothing to clean (an empty report); a file that cannot
    be removed (another user's) is left as it is."""
    try:
        names = sorted(os.listdir(directory))
    except OSError:
        return CleanReport()
    removed: list[str] = []
    segments = ports = 0
    for name in names:
        lock = os.path.join(directory, name)
        if _SEGMENT_LOCK.match(name):
            if _locked(lock):
                segments += 1
                continue
            targets = [lock[:-3], lock]
        elif _PORT_LOCK.match(name):
            if _locked(lock):
                ports += 1
                continue
            port = name[:-3]
            targets = [os.path.join(directory, port), lock, os.path.join(directory, f"sem.{port}_mutex")]
        else:
            continue
        for path in targets:
            _remove(path, removed)
    return CleanReport(removed=removed, segments_in_use=segments, ports_in_use=ports)


def main(argv: list[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) > 1 or (args and args[0].startswith("-")):
        print("usage: python -m thor_twin_nodes.fastdds_shm [DIR]", file=sys.stderr)
        return 2
    report = clean_stale(args[0] if args else SHM_DIR)
    if report.removed:
        print(f"fastdds_shm: removed {len(report.removed)} files of dead DDS participants "
              f"({report.segments_in_use} segments, {report.ports_in_use} ports in use)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
