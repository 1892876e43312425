"""Replay of a reference (synthetic lab) bag: the baseline twin, a real gap, a report that shows where."""
import json
import subprocess
from pathlib import Path

import pytest

from thor_twin.pipeline import replay

REPO = Path(__file__).resolve().parents[1]
BAG = REPO / "bags" / "reference" / "vdt_10g_40ms_lab"


@pytest.fixture(scope="module")
def evaluation(tmp_path_factory):
    if not BAG.is_dir():
        pytest.skip("reference library not generated (thor-twin reference)")
    out = tmp_path_factory.mktemp("replay") / "report"
    return replay(BAG, report_dir=out), out


@pytest.mark.slow
def test_reference_bag_replays_with_the_baseline_twin_below_one(evaluation):
    ev, _ = evaluation
    assert ev["replay"]["twin"] == "baseline"
    assert ev["replay"]["solver"] == {"effects": None, "params": None, "lab": False, "seed": None}
    total = ev["rating"]["total"]
    assert 0.2 < total < 0.99  # the lab's effects are unknown to the twin: a real gap
    scores = ev["rating"]["channels"]
    assert len(scores) >= 10 and min(scores.values()) < total < max(scores.values())


@pytest.mark.slow
def test_report_shows_where(evaluation):
    ev, out = evaluation
    index = (out / "index.html").read_text()
    worst = min(ev["rating"]["channels"], key=ev["rating"]["channels"].get)
    assert (out / f"channel_{worst}.png").stat().st_size > 10_000
    assert worst in index and "scores.png" in index
    data = json.loads((out / "rating.json").read_text())
    assert data["total"] == pytest.approx(ev["rating"]["total"])
    # the reference library is synthetic, and the report says so
    assert data["synthetic"] == {"reference": True, "candidate": False}
    assert "Synthetic data: " in index and "not validation against reality" in index


@pytest.mark.slow
def test_replay_script_prints_the_baseline_and_refuses_an_existing_report(tmp_path):
    if not BAG.is_dir():
        pytest.skip("reference library not generated")
    (tmp_path / "r").mkdir()
    proc = subprocess.run([str(REPO / "launch_scripts" / "replay.sh"), str(BAG), "--html", str(tmp_path / "r")],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "exists" in proc.stderr
