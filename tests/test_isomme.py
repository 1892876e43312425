"""ISO-MME (MME 1.6): the real sample, lossless round trip of a twin bag, bad input named."""
from __future__ import annotations

import re
import shutil

import numpy as np
import pytest

from conftest import shared_data
from thor_twin.channels import load_channel_map
from thor_twin.errors import ChannelError, FileFormatError, SampleRateError, UnitError
from thor_twin.io.bag import read_test_bag, write_test_bag
from thor_twin.io.isomme import read_channel_file, read_isomme, write_isomme
from thor_twin.testdata import TestRecord

SAMPLE_CODE = "24NECKUP00P2MOZP"


def channel_values(path):
    """The numbers of a channel file after its header, as written."""
    lines = path.read_text(encoding="iso-8859-1").splitlines()
    return np.array([float(s) for s in lines if s.strip() and ":" not in s])


def twin_record(n=300, seed=11) -> TestRecord:
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 10_000.0
    rec = TestRecord("vdt_10g_40ms lab", t, metadata={"test": "vdt_10g_40ms", "rig": "vdt", "synthetic": True,
                                                       "seed": 3, "effects": {"pelvis_foam_rate": {"k": 1.2}}})
    for spec in load_channel_map():
        rec.add(spec.code, rng.standard_normal(n) * 10.0 ** rng.integers(-3, 4), spec.unit)
    rec.add("11HEAD0000H3ACXA", rng.standard_normal(n), "m/s^2")  # filtered Hybrid III channel
    return rec


def test_real_sample_reads_with_the_header_values(tmp_path):
    rec = read_isomme(shared_data("isomme_sample"))
    v = rec.values(SAMPLE_CODE)
    assert v.size == 6000 and rec.t[0] == -0.1 and rec.dt == pytest.approx(1e-4, rel=1e-12)
    assert v.max() == 2.171756 and rec.t[np.argmax(v)] == pytest.approx(0.1417, abs=1e-9)
    assert v.min() == -1.540194 and rec.t[np.argmin(v)] == pytest.approx(0.0331, abs=1e-9)
    assert rec.channels[SAMPLE_CODE].unit == "N*m"
    code = rec.channels[SAMPLE_CODE].parsed
    assert (code.main_location, code.fine_location_1, code.fine_location_3, code.dimension, code.direction,
            code.filter_class) == ("NECK", "UP", "P2", "MO", "Z", "P")
    assert rec.metadata["synthetic"] is False and len(rec.metadata["isomme"]["channels_listed_without_file"]) == 78
    # to a bag and back out to ISO-MME: the channel file holds the same values
    bag = read_test_bag(write_test_bag(tmp_path / "sample_bag", rec))
    assert bag.t.size == 6000 and np.array_equal(bag.values(SAMPLE_CODE), v)
    out = write_isomme(tmp_path / "export", bag)
    written = list((out / "Channel").glob("*.001"))
    original = channel_values(shared_data("isomme_sample") / "test.001")
    assert np.array_equal(channel_values(written[0]), original)
    again = read_isomme(out)
    np.testing.assert_allclose(again.t, rec.t, rtol=0, atol=1e-15)


def test_twin_bag_round_trip_is_lossless(tmp_path):
    rec = twin_record()
    bag = read_test_bag(write_test_bag(tmp_path / "twin", rec))
    folder = write_isomme(tmp_path / "iso", bag)
    assert (folder / "vdt_10g_40ms_lab.mme").is_file() and (folder / "Channel" / "vdt_10g_40ms_lab.chn").is_file()
    back = read_test_bag(write_test_bag(tmp_path / "twin2", read_isomme(folder)))
    assert back.codes == rec.codes
    for code in rec.codes:
        assert np.array_equal(back.values(code), rec.values(code)), code
        assert back.channels[code].unit == rec.channels[code].unit
    np.testing.assert_allclose(back.t, rec.t, rtol=0, atol=1e-15)
    assert back.t.size == rec.t.size and back.dt == pytest.approx(rec.dt, rel=1e-12)
    for key in ("test", "rig", "synthetic", "seed", "effects"):
        assert back.metadata[key] == rec.metadata[key]


def test_lab_units_export(tmp_path):
    rec = twin_record(n=50)
    folder = write_isomme(tmp_path / "lab", rec, units="lab")
    text = (folder / "Channel" / "vdt_10g_40ms_lab.003").read_text()  # head accel x, in g
    assert re.search(r"^Unit\s*:g$", text, re.M)
    back = read_isomme(folder)
    for code in rec.codes:
        np.testing.assert_allclose(back.values(code), rec.values(code), rtol=1e-14, atol=0)


@pytest.fixture
def folder(tmp_path):
    rec = twin_record(n=40)
    keep = ["11HEAD0000THACX0", "11NECKUP00THFOZ0"]
    rec = TestRecord(rec.name, rec.t, {c: rec.channels[c] for c in keep}, rec.metadata)
    return write_isomme(tmp_path / "bad", rec)


def _edit(path, fn):
    path.write_text(fn(path.read_text()))


def test_truncated_channel_file(folder):
    f = folder / "Channel" / "vdt_10g_40ms_lab.002"
    data = f.read_bytes()
    f.write_bytes(data[: len(data) - 150])
    with pytest.raises(FileFormatError, match=r"vdt_10g_40ms_lab\.002: header \(line 16\) declares 40 samples, "
                                              r"the file holds \d+ value lines .*truncated"):
        read_isomme(folder)


def test_header_values_count_mismatch(folder):
    f = folder / "Channel" / "vdt_10g_40ms_lab.001"
    _edit(f, lambda s: s.replace("Number of samples           :40", "Number of samples           :41"))
    with pytest.raises(FileFormatError, match=r"\.001: header \(line 16\) declares 41 samples, the file holds 40"):
        read_isomme(folder)


def test_unknown_channel_code(folder):
    f = folder / "Channel" / "vdt_10g_40ms_lab.001"
    _edit(f, lambda s: s.replace("Channel code                :11HEAD0000THACX0", "Channel code                :11HEAD00THACX0"))
    with pytest.raises(ChannelError, match=r"\.001: line 1: unknown channel code '11HEAD00THACX0'"):
        read_isomme(folder)
    chn = folder / "Channel" / "vdt_10g_40ms_lab.chn"
    _edit(f, lambda s: s.replace("11HEAD00THACX0", "11HEAD0000THACY0"))
    with pytest.raises(ChannelError, match=r"channel code 11HEAD0000THACY0 is not in the channel list .*\.chn"):
        read_isomme(folder)
    _edit(chn, lambda s: s.replace("11HEAD0000THACX0", "11HEAD0000THACQ0"))
    with pytest.raises(ChannelError, match=r"\.chn: line 3: unknown channel code '11HEAD0000THACQ0'"):
        read_isomme(folder)


def test_missing_time_base(folder):
    f = folder / "Channel" / "vdt_10g_40ms_lab.002"
    _edit(f, lambda s: re.sub(r"^Sampling interval.*\n", "", s, flags=re.M))
    with pytest.raises(FileFormatError, match=r"vdt_10g_40ms_lab\.002: missing 'time base: Sampling interval'"):
        read_isomme(folder)


def test_mixed_sample_rates(folder):
    f = folder / "Channel" / "vdt_10g_40ms_lab.002"
    _edit(f, lambda s: re.sub(r"^Sampling interval( *):.*$", r"Sampling interval\1:5e-05", s, flags=re.M))
    with pytest.raises(SampleRateError, match=r"mixed sample rates: vdt_10g_40ms_lab\.002 \(channel 11NECKUP00THFOZ0\)"):
        read_isomme(folder)


def test_bad_value_and_unit_named(folder):
    f = folder / "Channel" / "vdt_10g_40ms_lab.001"
    lines = f.read_text().splitlines()
    lines[30] = "1.2.3"
    f.write_text("\n".join(lines) + "\n")
    with pytest.raises(FileFormatError, match=r"\.001: line 31: value '1.2.3' is not a number"):
        read_channel_file(f)
    g = folder / "Channel" / "vdt_10g_40ms_lab.002"
    _edit(g, lambda s: s.replace("Unit                        :N", "Unit                        :furlong"))
    with pytest.raises(UnitError, match=r"\.002: line 11: channel 11NECKUP00THFOZ0: unknown unit 'furlong'"):
        read_channel_file(g)
    _edit(g, lambda s: s.replace(":furlong", ":mm"))
    with pytest.raises(UnitError, match=r"channel 11NECKUP00THFOZ0 is dimension FO \(N\) but its unit 'mm' is m"):
        read_channel_file(g)


def test_refuses_to_overwrite_and_missing_folder(tmp_path, folder):
    from thor_twin.errors import OutputError

    with pytest.raises(OutputError):
        write_isomme(folder, twin_record(n=10))
    with pytest.raises(FileFormatError, match="no such directory"):
        read_isomme(tmp_path / "nowhere")
    shutil.rmtree(folder / "Channel")
    with pytest.raises(FileFormatError, match="no channel files"):
        read_isomme(folder)


# ------------------------------------------------------------------------------- .zip containers
def _zip(folder, archive, prefix=None):
    """Zip ``folder`` as a lab sends it: under its own folder name (default) or at the top."""
    import zipfile

    with zipfile.ZipFile(archive, "w", zipfile.ZIP_DEFLATED) as zf:
        for p in sorted(folder.rglob("*")):
            if p.is_file():
                rel = p.relative_to(folder)
                zf.write(p, str(rel) if prefix == "" else f"{prefix or folder.name}/{rel}")
    return archive


def test_zip_container_reads_like_the_folder(tmp_path, capsys):
    from thor_twin.cli import main

    rec = twin_record(n=60)
    folder = write_isomme(tmp_path / "T0815", rec)
    direct = read_isomme(folder)
    for prefix in (None, ""):  # in a folder inside the archive, and at its top
        archive = _zip(folder, tmp_path / f"T0815{'_top' if prefix == '' else ''}.zip", prefix)
        z = read_isomme(archive)
        assert z.codes == direct.codes and np.array_equal(z.t, direct.t) and z.name == direct.name
        for code in direct.codes:
            assert np.array_equal(z.values(code), direct.values(code))
        assert z.metadata["isomme"]["container"] == str(archive)
        assert z.metadata["isomme"]["folder"].startswith(f"{archive}!")
    # the real sample (flat, no test file) zipped at the top: named after the archive
    sample = read_isomme(_zip(shared_data("isomme_sample"), tmp_path / "sample.zip", ""))
    assert sample.name == "sample" and sample.values(SAMPLE_CODE).max() == 2.171756
    # the CLI takes the archive as users receive it
    assert main(["import-isomme", str(tmp_path / "T0815.zip"), "--out", str(tmp_path / "bag")]) == 0
    assert "wrote" in capsys.readouterr().out
    assert np.array_equal(read_test_bag(tmp_path / "bag").values("11HEAD0000THACX0"), direct.values("11HEAD0000THACX0"))


def test_bad_zip_containers_are_named(tmp_path, folder):
    import zipfile

    good = _zip(folder, tmp_path / "good.zip")
    damaged = tmp_path / "damaged.zip"
    damaged.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(FileFormatError, match=r"damaged\.zip: damaged"):
        read_isomme(damaged)
    two = tmp_path / "two.zip"
    with zipfile.ZipFile(two, "w") as zf:
        for p in folder.rglob("*"):
            if p.is_file():
                zf.write(p, f"a/{p.relative_to(folder)}")
                zf.write(p, f"b/{p.relative_to(folder)}")
    with pytest.raises(FileFormatError, match=r"two\.zip: the archive holds 2 ISO-MME tests \(a, b\)"):
        read_isomme(two)
    evil = tmp_path / "evil.zip"
    with zipfile.ZipFile(evil, "w") as zf:
        zf.writestr("../outside.mme", "Title :x\n")
    with pytest.raises(FileFormatError, match=r"evil\.zip: unsafe member name '\.\./outside\.mme'"):
        read_isomme(evil)
    empty = tmp_path / "empty.zip"
    with zipfile.ZipFile(empty, "w") as zf:
        zf.writestr("readme.txt", "nothing here")
    with pytest.raises(FileFormatError, match=r"empty\.zip: the archive holds no ISO-MME test"):
        read_isomme(empty)
    # an error inside a member names the archive and the member, not a temporary folder
    f = folder / "Channel" / "vdt_10g_40ms_lab.001"
    _edit(f, lambda s: s.replace("Number of samples           :40", "Number of samples           :41"))
    with pytest.raises(FileFormatError, match=r"bad\.zip!bad/Channel/vdt_10g_40ms_lab\.001: header"):
        read_isomme(_zip(folder, tmp_path / "bad.zip"))


# ------------------------------------------------------------------------------- US units
def test_us_units_exact_factors():
    from fractions import Fraction

    from thor_twin.units import si_unit_of, to_si

    inch, foot = Fraction("0.0254"), Fraction("0.3048")          # exact by definition (1959)
    lbf = Fraction("0.45359237") * Fraction("9.80665")            # 1 lb x standard gravity, exact
    assert lbf == Fraction("4.4482216152605")
    exact = {"in": (inch, "m"), "ft": (foot, "m"), "in/s": (inch, "m/s"), "ft/s": (foot, "m/s"),
             "ft/s^2": (foot, "m/s^2"), "lbf": (lbf, "N"), "in·lbf": (inch * lbf, "N*m"),
             "in-lbf": (inch * lbf, "N*m"), "lbf-in": (inch * lbf, "N*m"), "ft·lbf": (foot * lbf, "N*m"),
             "ft-lbf": (foot * lbf, "N*m"), "psi": (lbf / inch ** 2, "Pa"), "mph": (Fraction(1609344, 3600000), "m/s"),
             "g": (Fraction("9.80665"), "m/s^2")}
    for unit, (factor, si) in exact.items():
        for spelled in (unit, unit.upper()):
            v, got = to_si([1.0, -2.5], spelled)
            assert got == si and si_unit_of(spelled) == si
            # within one rounding of the exact product (float64: 1.1e-16 relative)
            assert abs(Fraction(v[0]) - factor) <= factor * Fraction(2, 10 ** 16), (spelled, v[0], float(factor))
            assert v[1] == -2.5 * v[0]
    with pytest.raises(UnitError, match="ambiguous unit 'lb'.*write 'lbf'"):
        to_si(1.0, "lb")
    with pytest.raises(UnitError, match="unknown unit 'MM'"):
        to_si(1.0, "MM")  # SI prefixes stay case-sensitive: MM would be megametres


def test_us_units_imported_from_isomme(tmp_path, capsys):
    """An ISO-MME test in US units (as FAA / NASA data come): read in SI with the exact factors."""
    from thor_twin.cli import main
    from thor_twin.units import FOOT, INCH, LBF

    rec = twin_record(n=40)
    keep = {"11HEAD0000THACX0": ("g", 9.80665), "11NECKUP00THFOZ0": ("lbf", LBF),
            "11NECKUP00THMOY0": ("in-lbf", INCH * LBF), "11LUSP0000THMOY0": ("FT*LBF", FOOT * LBF),
            "11CHST0000THDSX0": ("in", INCH), "11HEAD0000THDSZ0": ("IN", INCH)}
    keep = {c: u for c, u in keep.items() if c in rec.channels}
    assert len(keep) == 6, sorted(rec.channels)
    raw = {c: np.round(np.random.default_rng(1).normal(size=40) * 100, 3) for c in keep}
    us = TestRecord("faa_test", rec.t, metadata={"synthetic": True})
    for c in keep:
        us.add(c, raw[c], rec.channels[c].unit)  # written as if SI, units patched below
    folder = write_isomme(tmp_path / "faa", us)
    chn = {l.split(":")[1].strip(): l.split()[3] for l in (folder / "Channel" / "faa_test.chn").read_text().splitlines()
           if l.startswith("Name of channel")}
    for code, (unit, _) in keep.items():
        f = folder / "Channel" / f"faa_test.{chn[code]}"
        _edit(f, lambda s, u=unit: re.sub(r"^Unit(\s*):.*$", rf"Unit\1:{u}", s, flags=re.M))
    back = read_isomme(folder)
    for code, (unit, factor) in keep.items():
        assert back.channels[code].unit == rec.channels[code].unit
        np.testing.assert_array_equal(back.values(code), raw[code] * factor)
    assert main(["import-isomme", str(folder), "--out", str(tmp_path / "faa_bag")]) == 0
    # a US unit of the wrong dimension is refused, naming file and channel
    f = folder / "Channel" / f"faa_test.{chn['11NECKUP00THFOZ0']}"
    _edit(f, lambda s: s.replace("Unit                        :lbf", "Unit                        :psi"))
    with pytest.raises(UnitError, match=r"channel 11NECKUP00THFOZ0 is dimension FO \(N\) but its unit 'psi' is Pa"):
        read_isomme(folder)


# ------------------------------------------------------------------------------- pyisomme interop
def _pyisomme():
    """pyisomme (MIT), the open ISO-MME library: test-only. Its 1.1.0 metadata pins numpy~=1.26,
    so it is installed without its pins (launch_scripts/setup.sh: requirements-nodeps.txt; its imports need only
    the packages of requirements-test.txt)."""
    return pytest.importorskip("pyisomme", reason="pyisomme not installed: pip install --no-deps -r "
                                                  "requirements-nodeps.txt (as launch_scripts/setup.sh does)")


def _pyisomme_si(channel, si_unit):
    """A pyisomme channel's time base and values in our SI unit (converted by pyisomme itself)."""
    return channel.data.index.to_numpy(), channel.get_data(unit=si_unit.replace("^", "**"))


def _same_as_pyisomme(ours: TestRecord, theirs) -> int:
    got = {str(ch.code): ch for ch in theirs.channels}
    assert set(got) == set(ours.codes)
    for code in ours.codes:
        t, v = _pyisomme_si(got[code], ours.channels[code].unit)
        np.testing.assert_allclose(t, ours.t, rtol=0, atol=1e-12)
        scale = np.max(np.abs(ours.values(code))) or 1.0
        np.testing.assert_allclose(v, ours.values(code), rtol=1e-13, atol=1e-13 * scale, err_msg=code)
    return len(got)


def test_astropy_unit_spellings(folder):
    """pyisomme writes units the astropy way ('N m', 'm / s2'): read without pyisomme installed."""
    f = folder / "Channel" / "vdt_10g_40ms_lab.001"  # head acceleration, m/s^2
    _edit(f, lambda s: re.sub(r"^Unit(\s*):.*$", r"Unit\1:m / s2", s, flags=re.M))
    assert read_channel_file(f).si_unit == "m/s^2"
    _edit(f, lambda s: re.sub(r"^Unit(\s*):.*$", r"Unit\1:g", s, flags=re.M))
    g = read_channel_file(f).values
    _edit(f, lambda s: re.sub(r"^Unit(\s*):.*$", r"Unit\1:ft / s2", s, flags=re.M))
    np.testing.assert_allclose(read_channel_file(f).values, g / 9.80665 * 0.3048, rtol=1e-15)


def test_reads_what_pyisomme_reads_and_writes(tmp_path):
    """Both directions on the same files: our reader and pyisomme agree, channel by channel, on the
    real sample, on our SI and lab-unit exports and on a .zip of one; and we read what pyisomme
    writes (folder and .zip) to the same values."""
    pyisomme = _pyisomme()
    # pyisomme wants a test file (.mme); the real sample has none: give it one, data unchanged
    sample = tmp_path / "sample"
    (sample / "Channel").mkdir(parents=True)
    for name in ("test.001", "test.CHN"):
        shutil.copy(shared_data("isomme_sample") / name, sample / "Channel" / name)
    (sample / "test.mme").write_text("Data format edition number  :1.6\nTest number                 :test\n")
    theirs = pyisomme.Isomme().read(str(sample))
    ours = read_isomme(sample)
    assert _same_as_pyisomme(ours, theirs) == 1
    assert np.array_equal(theirs.channels[0].get_data(), ours.values(SAMPLE_CODE))  # N*m, as written
    rec = twin_record(n=80)
    for units in ("si", "lab"):
        folder = write_isomme(tmp_path / f"twin_{units}", rec, units=units)
        assert _same_as_pyisomme(read_isomme(folder), pyisomme.Isomme().read(str(folder))) == len(rec.codes)
    archive = _zip(tmp_path / "twin_lab", tmp_path / "twin_lab.zip")
    assert _same_as_pyisomme(read_isomme(archive), pyisomme.Isomme().read(str(archive))) == len(rec.codes)
    # what pyisomme writes (units spelled the astropy way, 'N m'; values rounded to 6 decimals), we
    # read as pyisomme reads it back, and within that rounding of the original
    for target in (tmp_path / "by_pyisomme", tmp_path / "by_pyisomme.zip"):
        theirs.write(str(target))
        back = read_isomme(target)
        assert _same_as_pyisomme(back, pyisomme.Isomme().read(str(target))) == 1
        np.testing.assert_allclose(back.values(SAMPLE_CODE), ours.values(SAMPLE_CODE), rtol=0, atol=5e-7)
    assert "N m" in (tmp_path / "by_pyisomme" / "Channel" / "test.001").read_text(encoding="iso-8859-1")
