"""thor-twin diagnose: where the sim-to-real gap lies, which effect causes it, how far it shrinks.

This module holds the ``diagnose`` group of the CLI (``register`` adds each subcommand; a
``biofidelity`` subcommand can be added beside ``diagnose`` with its own ``_register_…``).
"""
from __future__ import annotations

import json
import sys

from ..metrics import METRICS


def register(sub) -> None:
    _register_diagnose(sub)


def _register_diagnose(sub) -> None:
    p = sub.add_parser(
        "diagnose", help="diagnose the sim-to-real gap of recorded tests (or --self-check)",
        description="Replay each test's own rig input through the twin, rate it against the test, "
                    "and find where the gap lies, which candidate effect (fitted on the calibration "
                    "tests, scored on the validation tests) explains it, and how far it shrinks. "
                    "--self-check runs the diagnosis on synthetic lab data whose effect is withheld.")
    p.add_argument("--calibration", nargs="+", metavar="BAG", help="tests the candidates are fitted on")
    p.add_argument("--validation", nargs="+", metavar="BAG", help="tests the candidates are scored on")
    p.add_argument("--candidates", nargs="+", metavar="NAME", default=["all"],
                   help="effects of the catalog, calibration:<parameter>, model:<part>.<parameter>, or "
                        "'all' (default: the whole open world)")
    p.add_argument("--exclude", nargs="+", metavar="NAME", default=None,
                   help="drop candidates by name, by model part (every candidate acting on it), by family "
                        "(model:*, calibration:*, effect:*) or by glob pattern (model:neck.*)")
    p.add_argument("--max-steps", type=int, default=None, metavar="N",
                   help="stepwise search: add up to N candidates, each refitted jointly with those "
                        "before it, while it beats the noise floor (default 3)")
    p.add_argument("--metric", choices=METRICS, default=METRICS[0])
    p.add_argument("--channels", nargs="+", metavar="CODE", help="rate only these channels")
    p.add_argument("--json", metavar="PATH", help="write the diagnosis (or self-check) JSON here")
    p.add_argument("--report", metavar="DIR", help="write an HTML report with figures into DIR")
    p.add_argument("--workers", type=int, default=None, help="parallel processes (default: all cores)")
    p.add_argument("--fit-on", choices=("proxy", "rating"), default="proxy",
                   help="fit objective on the calibration tests: the signal-space residual (default, "
                        "~5x faster) or the rating itself; validation is always the rating")
    p.add_argument("--overwrite", action="store_true", help="replace existing --json / --report output")
    p.add_argument("--self-check", action="store_true",
                   help="diagnose synthetic lab data with a withheld effect and report the hit rate")
    p.add_argument("--effects", nargs="+", metavar="NAME",
                   help="self-check: effects to withhold (default: the whole catalog)")
    p.add_argument("--seeds", type=int, default=3, help="self-check: seeds per effect (default 3)")
    p.add_argument("--null-cases", type=int, default=5,
                   help="self-check: cases with no effect (default 5)")
    p.add_argument("--classes", nargs="+", metavar="CLASS", choices=("a", "b", "c", "d", "e"), default=None,
                   help="self-check classes: a single effects, b two effects at once, c leave-one-out (the "
                        "effect withheld from the candidates too), d model-part perturbations, e nulls "
                        "(default: a and e, the issue-5 self-check)")
    p.add_argument("--seed-base", type=int, default=0, metavar="S",
                   help="self-check: case seeds are S+1, S+2, ... (default 0)")
    p.add_argument("--class-cases", type=int, default=5, metavar="N",
                   help="self-check: cases of each of the classes b, c and d (default 5)")
    p.add_argument("--min-signature-gap", type=float, default=None, metavar="GAP",
                   help="self-check: redraw effect parameters whose own signature gap (ideal twin with "
                        "vs without the effect) is below GAP (default 0.01; 0 keeps every draw)")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..errors import ConfigError

    if args.self_check:
        if args.calibration or args.validation:
            raise ConfigError("--self-check makes its own lab data; do not give --calibration/--validation")
        return _run_self_check(args)
    if not args.calibration or not args.validation:
        raise ConfigError("give --calibration BAG... and --validation BAG... (or --self-check)")
    if args.effects:
        raise ConfigError("--effects belongs to --self-check; use --candidates to choose candidates")
    if args.min_signature_gap is not None:
        raise ConfigError("--min-signature-gap belongs to --self-check")
    if args.classes:
        raise ConfigError("--classes belongs to --self-check")
    if args.class_cases != 5:
        raise ConfigError("--class-cases belongs to --self-check")
    return _run_diagnose(args)


def _read(paths):
    from ..io.bag import read_test_bag

    return [read_test_bag(p) for p in paths]


def _candidates(args):
    return "all" if args.candidates in (None, ["all"]) else args.candidates


def _check_outputs(args):
    from pathlib import Path

    from ..errors import OutputError

    for path in (args.json, getattr(args, "report", None)):
        if path and Path(path).exists() and not args.overwrite:
            raise OutputError(f"{path} exists; refusing to overwrite it (choose another path or pass --overwrite)")


def _max_steps(args) -> int:
    from ..diagnosis.core import MAX_STEPS
    from ..errors import ConfigError

    n = MAX_STEPS if args.max_steps is None else args.max_steps
    if n < 1:
        raise ConfigError(f"--max-steps {n}: the search needs at least one step (N >= 1)")
    return n


def _check_split_paths(args) -> None:
    """The same bag given as calibration and validation: an error before any bag is read."""
    from pathlib import Path

    from ..errors import InputDataError

    cal = {str(Path(p).resolve()): p for p in args.calibration}
    both = [cal[str(Path(p).resolve())] for p in args.validation if str(Path(p).resolve()) in cal]
    if both:
        raise InputDataError(f"calibration and validation overlap: {', '.join(both)} given as both "
                             "(validation must use tests the fit did not see)")


def _run_diagnose(args) -> int:
    from ..diagnosis import diagnose, resolve_candidates
    from ..diagnosis.report import write_report
    from ..io.atomic import atomic_file

    _check_outputs(args)
    max_steps = _max_steps(args)
    resolve_candidates(_candidates(args), args.exclude)  # bad names fail before the bags are read
    _check_split_paths(args)
    cal = _read(args.calibration)
    val = _read(args.validation)
    d = diagnose(cal, val, candidates=_candidates(args), metric=args.metric, channels=args.channels,
                 workers=args.workers, fit_on=args.fit_on, exclude=args.exclude, max_steps=max_steps)
    print(d.summary())
    if args.json:
        with atomic_file(args.json, overwrite=args.overwrite) as fh:
            fh.write(d.dumps())
        print(f"json: {args.json}")
    if args.report:
        write_report(d, args.report, overwrite=args.overwrite)
        print(f"report: {args.report}/index.html")
    return 0


def _run_self_check(args) -> int:
    from ..diagnosis.selfcheck import self_check
    from ..io.atomic import atomic_file

    _check_outputs(args)

    def show(case):
        mark = "hit" if case.hit else ("ok" if case.truth == "none" and not case.claimed else "MISS")
        drawn = f", draw {case.draws}" if case.draws > 1 else ""
        steps = " + ".join(n for n, _, _ in case.steps) or "unexplained"
        print(f"[{case.klass}] {case.truth:32s} seed {case.seed}{drawn}: steps {steps:40s} shrink "
              f"{case.shrink * 100:5.1f} % ({case.seconds:.0f} s) {mark}", file=sys.stderr)

    extra = {} if args.min_signature_gap is None else {"min_signature_gap": args.min_signature_gap}
    sc = self_check(effects=args.effects, seeds=args.seeds, null_cases=args.null_cases,
                    candidates=_candidates(args), metric=args.metric, workers=args.workers, on_case=show,
                    classes=args.classes, class_cases=args.class_cases, exclude=args.exclude, seed_base=args.seed_base,
                    max_steps=_max_steps(args), **extra)
    print(sc.summary())
    print(sc.confusion_markdown())
    if args.json:
        with atomic_file(args.json, overwrite=args.overwrite) as fh:
            fh.write(json.dumps(sc.to_json(), indent=1))
        print(f"json: {args.json}")
    return 0
