"""The builder of the synthetic reference test library (``bags/reference``): lab tests until real
tests arrive. It runs the solver; :mod:`thor_twin.io.reference` reads the library back.

Each bag is one test of :data:`REFERENCE_TESTS` (HIA and VDT at 6/8/10 g with 40/70/100 ms rise,
the three drop-tower tests) simulated with the *lab configuration*: the model-layer effects the
reference study names as causes of its own remaining gap switched on at their catalog nominal
values (:data:`LAB_EFFECTS`), the sensor mount resonance, and sensor realism
(``lab=True``: :meth:`thor_twin.instrumentation.SensorConfig.lab`), seeded per test. The data
are synthetic and say so in every bag (``synthetic: true``) and in ``manifest.yaml``, which
lists per bag its test, rig, pulse, configuration hash, effects and their parameters, seed.

Regenerate with ``thor-twin reference`` (bags are MCAP with zstd chunk compression, which Foxglove
and the ``mcap`` tools open, and carry the dummy as markers and the static transform for a viewer,
:mod:`thor_twin.display`; the library is refused above :data:`MAX_BYTES`).
"""
from __future__ import annotations

import hashlib
import json
import zlib
from pathlib import Path

import yaml

from .errors import OutputError
from .io.atomic import atomic_dir
from .io.bag import write_test_bag

# Size limit of the library: 21 bags with chunk compression and markers measured 29.7 MB
# (2026-12-17); file compression, which Foxglove and the mcap tools do not open, had 15.0 MB.
MAX_BYTES = 32_000_000
# Markers of the dummy in the library's bags (Hz): a frame every 2 ms.
REFERENCE_MARKER_RATE_HZ = 500.0
REFERENCE_TESTS = tuple(
    [f"{rig}_{g}g_{rise}ms" for rig in ("hia", "vdt") for g in (6, 8, 10) for rise in (40, 70, 100)]
    + ["drop_trapezoid_a", "drop_trapezoid_b", "drop_halfsine_orion"])
# The study's own list of causes of its remaining gap (DESIGN.md section 2): rate-dependent and
# hysteretic foam, joint (OC) damping, contact friction, pre-impact posture, belt position; plus
# the accelerometer mount resonance of a physical dummy.
LAB_EFFECTS = ("pelvis_foam_rate", "pelvis_foam_hysteresis", "neck_damping", "seat_friction", "posture",
               "belt_slack", "sensor_mount_resonance")
BASE_SEED = 20_240_000


def reference_seed(test: str) -> int:
    """The seed of a reference test: stable under adding or removing other tests."""
    return BASE_SEED + zlib.crc32(test.encode()) % 100_000


def lab_effects() -> dict[str, dict[str, float]]:
    """LAB_EFFECTS with their catalog nominal parameters (thor_twin.solver.effects.EFFECTS)."""
    from .solver.effects import EFFECTS

    out = {}
    for name in LAB_EFFECTS:
        if name not in EFFECTS:
            raise OutputError(f"reference library: effect {name} is not in the solver's effect catalog "
                              f"({', '.join(EFFECTS)})")
        out[name] = {p: float(spec.nominal) for p, spec in EFFECTS[name].params.items()}
    return out


def config_hash(test_spec: dict, effects: dict, seed: int, model_hash: str | None) -> str:
    """sha256 (16 hex) of test, effects, seed and model: used when the simulator's result does
    not state its own ``config_hash`` (thor_twin.solver's does)."""
    blob = json.dumps({"test": test_spec, "effects": effects, "seed": seed, "lab": True, "model": model_hash},
                      sort_keys=True, default=str).encode()
    return hashlib.sha256(blob).hexdigest()[:16]


def _model_hash() -> str | None:
    try:
        from .solver.model import load_model

        return load_model().config_hash()
    except Exception:  # noqa: BLE001 - a solver without a model file still makes a library
        return None


def _lab_bag(folder: Path, name: str, simulate, effects: dict, model_hash: str | None,
             compression: str | None, marker_rate: float) -> dict:
    """Simulate the matrix test ``name`` in the lab configuration, write its bag into ``folder``
    and return its manifest entry."""
    from .pulses import get_test

    spec = get_test(name)
    seed = reference_seed(name)
    result = simulate(name, effects=effects, lab=True, seed=seed)
    record = result.to_record(name=f"{name}_lab")
    meta = record.metadata
    # the solver's hash covers model, test, effects, params, lab, seed, rate and step
    chash = meta.get("config_hash") or config_hash(spec.to_dict(), effects, seed, model_hash)
    for key, value in (("test", name), ("rig", spec.rig), ("source", "lab"), ("effects", effects),
                       ("seed", seed), ("test_spec", spec.to_dict())):
        meta.setdefault(key, value)
    meta.update({"synthetic": True, "lab": True, "config_hash": chash, "library": "bags/reference"})
    bag = folder / record.name
    display = None
    if getattr(result, "geometry", None) is not None and getattr(result, "bodies", None):
        from .display import display_topics

        display = display_topics(result.geometry, result.bodies, record.t, marker_rate)
    write_test_bag(bag, record, extra_topics=display, compression=compression)
    size = sum(p.stat().st_size for p in bag.iterdir())
    return {"bag": record.name, "test": name, "rig": spec.rig, "pulse": spec.to_dict()["pulse"],
            "duration_s": spec.duration_s, "config_hash": chash, "model_hash": model_hash,
            "effects": meta["effects"], "sensors": "lab", "seed": meta["seed"], "synthetic": True,
            "channels": len(record.codes), "samples": int(record.t.size),
            "rate_hz": round(record.rate_hz, 6), "bytes": size}


def build_reference(out=None, tests=None, overwrite: bool = False, simulate=None, effects=None,
                    max_bytes: int = MAX_BYTES, compression: str | None = "zstd",
                    marker_rate: float = REFERENCE_MARKER_RATE_HZ) -> tuple[Path, dict]:
    """Simulate and write the library; returns (folder, manifest). ``simulate`` defaults to
    :func:`thor_twin.solver.simulate`; ``effects`` to :func:`lab_effects`; ``compression`` and
    ``marker_rate`` (markers of the dummy, Hz) as :func:`thor_twin.io.bag.write_test_bag` and
    :func:`thor_twin.display.display_topics` take them."""
    from .paths import reference_dir
    from .progress import progress

    if simulate is None:
        from .solver import simulate
    out = Path(out) if out is not None else reference_dir()
    tests = list(tests or REFERENCE_TESTS)
    effects = lab_effects() if effects is None else effects
    model_hash = _model_hash()
    if out.exists() and not overwrite:
        raise OutputError(f"{out} exists; refusing to overwrite it (pass --overwrite to regenerate)")
    entries = []
    with atomic_dir(out, overwrite=overwrite) as tmp:
        for name in progress(tests, total=len(tests), desc="reference library", unit="test"):
            entries.append(_lab_bag(tmp, name, simulate, effects, model_hash, compression, marker_rate))
        total = sum(e["bytes"] for e in entries)
        if total > max_bytes:
            raise OutputError(f"reference library would be {total / 1e6:.2f} MB, above the {max_bytes / 1e6:.0f} MB "
                              "limit; nothing written")
        manifest = {
            "description": "Synthetic reference test library: the thor_twin lab configuration (effects on, "
                           "sensor realism on, seeded) over the reference test matrix. NOT real test data: "
                           "use it for replay, rating, calibration and diagnosis until real tests exist.",
            "synthetic": True,
            "regenerate": "thor-twin reference --overwrite",
            "storage": (f"rosbag2 v9, MCAP, chunk compression {compression} (<bag>.mcap; thor_twin.io.bag layout); "
                        f"/twin/markers at {marker_rate:g} Hz and /tf_static for a viewer (thor_twin.display)"),
            "lab_effects": list(effects), "sensors": "thor_twin.instrumentation.SensorConfig.lab(seed)",
            "model_hash": model_hash, "total_bytes": total, "max_bytes": max_bytes,
            "bags": entries,
        }
        (tmp / "manifest.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False, allow_unicode=True))
    return out, manifest
