"""thor-twin biofidelity: the twin's head-neck driven by volunteers' T1 motion, rated against the
volunteer family (characteristic average, corridors; ISO/TS 18571, CORA, ISO 9790 style)."""
from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser(
        "biofidelity", help="rate the twin's head-neck against a volunteer family (NBDL)",
        description="Drive the twin's head-neck (rig nbdl) with each volunteer run's own T1 motion and "
                    "rate its head channels against the family's characteristic average and corridors "
                    "(ISO/TS 18571, CORA, ISO 9790 style biofidelity). DIR: a folder written by "
                    "thor-twin import-nbdl (manifest.yaml and one bag per run). Nothing is fitted.")
    p.add_argument("--volunteers", required=True, metavar="DIR", help="folder from thor-twin import-nbdl")
    p.add_argument("--channels", nargs="+", metavar="CODE",
                   help="volunteer channels to rate (default: every head channel)")
    p.add_argument("--k", type=float, default=1.0, help="corridor half-width in standard deviations (default 1)")
    p.add_argument("--corridor-method", choices=("point-wise", "arc-length"), default=None,
                   help="corridor of the family: point-wise mean +/- k SD (default; the method of the corridors "
                        "distributed with the NBDL data) or arc-length (ARCGen, with registration)")
    p.add_argument("--json", metavar="PATH", help="write the ratings as JSON")
    p.add_argument("--report", metavar="DIR", help="write an HTML report with PNG plots into DIR")
    p.add_argument("--overwrite", action="store_true", help="replace existing --json / --report output")
    p.set_defaults(func=run)


def run(args) -> int:
    from pathlib import Path

    from ..biofidelity import load_volunteers, rate_biofidelity, write_json
    from ..io.atomic import check_target
    from ..report.biofidelity_report import write_biofidelity_report

    # refuse existing outputs before minutes of work
    for target in (args.json, args.report):
        if target:
            check_target(Path(target), args.overwrite)
    family = load_volunteers(args.volunteers)
    result = rate_biofidelity(family, channels=args.channels, k=args.k, corridor_method=args.corridor_method)
    doc = result.to_json()
    print(f"biofidelity of the twin ({doc['test']}) against {len(doc['runs'])} volunteer runs "
          f"from {doc['volunteers']} ({'SYNTHETIC data' if doc['synthetic'] else 'real data'})")
    print(f"  ISO/TS 18571 total {doc['iso18571_total']:.3f} ({doc['iso18571_grade']}), CORA total "
          f"{doc['cora_total']:.3f}, ISO 9790 style rating {doc['biofidelity_rating']:.2f} / 10 "
          f"({doc['biofidelity_class']}); paired ISO/TS 18571 {doc['iso18571_paired_total']:.3f}")
    cm = doc["corridor_method"]
    print(f"  corridor: {cm['name']} ({cm['chosen_by']}), k = {args.k:g} SD; {cm['time_base']}")
    print(f"  {'channel':18s} {'ISO18571':>8s} {'CORA':>6s} {'ISO9790':>7s} {'inside':>6s} {'paired':>6s}")
    for code, ch in doc["channels"].items():
        print(f"  {code:18s} {ch['iso18571']:8.3f} {ch['cora']:6.3f} {ch['biofidelity']:7.1f} "
              f"{ch['inside_corridor_fraction']:6.2f} {ch['iso18571_paired']:6.3f}")
    frame = doc.get("input_frame_check") or {}
    if frame:
        print(f"  input frame check: T1 ACX - d2(T1 DSX)/dt2 = {frame['family_mean_80_180ms_g']:.1f} g "
              "mean over 80-180 ms (0 if the T1 displacements were inertial)")
    if args.json:
        print(f"json: {write_json(result, args.json, overwrite=args.overwrite)}")
    if args.report:
        print(f"report: {write_biofidelity_report(result, args.report, overwrite=args.overwrite)}/index.html")
    return 0
