"""Helpers that launch_scripts/run_lab.sh calls (``python -m thor_twin.pipeline_cli ...``):

``resolve [TEST]``   check the test name (default: the matrix default) and print
                     ``<test>\t<bag path>\t<node parameter file>`` for a new run under bags/runs/;
``check BAG``        check the finished run's bag (rosbags + mcap reader, continuity, rates,
                     rating results) and print ``bag: <path>`` and the rating summary;
``cleanup BAG``      remove what an interrupted run left (its hidden partial folder, report);
``warmup [--key-file F --key K]``  compile / load every numba kernel the nodes and the CLI use
                     (:mod:`thor_twin.warmup`, a progress line per step on stderr); with
                     ``--key-file`` write ``K`` to F afterwards (setup.sh's "kernel cache warm"
                     marker), written only when the warm-up succeeded.

Errors print ``run_lab: error: ...`` and exit 2.
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

from .errors import ThorTwinError


def resolve(test: str) -> tuple[str, Path]:
    """The matrix test (clear error if unknown) and a fresh bag path under the runs folder,
    whose parent is writable. Only the test's name is checked here, from the matrix file with
    PyYAML alone (0.15 s instead of 0.5 s CPU with thor_twin.pulses and numpy, before every
    run); the pulse generator reads the whole entry and names what is wrong in it."""
    import yaml

    from .errors import ConfigError, UnknownNameError, did_you_mean
    from .io.atomic import ensure_writable_dir
    from .paths import config_file, runs_dir

    path = config_file("test_matrix.yaml")
    try:
        data = yaml.load(path.read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.YAMLError as exc:
        raise ConfigError(f"test matrix {path} is not valid YAML: {exc}") from None
    tests = data.get("tests") if isinstance(data, dict) else None
    if not isinstance(tests, dict):
        raise ConfigError(f"test matrix {path}: expected a mapping with a 'tests' mapping")
    name = test or data.get("default_test", "vdt_10g_40ms")
    if name not in tests:
        raise UnknownNameError(f"unknown test {name!r}{did_you_mean(name, tests)} (thor-twin tests lists {len(tests)})")
    runs = ensure_writable_dir(runs_dir(), "the runs folder")
    stem = f"{name}_{time.strftime('%Y%m%d-%H%M%S')}"
    path, k = runs / stem, 1
    while path.exists() or (path.parent / (path.name + ".rating.json")).exists():
        k += 1
        path = runs / f"{stem}-{k}"
    return name, path


def check(bag: str) -> list[str]:
    from . import pipeline

    summary = pipeline.check_run_bag(bag)
    report = pipeline.report_path_for(bag)
    lines = [f"bag: {summary['bag']}"]
    if report.is_file():
        evaluation = json.loads(report.read_text())
        lines += pipeline.summary_lines(evaluation)
        lines.append(f"report: {report}")
    else:
        lines += [f"{d['name']}: {d['message']}" for d in summary["rating"]]
    return lines


def cleanup(bag: str) -> list[str]:
    """Remove the hidden partial folder(s) of an interrupted run (never a complete bag)."""
    path = Path(bag)
    removed = []
    for partial in path.parent.glob(f".{path.name}.partial-*"):
        shutil.rmtree(partial, ignore_errors=True)
        removed.append(str(partial))
    return removed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="run_lab", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    sub.add_parser("resolve").add_argument("test", nargs="?", default="")
    sub.add_parser("check").add_argument("bag")
    sub.add_parser("cleanup").add_argument("bag")
    warm = sub.add_parser("warmup")
    warm.add_argument("--key-file", default=None)
    warm.add_argument("--key", default="")
    args = parser.parse_args(argv)
    try:
        if args.cmd == "resolve":
            from .paths import config_file

            name, path = resolve(args.test)
            print(f"{name}\t{path}\t{config_file('nodes.yaml')}")
        elif args.cmd == "check":
            print("\n".join(check(args.bag)))
        elif args.cmd == "warmup":
            from .warmup import warmup

            warmup()
            if args.key_file:
                from .io.atomic import atomic_file

                Path(args.key_file).parent.mkdir(parents=True, exist_ok=True)
                with atomic_file(args.key_file, overwrite=True) as fh:
                    fh.write(args.key + "\n")
        else:
            for p in cleanup(args.bag):
                print(f"removed {p}", file=sys.stderr)
    except ThorTwinError as exc:
        print(f"run_lab: error: {exc}", file=sys.stderr)
        return exc.exit_code
    return 0


if __name__ == "__main__":
    sys.exit(main())
