"""thor-twin replay: replay a recorded test's sled channel through the twin and rate it."""
from __future__ import annotations

import json
import sys

from ..metrics import METRICS


def register(sub) -> None:
    p = sub.add_parser("replay", help="replay the sled channel of a recorded test bag through the twin "
                                      "and rate the twin against the recorded channels")
    p.add_argument("bag", help="recorded test bag (rosbag2 directory with MCAP storage)")
    p.add_argument("--against", metavar="REFERENCE", default=None,
                   help="rate against this test bag instead of BAG's own channels")
    p.add_argument("--metric", choices=METRICS, default=METRICS[0], help="rating metric (default %(default)s)")
    p.add_argument("--json", action="store_true", help="print the evaluation as JSON")
    p.add_argument("--report", metavar="PATH", default=None, help="also write the evaluation as JSON to PATH")
    p.add_argument("--html", metavar="DIR", default=None,
                   help="write the HTML rating report (per-channel time histories with corridors, "
                        "component scores, injury criteria side by side) into DIR")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --html folder")
    p.add_argument("--min-score", type=float, default=None,
                   help="exit 1 when the total rating is below this value")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..io.atomic import check_target
    from ..pipeline import replay, summary_lines, write_report

    if args.report:
        check_target(args.report)   # before the replay, not after it
    evaluation = replay(args.bag, against=args.against, metric=args.metric, report_dir=args.html,
                        overwrite=args.overwrite)
    if args.report:
        write_report(evaluation, args.report)
    if args.json:
        print(json.dumps(evaluation, indent=1))
    else:
        print("\n".join(summary_lines(evaluation)))
        if evaluation.get("report"):
            print(f"report: {evaluation['report']}")
    total = (evaluation.get("rating") or {}).get("total")
    if args.min_score is not None and (total is None or total < args.min_score):
        print(f"thor-twin replay: total rating {total} below --min-score {args.min_score}", file=sys.stderr)
        return 1
    return 0
