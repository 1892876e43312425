"""The ``thor-twin`` command line. Each subcommand lives in ``thor_twin.commands.<module>``
with ``register(subparsers)``; heavy imports stay inside each command's run function so that
``thor-twin --help`` is fast."""
from __future__ import annotations

import argparse
import importlib
import sys

from . import __version__
from .errors import ThorTwinError

# Command modules in help order (one module may register several subcommands).
COMMAND_MODULES = (
    "tests",        # tests: list the test matrix
    "simulate",     # simulate
    "animate",      # animate
    "rate",         # rate
    "data",         # import-isomme, export-isomme, import-nbdl, import-csv, reference
    "replay",       # replay
    "diagnose",     # diagnose
    "biofidelity",  # biofidelity
    "calibrate",    # calibrate, sensitivity
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="thor-twin", description=__doc__.split("\n")[0])
    parser.add_argument("--version", action="version", version=f"thor_twin {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(f"thor_twin.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"thor_twin.commands.{name}":
                continue  # that command group is not part of this build
            raise
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        rc = args.func(args)
    except ThorTwinError as exc:
        print(f"thor-twin {args.command}: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print(f"thor-twin {args.command}: interrupted", file=sys.stderr)
        return 130
    return int(rc or 0)


if __name__ == "__main__":  # python -m thor_twin.cli (python -m thor_twin does the same)
    raise SystemExit(main())
