"""thor-twin data commands: import-isomme, export-isomme, import-nbdl, import-csv, reference."""
from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("import-isomme", help="ISO-MME test folder or .zip -> test bag",
                       description="Read an ISO-MME (MME 1.6) test folder (test file, channel list, channel "
                                   "files) or a .zip container of one test, convert to SI (US units in, ft, "
                                   "in/s, ft/s, lbf, in-lbf, ft-lbf, psi accepted, exact factors) and write a "
                                   "rosbag2/MCAP test bag.")
    p.add_argument("folder", metavar="DIR|ZIP", help="ISO-MME test folder or .zip archive holding one")
    p.add_argument("--out", required=True, metavar="BAG", help="bag folder to write")
    p.add_argument("--overwrite", action="store_true", help="replace an existing bag")
    p.set_defaults(func=run_import_isomme)

    p = sub.add_parser("export-isomme", help="test bag -> ISO-MME test folder",
                       description="Write a test bag as an ISO-MME (MME 1.6) test folder. --units si (default) "
                                   "is lossless; --units lab writes g, mm, deg.")
    p.add_argument("bag", metavar="BAG", help="test bag folder")
    p.add_argument("--out", required=True, metavar="DIR", help="ISO-MME folder to write")
    p.add_argument("--units", choices=("si", "lab"), default="si")
    p.add_argument("--overwrite", action="store_true", help="replace an existing folder")
    p.set_defaults(func=run_export_isomme)

    p = sub.add_parser("import-nbdl", help="NBDL volunteer runs (ARCGen .mat) -> one bag per run + manifest",
                       description="Read the ARCGen response-curve files of an NBDL folder into one test bag "
                                   "per run (SI units, human volunteer codes HM) plus manifest.yaml.")
    p.add_argument("folder", metavar="DIR", help="folder with <Channel>.mat files")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (bags + manifest.yaml)")
    p.add_argument("--units", nargs="+", default=[], metavar="CHANNEL=UNIT",
                   help="override a declared unit, e.g. Head_XDisp=mm (checked for plausibility)")
    p.add_argument("--sled-peak-g", type=float, default=15.0, help="nominal sled peak of the family (g)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing output folder")
    p.set_defaults(func=run_import_nbdl)

    p = sub.add_parser("import-csv", help="measured sled pulse CSV -> test bag with the sled channels",
                       description="Read a two-column CSV (time, pulse magnitude) with declared units and write "
                                   "a bag holding 10SLED000000ACX0/ACZ0 (SAE J211 signs: -a along the axis).")
    p.add_argument("csv", metavar="CSV")
    p.add_argument("--out", required=True, metavar="BAG")
    p.add_argument("--unit", default="g", help="acceleration unit of the file (default g)")
    p.add_argument("--time-unit", choices=("s", "ms"), help="time unit when the header does not declare it")
    p.add_argument("--axis", choices=("x", "z"), default="x", help="rig axis of the pulse (x: HIA, z: VDT / drop)")
    p.add_argument("--signed", action="store_true", help="the file holds J211-signed sled acceleration, "
                                                         "not the pulse magnitude")
    p.add_argument("--column", type=int, default=1, help="acceleration column (0-based, default 1)")
    p.add_argument("--overwrite", action="store_true")
    p.set_defaults(func=run_import_csv)

    p = sub.add_parser("reference", help="regenerate the synthetic reference test library (bags/reference)",
                       description="Simulate the lab configuration (effects on, sensor realism on, seeded) over "
                                   "the reference matrix and write compressed bags plus manifest.yaml.")
    p.add_argument("--out", metavar="DIR", help="library folder (default: bags/reference of the checkout)")
    p.add_argument("--tests", nargs="+", metavar="TEST", help="only these tests of the reference matrix")
    p.add_argument("--overwrite", action="store_true", help="replace an existing library")
    p.set_defaults(func=run_reference)


def _summary(path, record) -> None:
    print(f"wrote {path}: {record.name}, {len(record.codes)} channels, {record.t.size} samples at "
          f"{record.rate_hz:g} Hz from {record.t[0]:+.4f} s")


def run_import_isomme(args) -> int:
    from ..io.bag import write_test_bag
    from ..io.isomme import read_isomme

    rec = read_isomme(args.folder)
    write_test_bag(args.out, rec, overwrite=args.overwrite)
    _summary(args.out, rec)
    return 0


def run_export_isomme(args) -> int:
    from ..io.bag import read_test_bag
    from ..io.isomme import write_isomme

    rec = read_test_bag(args.bag)
    write_isomme(args.out, rec, units=args.units, overwrite=args.overwrite)
    _summary(args.out, rec)
    return 0


def _pairs(items, what):
    from ..errors import ConfigError

    out = {}
    for item in items:
        if "=" not in item:
            raise ConfigError(f"{what} {item!r}: expected NAME=VALUE")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def run_import_nbdl(args) -> int:
    import yaml

    from ..io.nbdl import import_nbdl

    out = import_nbdl(args.folder, args.out, units=_pairs(args.units, "--units"), overwrite=args.overwrite,
                      sled_peak_g=args.sled_peak_g)
    manifest = yaml.safe_load((out / "manifest.yaml").read_text())
    n_ch = len(manifest["runs"][0]["channels"]) if manifest["runs"] else 0
    n_derived = len(manifest.get("derived_channels") or {})
    derived = f" + {n_derived} derived (sled pulse estimate)" if n_derived else ""
    print(f"wrote {out}: {len(manifest['runs'])} runs x {n_ch - n_derived} measured channels{derived} "
          "(SI, SAE J211) and manifest.yaml")
    return 0


def run_import_csv(args) -> int:
    from pathlib import Path

    from ..io.bag import write_test_bag
    from ..io.csv_pulse import pulse_record, read_pulse_csv

    t, a = read_pulse_csv(args.csv, unit=args.unit, time_unit=args.time_unit, column=args.column)
    rec = pulse_record(t, a, axis=args.axis, signed=args.signed, name=Path(args.csv).stem, source=str(args.csv))
    write_test_bag(args.out, rec, overwrite=args.overwrite)
    _summary(args.out, rec)
    return 0


def run_reference(args) -> int:
    from ..reference_library import build_reference

    out, manifest = build_reference(out=args.out, tests=args.tests, overwrite=args.overwrite)
    print(f"wrote {out}: {len(manifest['bags'])} synthetic lab bags, {manifest['total_bytes'] / 1e6:.2f} MB "
          f"(manifest.yaml)")
    return 0
