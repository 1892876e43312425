"""simulate / SolverSession / simulate_many: the public face of the solver."""
from __future__ import annotations

import copy
import hashlib
import json
import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..channels import ChannelCode
from ..errors import (ConfigError, InputDataError, InstabilityError, SimulationError,
                      UnknownNameError, did_you_mean)
from ..pulses import MAX_PEAK_G, SLED_X, SLED_Z, TestSpec, get_test, sled_input
from ..units import G0
from . import assemble
from .effects import EFFECTS, SENSOR_LAYER, resolve_effects
from .kernels import integrator as integ
from .kernels.static import chord_solve, static_solve
from .model import load_model, shared_model
from .outputs import (ROTATION_SIGN, body_tracks, channel_units, channels_from_history,
                      new_reference, produced_codes)
from .timestep import stable_time_step

# the nbdl rig's input, the T1 motion: match keys (any object type and filter class) and the
# codes the twin reports them under
T1_INPUT = ("11SPIN0100??DSX?", "11SPIN0100??DSZ?", "11SPIN0100??ANY?")
T1_CODES = tuple(key[:10] + "TH" + key[12:15] + "0" for key in T1_INPUT)
# the lab's nuisance (lab=True), all assumed - calibrate: part-to-part scatter of a physical
# dummy (relative standard deviation), posture set-up scatter (deg) and trigger jitter (s)
LAB_SCATTER = {"neck.puck_stiffness_scale": 0.03, "oc_joint.stiffness_scale": 0.03,
               "pelvis_flesh.qs_scale": 0.05, "thigh_flesh.qs_scale": 0.05,
               "ufj.loading_scale": 0.03, "lfj.loading_scale": 0.03,
               "harness.webbing_stiffness": 0.03, "back_contact.stiffness": 0.05,
               "chest.damping": 0.05, "neck.cable_friction": 0.05}
LAB_POSTURE_SD_DEG = {"head_pitch_deg": 1.0, "thorax_pitch_deg": 0.5}
LAB_TRIGGER_SD_S = 1.0e-4
DT_SAFETY = 0.5          # default time step = DT_SAFETY x the stable limit, or smaller
STATIC_TOL_N = 1e-3
CHORD_MAX_ITER = 60   # chord iterations of a warm-started seating solve before a full solve


@dataclass
class SimulationResult:
    """One simulated test: time base, channels (code -> values, raw, SI, J211), energy
    histories and the relative energy balance error, metadata, body tracks and geometry."""

    t: np.ndarray
    channels: dict
    units: dict
    energy: dict
    energy_balance_error: float
    metadata: dict
    bodies: dict = field(default_factory=dict)
    geometry: dict = field(default_factory=dict)
    truth: dict | None = None
    # the drawing is described on first use (``geometry``): a callable that gives it, or None
    _describe: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        if self._describe is not None:
            # ``geometry`` becomes the lazily described drawing (describe takes 10-45 ms per
            # assembly, more than a run; campaigns never draw)
            self.__dict__.pop("geometry", None)

    def __getattr__(self, name):
        if name == "geometry":
            describe = self.__dict__.get("_describe")
            geo = describe() if describe is not None else {}
            self.__dict__["geometry"] = geo
            self.__dict__["_describe"] = None
            return geo
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __getstate__(self):
        state = dict(self.__dict__)
        if "geometry" not in state:
            state["geometry"] = self.geometry
        state["_describe"] = None
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)

    def to_record(self, name: str | None = None):
        from ..testdata import TestRecord

        rec = TestRecord(name or self.metadata.get("test", "twin"), self.t.copy(),
                         metadata=copy.deepcopy(self.metadata))
        for code, values in self.channels.items():
            rec.add(code, values, self.units[code])
        return rec

    def peaks(self) -> dict:
        return {c: float(v[np.argmax(np.abs(v))]) for c, v in self.channels.items()}


# ------------------------------------------------------------------ preparation (cached)
def _posture(spec: TestSpec) -> dict:
    p = dict(spec.posture or {})
    return {"head_pitch_deg": float(p.get("head_pitch_deg", 0.0)),
            "thorax_pitch_deg": float(p.get("thorax_pitch_deg", 0.0))}


def _freeze(d):
    return json.dumps(d, sort_keys=True, default=str)


_MODEL_KEYS: dict = {}


def _model_key(model) -> str:
    """config_hash of the shared (never changed) model, kept per model object: hashing the whole
    model file's parts was a millisecond of every session."""
    hit = _MODEL_KEYS.get(id(model))
    if hit is None or hit[0] is not model:
        hit = _MODEL_KEYS[id(model)] = (model, model.config_hash())
    return hit[1]


def _wanted_channels(asm, channels):
    """``channels=`` of simulate / SolverSession: None (all) or the set of codes asked for, each
    one that this rig produces (UnknownNameError otherwise)."""
    if channels is None:
        return None
    if isinstance(channels, str):
        channels = [channels]
    produced = produced_codes(asm, (SLED_X, SLED_Z))
    known = set(produced)
    want = set()
    for code in channels:
        if code not in known:
            raise UnknownNameError(f"channels: the {asm.rig} rig produces no channel {code!r}"
                                   f"{did_you_mean(str(code), produced)}")
        want.add(code)
    if not want:
        raise ConfigError("channels: an empty selection (None gives every channel)")
    return want


@lru_cache(maxsize=32)
def _prepared(model_key: str, rig: str, posture_s: str, seat_s: str, pretension: float,
              effects_s: str, params_s: str, warm: bool = False):
    """Assembly + static seating solve + stable step for one configuration (cached). ``warm``:
    a configuration with parameters starts its seating solve from the nominal configuration's
    seated state (see :func:`simulate`, ``warm_start``)."""
    params = json.loads(params_s)
    # the builder changes the model it is given: a private copy (with_params copies)
    model = shared_model().with_params(params) if params else load_model()
    effects = json.loads(effects_s)
    asm = assemble.build(model, rig, json.loads(posture_s), json.loads(seat_s), pretension, effects)
    t = asm.tables
    belt_i, belt_f = t[31], t[32]
    tighten = [i for i, m in enumerate(asm.families["belt"].meta) if "cable" not in m]
    for i, m in enumerate(asm.families["belt"].meta):
        if "cable" in m:   # neck cables: springs at their preload in the design posture
            belt_f[i, 0] = belt_f[i, 0] - _curve_inverse(asm, belt_i[i, 0], belt_f[i, 7])
    for i in tighten:
        belt_i[i, 2] = 1   # static solve: straps pull with their pretension
    q = asm.q0.copy()
    gx, gz = asm.gravity
    dofs = np.argwhere(asm.static_dof_mask).astype(np.int64)
    jac = np.zeros((len(dofs), len(dofs)))
    it = -1
    if params and warm:
        # warm start: the nominal configuration's seating displacement from its design posture
        # (same rig, posture, seat and effects), solved with the nominal's last Jacobian (chord
        # iterations, one force evaluation each); a full solve from there if that stalls
        nominal = _prepared(model_key, rig, posture_s, seat_s, pretension, effects_s, "{}")
        if nominal.q0.shape == q.shape and nominal.static_jacobian.shape == jac.shape:
            q = q + (nominal.q_static - nominal.q0)
            it, res = chord_solve(q, asm.inv_mass, asm.kind, t, gx, gz, dofs, STATIC_TOL_N,
                                  CHORD_MAX_ITER, nominal.static_jacobian)
            if res <= STATIC_TOL_N:
                jac = nominal.static_jacobian
            else:
                it = -1
    if it < 0:
        it, res = static_solve(q, asm.inv_mass, asm.kind, t, gx, gz, dofs, STATIC_TOL_N, 400, jac)
    if not (res <= max(STATIC_TOL_N * 100, 1e-2)):
        raise SimulationError(f"static seating solve did not converge for rig {rig} "
                              f"(max residual {res:.3g} N after {it} iterations)")
    # straps: after seating they hold the pretension (or hang slack)
    for i in tighten:
        length = _belt_length(asm, q, i)
        k = belt_f[i, 1]
        pre = asm.belt_pretension[i]
        slack = asm.belt_slack[i]
        belt_f[i, 0] = length + slack if slack > 0 else length - pre / k
        belt_i[i, 2] = 0
    asm.q_static = q
    asm.static_jacobian = jac
    asm.static_iterations = it
    asm.static_residual = res
    dt_crit, limiting = stable_time_step(asm)
    asm.dt_crit = dt_crit
    asm.dt_limiting = limiting
    asm.model = model
    asm.model_hash = model.config_hash()
    return asm


def _curve_inverse(asm, cid, y):
    if y <= 0 or cid < 0:
        return 0.0
    cx, cy, cs = asm.tables[0], asm.tables[1], asm.tables[3]
    return float(np.interp(y, cy[cs[cid]:cs[cid + 1]], cx[cs[cid]:cs[cid + 1]]))


def _belt_length(asm, q, i):
    t = asm.tables
    start, body, local = t[35], t[36], t[37]
    pts = []
    for j in range(start[i], start[i + 1]):
        b = body[j]
        c, s = math.cos(q[b, 2]), math.sin(q[b, 2])
        lx, lz = local[j]
        pts.append((q[b, 0] + c * lx - s * lz, q[b, 1] + s * lx + c * lz))
    return sum(math.dist(pts[k], pts[k + 1]) for k in range(len(pts) - 1))


def _fresh_tables(tables):
    return tuple(np.array(a, copy=True) for a in tables)


def _lab_draws(seed, model):
    rng = np.random.default_rng([int(seed), 7])
    params = {}
    for name, sd in LAB_SCATTER.items():
        spec = model.specs[name]
        params[name] = float(np.clip(model.value(name) * (1.0 + sd * rng.standard_normal()),
                                     spec.lo, spec.hi))
    posture = {k: float(sd * rng.standard_normal()) for k, sd in LAB_POSTURE_SD_DEG.items()}
    trigger = float(LAB_TRIGGER_SD_S * rng.standard_normal())
    return params, posture, trigger


# ------------------------------------------------------------------ the session
class SolverSession:
    """A test advanced block by block (the ROS solver node). ``step(block)`` takes the rig input
    of 1..N output samples ({code: values}: the sled channels, or for the nbdl rig the T1
    motion) and returns the channels (sensor truth) of those samples; ``finish()`` returns the
    whole SimulationResult (sensor layer applied when lab / sensor effects are on)."""

    def __init__(self, test, effects=None, params=None, lab=False, seed=None, output_rate=10_000,
                 dt=None, channels=None, warm_start=False):
        self.spec = get_test(test)
        if not (isinstance(output_rate, (int, float)) and 100 <= output_rate <= 1e6):
            raise ConfigError(f"output_rate {output_rate!r} Hz outside 100 .. 1e6")
        self.output_rate = float(output_rate)
        self.lab = bool(lab)
        self.seed = seed
        if self.lab and seed is None:
            raise ConfigError("lab=True needs a seed (the lab's nuisance is drawn from it)")
        self.effects = resolve_effects(effects, seed)
        model_effects = {k: v for k, v in self.effects.items() if EFFECTS[k].layer == "model"}
        base = shared_model()
        user_params = dict(params or {})
        base.checked_params(user_params)  # validate names and ranges first
        posture = _posture(self.spec)
        self.trigger_s = 0.0
        lab_params = {}
        if self.lab:
            lab_params, dpost, self.trigger_s = _lab_draws(seed, base)
            for k, v in dpost.items():
                posture[k] += v
            for k in user_params:
                lab_params.pop(k, None)
        all_params = {**lab_params, **user_params}
        if "seat_cushion" in model_effects and model_effects["seat_cushion"]["thickness"] <= 0:
            model_effects.pop("seat_cushion")
        self.params = all_params
        self.model_effects = model_effects
        self.warm_start = bool(warm_start)
        self.asm = _prepared(_model_key(base), self.spec.rig, _freeze(posture),
                             _freeze(dict(self.spec.seat or {})),
                             float(self.spec.harness_pretension_n), _freeze(model_effects),
                             _freeze(all_params), self.warm_start and bool(all_params))
        asm = self.asm
        self.want = _wanted_channels(asm, channels)
        self.posture = posture
        rate = self.output_rate
        if dt is None:
            n_sub = max(1, math.ceil(1.0 / (rate * DT_SAFETY * asm.dt_crit)))
            self.dt = 1.0 / (rate * n_sub)
        else:
            dt = float(dt)
            if not (dt > 0):
                raise SimulationError(f"time step {dt!r} s must be > 0")
            if dt > asm.dt_crit:
                raise SimulationError(f"time step {dt:.3g} s is above the stability limit "
                                      f"{asm.dt_crit:.3g} s set by {asm.dt_limiting}")
            n_sub = round(1.0 / (rate * dt))
            if n_sub < 1 or abs(n_sub * dt * rate - 1.0) > 1e-9:
                raise SimulationError(f"time step {dt:.6g} s must divide the output interval "
                                      f"{1.0 / rate:.6g} s into whole steps")
            self.dt = dt
        self.n_sub = int(n_sub)
        self.tables = _fresh_tables(asm.tables)
        self.q = asm.q_static.copy()
        self.v = np.zeros_like(self.q)
        self.f = np.zeros_like(self.q)
        self.fprev = np.zeros_like(self.q)
        self.energy = np.zeros(4)
        self.status = np.zeros(5, dtype=np.int64)
        self.first_step = np.array([True])
        self.k = 0
        self._blocks = []
        self._last_field = None
        self._last_presc = None
        self._ref = None
        self._geometry = None
        self._nbdl_sled = []     # sled channels given to the nbdl rig (frame acceleration)

    # -- rig input -> field and prescribed motion
    def _input_arrays(self, block: dict, n: int):
        asm = self.asm
        for code, v in block.items():
            v = np.asarray(v, dtype=np.float64)
            if v.shape != (n,):
                raise InputDataError(f"input channel {code}: {v.size} samples, expected {n}")
            if not np.all(np.isfinite(v)):
                i = int(np.argmax(~np.isfinite(v)))
                raise InputDataError(f"input channel {code} has NaN/Inf at sample {self.k + i}")
        gx, gz = asm.gravity
        presc = np.zeros((n, len(asm.presc_idx), 3))
        if asm.rig == "nbdl":
            keys = {}
            for c in block:
                keys.setdefault(ChannelCode.parse(c).match_key, c)
            vals = []
            for key in T1_INPUT:
                if key not in keys:
                    raise InputDataError(f"nbdl rig: the input lacks the T1 channel {key} "
                                         f"(has {', '.join(sorted(block)) or 'nothing'})")
                vals.append(np.asarray(block[keys[key]], dtype=np.float64))
            # the T1 point (photo target) follows the given x, z; the body turns about it
            tb = asm.presc_idx[0]
            x0, z0, a0 = asm.q_static[tb]
            lx, lz = asm.local(tb, asm.points["t1_accel"])
            phi = a0 + vals[2] / ROTATION_SIGN
            t1x = x0 + math.cos(a0) * lx - math.sin(a0) * lz
            t1z = z0 + math.sin(a0) * lx + math.cos(a0) * lz
            presc[:, 0, 0] = t1x + vals[0] - (np.cos(phi) * lx - np.sin(phi) * lz)
            presc[:, 0, 1] = t1z - vals[1] - (np.sin(phi) * lx + np.cos(phi) * lz)
            presc[:, 0, 2] = phi
            for code in (SLED_X, SLED_Z):
                if code in block and code not in self._nbdl_sled:
                    self._nbdl_sled.append(code)
        # sled (frame) acceleration -> pseudo-force field. On the nbdl rig the T1 motion is then
        # relative to the sled (volunteer photo targets); without sled channels it is taken as
        # inertial (zero sled acceleration), as before.
        sled = {}
        for code in (SLED_X, SLED_Z):
            v = block.get(code)
            sled[code] = np.zeros(n) if v is None else np.asarray(v, dtype=np.float64)
        (cx_, sx), (cz_, sz) = asm.input_axes[SLED_X], asm.input_axes[SLED_Z]
        comp = [np.zeros(n), np.zeros(n)]
        comp[cx_] = comp[cx_] + sx * sled[SLED_X]
        comp[cz_] = comp[cz_] + sz * sled[SLED_Z]
        ax, az = comp
        peak = np.max(np.abs(np.concatenate([ax, az])))
        if peak > MAX_PEAK_G * G0:
            raise SimulationError(f"sled input peaks at {peak / G0:.0f} g: absurd (> {MAX_PEAK_G:.0f} g)")
        if asm.rig == "nbdl" and np.max(np.abs(presc[:, 0, :2] - asm.q_static[asm.presc_idx[0], :2])) > 2.0:
            raise SimulationError("nbdl rig: prescribed T1 displacement above 2 m is absurd")
        return gx - ax, gz - az, presc, sled

    def _block_input(self, block: dict):
        """The checked rig input of a block: (field x, field z, prescribed, sled channels, n)."""
        if not block:
            raise InputDataError("step: empty input block")
        n = len(next(iter(block.values())))
        if n < 1:
            raise InputDataError("step: an input block needs at least one sample")
        fx, fz, presc, sled = self._input_arrays(block, n)
        return fx, fz, presc, sled, n

    def step(self, block: dict) -> dict:
        """Advance by the samples of ``block`` and return their channels (truth)."""
        fx, fz, presc, sled, n = self._block_input(block)
        asm = self.asm
        nb = self.q.shape[0]
        # one history buffer per block; when continuing a stream its row 0 stands for the
        # previous sample (the kernel writes rows k0.. only), so ``hq`` is a view from row ``off``
        off = 0 if self.k == 0 else 1
        hq_all = np.empty((n + off, nb, 3))
        hv_all = np.empty_like(hq_all)
        ha_all = np.empty_like(hq_all)
        ho_all = np.empty((n + off, asm.n_elements, 6))
        he_all = np.empty((n + off, 5))
        hq, hv, ha, ho, he = hq_all[off:], hv_all[off:], ha_all[off:], ho_all[off:], he_all[off:]
        start = 0
        if self.k == 0:
            if len(asm.presc_idx):
                self.q[asm.presc_idx] = presc[0]
            ok = integ.initialize(self.q, self.v, self.f, asm.inv_mass, asm.kind, self.tables,
                                  self.dt, self.energy, fx[0], fz[0], self.status, hq, hv, ha, ho, he)
            if not ok:
                self._raise(0)
            start = 1
        if n > start:
            # field / prescribed arrays with the previous sample prepended (interpolation)
            if off:
                fxa = np.concatenate([[self._last_field[0]], fx])
                fza = np.concatenate([[self._last_field[1]], fz])
                pa = np.concatenate([self._last_presc[None], presc])
            else:
                fxa, fza, pa = fx, fz, presc
            done = integ.advance(self.q, self.v, self.f, asm.inv_mass, asm.kind, self.tables, self.dt,
                                 self.n_sub, self.energy, self.fprev, fxa, fza, asm.presc_idx, pa,
                                 1, self.first_step, self.status, hq_all, hv_all, ha_all, ho_all,
                                 he_all)
            if done < n + off - 1:
                self._raise(self.k + start + done)
        return self._collect(fx, fz, presc, sled, hq, hv, ha, ho, he)

    def _collect(self, fx, fz, presc, sled, hq, hv, ha, ho, he) -> dict:
        """Channels of an integrated block (histories ``hq`` .. ``he``); the session moves on."""
        asm = self.asm
        n = hq.shape[0]
        self._last_field = (fx[-1], fz[-1])
        self._last_presc = presc[-1].copy()
        if self._ref is None:
            self._ref = new_reference(hq)
        ch = channels_from_history(asm, hq, hv, ha, ho, (fx, fz), sled, 1.0 / self.output_rate,
                                   self._ref, self.want)
        self._blocks.append((ch, hq, he))
        self.k += n
        return ch

    def _raise(self, k):
        fam_code, idx = int(self.status[1]), int(self.status[2])
        t = (k - 1 + (self.status[4] + 1) / self.n_sub) / self.output_rate if k > 0 else 0.0
        if fam_code == 8:
            what = f"body {self.asm.body_names[idx]} diverged"
        elif integ.FAMILIES[fam_code] == "mesh" and not (self.tables[43][idx, 2] > 0.0):
            what = (f"mesh element {self.asm.families['mesh'].names[idx]} inverted (det F = "
                    f"{self.tables[43][idx, 2]:.3g})")
        else:
            fam = integ.FAMILIES[fam_code]
            what = f"{fam} element {self.asm.families[fam].names[idx]} gave a non-finite force"
        raise InstabilityError(f"test {self.spec.name}: {what} at t = {t:.6f} s "
                               f"(time step {self.dt:.3g} s, stable limit {self.asm.dt_crit:.3g} s "
                               f"set by {self.asm.dt_limiting})")

    def finish(self) -> SimulationResult:
        if not self._blocks:
            raise SimulationError("finish: no samples were simulated")
        asm = self.asm
        channels = {c: np.concatenate([b[0][c] for b in self._blocks]) for c in self._blocks[0][0]}
        hq = np.concatenate([b[1] for b in self._blocks])
        he = np.concatenate([b[2] for b in self._blocks])
        n = hq.shape[0]
        t = np.arange(n) / self.output_rate
        ke, e_int, e_damp, e_con, w_ext = (he[:, i] for i in range(5))
        residual = (ke - ke[0]) + e_int + e_damp + e_con - w_ext
        scale = max(np.max(np.abs(w_ext)), np.max(ke), np.max(np.abs(e_int) + e_damp + np.abs(e_con)),
                    1e-12)
        err = float(np.max(np.abs(residual)) / scale)
        units = channel_units(asm, channels)
        truth = None
        synthetic = self.lab or bool(self.effects)
        sensor_fx = {k: v for k, v in self.effects.items() if k in SENSOR_LAYER}
        if self.lab or sensor_fx:
            from ..instrumentation import SensorConfig, instrument

            cfg = SensorConfig.lab(self.seed) if self.lab else SensorConfig.ideal()
            cfg = cfg.with_effects(sensor_fx)
            truth = channels
            channels = instrument(t, channels, cfg)
        spec_dict = self.spec.to_dict()
        meta = {
            "test": self.spec.name, "rig": self.spec.rig, "source": "lab" if self.lab else "twin",
            "synthetic": synthetic, "effects": self.effects, "params": self.params,
            "seed": self.seed, "config_hash": self.config_hash(spec_dict),
            "input_channels": [c for c in channels if c.startswith("10SLED")] if asm.rig != "nbdl"
            else list(T1_CODES) + self._nbdl_sled,
            "test_spec": spec_dict, "output_rate_hz": self.output_rate,
            "dt_s": self.dt, "dt_stable_s": asm.dt_crit, "dt_limiting_element": asm.dt_limiting,
            "posture": self.posture, "trigger_offset_s": self.trigger_s,
            "static_residual_n": float(asm.static_residual),
            "model": "thor50m", "energy_balance_error": err,
        }
        return SimulationResult(
            t=t, channels=channels, units=units,
            energy={"kinetic": ke, "internal": e_int, "damping": e_damp, "contact": e_con,
                    "external_work": w_ext, "balance_residual": residual},
            energy_balance_error=err, metadata=meta, bodies=body_tracks(asm, hq),
            truth=truth, _describe=self.geometry)

    def config_hash(self, spec_dict: dict | None = None) -> str:
        blob = _freeze({"model": self.asm.model_hash,
                        "test": self.spec.to_dict() if spec_dict is None else spec_dict,
                        "effects": self.effects, "params": self.params, "lab": self.lab,
                        "seed": self.seed, "rate": self.output_rate, "dt": self.dt})
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    def last_block_tracks(self) -> dict:
        """Body tracks ``{body: (samples, 3) x, z, theta}`` of the block the last ``step`` solved
        (what the solver node draws as markers); empty before the first step."""
        if not self._blocks:
            return {}
        return body_tracks(self.asm, self._blocks[-1][1])

    def geometry(self) -> dict:
        from .geometry import describe

        if self._geometry is None:
            # the drawing depends on the assembly only: described once per assembly (a dict that
            # every result of it shares, for reading)
            geo = getattr(self.asm, "geometry_description", None)
            if geo is None:
                geo = self.asm.geometry_description = describe(self.asm)
            self._geometry = geo
        return self._geometry


# ------------------------------------------------------------------ public functions
def _input_block(spec: TestSpec, t: np.ndarray, input, rate: float, trigger_s: float):
    """The rig input on the output time base: nominal pulse, or resampled from ``input``."""
    if input is None:
        if spec.rig == "nbdl":
            raise ConfigError(f"test {spec.name}: the nbdl rig needs input= with the T1 motion "
                              "(a volunteer TestRecord, thor-twin import-nbdl)")
        _, ch = sled_input(spec, rate, t=t - trigger_s)
        return ch
    if hasattr(input, "channels"):
        t_in = input.t
        data = {c: ch.values for c, ch in input.channels.items()}
    elif isinstance(input, dict):
        if "t" not in input:
            raise InputDataError("input mapping needs a 't' time base")
        t_in = np.asarray(input["t"], dtype=np.float64)
        data = {c: np.asarray(v, dtype=np.float64) for c, v in input.items() if c != "t"}
    else:
        raise InputDataError(f"input must be a TestRecord or a mapping, got {type(input).__name__}")
    if t_in.ndim != 1 or t_in.size < 2 or np.any(np.diff(t_in) <= 0):
        raise InputDataError("input time base must increase strictly")
    for c, v in data.items():
        if v.shape != t_in.shape:
            raise InputDataError(f"input channel {c}: {v.size} samples, time base has {t_in.size}")
        if not np.all(np.isfinite(v)):
            i = int(np.argmax(~np.isfinite(v)))
            raise InputDataError(f"input channel {c} has NaN/Inf at sample {i} (t = {t_in[i]:.6f} s)")
    keys = {ChannelCode.parse(c).match_key: c for c in data}
    out = {}
    te = t - trigger_s
    if spec.rig == "nbdl":
        from scipy.interpolate import CubicSpline

        for key, code in zip(T1_INPUT, T1_CODES):
            src = keys.get(key)
            if src is None:
                raise InputDataError(f"nbdl rig: the input lacks the T1 channel {key} "
                                     f"(has {', '.join(sorted(data))})")
            y = CubicSpline(t_in, data[src])(np.clip(te, t_in[0], t_in[-1]))
            y[te > t_in[-1]] = data[src][-1]
            out[code] = y
        # optional sled (frame) acceleration: the T1 motion is then relative to the sled
        for code in (SLED_X, SLED_Z):
            src = keys.get(ChannelCode.parse(code).match_key)
            if src is not None:
                out[code] = np.interp(te, t_in, data[src], left=0.0, right=0.0)
        return out
    found = False
    for code in (SLED_X, SLED_Z):
        src = keys.get(ChannelCode.parse(code).match_key)
        if src is not None:
            found = True
            out[code] = np.interp(te, t_in, data[src], left=0.0, right=0.0)
        else:
            out[code] = np.zeros_like(t)
    if not found:
        raise InputDataError(f"input has no sled channel {SLED_X} / {SLED_Z} (has {', '.join(sorted(data))})")
    return out


def check_duration(spec: TestSpec, duration, output_rate) -> float:
    """The run's duration (s): the test's or ``duration``, in (0, 5] and >= 2 output samples."""
    dur = spec.duration_s if duration is None else float(duration)
    if not (0 < dur <= 5.0):
        raise ConfigError(f"duration {duration!r} s must be in (0, 5]")
    if int(round(dur * float(output_rate))) < 2:
        raise ConfigError(f"duration {dur} s gives fewer than 2 samples at {output_rate} Hz")
    return dur


def simulate(test, effects=None, params=None, duration=None, output_rate=10_000, lab=False,
             seed=None, input=None, dt=None, channels=None, warm_start=False) -> SimulationResult:
    """Simulate one test of the matrix (name, TestSpec or dict): the THOR-50M twin on its rig.

    ``effects``: {name: {param: value}} / list of names / {name: "random"}; ``params``:
    {"pelvis_flesh.qs_scale": 1.1, ...}; ``duration`` (s) overrides the test's; ``lab``: add the
    nuisance of a physical lab drawn from ``seed``; ``input``: measured rig input (TestRecord or
    {code: values, "t": t}) replacing the nominal pulse; ``dt``: integration step (s), default
    from the stability limit; ``channels``: the codes to assemble (None: every channel the rig
    produces; a code the rig does not produce is an UnknownNameError), the others are not
    computed; ``warm_start``: with ``params`` (or lab scatter), start the static seating solve
    from the nominal configuration's seated state instead of the design posture — a few times
    fewer Newton iterations; the seated state then differs within the solve's tolerance (1e-3 N),
    which the near-slack neck cables can carry to a few % of a channel's peak."""
    spec = get_test(test)
    sess = SolverSession(spec, effects=effects, params=params, lab=lab, seed=seed,
                         output_rate=output_rate, dt=dt, channels=channels, warm_start=warm_start)
    dur = check_duration(spec, duration, sess.output_rate)
    n = int(round(dur * sess.output_rate))
    t = np.arange(n) / sess.output_rate
    block = _input_block(spec, t, input, sess.output_rate, sess.trigger_s)
    sess.step(block)
    return sess.finish()


def _run_one(kwargs):
    return simulate(**kwargs)


def simulate_many(runs: list[dict], workers: int | None = None) -> list[SimulationResult]:
    """Run several simulate(**kwargs) in parallel processes; results equal the serial ones
    (each run is deterministic and independent), in the order of ``runs``. ``workers`` None: one
    per CPU; 1: serial. A run that fails raises its error (the one of the lowest run index)."""
    runs = list(runs)
    for i, r in enumerate(runs):
        if not isinstance(r, dict):
            raise ConfigError(f"simulate_many: run {i} must be a dict of simulate arguments")
    import os

    # no more processes than runs (a helper without a run would only be forked and joined)
    workers = min(len(runs), (os.cpu_count() or 1) if workers is None else workers)
    from .batch import batch_arguments, simulate_batch

    common = batch_arguments(runs)
    if common is not None:
        # variants of one test: integrated in lockstep, one kernel call per 16 (simulate_batch)
        import numba

        return simulate_batch(**common, threads=max(1, min(workers, numba.config.NUMBA_NUM_THREADS)))
    if workers <= 1:
        return [simulate(**r) for r in runs]
    if hasattr(os, "fork"):
        return _forked_batch(runs, workers)
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn")) as ex:
        return list(ex.map(_run_one, runs))


def _forked_batch(runs: list[dict], workers: int) -> list[SimulationResult]:
    """The calling process and ``workers - 1`` forked helpers take the next run from one shared
    counter; helpers leave each result as a file in a private temporary folder (in memory where
    /dev/shm exists) which the caller loads between its own runs.

    Why not a process pool: with the caller working too, its executor threads waited for the GIL
    to hand out runs and read back results (1.3 MB each through a pipe), the helper stalled on
    them and a 200-run batch on 2 cores was only 1.3-1.7x the serial one. Here nothing is passed
    while the batch runs except one locked integer."""
    import multiprocessing as mp
    import os
    import shutil
    import tempfile

    n = len(runs)
    ctx = mp.get_context("fork")
    counter = ctx.Value("q", 0)
    shm = "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else None
    folder = tempfile.mkdtemp(prefix="thor_twin_batch_", dir=shm)

    def claim() -> int:
        with counter.get_lock():
            i = counter.value
            counter.value = i + 1
        return i

    def stop_all():
        with counter.get_lock():
            counter.value = n

    def helper():
        while (i := claim()) < n:
            try:
                payload = (True, simulate(**runs[i]))
            except BaseException as exc:  # handed to the caller, which raises it
                stop_all()
                payload = (False, exc)
            part = os.path.join(folder, f"{i}.part")
            try:
                _write_result(part, payload)
            except Exception as exc:  # a result or error that does not pickle or fit: say so
                stop_all()
                what = "its result" if payload[0] else f"its error {payload[1]!r}"
                _write_result(part, (False, SimulationError(
                    f"simulate_many: run {i}: {what} could not be handed back by the helper ({exc!r})")))
            os.replace(part, os.path.join(folder, f"{i}.pkl"))

    results: list = [None] * n
    errors: dict[int, BaseException] = {}

    def collect():
        for name in os.listdir(folder):
            if name.endswith(".pkl"):
                ok, value = _read_result(os.path.join(folder, name))
                i = int(name[:-4])
                if ok:
                    results[i] = value
                else:
                    errors[i] = value

    procs = [ctx.Process(target=helper, name=f"thor_twin batch helper {k + 1}", daemon=True)
             for k in range(workers - 1)]
    try:
        for proc in procs:
            proc.start()
        while (i := claim()) < n:
            try:
                results[i] = simulate(**runs[i])
            except Exception as exc:
                stop_all()
                errors[i] = exc
            collect()
        for proc in procs:
            proc.join()
        collect()
        if errors:
            raise errors[min(errors)]
        lost = [i for i, r in enumerate(results) if r is None]
        if lost:
            codes = ", ".join(str(p.exitcode) for p in procs)
            raise SimulationError(f"simulate_many: a helper process ended without the results of "
                                  f"run(s) {lost[:10]}{' ...' if len(lost) > 10 else ''} "
                                  f"(helper exit codes {codes})")
        return results
    finally:
        for proc in procs:
            if proc.is_alive():
                proc.terminate()
                proc.join()
        shutil.rmtree(folder, ignore_errors=True)


_ALIGN = 64


def _write_result(path: str, payload) -> None:
    """One helper result as a file: pickle protocol 5 with the arrays out of band, each at a
    64-byte aligned offset, so that :func:`_read_result` maps them instead of copying them."""
    import pickle
    import struct

    buffers: list = []
    head = pickle.dumps(payload, protocol=5, buffer_callback=buffers.append)
    raws = [b.raw() for b in buffers]
    with open(path, "wb") as fh:
        fh.write(struct.pack("<QQ", len(head), len(raws)))
        fh.write(struct.pack(f"<{len(raws)}Q", *(r.nbytes for r in raws)))
        fh.write(head)
        for r in raws:
            fh.write(b"\0" * (-fh.tell() % _ALIGN))
            fh.write(r)


def _read_result(path: str):
    """Inverse of :func:`_write_result`. The file is mapped copy-on-write and removed at once: the
    result's arrays live in the mapping (writable, private), which goes when they do. Loading a
    1.3 MB result this way costs no copy and no page zeroing (about 5 % of a 2-worker batch)."""
    import mmap
    import os
    import pickle
    import struct

    with open(path, "rb") as fh:
        mm = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_COPY)
    os.unlink(path)
    view = memoryview(mm)
    n_head, n_buf = struct.unpack_from("<QQ", view, 0)
    sizes = struct.unpack_from(f"<{n_buf}Q", view, 16)
    pos = 16 + 8 * n_buf
    head = view[pos:pos + n_head]
    pos += n_head
    buffers = []
    for size in sizes:
        pos += -pos % _ALIGN
        buffers.append(view[pos:pos + size])
        pos += size
    return pickle.loads(head, buffers=buffers)
