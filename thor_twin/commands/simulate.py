"""thor-twin simulate: run the THOR-50M twin on a test of the matrix and write a bag.

``thor-twin simulate TEST [--effect NAME[:random|:k=v,...]]... [--set PARAM=VALUE]... [--lab]
[--seed N] [--marker-rate HZ] --out BAG [--json]``.

The bag carries the channels and, for a viewer, the dummy as markers (``/twin/markers``) and the
static transform between the display frame and the SAE J211 sled axes (``/tf_static``), see
:mod:`thor_twin.display`; MCAP with zstd chunk compression.
"""
from __future__ import annotations

import json


def register(sub) -> None:
    p = sub.add_parser("simulate", help="simulate a test with the THOR-50M twin and write a bag")
    p.add_argument("test", help="test of the matrix (thor-twin tests lists them)")
    p.add_argument("--effect", action="append", default=[], metavar="NAME[:random|:k=v,...]",
                   help="switch an effect on: nominal values, random in its range, or given values")
    p.add_argument("--set", action="append", default=[], metavar="PARAM=VALUE", dest="params",
                   help="set a model / calibration parameter, e.g. pelvis_flesh.qs_scale=1.2")
    p.add_argument("--lab", action="store_true", help="add the nuisance of a physical lab (needs --seed)")
    p.add_argument("--seed", type=int, default=None, help="seed of the lab draws and random effects")
    p.add_argument("--duration", type=float, default=None, help="override the test duration (s)")
    p.add_argument("--rate", type=float, default=10_000, help="output rate (Hz), default 10000")
    p.add_argument("--marker-rate", type=float, default=None, metavar="HZ",
                   help="rate of the /twin/markers frames in the bag (default 500; 0: no markers)")
    p.add_argument("--out", required=True, help="bag directory to write (must not exist)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing bag")
    p.add_argument("--json", action="store_true", help="print a JSON summary (peaks, energy balance)")
    p.set_defaults(func=run)


def parse_effect(text: str):
    """NAME | NAME:random | NAME:k=v,k=v -> (name, None | 'random' | {k: v})."""
    from ..errors import ConfigError

    name, sep, rest = text.partition(":")
    name = name.strip()
    if not name:
        raise ConfigError(f"--effect {text!r}: needs a name")
    if not sep or not rest.strip():
        return name, None
    if rest.strip() == "random":
        return name, "random"
    values = {}
    for item in rest.split(","):
        k, eq, v = item.partition("=")
        if not eq or not k.strip():
            raise ConfigError(f"--effect {text!r}: expected k=v pairs, got {item!r}")
        try:
            values[k.strip()] = float(v)
        except ValueError:
            raise ConfigError(f"--effect {text!r}: {k.strip()} = {v!r} is not a number") from None
    return name, values


def parse_set(text: str):
    from ..errors import ConfigError

    k, eq, v = text.partition("=")
    if not eq or not k.strip():
        raise ConfigError(f"--set {text!r}: expected PARAM=VALUE")
    try:
        return k.strip(), float(v)
    except ValueError:
        raise ConfigError(f"--set {text!r}: {v!r} is not a number") from None


def run(args) -> int:
    from ..display import MARKER_RATE_HZ, display_topics
    from ..errors import ConfigError
    from ..io.atomic import check_target
    from ..io.bag import write_test_bag
    from ..solver import simulate

    effects = {}
    for text in args.effect:
        name, values = parse_effect(text)
        if name in effects:
            raise ConfigError(f"--effect {name} given twice")
        effects[name] = values
    params = dict(parse_set(s) for s in args.params)
    if args.lab and args.seed is None:
        raise ConfigError("--lab needs --seed N (the lab's nuisance is drawn from it)")
    marker_rate = MARKER_RATE_HZ if args.marker_rate is None else args.marker_rate
    if not (0 <= marker_rate <= args.rate):
        raise ConfigError(f"--marker-rate {marker_rate:g}: need 0 .. the output rate {args.rate:g} Hz")
    check_target(args.out, args.overwrite)   # before the simulation, not after it
    res = simulate(args.test, effects=effects or None, params=params or None, duration=args.duration,
                   output_rate=args.rate, lab=args.lab, seed=args.seed)
    record = res.to_record()
    extra = display_topics(res.geometry, res.bodies, record.t, marker_rate) if marker_rate > 0 else None
    write_test_bag(args.out, record, extra_topics=extra, overwrite=args.overwrite)
    summary = {"test": res.metadata["test"], "rig": res.metadata["rig"], "bag": str(args.out),
               "source": res.metadata["source"], "synthetic": res.metadata["synthetic"],
               "effects": res.metadata["effects"], "params": res.metadata["params"],
               "seed": res.metadata["seed"], "config_hash": res.metadata["config_hash"],
               "samples": int(res.t.size), "duration_s": float(res.t[-1] + 1.0 / args.rate),
               "energy_balance_error": res.energy_balance_error,
               "dt_s": res.metadata["dt_s"], "peaks": res.peaks()}
    if args.json:
        print(json.dumps(summary, indent=1))
    else:
        print(f"{summary['test']}: {summary['samples']} samples, {len(res.channels)} channels, "
              f"energy balance error {res.energy_balance_error:.2e} -> {args.out}")
    return 0
