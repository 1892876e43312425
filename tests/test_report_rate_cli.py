"""Rating report (HTML + PNG + JSON) and the thor-twin rate CLI on bags and ISO-MME folders."""
from __future__ import annotations

import json

import numpy as np
import pytest

from test_rating_tests import synthetic_pair
from thor_twin.cli import main
from thor_twin.injury import injury_summary
from thor_twin.rating import rate_tests
from thor_twin.report import write_rating_report
from thor_twin.report import plots

CODES = ["11HEAD0000THACX0", "11HEAD0000THACZ0", "11NECKUP00THFOZ0", "11NECKUP00THMOY0",
         "11LUSP0000THFOZ0"]


@pytest.mark.slow
def test_report_folder(tmp_path):
    ref, cand = synthetic_pair(codes=CODES, n=1200)
    rating = rate_tests(ref, cand)
    out = write_rating_report(tmp_path / "rep", rating, ref, cand, injury_summary(ref), injury_summary(cand))
    files = {p.name for p in out.iterdir()}
    assert {"index.html", "rating.json", "scores.png", "injury.png"} <= files
    assert len([f for f in files if f.startswith("channel_")]) == len(CODES)
    html = (out / "index.html").read_text()
    assert "11NECKUP00THFOZ0" in html and "HIC15" in html and "<img" in html
    assert (out / "scores.png").read_bytes()[:4] == b"\x89PNG"
    data = json.loads((out / "rating.json").read_text())
    assert data["total"] == pytest.approx(rating.total)
    assert data["synthetic"] == {"reference": True, "candidate": True} and "Synthetic data: test, twin" in html
    from thor_twin.errors import OutputError
    with pytest.raises(OutputError, match="refusing to overwrite"):
        write_rating_report(out, rating, ref, cand)


def test_gap_map_and_overlay_helpers(tmp_path):
    fig = plots.new_figure()
    ax1, ax2 = fig.subplots(1, 2)
    plots.plot_gap_map(ax1, np.random.default_rng(0).random((3, 4)), ["a", "b", "c"], list("wxyz"), "gap map")
    t = np.linspace(0, 0.1, 50)
    plots.plot_overlay(ax2, t, {"before": t * 0 + 1, "after": t * 0 + 2}, "m/s^2", reference=t * 0 + 1.5)
    plots.save_png(fig, tmp_path / "x.png")
    assert (tmp_path / "x.png").stat().st_size > 1000


def _write_bags(tmp_path):
    bag = pytest.importorskip("thor_twin.io.bag")
    ref, cand = synthetic_pair(codes=CODES, n=1200)
    bag.write_test_bag(tmp_path / "ref_bag", ref)
    bag.write_test_bag(tmp_path / "twin_bag", cand)
    return ref, cand


@pytest.mark.slow
def test_cli_rate_bags(tmp_path, capsys):
    ref, cand = _write_bags(tmp_path)
    rc = main(["rate", str(tmp_path / "ref_bag"), str(tmp_path / "twin_bag"), "--json", str(tmp_path / "r.json"),
               "--report", str(tmp_path / "rep")])
    assert rc == 0
    out = capsys.readouterr().out
    assert "iso18571 rating of" in out and "HIC15" in out
    data = json.loads((tmp_path / "r.json").read_text())
    assert data["total"] == pytest.approx(rate_tests(ref, cand).total, abs=1e-9)
    assert set(data["channels"]) == set(CODES)
    assert "components" in data["channels"][CODES[0]] and "HIC15" in data["injury"]["candidate"]
    assert (tmp_path / "rep" / "index.html").is_file()
    # refuses to overwrite the JSON
    rc = main(["rate", str(tmp_path / "ref_bag"), str(tmp_path / "twin_bag"), "--json", str(tmp_path / "r.json")])
    assert rc == 2 and "refusing to overwrite" in capsys.readouterr().err


def test_cli_rate_cora_isomme(tmp_path, capsys):
    iso = pytest.importorskip("thor_twin.io.isomme")
    ref, cand = synthetic_pair(codes=CODES, n=1200)
    iso.write_isomme(tmp_path / "ref_mme", ref)
    iso.write_isomme(tmp_path / "twin_mme", cand)
    rc = main(["rate", str(tmp_path / "ref_mme"), str(tmp_path / "twin_mme"), "--metric", "cora"])
    assert rc == 0
    assert "cora rating" in capsys.readouterr().out


def test_cli_errors(tmp_path, capsys):
    rc = main(["rate", str(tmp_path / "nope"), str(tmp_path / "nope2")])
    assert rc == 2 and "no such file" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["rate", "a", "b", "--metric", "rmse"])
