"""thor-twin rate: rate a twin test against a reference test (bags or ISO-MME folders)."""
from __future__ import annotations

import json

from ..metrics import METRICS


def register(sub) -> None:
    p = sub.add_parser("rate", help="rate a twin test against a reference test (ISO/TS 18571 or CORA)",
                       description="Rate CANDIDATE (the twin) against REFERENCE (the test): channels "
                                   "matched by ISO-MME code, CFC-filtered per the channel map, rated "
                                   "and weighted (kinematic / kinetic 0.5/N each); injury criteria "
                                   "of both. REFERENCE / CANDIDATE: rosbag2 bag folders or ISO-MME folders.")
    p.add_argument("reference", metavar="REFERENCE", help="reference test: bag or ISO-MME folder")
    p.add_argument("candidate", metavar="CANDIDATE", help="twin test: bag or ISO-MME folder")
    p.add_argument("--metric", choices=METRICS, default=METRICS[0])
    p.add_argument("--channels", nargs="+", metavar="CODE", help="rate only these channels")
    p.add_argument("--weights", choices=("study", "equal"), default="study",
                   help="channel weights (study: kinematic and kinetic 0.5/N each)")
    p.add_argument("--cora-release", choices=("3.6", "4.0"), default="4.0", help="CORA default parameters")
    p.add_argument("--dummy", default="THOR", help="dummy for Nij / BrIC intercepts (THOR, Hybrid3-50M)")
    p.add_argument("--json", metavar="PATH", help="write the rating and injury criteria as JSON")
    p.add_argument("--report", metavar="DIR", help="write an HTML report with PNG plots into DIR")
    p.add_argument("--overwrite", action="store_true", help="replace existing --json / --report outputs")
    p.set_defaults(func=run)


def load_test(path):
    """A TestRecord from a rosbag2 bag folder (metadata.yaml) or an ISO-MME folder."""
    from pathlib import Path

    from ..errors import FileFormatError

    p = Path(path)
    if not p.exists():
        raise FileFormatError(f"{p}: no such file or folder")
    if p.is_dir() and (p / "metadata.yaml").is_file():
        from ..io.bag import read_test_bag

        return read_test_bag(p)
    if p.is_dir():  # not a bag: an ISO-MME folder (read_isomme names what is missing)
        from ..io.isomme import read_isomme

        return read_isomme(p)
    raise FileFormatError(f"{p}: neither a rosbag2 bag folder (metadata.yaml) nor an ISO-MME folder")


def _print_summary(rating, inj_ref, inj_cand) -> None:
    print(f"{rating.metric} rating of {rating.candidate} against {rating.reference}: "
          f"total {rating.total:.3f} over {len(rating.channels)} channels")
    comps = list(next(iter(rating.channels.values())).components)
    print(f"  {'channel':18s} {'score':>6s} {'weight':>6s} " + " ".join(f"{c[:10]:>10s}" for c in comps)
          + "  shift(ms)")
    for code, cr in rating.channels.items():
        print(f"  {code:18s} {cr.score:6.3f} {cr.weight:6.3f} "
              + " ".join(f"{cr.components[c]:10.3f}" for c in comps) + f"  {cr.result.shift_s * 1e3:+8.2f}")
    if rating.unmatched:
        print(f"  not in the twin: {', '.join(rating.unmatched)}")
    names = [k for k in inj_ref if k != "skipped"] + [k for k in inj_cand if k != "skipped" and k not in inj_ref]
    if names:
        print(f"  {'injury criterion':18s} {'test':>10s} {'twin':>10s} {'limit':>8s}")
        for k in names:
            r, c = inj_ref.get(k, {}), inj_cand.get(k, {})
            lim = (r or c).get("limit")
            fmt = lambda d: f"{d['value']:10.4g}" if d else f"{'-':>10s}"  # noqa: E731
            print(f"  {k:18s} {fmt(r)} {fmt(c)} {lim if lim is not None else '-':>8}")


def run(args) -> int:
    from ..injury import injury_summary
    from ..io.atomic import atomic_file
    from ..rating import CORAParams, rate_tests
    from ..report import rating_report_dict, write_rating_report

    reference = load_test(args.reference)
    candidate = load_test(args.candidate)
    params = CORAParams.for_release(args.cora_release) if args.metric == "cora" else None
    rating = rate_tests(reference, candidate, metric=args.metric, channels=args.channels,
                        weights=args.weights, params=params)
    inj_ref = injury_summary(reference, dummy=args.dummy)
    inj_cand = injury_summary(candidate, dummy=args.dummy)
    _print_summary(rating, inj_ref, inj_cand)
    if args.json:
        content = rating_report_dict(rating, inj_ref, inj_cand, args.reference, args.candidate)
        with atomic_file(args.json, overwrite=args.overwrite) as fh:
            json.dump(content, fh, indent=1)
        print(f"rating JSON: {args.json}")
    if args.report:
        out = write_rating_report(args.report, rating, reference, candidate, inj_ref, inj_cand,
                                  overwrite=args.overwrite, reference_source=args.reference,
                                  candidate_source=args.candidate)
        print(f"report: {out}/index.html")
    return 0
