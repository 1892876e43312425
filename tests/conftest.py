"""Shared pytest fixtures: the shared data folder, quiet progress, isolated run output."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED_DATA = REPO.parent / "shared" / "data"

os.environ.setdefault("THOR_TWIN_PROGRESS", "0")

#: DDS domains of the tests that run node graphs of their own: a block of DOMAIN_SLOTS per
#: pytest process (100-219, past launch_scripts/test.sh's 10-99), one slot per graph, so that
#: no two graphs of one run ever share a domain. A graph whose process a test kills or freezes
#: (SIGKILL, SIGSTOP) can leave Fast DDS shared-memory ports of its domain locked: no later
#: graph of the run may use that domain (test.sh gives the run a /dev/shm of its own, so that
#: nothing left by an earlier run is met either).
DOMAIN_SLOTS = 12


def dds_domain(slot: int) -> int:
    """The DDS domain id of node-graph ``slot`` (0..DOMAIN_SLOTS-1) of this pytest process."""
    if not 0 <= slot < DOMAIN_SLOTS:
        raise ValueError(f"dds_domain: slot {slot} outside 0..{DOMAIN_SLOTS - 1}")
    return 100 + (os.getpid() % 10) * DOMAIN_SLOTS + slot


def shared_data(name: str) -> Path:
    """A folder of ../shared/data, or skip the test with a clear message when it is absent."""
    path = SHARED_DATA / name
    if not path.is_dir():
        pytest.skip(f"shared test data {path} is not present (it lives beside the checkout, never in it)")
    return path


@pytest.fixture
def runs_dir(tmp_path, monkeypatch):
    """Send run output (bags/runs) to a temporary folder."""
    out = tmp_path / "runs"
    monkeypatch.setenv("THOR_TWIN_RUNS_DIR", str(out))
    return out
