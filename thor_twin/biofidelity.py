"""Biofidelity of the twin's head-neck against a family of human volunteers (NBDL style).

Each volunteer run's own T1 motion (x, z, rotation about y: the record's ``input_channels``)
drives the twin on the head-neck rig (``nbdl``); the twin's head channels are rated against the
volunteer family:

* the family of each channel gives a characteristic average and a k-SD corridor
  (:func:`thor_twin.rating.characteristic_corridor`, on the volunteers' curves as distributed:
  they were processed by their authors, the filter is not stated) by the method named in
  ``corridor_method`` (default ``"point-wise"``, see :func:`corridor_choice`); every result says
  which method it used and why (``to_json()["corridor_method"]``);
* the twin's channels are filtered per the channel map's CFC class at the twin's own rate
  (10 kHz, as a lab filters a raw channel) and interpolated onto the corridor grid;
* every twin run is rated against the characteristic average with ISO/TS 18571 and CORA (CORA
  with the family's standard deviation as ``reference_std``), and against the corridors with the
  ISO 9790 style :func:`thor_twin.rating.biofidelity`; a channel's score is the mean over the
  runs, the totals are the equal-weight means over channels;
* paired: each twin run is also rated (ISO/TS 18571) against the volunteer run whose T1 motion
  drove it — the number a per-test diagnosis sees.

Inputs come from ``thor-twin import-nbdl`` (a folder with ``manifest.yaml`` and one bag per run).
Nothing is fitted here: the twin runs with the model's parameters as they are (or with the
``effects`` / ``params`` given, for what-if comparisons).
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .channels import ChannelCode, load_channel_map
from .errors import ChannelError, ConfigError, FileFormatError, InputDataError
from .io.nbdl import HEAD_ACCEL_CODES as NBDL_HEAD_ACCEL_CODES
from .io.nbdl import HEAD_ACCEL_FRAME as NBDL_HEAD_ACCEL_FRAME
from .io.nbdl import HEAD_DISP_CODES as NBDL_HEAD_DISP_CODES
from .io.nbdl import HEAD_DISP_ORIGIN as NBDL_HEAD_DISP_ORIGIN
from .io.nbdl import INPUT_CODES as NBDL_INPUT_CODES
from .testdata import TestRecord

DEFAULT_TEST = "nbdl_15g_frontal"
HEAD_REGION = "HEAD"
TWIN_RATE_HZ = 10_000
CORRIDOR_K = 1.0
CORRIDOR_METHOD = "point-wise"
# Why each corridor method suits a volunteer family (said in every result; docs/RATING.md).
CORRIDOR_REASONS = {
    "point-wise": "mean -/+ k SD at each time of the family's time base: the method of the corridors "
                  "distributed with the NBDL volunteer data (*_PointWiseAvg.mat, reproduced to 1e-12 of the "
                  "range), so the twin is rated against the corridors other users of the data use; it "
                  "needs the runs on one time base with their features aligned in time",
    "arc-length": "ARCGen (Hartlen & Cronin 2022): arc-length re-parametrisation with signal registration, "
                  "mean point and SD in time and value; for runs with different time bases or durations, "
                  "features shifted in time, or hysteretic responses, where a point-wise mean smears the "
                  "features",
}
# The prescribed T1 motion, as import-nbdl writes it (matched on any test-object type and filter class).
T1_INPUT = NBDL_INPUT_CODES


# ------------------------------------------------------------------------------- volunteers
@dataclass
class VolunteerFamily:
    """The runs of one volunteer condition, read from an ``import-nbdl`` folder."""

    folder: Path
    manifest: dict
    records: list
    codes: list            # channel codes every run has (the first run's, in its order)
    input_codes: list      # the T1 motion codes (rig input)

    @property
    def names(self) -> list[str]:
        return [r.name for r in self.records]

    @property
    def test(self) -> str:
        return str(self.records[0].metadata.get("test") or self.manifest.get("family") or DEFAULT_TEST)


def _key(code: str) -> str:
    return ChannelCode.parse(code).match_key


def load_volunteers(folder) -> VolunteerFamily:
    """Read the volunteer runs listed in ``folder/manifest.yaml`` (``thor-twin import-nbdl``).

    Errors: no such folder / no manifest → FileFormatError; an empty folder or a manifest without
    runs → InputDataError; fewer than 2 runs (no corridor) → InputDataError; runs with different
    channel sets or a run without its T1 motion → ChannelError naming the run and the channels."""
    import yaml

    from .io.bag import read_test_bag

    folder = Path(folder)
    if not folder.is_dir():
        raise FileFormatError(f"{folder}: no such volunteer folder (make one with thor-twin import-nbdl)")
    manifest_path = folder / "manifest.yaml"
    if not manifest_path.is_file():
        if not any(folder.iterdir()):
            raise InputDataError(f"{folder}: the volunteer folder is empty (make it with thor-twin import-nbdl)")
        raise FileFormatError(f"{folder}: no manifest.yaml — not a volunteer folder written by "
                              "thor-twin import-nbdl")
    try:
        manifest = yaml.safe_load(manifest_path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise FileFormatError(f"{manifest_path}: not valid YAML ({exc})") from None
    runs = manifest.get("runs") if isinstance(manifest, dict) else None
    if not runs:
        raise InputDataError(f"{manifest_path}: lists no runs")
    records = []
    for i, entry in enumerate(runs):
        bag = entry.get("bag") if isinstance(entry, dict) else None
        if not bag:
            raise FileFormatError(f"{manifest_path}: runs[{i}] names no bag")
        path = folder / str(bag)
        if not path.is_dir():
            raise FileFormatError(f"{manifest_path}: runs[{i}]: bag {path} is missing")
        rec = read_test_bag(path)
        rec.check_finite()
        records.append(rec)
    if len(records) < 2:
        raise InputDataError(f"{folder}: {len(records)} run; a family corridor needs at least 2")
    first = records[0]
    ref = {_key(c): c for c in first.codes}
    for rec in records[1:]:
        keys = {_key(c): c for c in rec.codes}
        if set(keys) != set(ref):
            parts = []
            if set(ref) - set(keys):
                parts.append("lacks " + ", ".join(sorted(ref[k] for k in set(ref) - set(keys))))
            if set(keys) - set(ref):
                parts.append("has " + ", ".join(sorted(keys[k] for k in set(keys) - set(ref)))
                             + f" that {first.name} lacks")
            raise ChannelError(f"{folder}: runs have different channel sets: {rec.name} {'; '.join(parts)} "
                               f"(compared with {first.name})")
    for rec in records:
        missing = [c for c in T1_INPUT if rec.find(c) is None]
        if missing:
            raise ChannelError(f"{folder}: run {rec.name} has no T1 input channel {', '.join(missing)} "
                               "(the twin's head-neck is driven by each run's own T1 motion x, z, rotation)")
    inputs = [first.find(c).code for c in T1_INPUT]
    return VolunteerFamily(folder, manifest, records, list(first.codes), inputs)


# ------------------------------------------------------------------------------- the twin
def simulate_twin(record: TestRecord, test: str | None = None, effects=None, params=None,
                  output_rate: float = TWIN_RATE_HZ):
    """The twin on the head-neck rig driven by ``record``'s T1 motion (SimulationResult). An NBDL
    run's T1 motion is filtered (:func:`thor_twin.io.nbdl.twin_input`, CFC
    :data:`thor_twin.io.nbdl.T1_INPUT_CFC`), so that the twin's T1 follows the torso, not the
    double-differentiated noise of the raw displacements nor the 30-80 Hz oscillation of the T1
    channels that the volunteers' heads do not carry (docs/NBDL_WORKED_EXAMPLE.md section 0d)."""
    from .io.nbdl import twin_input
    from .pulses import get_test
    from .solver import simulate

    spec = get_test(test or record.metadata.get("test") or DEFAULT_TEST)
    if spec.rig != "nbdl":
        raise ConfigError(f"test {spec.name} runs on rig {spec.rig!r}; biofidelity drives the head-neck "
                          "rig 'nbdl' with the volunteers' T1 motion")
    return simulate(spec, effects=effects, params=params, duration=record.duration_s, output_rate=output_rate,
                    input=twin_input(record))


# Axes a volunteer acceleration channel can be given in: "body" (the axes of the body it is fixed
# in, as a THOR accelerometer and the twin's channels) or "sled" (the laboratory / sled axes).
ACCEL_FRAMES = ("body", "sled")
# What a volunteer displacement channel is measured from besides the twin's own (the sled, "body"
# in twin_channel's terms): "t1", the T1 point (the NBDL head displacements, io.nbdl.HEAD_DISP_ORIGIN).
DISP_FRAMES = ("t1",)
FRAMES = ACCEL_FRAMES + DISP_FRAMES
# twin body whose angle turns a location's body-axes accelerometer into the sled axes
ACCEL_BODY = {"HEAD": "head"}
# the twin's T1 displacement channels (x, z): what a "t1" displacement is measured from
T1_DISP = {"X": "11SPIN0100THDSX0", "Z": "11SPIN0100THDSZ0"}


def reference_frame(record: TestRecord, code: str) -> str:
    """The axes ``record``'s channel ``code`` is given in: its ``accel_frames`` metadata
    (``thor-twin import-nbdl`` writes it), else for NBDL runs imported before it did, the NBDL
    head accelerations' frame (:data:`thor_twin.io.nbdl.HEAD_ACCEL_FRAME`), else ``"body"``.
    For a displacement channel: ``"t1"`` when it is measured from the T1 point (its
    ``displacement_origins`` metadata, or the NBDL head displacements of an older import,
    :data:`thor_twin.io.nbdl.HEAD_DISP_ORIGIN`), else ``"body"`` (as the twin reports it)."""
    key = _key(code)
    if ChannelCode.parse(code).dimension == "DS":
        origins = record.metadata.get("displacement_origins") or {}
        for c, origin in origins.items():
            if _key(c) == key:
                return "t1" if origin == "t1" else "body"
        if record.metadata.get("source") == "nbdl" and key in {_key(c) for c in NBDL_HEAD_DISP_CODES}:
            return "t1" if NBDL_HEAD_DISP_ORIGIN == "t1" else "body"
        return "body"
    frames = record.metadata.get("accel_frames") or {}
    for c, frame in frames.items():
        if _key(c) == key:
            if frame not in ACCEL_FRAMES:
                raise ConfigError(f"{record.name}: accel_frames[{c}] = {frame!r}; known {', '.join(ACCEL_FRAMES)}")
            return frame
    if record.metadata.get("source") == "nbdl" and key in {_key(c) for c in NBDL_HEAD_ACCEL_CODES}:
        return NBDL_HEAD_ACCEL_FRAME
    return "body"


def sled_axes_acceleration(sim, twin_code: str) -> np.ndarray:
    """The twin's body-axes accelerometer channel ``twin_code`` (ACX or ACZ, zeroed at t0, as a
    THOR's) as an accelerometer in the sled axes zeroed at t0 reads it (J211, m/s^2).

    With ``phi`` the body's angle in the sled frame (``sim.bodies``; x forward, z up) and ``s0``
    the specific force at t0 (at rest on the sled: minus the field, i.e. the sled acceleration
    minus gravity), the body-axes reading is ``m_b = R(phi)^T s - R(phi0)^T s0``, so
    ``s - s0 = R(phi) (m_b + R(phi0)^T s0) - s0``: the zero offset moves with the body (the 1 g
    of gravity turns with the head), which a plain rotation of the zeroed channels would miss."""
    from .units import G0

    c = ChannelCode.parse(twin_code)
    if c.dimension != "AC" or c.direction not in ("X", "Z"):
        raise ChannelError(f"{twin_code}: sled axes only for an x / z acceleration channel")
    body = ACCEL_BODY.get(c.main_location)
    stem = twin_code[:12]
    if body is None or body not in sim.bodies:
        raise ChannelError(f"{twin_code}: no twin body angle to turn it into the sled axes "
                           f"(known: {', '.join(ACCEL_BODY)})")
    if stem + "ACX0" not in sim.channels or stem + "ACZ0" not in sim.channels:
        raise ChannelError(f"{twin_code}: the twin lacks {stem}ACX0 / ACZ0")
    bx = np.asarray(sim.channels[stem + "ACX0"], dtype=np.float64)
    bz = -np.asarray(sim.channels[stem + "ACZ0"], dtype=np.float64)   # J211 z down -> z up
    phi = np.asarray(sim.bodies[body][:, 2], dtype=np.float64)
    if phi.shape != bx.shape:
        raise ChannelError(f"{twin_code}: body track {body} has {phi.size} samples, the channel {bx.size}")
    ax0 = float(sim.channels["10SLED000000ACX0"][0]) if "10SLED000000ACX0" in sim.channels else 0.0
    az0 = float(sim.channels["10SLED000000ACZ0"][0]) if "10SLED000000ACZ0" in sim.channels else 0.0
    s0x, s0z = ax0, G0 - az0                                          # z up
    c0, n0 = np.cos(phi[0]), np.sin(phi[0])
    fx, fz = bx + (c0 * s0x + n0 * s0z), bz + (c0 * s0z - n0 * s0x)   # + R(phi0)^T s0
    cp, sp = np.cos(phi), np.sin(phi)
    sx, sz = cp * fx - sp * fz - s0x, sp * fx + cp * fz - s0z         # R(phi) (...) - s0
    return sx if c.direction == "X" else -sz


def t1_relative_displacement(sim, twin_code: str) -> np.ndarray:
    """The twin's displacement channel ``twin_code`` (x or z, from t0, sled axes, J211) measured
    from its T1 point instead of the sled: ``DS - T1 DS``, i.e. (point - T1)(t) - (point - T1)(t0),
    as the NBDL head displacements are given (:data:`thor_twin.io.nbdl.HEAD_DISP_ORIGIN`)."""
    c = ChannelCode.parse(twin_code)
    if c.dimension != "DS" or c.direction not in T1_DISP:
        raise ChannelError(f"{twin_code}: a T1-relative displacement needs an x / z displacement channel")
    t1 = T1_DISP[c.direction]
    if twin_code not in sim.channels or t1 not in sim.channels:
        raise ChannelError(f"{twin_code}: the twin lacks {twin_code if twin_code not in sim.channels else t1}")
    return (np.asarray(sim.channels[twin_code], dtype=np.float64)
            - np.asarray(sim.channels[t1], dtype=np.float64))


def twin_channel(sim, code: str, t_grid: np.ndarray, channel_map=None, frame: str = "body"):
    """(values on ``t_grid``, twin code, CFC) of the twin channel matching ``code``: filtered with
    the channel map's CFC class at the twin's rate, then linearly interpolated. ``frame="sled"``
    turns a body-axes acceleration into the sled axes first (:func:`sled_axes_acceleration`), for
    a reference given in the sled axes (:func:`reference_frame`); ``frame="t1"`` gives a
    displacement channel measured from the twin's T1 point (:func:`t1_relative_displacement`)."""
    from .signals import cfc_filter

    if frame not in FRAMES:
        raise ConfigError(f"frame {frame!r}: known {', '.join(FRAMES)}")
    cmap = channel_map or load_channel_map()
    key = _key(code)
    hits = [c for c in sim.channels if _key(c) == key]
    if not hits:
        raise ChannelError(f"the twin has no channel matching {code} (rig {sim.metadata.get('rig')})")
    twin_code = hits[0]
    spec = cmap.get(twin_code) if twin_code in cmap else None
    cfc = spec.cfc if spec is not None else None
    if frame == "body":
        y = sim.channels[twin_code]
    elif frame == "t1":
        y = t1_relative_displacement(sim, twin_code)
    else:
        y = sled_axes_acceleration(sim, twin_code)
    if cfc:
        y = cfc_filter(y, float(sim.t[1] - sim.t[0]), cfc)
    t_twin = sim.t + float(sim.metadata.get("t0", 0.0))
    if t_grid[0] < t_twin[0] - 1e-9 or t_grid[-1] > t_twin[-1] + 1e-9:
        raise InputDataError(f"{code}: the corridor spans {t_grid[0]:.4f}..{t_grid[-1]:.4f} s, the twin "
                             f"{t_twin[0]:.4f}..{t_twin[-1]:.4f} s")
    return np.interp(t_grid, t_twin, y), twin_code, cfc


def input_frame_acceleration(record: TestRecord, location: str = "11SPIN0100", span_s: float = 0.005):
    """Acceleration of the frame the displacement channels are given in, along x, estimated as
    the measured accelerometer x minus the second derivative of the displacement x at the same
    site: ``a_frame ≈ ACX − d²DSX/dt²`` (second difference over ±``span_s``, which smooths like
    a short moving average; body rotation neglected, T1 rotates < 20° in these runs).

    Zero (within noise) when the displacements are inertial; the sled pulse when they are given
    relative to the sled. Returns (t, a_frame in m/s²) or None when the channels are absent."""
    acx = record.find(location + "HMACX0")
    dsx = record.find(location + "HMDSX0")
    if acx is None or dsx is None:
        return None
    h = max(1, int(round(span_s / record.dt)))
    x = np.pad(dsx.values, h, mode="edge")
    d2 = (x[2 * h:] - 2.0 * x[h:-h] + x[:-2 * h]) / (h * record.dt) ** 2
    return record.t.copy(), acx.values - d2


# ------------------------------------------------------------------------------- rating
@dataclass(kw_only=True)
class ChannelBiofidelity:
    code: str
    twin_code: str
    unit: str
    cfc: float | None
    corridor: object                      # thor_twin.rating.Corridor
    twin: np.ndarray = field(repr=False)  # (runs, grid) twin responses on the corridor grid
    iso18571: list = field(default_factory=list)     # ISO18571Result per twin run
    cora: list = field(default_factory=list)         # CORAResult per twin run
    biofidelity: list = field(default_factory=list)  # ISO 9790 rating (0/5/10) per twin run
    paired_iso18571: list = field(default_factory=list)  # float per run, against its own volunteer
    weight: float = 0.0
    frame: str = "body"   # axes the twin's channel was rated in (reference_frame)

    @property
    def iso18571_score(self) -> float:
        return float(np.mean([r.total for r in self.iso18571]))

    @property
    def cora_score(self) -> float:
        return float(np.mean([r.total for r in self.cora]))

    @property
    def biofidelity_score(self) -> float:
        return float(np.mean(self.biofidelity))

    def mean_components(self, results) -> dict:
        return {k: float(np.mean([r.components[k] for r in results])) for k in results[0].components}

    def to_dict(self) -> dict:
        from .rating.iso18571 import grade

        cor = self.corridor
        peak_i = int(np.argmax(np.abs(cor.average)))
        twin_mean = self.twin.mean(axis=0)
        peak_t = int(np.argmax(np.abs(twin_mean)))
        return {
            "twin_code": self.twin_code, "unit": self.unit, "twin_cfc": self.cfc, "weight": self.weight,
            "axes": self.frame,
            "iso18571": self.iso18571_score, "iso18571_grade": grade(self.iso18571_score),
            "iso18571_components": self.mean_components(self.iso18571),
            "cora": self.cora_score, "cora_components": self.mean_components(self.cora),
            "biofidelity": self.biofidelity_score,
            "inside_corridor_fraction": float(np.mean([self._inside(y) for y in self.twin])),
            "iso18571_runs": [float(r.total) for r in self.iso18571],
            "cora_runs": [float(r.total) for r in self.cora],
            "biofidelity_runs": [float(b) for b in self.biofidelity],
            "iso18571_paired": float(np.mean(self.paired_iso18571)),
            "iso18571_paired_runs": [float(v) for v in self.paired_iso18571],
            "peak_average": {"value": float(cor.average[peak_i]), "t_s": float(cor.t[peak_i])},
            "peak_twin_mean": {"value": float(twin_mean[peak_t]), "t_s": float(cor.t[peak_t])},
        }

    def _inside(self, y) -> float:
        c = self.corridor
        return float(np.mean((y >= c.lower) & (y <= c.upper)))


@dataclass(kw_only=True)
class BiofidelityResult:
    """The twin against a volunteer family: per-channel and total scores."""

    test: str
    folder: str
    runs: list
    channels: dict        # volunteer code -> ChannelBiofidelity
    k: float
    twin_metadata: dict
    volunteers: object = field(repr=False, default=None)   # VolunteerFamily
    frame_check: dict = field(default_factory=dict)
    synthetic: bool = False   # some volunteer run says metadata synthetic: true
    corridor_method: dict = field(default_factory=dict)   # corridor_choice(): name, why, ...

    @property
    def iso18571_total(self) -> float:
        return float(sum(c.weight * c.iso18571_score for c in self.channels.values()))

    @property
    def cora_total(self) -> float:
        return float(sum(c.weight * c.cora_score for c in self.channels.values()))

    @property
    def biofidelity_rating(self) -> float:
        return float(sum(c.weight * c.biofidelity_score for c in self.channels.values()))

    @property
    def paired_iso18571_total(self) -> float:
        return float(sum(c.weight * np.mean(c.paired_iso18571) for c in self.channels.values()))

    def to_json(self) -> dict:
        from .rating.corridors import ACCEPTABLE, BIOFIDELITY_CLASSES
        from .rating.iso18571 import grade

        rating = self.biofidelity_rating
        cls = next(name for limit, name in BIOFIDELITY_CLASSES if rating > limit)
        return {
            "test": self.test, "volunteers": self.folder, "runs": list(self.runs),
            "synthetic": bool(self.synthetic),
            "iso18571_total": self.iso18571_total, "iso18571_grade": grade(self.iso18571_total),
            "cora_total": self.cora_total,
            "biofidelity_rating": rating, "biofidelity_class": cls,
            "biofidelity_acceptable": rating >= ACCEPTABLE,
            "iso18571_paired_total": self.paired_iso18571_total,
            "corridor_method": self.corridor_method,
            "channels": {code: c.to_dict() for code, c in self.channels.items()},
            "method": {
                "corridor": f"characteristic_corridor (method {self.corridor_method.get('name')!r}), "
                            f"k = {self.k} SD, of the volunteers' curves as distributed",
                "twin": f"each run's own T1 motion prescribed on rig nbdl, output {TWIN_RATE_HZ} Hz, "
                        "filtered per channel-map CFC, interpolated onto the corridor grid",
                "scores": "ISO/TS 18571 and CORA of each twin run against the characteristic average "
                          "(CORA with the family SD as reference_std); ISO 9790 style rating against "
                          "the corridor (10 inside, 5 inside twice the width, 0 otherwise); channel "
                          "score = mean over runs; totals = equal-weight mean over channels",
                "paired": "ISO/TS 18571 of each twin run against the volunteer run that drove it",
            },
            "twin": self.twin_metadata,
            "input_frame_check": self.frame_check,
        }


def _default_channels(family: VolunteerFamily) -> list[str]:
    inputs = {_key(c) for c in family.input_codes}
    codes = [c for c in family.codes if ChannelCode.parse(c).main_location == HEAD_REGION
             and _key(c) not in inputs]
    if not codes:
        raise ChannelError(f"{family.folder}: the volunteers have no head channel to rate")
    return codes


def _choose(family: VolunteerFamily, channels) -> list[str]:
    if not channels:
        return _default_channels(family)
    inputs = {_key(c) for c in family.input_codes}
    out = []
    for c in channels:
        ch = family.records[0].find(c)
        if ch is None:
            raise ChannelError(f"channel {c} is not among the volunteers' channels ({', '.join(family.codes)})")
        if _key(c) in inputs:
            raise ChannelError(f"channel {c} is the T1 input that drives the twin; rating it measures nothing")
        out.append(ch.code)
    return out


def _frame_check(family: VolunteerFamily) -> dict:
    """Peak and pulse-window mean of the estimated frame acceleration of the T1 displacements."""
    from .units import G0

    peaks, means = [], []
    for rec in family.records:
        est = input_frame_acceleration(rec)
        if est is None:
            return {}
        t, a = est
        sel = (t >= 0.08) & (t <= 0.18)
        peaks.append(float(a[np.argmax(np.abs(a))] / G0))
        means.append(float(a[sel].mean() / G0) if sel.any() else float("nan"))
    return {"what": "T1 ACX - d2(T1 DSX)/dt2 (g): the acceleration of the frame the T1 displacements "
                    "are given in (0 if inertial; the sled pulse if sled-relative)",
            "mean_80_180ms_g": means, "peak_g": peaks,
            "family_mean_80_180ms_g": float(np.mean(means))}


def corridor_choice(family: VolunteerFamily, method: str | None = None) -> dict:
    """The corridor method for ``family`` and why: ``method`` when the caller names one, else
    :data:`CORRIDOR_METHOD`; the reason says whether the runs share one time base."""
    from .errors import UnknownNameError
    from .rating.corridors import CORRIDOR_METHODS

    name = CORRIDOR_METHOD if method is None else method
    if name not in CORRIDOR_METHODS:
        raise UnknownNameError(f"unknown corridor method {name!r}; known: {', '.join(CORRIDOR_METHODS)}")
    t0 = family.records[0].t
    shared = all(r.t.shape == t0.shape and np.array_equal(r.t, t0) for r in family.records)
    base = (f"the {len(family.records)} runs share one time base ({t0.size} samples at {1 / family.records[0].dt:g} Hz)"
            if shared else "the runs do not share one time base (point-wise interpolates them onto the span "
                           "they all cover)")
    return {"name": name, "chosen_by": "default" if method is None else "caller",
            "why": CORRIDOR_REASONS[name], "time_base": base, "shared_time_base": bool(shared)}


def rate_biofidelity(volunteers, channels=None, k: float = CORRIDOR_K, effects=None, params=None,
                     test: str | None = None, progress_desc: str = "biofidelity",
                     corridor_method: str | None = None) -> BiofidelityResult:
    """Drive the twin with each volunteer run's T1 motion and rate it against the family.

    ``volunteers``: a folder from ``thor-twin import-nbdl`` or a :class:`VolunteerFamily`;
    ``channels``: volunteer codes to rate (default: the head channels); ``k``: corridor width in
    standard deviations; ``corridor_method``: ``"point-wise"`` (default) or ``"arc-length"``
    (:data:`thor_twin.rating.corridors.CORRIDOR_METHODS`)."""
    from .progress import progress
    from .rating import biofidelity as iso9790
    from .rating import characteristic_corridor, cora, iso18571
    from .rating.totals import resolve_weights

    family = volunteers if isinstance(volunteers, VolunteerFamily) else load_volunteers(volunteers)
    if not (isinstance(k, (int, float)) and k > 0):
        raise InputDataError(f"corridor width k = {k!r} SD must be > 0")
    codes = _choose(family, channels)
    choice = corridor_choice(family, corridor_method)
    weights = resolve_weights(codes, "equal")
    cmap = load_channel_map()
    sims = [simulate_twin(r, test=test, effects=effects, params=params)
            for r in progress(family.records, total=len(family.records), desc=progress_desc)]
    out = {}
    for code in codes:
        curves = [(r.t, r.find(code).values) for r in family.records]
        cor = characteristic_corridor(curves, k=k, method=choice["name"])
        sd = cor.sd_on_grid()
        twin_rows = []
        cb = None
        frame = reference_frame(family.records[0], code)
        for rec, sim in zip(family.records, sims):
            if reference_frame(rec, code) != frame:
                raise ConfigError(f"{code}: run {rec.name} is in the {reference_frame(rec, code)} axes, "
                                  f"{family.records[0].name} in the {frame} axes")
            y, twin_code, cfc = twin_channel(sim, code, cor.t, cmap, frame=frame)
            twin_rows.append(y)
            if cb is None:
                cb = ChannelBiofidelity(code=code, twin_code=twin_code, unit=family.records[0].find(code).unit,
                                        cfc=cfc, corridor=cor, twin=np.empty(0), weight=weights[code],
                                        frame=frame)
            cb.iso18571.append(iso18571(cor.t, cor.average, y, name=code))
            cb.cora.append(cora(cor.t, cor.average, y, reference_std=sd, name=code))
            own, _, _ = twin_channel(sim, code, rec.t, cmap, frame=frame)
            cb.paired_iso18571.append(float(iso18571(rec.t, rec.find(code).values, own, name=code).total))
        cb.twin = np.array(twin_rows)
        out[code] = cb
    # ISO 9790 rating per twin run over all channels at once (weights equal)
    for i in range(len(sims)):
        res = iso9790({c: out[c].corridor for c in codes},
                      {c: (out[c].corridor.t, out[c].twin[i]) for c in codes}, weights=weights)
        for c in codes:
            out[c].biofidelity.append(res.channels[c].rating)
    meta = sims[0].metadata
    twin_meta = {"test": meta.get("test"), "rig": meta.get("rig"), "model": meta.get("model"),
                 "effects": meta.get("effects"), "params": meta.get("params"),
                 "output_rate_hz": meta.get("output_rate_hz"),
                 "config_hash": [s.metadata.get("config_hash") for s in sims],
                 "energy_balance_error_max": float(max(s.energy_balance_error for s in sims))}
    return BiofidelityResult(test=family.test, folder=str(family.folder), runs=family.names, channels=out,
                             k=float(k), twin_metadata=twin_meta, volunteers=family,
                             frame_check=_frame_check(family),
                             synthetic=any(bool(r.metadata.get("synthetic")) for r in family.records),
                             corridor_method=choice)


# ------------------------------------------------------------------------------- outputs
def write_json(result: BiofidelityResult, path, overwrite: bool = False) -> Path:
    from .io.atomic import atomic_file
    from .io.bag import json_default

    with atomic_file(path, overwrite=overwrite) as fh:
        json.dump(result.to_json(), fh, indent=2, default=json_default)
    return Path(path)
