"""thor-twin calibrate / sensitivity: the reference study's calibration and sensitivity
campaigns, run in parallel on this machine or on a Dask cluster, cached on disk."""
from __future__ import annotations

import json
import sys
from pathlib import Path

from ..metrics import METRICS


def register(sub) -> None:
    _register_calibrate(sub)
    _register_sensitivity(sub)


def _campaign_args(p) -> None:
    p.add_argument("--scheduler", metavar="ADDR", help="run on this Dask scheduler (tcp://host:8786)")
    p.add_argument("--timeout", type=float, default=10.0,
                   help="seconds to wait for the scheduler (default 10)")
    p.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    p.add_argument("--cache", metavar="DIR",
                   help="result cache folder (default: <runs folder>/cache); an interrupted campaign "
                        "resumes from it")
    p.add_argument("--no-cache", action="store_true", help="do not read or write the result cache")
    p.add_argument("--seed", type=int, default=0, help="seed of the optimizer / design (default 0)")
    p.add_argument("--json", metavar="PATH", help="write the results as JSON here")
    p.add_argument("--report", metavar="DIR", help="write an HTML report with PNG figures into DIR")
    p.add_argument("--overwrite", action="store_true", help="replace existing --json / --report output")


def _register_calibrate(sub) -> None:
    p = sub.add_parser(
        "calibrate", help="calibrate model parameters by maximising the rating against tests",
        description="Replay each test's own rig input through the twin and maximise the weighted "
                    "total rating (CORA or ISO/TS 18571) over the named parameters, with CMA-ES or "
                    "differential evolution, in one stage or a staged protocol (--stages); then score "
                    "the held-out --validation tests before and after.")
    p.add_argument("--tests", nargs="+", metavar="BAG", required=True, help="calibration tests (bags)")
    p.add_argument("--validation", nargs="+", metavar="BAG", default=[], help="held-out tests (bags)")
    p.add_argument("--params", nargs="+", metavar="NAME[:lo:hi]",
                   help="parameters to calibrate (calibration parameters, EFFECT.PARAM, test.FIELD:lo:hi)")
    p.add_argument("--metric", choices=METRICS, default="cora",
                   help="rating to maximise (default cora, as the study)")
    p.add_argument("--optimizer", choices=("cmaes", "de"), default="cmaes")
    p.add_argument("--budget", type=int, default=200,
                   help="objective evaluations per stage, start point included (default 200); each "
                        "evaluation replays every test of the stage")
    p.add_argument("--stages", metavar="FILE", help="YAML protocol: stages of tests and parameters")
    p.add_argument("--channels", nargs="+", metavar="CODE", help="rate only these channels")
    p.add_argument("--lab-draws", type=int, default=0, metavar="K",
                   help="widen the 95 %% intervals by what the twin's own lab nuisance model does to the "
                        "fit: K >= 20 twin-made lab replicates at the calibrated values (default 0: the "
                        "intervals of the data's own residuals only)")
    _campaign_args(p)
    p.set_defaults(func=run_calibrate)


def _register_sensitivity(sub) -> None:
    p = sub.add_parser(
        "sensitivity", help="Sobol indices or a Latin hypercube study of injury outputs",
        description="Vary factors (calibration parameters, EFFECT.PARAM, test.FIELD) over their "
                    "ranges on one test and compute outputs (HIC15, HIC36, BC, lumbar_load, Nij, "
                    "BrIC, DRI, peak:CODE); Sobol indices (SALib) or a Latin hypercube with "
                    "quadratic response surfaces.")
    p.add_argument("--test", required=True, help="test of the matrix (thor-twin tests lists them)")
    p.add_argument("--factors", nargs="+", metavar="NAME:lo:hi", required=True)
    p.add_argument("--outputs", nargs="+", metavar="NAME", required=True)
    p.add_argument("--method", choices=("sobol", "lhs"), default="sobol")
    p.add_argument("--n", type=int, default=1024,
                   help="Sobol base sample (power of two; runs = n·(factors + 2)) or LHS points")
    p.add_argument("--second-order", action="store_true",
                   help="Sobol: also second-order indices (runs = n·(2·factors + 2))")
    _campaign_args(p)
    p.set_defaults(func=run_sensitivity)


def _check_outputs(args) -> None:
    from ..errors import OutputError

    for path in (args.json, args.report):
        if path and Path(path).exists() and not args.overwrite:
            raise OutputError(f"{path} exists; refusing to overwrite it (choose another path or pass --overwrite)")


def _campaign(args, desc):
    from ..calibration.campaign import Campaign
    from ..paths import runs_dir

    cache = None if args.no_cache else (args.cache or runs_dir() / "cache")
    return Campaign(workers=args.workers, scheduler=args.scheduler, cache=cache, timeout=args.timeout,
                    desc=desc)


def _write_json(path, payload, overwrite) -> None:
    from ..io.atomic import atomic_file

    with atomic_file(path, overwrite=overwrite) as fh:
        json.dump(payload, fh, indent=1)


def _read_bags(paths, what):
    from ..errors import ConfigError
    from ..io.bag import read_test_bag

    records, aliases = [], {}
    for path in paths:
        rec = read_test_bag(path)
        records.append(rec)
        aliases[Path(path).name] = rec.name
        aliases[str(path)] = rec.name
        aliases[rec.name] = rec.name
    names = [r.name for r in records]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"{what} tests named more than once: {', '.join(dup)}")
    return records, aliases


def run_calibrate(args) -> int:
    from ..calibration.objective import ReplayObjective
    from ..calibration.protocol import calibrate, load_stages
    from ..calibration.report import write_calibration_report
    from ..calibration.space import space_from_args
    from ..errors import ConfigError

    _check_outputs(args)
    if args.stages and args.params:
        raise ConfigError("give either --params (one stage) or --stages FILE, not both")
    if not args.stages and not args.params:
        raise ConfigError("name the parameters to calibrate: --params NAME[:lo:hi]... or --stages FILE")
    records, aliases = _read_bags(args.tests, "calibration")
    validation, _ = _read_bags(args.validation, "validation")
    if args.stages:
        from dataclasses import replace

        stages = [replace(st, tests=list(dict.fromkeys(aliases[t] for t in st.tests)))  # bag paths -> test names
                  for st in load_stages(args.stages, list(aliases), args.budget, args.optimizer)]
        space = None
    else:
        stages = None
        space = space_from_args(args.params)
    with _campaign(args, "calibrate") as campaign:
        result = calibrate(records, space, validation, stages=stages, metric=args.metric,
                           optimizer=args.optimizer, budget=args.budget, seed=args.seed,
                           campaign=campaign, channels=args.channels, lab_draws=args.lab_draws)
    payload = result.to_json()
    if args.json:
        _write_json(args.json, payload, args.overwrite)
    if args.report:
        objectives = {"calibration": ReplayObjective(records, space=result.space, metric=args.metric,
                                                     channels=args.channels)}
        if validation:
            objectives["validation"] = ReplayObjective(validation, space=result.space, metric=args.metric,
                                                       channels=args.channels)
        write_calibration_report(args.report, result, objectives.__getitem__, payload, args.overwrite)
    _print_calibration(result)
    return 0


def _print_calibration(result) -> None:
    out = sys.stdout
    print(f"calibration ({result.metric}, {result.where}): {result.before.total:.4f} -> "
          f"{result.after.total:.4f} on {', '.join(result.before.tests)}", file=out)
    if result.validation_before is not None:
        print(f"validation: {result.validation_before.total:.4f} -> {result.validation_after.total:.4f} "
              f"on {', '.join(result.validation_before.tests)}", file=out)
    for p in result.space:
        line = (f"  {p.name:32s} {result.original[p.name]:10.4g} -> {result.params[p.name]:10.4g}"
                f"   (range {p.lo:g}..{p.hi:g})")
        u = result.uncertainty.get(p.name)
        if u:
            lo, hi = u["interval"]
            line += f"  95 % [{lo:.4g}, {hi:.4g}]" + ("" if u["identifiable"] else "  NOT IDENTIFIABLE")
        print(line, file=out)


def run_sensitivity(args) -> int:
    from ..calibration.report import write_sensitivity_report
    from ..calibration.sensitivity import parse_outputs, run_sensitivity as run_study
    from ..calibration.space import space_from_args

    _check_outputs(args)
    space = space_from_args(args.factors)
    outputs = parse_outputs(args.outputs)
    with _campaign(args, "sensitivity") as campaign:
        result = run_study(args.test, space, outputs, method=args.method, n=args.n, seed=args.seed,
                           campaign=campaign, second_order=args.second_order)
    payload = result.to_json()
    if args.json:
        _write_json(args.json, payload, args.overwrite)
    if args.report:
        write_sensitivity_report(args.report, result, payload, args.overwrite)
    print(f"sensitivity {result.method} on {result.test}: {len(result.x)} runs + nominal ({result.where})")
    for o, pc in result.percent_changes().items():
        line = f"  {o:24s} nominal {pc['baseline']:.4g}  range {pc['min']:.4g}..{pc['max']:.4g}  " \
               f"largest change {pc['max_abs_pct']:.1f} %"
        idx = result.indices.get(o, {})
        if "ST" in idx:
            line += "  ST " + " ".join(f"{n}={v:.2f}" if v is not None else f"{n}=nan"
                                       for n, v in zip(space.names, idx["ST"]))
        print(line)
    return 0
