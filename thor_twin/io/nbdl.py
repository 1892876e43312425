"""NBDL human-volunteer sled runs in the ARCGen response-curve format -> one TestRecord per run.

The folder (``../shared/data/nbdl_15g_frontal``, see its SOURCE.md) holds one MATLAB file per
channel, ``<Channel>.mat`` with ``responseCurves`` (struct array: ``specId`` = run number,
``data`` = N x 2 [time ms, value]), and ``<Channel>_PointWiseAvg.mat`` with the characteristic
average and corridor bounds (``pointAvg``, ``innerCorr``, ``outerCorr``; N x 2 each).

Every channel has a declared unit (:data:`DECLARED_UNITS`, from SOURCE.md "units as observed in
the values"; the caller may override it). The values are converted to SI and checked for
plausibility against the declared unit's physical dimension (:func:`plausible_peaks`): a channel
whose values do not fit — displacement declared ``m`` whose peak is hundreds of metres, a
rotation declared ``rad`` peaking at 90 — is refused with a :class:`UnitError` naming the file
and the channel, never guessed.

Codes: human volunteer test-object code ``HM``; location, dimension and direction match the
channel map's THOR codes by ``match_key`` (``11HEAD0000HMACX0`` ~ ``11HEAD0000THACX0``). The
filter class is ``0``: the curves were processed by their authors, the filter is not stated.
Frame: the distributed curves use x forward, z up and rotation about y positive in flexion
(chin down) — a right-handed frame with y to the left (head z displacement is negative as the
head drops, head rotation +86 deg in flexion). They are converted on import to SAE J211
(x forward, y right, z down; rotations right-hand about +y, so extension positive): z channels
and y-rotation channels change sign (:func:`j211_sign`). The twin records the same convention.
The accelerations (head and T1) are in the sled axes, not in the body axes of a THOR's
accelerometers: each run's metadata says so (``accel_frames``) and the rating turns the twin's
into them (:data:`HEAD_ACCEL_FRAME`, :func:`head_accel_axes_check`).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..channels import ChannelCode
from ..errors import ChannelError, ConfigError, FileFormatError, SampleRateError, UnitError
from ..rig_inputs import SLED_AXES, t1_motion_codes
from ..testdata import TestRecord, check_uniform
from ..units import G0, si_unit_of, to_si

TEST_NAME = "nbdl_15g_frontal"
RIG = "nbdl"
PROVENANCE = ("Naval Biodynamics Laboratory (NBDL) 15 g frontal human-volunteer sled runs, response curves "
              "distributed with ARCGen (Hartlen & Cronin 2022, Front. Bioeng. Biotechnol. 10:843148), "
              "repository IMMC-UWaterloo/ARCGen, folder 'TestCases/NBDL 15g Frontal', GPL-3.0")

# ARCGen channel name -> (ISO-MME code, declared unit of the values)
DECLARED_UNITS: dict[str, tuple[str, str]] = {
    "Head_XAccel": ("11HEAD0000HMACX0", "g"),
    "Head_ZAccel": ("11HEAD0000HMACZ0", "g"),
    "Head_YrotAccel": ("11HEAD0000HMAAY0", "rad/s^2"),
    "Head_XDisp": ("11HEAD0000HMDSX0", "mm"),
    "Head_ZDisp": ("11HEAD0000HMDSZ0", "mm"),
    "Head_YrotDisp": ("11HEAD0000HMANY0", "deg"),
    "T1_XAccel": ("11SPIN0100HMACX0", "g"),
    "T1_ZAccel": ("11SPIN0100HMACZ0", "g"),
    "T1_XDisp": ("11SPIN0100HMDSX0", "mm"),
    "T1_ZDisp": ("11SPIN0100HMDSZ0", "mm"),
    "T1_YrotDisp": ("11SPIN0100HMANY0", "deg"),
}
# The rig input of the NBDL rig: prescribed T1 motion (what thor_twin.solver takes as input),
# relative to the sled, and the sled (frame) acceleration derived from the T1 channels.
INPUT_CODES = t1_motion_codes("HM")
T1_ACCEL_CODES = ("11SPIN0100HMACX0", "11SPIN0100HMACZ0")
# The axes of the head accelerations (Head_XAccel, Head_ZAccel): the sled (laboratory) axes, as the
# T1 ones. Neither the files nor ARCGen's scripts and readme state it; the data decide it
# (head_accel_axes_check, docs/NBDL_WORKED_EXAMPLE.md section 0): the head point's inertial
# acceleration from the given displacements and the derived sled pulse, a_sled + d2[DSX, DSZ]/dt2,
# matches the measured head accelerations better in the sled axes than turned into the head axes
# by the given head angle, in x and z of all 7 runs (z correlation 0.38-0.75 against 0.08-0.23).
HEAD_ACCEL_CODES = ("11HEAD0000HMACX0", "11HEAD0000HMACZ0")
HEAD_ACCEL_FRAME = "sled"
# What the head displacements (Head_XDisp, Head_ZDisp) are measured from: the T1 point, not the
# sled. Not stated by the files or ARCGen either; the data decide it (head_disp_origin_check,
# docs/NBDL_WORKED_EXAMPLE.md section 0c): the measured head acceleration equals the T1
# acceleration plus the second derivative of the head displacement, a_T1 + d2[DSX, DSZ]/dt2, to
# 0.2-0.6 g rms with correlation 1.00 in x and z of all 7 runs (50-250 ms), while the head point's
# acceleration with the displacement read as sled-relative, a_sled + d2[DSX, DSZ]/dt2, misses it
# by 4.5-15 g rms. So DSX/DSZ = (head point - T1 point)(t) - (head point - T1 point)(t0), in the sled
# axes; the T1 displacements themselves are sled-relative (section 2). The head rotation is the
# head's angle in the sled frame (rated as the twin's head angle).
HEAD_DISP_CODES = ("11HEAD0000HMDSX0", "11HEAD0000HMDSZ0")
HEAD_DISP_ORIGIN = "t1"
DISP_ORIGINS = ("sled", "t1")
# smoothing of the derived sled pulse: SAE J211 CFC 60 (the class J211 gives sled acceleration
# for integration / kinematics) on displacements and accelerations alike, before differentiating
SLED_CFC = 60
ACCEL_FRAMES = ("sled", "t1")

# Plausible peak |value| (SI) of a human head / T1 channel in a sled run, per physical
# dimension: (lowest, highest). Wide on purpose: they catch unit mistakes (factors of 1000,
# 57.3, 9.81), not unusual runs. Head and T1 follow the sled, so their acceleration peaks at
# no less than 0.3 x the nominal sled peak (the 15 g runs here peak at 14.6 g or more).
ACCEL_PEAK_FRACTION = 0.3


def plausible_peaks(sled_peak_g: float) -> dict[str, tuple[float, float]]:
    return {
        "AC": (ACCEL_PEAK_FRACTION * sled_peak_g * G0, 500 * G0),  # m/s^2 .. 500 g
        "AA": (10.0, 1.0e5),                                       # rad/s^2
        "DS": (1.0e-3, 2.0),                                       # m: 1 mm .. 2 m
        "AN": (np.radians(0.5), np.pi),                            # rad: 0.5 deg .. 180 deg
    }


@dataclass(kw_only=True)
class Corridor:
    """ARCGen characteristic average and corridor of one channel (SI, time in s)."""

    code: str
    t: np.ndarray
    average: np.ndarray
    inner: np.ndarray
    outer: np.ndarray
    unit: str

    @property
    def lower(self) -> np.ndarray:
        return np.minimum(self.inner, self.outer)

    @property
    def upper(self) -> np.ndarray:
        return np.maximum(self.inner, self.outer)


def _loadmat(path: Path) -> dict:
    from scipy.io import loadmat

    try:
        return loadmat(path, squeeze_me=True, struct_as_record=False)
    except Exception as exc:  # noqa: BLE001 - scipy raises several kinds for damaged files
        raise FileFormatError(f"{path}: not a readable MATLAB file ({type(exc).__name__}: {exc})") from None


def check_plausible(values_si: np.ndarray, code: str, declared: str, where: str,
                    sled_peak_g: float = 15.0) -> None:
    """UnitError unless the peak of ``values_si`` fits the physical dimension of ``code``."""
    dim = ChannelCode.parse(code).dimension
    bounds = plausible_peaks(sled_peak_g).get(dim)
    if bounds is None:
        return
    peak = float(np.max(np.abs(values_si)))
    lo, hi = bounds
    si = si_unit_of(declared)
    if not (lo <= peak <= hi):
        raise UnitError(f"{where}: channel {code}: declared unit {declared!r} gives a peak of {peak:.4g} {si}, "
                        f"outside the plausible {lo:.3g}..{hi:.3g} {si} for dimension {dim}; "
                        "the declared unit does not fit the values (check it, do not guess)")


def _time_s(t_ms: np.ndarray, where: str) -> np.ndarray:
    t, _ = to_si(t_ms, "ms")
    check_uniform(t, what=where)
    return t


def j211_sign(code: str) -> float:
    """Factor taking an NBDL channel from the distributed frame (x fwd, y left, z up) to SAE J211
    (x fwd, y right, z down): a 180 deg turn about x negates z and y components, so z
    displacements/accelerations and rotations about y change sign."""
    c = ChannelCode.parse(code)
    if c.direction == "Z" and c.dimension in ("DS", "AC", "VE"):
        return -1.0
    if c.direction == "Y" and c.dimension in ("AN", "AV", "AA"):
        return -1.0
    return 1.0


def derive_sled_acceleration(t: np.ndarray, channels: dict, cfc: float = SLED_CFC,
                             accel_frame: str = "sled") -> tuple[np.ndarray, np.ndarray]:
    """Estimate of the sled (frame) acceleration (x, z; SI, SAE J211) of one run from its T1
    channels: the T1 point's inertial acceleration minus the second derivative of its
    sled-relative displacement, ``a_frame = a_T1 - d2[DSX, DSZ]/dt2``.

    ``channels``: {code: SI values} with T1 ACX, ACZ, DSX, DSZ (and ANY for ``accel_frame="t1"``).
    All four are CFC ``cfc`` filtered first (the same bandwidth for both terms), the second
    derivative by central differences (``np.gradient`` twice).

    The accelerometer values are zeroed at t0 (they read 0.00 g at rest, so the 1 g of gravity
    the transducers sense is not in them, or was removed with the offset). ``accel_frame``:

    * ``"sled"`` (default): the T1 accelerations are given in the sled (laboratory) axes, so
      ``a_T1 = [ACX, ACZ] - [ACX, ACZ](t0)``. Chosen on the data: with it the derived z pulse
      averages 0.0 g over 80-180 ms in all 7 runs (a horizontal sled), while rotating by the T1
      angle leaves +/-3..5 g of spurious vertical pulse (``tests/test_nbdl.py``).
    * ``"t1"``: the accelerations are in the T1 body axes (specific force, gravity included,
      zeroed at t0): ``a_T1 = R(theta) (m - g) + g`` with ``R`` the J211 rotation about +y by the
      T1 angle (body x = (cos, -sin), body z = (sin, cos) in sled x, z) and ``g = (0, +G0)``.
    """
    from ..signals import cfc_filter

    if accel_frame not in ACCEL_FRAMES:
        raise ConfigError(f"accel_frame {accel_frame!r}: known {', '.join(ACCEL_FRAMES)}")
    need = T1_ACCEL_CODES + INPUT_CODES[:2] + (INPUT_CODES[2:] if accel_frame == "t1" else ())
    missing = [c for c in need if c not in channels]
    if missing:
        raise ChannelError(f"deriving the sled acceleration needs the T1 channels {', '.join(missing)}")
    t = np.asarray(t, dtype=np.float64)
    dt = float(t[1] - t[0])
    f = {c: cfc_filter(np.asarray(channels[c], dtype=np.float64), dt, cfc, name=c) for c in need}
    mx = f[T1_ACCEL_CODES[0]] - f[T1_ACCEL_CODES[0]][0]
    mz = f[T1_ACCEL_CODES[1]] - f[T1_ACCEL_CODES[1]][0]
    if accel_frame == "sled":
        ax, az = mx, mz
    else:
        th = f[INPUT_CODES[2]]
        c, s = np.cos(th), np.sin(th)
        bz = mz - G0
        ax = c * mx + s * bz
        az = -s * mx + c * bz + G0
    d2x = _d2(f[INPUT_CODES[0]], dt)
    d2z = _d2(f[INPUT_CODES[1]], dt)
    return ax - d2x, az - d2z


HEAD_AXES_WINDOW_S = (0.05, 0.25)
HEAD_CODES = ("11HEAD0000HMDSX0", "11HEAD0000HMDSZ0", "11HEAD0000HMANY0")


def head_accel_axes_check(record: TestRecord, cfc: float = SLED_CFC,
                          window_s: tuple[float, float] = HEAD_AXES_WINDOW_S,
                          origin: str = HEAD_DISP_ORIGIN) -> dict:
    """Which axes a run's head accelerations are in, from its own kinematics: the head point's
    inertial acceleration in the sled axes is ``A = a_T1 + d2[DSX, DSZ]/dt2`` with the head
    displacements measured from T1 (``origin="t1"``, :data:`HEAD_DISP_ORIGIN`; ``a_T1`` the T1
    accelerations, sled axes), or ``A = a_sled + d2[DSX, DSZ]/dt2`` read as relative to the sled
    (``origin="sled"``, ``a_sled`` the derived sled pulse). An accelerometer zeroed at t0 reads

    * in the sled axes: ``A - A(t0)`` (gravity constant, removed with the offset);
    * in the head axes: ``R(theta)^T (A - g) - R(theta0)^T (A(t0) - g)`` (J211 rotation by the
      given head angle; gravity turns with the head).

    Returns ``{"sled": {...}, "head": {...}}`` with, per hypothesis, the rms residual [g] and the
    correlation of measured and predicted x and z over ``window_s`` (all channels CFC ``cfc``
    first, second derivatives by central differences)."""
    if origin not in DISP_ORIGINS:
        raise ConfigError(f"origin {origin!r}: known {', '.join(DISP_ORIGINS)}")
    frame_codes = T1_ACCEL_CODES if origin == "t1" else SLED_AXES
    f, t, dt = _filtered(record, HEAD_ACCEL_CODES + HEAD_CODES + frame_codes, cfc, "the head axes check")
    mx, mz = (f[c] - f[c][0] for c in HEAD_ACCEL_CODES)
    ax = f[frame_codes[0]] + _d2(f[HEAD_CODES[0]], dt)
    az = f[frame_codes[1]] + _d2(f[HEAD_CODES[1]], dt)
    th = f[HEAD_CODES[2]]
    c, s = np.cos(th), np.sin(th)
    hx = c * ax - s * (az - G0)          # head axes: body x = (cos, -sin), body z = (sin, cos)
    hz = s * ax + c * (az - G0)
    w = (t >= window_s[0]) & (t <= window_s[1])
    out = {}
    for name, (px, pz) in (("sled", (ax - ax[0], az - az[0])), ("head", (hx - hx[0], hz - hz[0]))):
        out[name] = {"rms_x_g": float(np.sqrt(np.mean((mx[w] - px[w]) ** 2)) / G0),
                     "rms_z_g": float(np.sqrt(np.mean((mz[w] - pz[w]) ** 2)) / G0),
                     "corr_x": float(np.corrcoef(mx[w], px[w])[0, 1]),
                     "corr_z": float(np.corrcoef(mz[w], pz[w])[0, 1])}
    return out


def _d2(y, dt):
    """Second time derivative of samples ``y`` at step ``dt`` (central differences inside)."""
    return np.gradient(np.gradient(y, dt), dt)


def _rotation_design(c, s, dt, w):
    """Least-squares design of a head- or T1-fixed vector r = (x, z) turning with an angle of
    cosine ``c`` and sine ``s``: the rows of d2[R] r over the samples ``w``, x rows then z rows
    (R e_x = (c, -s), R e_z = (s, c) in the sled x, z, J211)."""
    return np.vstack([np.stack([_d2(c, dt), _d2(s, dt)], 1)[w], np.stack([_d2(-s, dt), _d2(c, dt)], 1)[w]])


def _filtered(record: TestRecord, codes, cfc: float, what: str):
    """({code: CFC ``cfc`` filtered SI values}, t, dt) of ``record``; ChannelError naming what lacks."""
    from ..signals import cfc_filter

    missing = [c for c in codes if record.find(c) is None]
    if missing:
        raise ChannelError(f"{record.name}: {what} needs {', '.join(missing)}")
    dt = record.dt
    f = {c: cfc_filter(np.asarray(record.find(c).values, dtype=np.float64), dt, cfc, name=c) for c in codes}
    return f, record.t, dt


def head_disp_origin_check(record: TestRecord, cfc: float = SLED_CFC,
                           window_s: tuple[float, float] = HEAD_AXES_WINDOW_S) -> dict:
    """What a run's head displacements are measured from, from its own kinematics, in the sled axes
    (where the head and T1 accelerations are, :data:`HEAD_ACCEL_FRAME`): the measured head
    acceleration (zeroed at t0) against the head point's acceleration predicted

    * ``"t1"``: displacements of the head point relative to T1, ``a_T1 + d2[DSX, DSZ]/dt2``
      (``a_T1`` the measured T1 accelerations, zeroed at t0);
    * ``"sled"``: displacements relative to the sled, ``a_sled + d2[DSX, DSZ]/dt2`` (``a_sled``
      the derived sled pulse, ``10SLED000000ACX0`` / ``ACZ0``).

    Returns ``{"t1": {...}, "sled": {...}}`` with the rms residual [g] and the correlation of
    measured and predicted x and z over ``window_s`` (CFC ``cfc`` on every channel first)."""
    f, t, dt = _filtered(record, HEAD_ACCEL_CODES + HEAD_CODES[:2] + T1_ACCEL_CODES + SLED_AXES, cfc,
                         "the head displacement origin check")
    w = (t >= window_s[0]) & (t <= window_s[1])
    mx, mz = (f[c] - f[c][0] for c in HEAD_ACCEL_CODES)
    d2x, d2z = (_d2(f[c], dt) for c in HEAD_CODES[:2])
    out = {}
    for name, (fx, fz) in (("t1", T1_ACCEL_CODES), ("sled", SLED_AXES)):
        px = f[fx] - f[fx][0] + d2x
        pz = f[fz] - f[fz][0] + d2z
        out[name] = {"rms_x_g": float(np.sqrt(np.mean((mx[w] - px[w]) ** 2)) / G0),
                     "rms_z_g": float(np.sqrt(np.mean((mz[w] - pz[w]) ** 2)) / G0),
                     "corr_x": float(np.corrcoef(mx[w], px[w])[0, 1]),
                     "corr_z": float(np.corrcoef(mz[w], pz[w])[0, 1])}
    return out



def head_point_offset_check(record: TestRecord, cfc: float = SLED_CFC,
                            window_s: tuple[float, float] = HEAD_AXES_WINDOW_S,
                            probe_m: float = 0.05) -> dict:
    """Whether a run's head accelerations and head displacements describe one head point, from its
    own kinematics (docs/NBDL_WORKED_EXAMPLE.md section 0d): were the accelerations those of a point A
    and the displacements those of D = A + R(theta) r (r fixed in the head, J211 head axes x, z), then
    ``a_T1 + d2[DSX, DSZ]/dt2 = a_A + d2[R(theta)]/dt2 r`` in the sled axes. Fits r by least squares
    over ``window_s`` (every channel CFC ``cfc`` first; theta the given head angle) and returns
    ``{"r_m": (x, z), "rms_fit_g", "rms_zero_g", "rms_probe_g"}``: the residual at the fitted r, at
    r = 0 and the smallest at an offset of ``probe_m`` along either head axis (+/-)."""
    f, t, dt = _filtered(record, HEAD_ACCEL_CODES + HEAD_CODES + T1_ACCEL_CODES, cfc, "the head point check")

    w = (t >= window_s[0]) & (t <= window_s[1])
    lhs = [f[a1] - f[a1][0] + _d2(f[ds], dt) - (f[ah] - f[ah][0])
           for a1, ds, ah in zip(T1_ACCEL_CODES, HEAD_CODES[:2], HEAD_ACCEL_CODES)]
    c, s = np.cos(f[HEAD_CODES[2]]), np.sin(f[HEAD_CODES[2]])
    a = _rotation_design(c, s, dt, w)
    b = np.concatenate([lhs[0][w], lhs[1][w]])
    r, *_ = np.linalg.lstsq(a, b, rcond=None)

    def rms(rv):
        return float(np.sqrt(np.mean((b - a @ np.asarray(rv, dtype=np.float64)) ** 2)) / G0)

    probes = [(probe_m, 0.0), (-probe_m, 0.0), (0.0, probe_m), (0.0, -probe_m)]
    return {"r_m": (float(r[0]), float(r[1])), "rms_fit_g": rms(r), "rms_zero_g": rms((0.0, 0.0)),
            "rms_probe_g": min(rms(p) for p in probes)}


def head_disp_axes_check(record: TestRecord, cfc: float = SLED_CFC,
                         window_s: tuple[float, float] = HEAD_AXES_WINDOW_S) -> dict:
    """Which axes a run's head displacements from T1 (DSX, DSZ) are given in, from its own kinematics
    (docs/NBDL_WORKED_EXAMPLE.md section 0e): the sled axes, where the head and T1 accelerations are,
    or axes fixed to T1, turning with its given angle phi. With d the given displacement and r0 the
    (unknown) T1-to-head vector at t0, the head point's acceleration is

    * ``"sled"``: ``a_T1 + d2[d]/dt2``;
    * ``"t1"``: ``a_T1 + d2[R(phi) (r0 + d)]/dt2`` (J211 rotation; r0 fitted by least squares, so
      this hypothesis gets every chance).

    Returns ``{"sled": {"rms_g"}, "t1": {"rms_g", "r0_m"}}``: the rms residual [g] against the
    measured head acceleration (x and z together, zeroed at t0) over ``window_s``, every channel CFC
    ``cfc`` first. The late drift of five runs' head x (section 0c) is what this asks about: a T1-fixed
    head x read as sled-relative would grow and shrink with the T1 rotation."""
    f, t, dt = _filtered(record, HEAD_ACCEL_CODES + HEAD_CODES[:2] + T1_ACCEL_CODES + INPUT_CODES[2:],
                         cfc, "the head displacement axes check")

    w = (t >= window_s[0]) & (t <= window_s[1])
    base = [f[ah] - f[ah][0] - (f[a1] - f[a1][0]) for ah, a1 in zip(HEAD_ACCEL_CODES, T1_ACCEL_CODES)]
    dx, dz = f[HEAD_CODES[0]], f[HEAD_CODES[1]]
    c, s = np.cos(f[INPUT_CODES[2]]), np.sin(f[INPUT_CODES[2]])
    sled = np.concatenate([(base[0] - _d2(dx, dt))[w], (base[1] - _d2(dz, dt))[w]])
    # R(phi) (dx, dz) = dx (c, -s) + dz (s, c) in the sled x, z (J211)
    b = np.concatenate([(base[0] - _d2(c * dx + s * dz, dt))[w], (base[1] - _d2(-s * dx + c * dz, dt))[w]])
    a = _rotation_design(c, s, dt, w)
    r0, *_ = np.linalg.lstsq(a, b, rcond=None)
    return {"sled": {"rms_g": float(np.sqrt(np.mean(sled ** 2)) / G0)},
            "t1": {"rms_g": float(np.sqrt(np.mean((b - a @ r0) ** 2)) / G0),
                   "r0_m": (float(r0[0]), float(r0[1]))}}

# The T1 motion the rig prescribes is filtered, never raw: prescribed raw, the double-differentiated
# digitisation noise of the 2 kHz displacements shakes the neck base by 9.4-10.4 g rms in x and
# 3.0-4.0 g in z more than the measured T1 acceleration (50-250 ms, all 7 runs; section 0c, where the
# class was SLED_CFC = 60: the twin's T1 then felt the measured T1 acceleration CFC 60 exactly).
# CFC 10 since section 0d: after the pulse onset the T1 channels (acceleration and, integrated from it,
# displacement) oscillate at 30-71 Hz, 6-31 g rms in z over 85-125 ms (30-80 Hz band, up to -85 / +60 g
# in run 1635), and none of it reaches the volunteers' heads (1.6-2.8 g in that band whatever T1
# carries; t1_band_check): the T1 mount on the soft tissue, or vertebral motion the human neck does
# not pass on. A rigid THOR T1 driven with it shakes the twin's head (it passes 37-56 % of it, the
# onset ringing of AAY / ACZ). CFC 10 (-3 dB near 17 Hz) keeps the torso's motion (the twin's T1 then
# feels the measured T1 acceleration low-passed CFC 10 to 0.15-0.51 g rms, 50-250 ms, and its
# displacement moves by <= 7.4 mm) and removes that band; chosen among CFC 60 / 30 / 20 / 10 by the
# calibration runs' rating under a rule written first (docs/NBDL_WORKED_EXAMPLE.md section 0d). The
# derived sled pulse keeps SLED_CFC; the stored channels stay as distributed.
T1_INPUT_CFC = 10
# the band of the T1 oscillation the volunteers' heads do not carry, and the window it is measured in
T1_BAND_HZ = (30.0, 80.0)
T1_BAND_WINDOW_S = (0.085, 0.125)


def rig_input(record: TestRecord, cfc: float = T1_INPUT_CFC) -> dict:
    """The rig input of an NBDL run as the twin is driven with it: ``{"t": ..., code: values}`` with
    the T1 motion (``INPUT_CODES``) filtered CFC ``cfc`` (SAE J211, zero phase; :data:`T1_INPUT_CFC`,
    10) and the derived sled pulse (``10SLED000000ACX0`` / ``ACZ0``, CFC 60 by its derivation) as
    stored. ChannelError if the run lacks its T1 motion."""
    f, t, _ = _filtered(record, INPUT_CODES, cfc, "the rig input (the T1 motion)")
    out = {"t": np.asarray(t, dtype=np.float64)}
    for c in INPUT_CODES:
        out[record.find(c).code] = f[c]
    for c in SLED_AXES:
        ch = record.find(c)
        if ch is not None:
            out[ch.code] = np.asarray(ch.values, dtype=np.float64)
    return out


def twin_input(record: TestRecord):
    """What the twin is driven with when it replays ``record``: an NBDL run's :func:`rig_input` (the
    T1 motion filtered CFC :data:`T1_INPUT_CFC`), any other record (lab, synthetic,
    twin bags) itself, unchanged. The one place ``biofidelity``, the replay objective (calibrate,
    diagnose) and ``animate`` take the drive from, so that they all compare the same twin."""
    return rig_input(record) if record.metadata.get("source") == "nbdl" else record


def t1_input_consistency(record: TestRecord, cfc: float | None = T1_INPUT_CFC,
                         window_s: tuple[float, float] = HEAD_AXES_WINDOW_S) -> dict:
    """How far the T1 point's inertial acceleration implied by the rig input, derived sled pulse +
    d2[T1 DSX, DSZ]/dt2 (T1 displacements filtered CFC ``cfc``; None: as distributed), is from the
    measured T1 acceleration (CFC :data:`SLED_CFC`): ``{"rms_x_g", "rms_z_g"}`` over ``window_s``."""
    from ..signals import cfc_filter

    f, t, dt = _filtered(record, T1_ACCEL_CODES, SLED_CFC, "the T1 input check")
    w = (t >= window_s[0]) & (t <= window_s[1])
    out = {}
    for axis, acc, ds, sled in zip("xz", T1_ACCEL_CODES, INPUT_CODES[:2], SLED_AXES):
        if record.find(sled) is None or record.find(ds) is None:
            raise ChannelError(f"{record.name}: the T1 input check needs {ds} and {sled}")
        d = np.asarray(record.find(ds).values, dtype=np.float64)
        if cfc is not None:
            d = cfc_filter(d, dt, cfc, name=ds)
        implied = np.asarray(record.find(sled).values, dtype=np.float64) + _d2(d, dt)
        measured = f[acc] - f[acc][0]
        out[f"rms_{axis}_g"] = float(np.sqrt(np.mean((implied[w] - measured[w]) ** 2)) / G0)
    return out


def t1_band_check(record: TestRecord, cfc: float | None = T1_INPUT_CFC, band_hz=T1_BAND_HZ,
                  window_s=T1_BAND_WINDOW_S) -> dict:
    """How much of the T1 channels' oscillation after the pulse onset reaches the head, from a run's
    own channels: the rms over ``window_s`` of each signal band-passed ``band_hz`` (4th-order
    Butterworth, zero phase) -- the measured T1 accelerations ``t1_x_g`` / ``t1_z_g``, the measured
    head accelerations ``head_x_g`` / ``head_z_g`` and ``head_aay`` (rad/s^2), and the T1
    acceleration the rig input makes the twin's T1 feel, derived sled pulse + d2[T1 DSX, DSZ]/dt2 of
    :func:`rig_input` at class ``cfc`` (``input_x_g`` / ``input_z_g``; None: the raw displacements)."""
    from scipy.signal import butter, sosfiltfilt

    codes = T1_ACCEL_CODES + HEAD_ACCEL_CODES + ("11HEAD0000HMAAY0",) + INPUT_CODES[:2] + SLED_AXES
    missing = [c for c in codes if record.find(c) is None]
    if missing:
        raise ChannelError(f"{record.name}: the T1 band check needs {', '.join(missing)}")
    lo, hi = band_hz
    if not (0.0 < lo < hi < 0.5 * record.rate_hz):
        raise ConfigError(f"band {band_hz} Hz: needs 0 < low < high < half the rate ({0.5 * record.rate_hz:g} Hz)")
    dt, t = record.dt, record.t
    sos = butter(4, [lo, hi], btype="band", fs=1.0 / dt, output="sos")
    w = (t >= window_s[0]) & (t <= window_s[1])

    def rms(y):
        return float(np.sqrt(np.mean(sosfiltfilt(sos, np.asarray(y, dtype=np.float64))[w] ** 2)))

    drive = rig_input(record, cfc) if cfc is not None else {c: record.values(c) for c in INPUT_CODES[:2]}
    implied = [record.values(sled) + _d2(drive[ds], dt)
               for ds, sled in zip(INPUT_CODES[:2], SLED_AXES)]
    return {"t1_x_g": rms(record.values(T1_ACCEL_CODES[0])) / G0, "t1_z_g": rms(record.values(T1_ACCEL_CODES[1])) / G0,
            "head_x_g": rms(record.values(HEAD_ACCEL_CODES[0])) / G0,
            "head_z_g": rms(record.values(HEAD_ACCEL_CODES[1])) / G0,
            "head_aay": rms(record.values("11HEAD0000HMAAY0")),
            "input_x_g": rms(implied[0]) / G0, "input_z_g": rms(implied[1]) / G0}


def read_nbdl(folder, units: dict[str, str] | None = None, sled_peak_g: float = 15.0) -> list[TestRecord]:
    """All runs of an NBDL folder as TestRecords (one per run, SI, sorted by run number).

    ``units``: override the declared unit of a channel (``{"Head_XDisp": "mm"}``);
    ``sled_peak_g``: nominal sled peak of the family, for the plausibility of accelerations.

    When a run has the T1 accelerations and displacements, its sled acceleration is derived
    (:func:`derive_sled_acceleration`) and stored as ``10SLED000000ACX0`` / ``ACZ0``, an estimate
    (metadata ``derived_channels``), and listed in ``input_channels`` with the T1 motion.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise FileFormatError(f"{folder}: not an NBDL folder (no such directory)")
    declared = _declared_units(units)
    runs: dict[str, dict] = {}
    time_base = None
    found = []
    for name, (code, _) in DECLARED_UNITS.items():
        path = folder / f"{name}.mat"
        if not path.is_file():
            continue
        found.append(name)
        for run, where, t, raw in _response_curves(path):
            if time_base is None:
                time_base = (t, path)
            elif t.size != time_base[0].size or not np.allclose(t, time_base[0], rtol=0, atol=1e-9):
                raise SampleRateError(f"{where} (run {run}): time base {t.size} samples {t[0]:.4f}..{t[-1]:.4f} s "
                                      f"differs from {time_base[1].name}'s")
            runs.setdefault(run, {})[code] = _si_values(raw, code, name, declared[name], path, run, sled_peak_g)
    if not found:
        raise FileFormatError(f"{folder}: no ARCGen channel files ({', '.join(n + '.mat' for n in DECLARED_UNITS)})")
    codes_all = [DECLARED_UNITS[n][0] for n in found]
    units_declared = {DECLARED_UNITS[n][0]: declared[n] for n in found}
    arcgen = {DECLARED_UNITS[n][0]: n for n in found}
    records = []
    for run in sorted(runs, key=lambda r: (len(r), r)):
        missing = [c for c in codes_all if c not in runs[run]]
        if missing:
            raise ChannelError(f"{folder}: run {run} lacks channels {', '.join(missing)}")
        records.append(_run_record(run, time_base[0], runs[run], codes_all, units_declared, arcgen, sled_peak_g))
    return records


def _declared_units(units: dict[str, str] | None) -> dict[str, str]:
    """ARCGen channel name -> unit: the declared ones with the caller's overrides (checked)."""
    declared = {name: unit for name, (_, unit) in DECLARED_UNITS.items()}
    for name, unit in (units or {}).items():
        if name not in declared:
            raise ChannelError(f"unknown NBDL channel {name!r} in the unit overrides (known: {', '.join(declared)})")
        si_unit_of(unit)  # UnitError for an unknown unit
        declared[name] = unit
    return declared


def _response_curves(path: Path):
    """(run, where, t (s), raw values) of every response curve of one ARCGen channel file."""
    mat = _loadmat(path)
    curves = mat.get("responseCurves")
    if curves is None:
        raise FileFormatError(f"{path}: no variable 'responseCurves' (ARCGen format)")
    for k, curve in enumerate(np.atleast_1d(curves)):
        where = f"{path}: responseCurves[{k}]"
        try:
            run = str(curve.specId)
            data = np.asarray(curve.data, dtype=np.float64)
        except AttributeError:
            raise FileFormatError(f"{where}: needs fields specId and data") from None
        if data.ndim != 2 or data.shape[1] != 2 or data.shape[0] < 2:
            raise FileFormatError(f"{where} (run {run}): data has shape {data.shape}, expected N x 2")
        if not np.all(np.isfinite(data)):
            i = int(np.argmax(~np.all(np.isfinite(data), axis=1)))
            raise FileFormatError(f"{where} (run {run}): NaN/Inf at row {i}")
        yield run, where, _time_s(data[:, 0], f"{where} (run {run}) time column"), data[:, 1]


def _si_values(raw: np.ndarray, code: str, name: str, unit: str, path: Path, run: str,
               sled_peak_g: float) -> tuple[np.ndarray, str]:
    """(values in SI and SAE J211 polarity, SI unit) of one curve of channel ``name`` (``code``),
    declared in ``unit``; UnitError / a plausibility error naming file, run and channel."""
    values, si = to_si(raw, unit)
    parsed = ChannelCode.parse(code)
    if parsed.si_unit != si:
        raise UnitError(f"{path}: channel {code} ({name}): declared unit {unit!r} is {si}, "
                        f"dimension {parsed.dimension} needs {parsed.si_unit}")
    check_plausible(values, code, unit, f"{path} (run {run})", sled_peak_g)
    return values * j211_sign(code), si


def _run_record(run: str, t: np.ndarray, channels: dict, codes: list[str], units_declared: dict,
                arcgen: dict, sled_peak_g: float) -> TestRecord:
    """The TestRecord of one run: its channels (``{code: (values, unit)}``) in ``codes`` order,
    the derived sled acceleration when the T1 channels allow it, and the run's metadata."""
    vals = {c: v for c, (v, _) in channels.items()}
    derived = {}
    if all(c in vals for c in T1_ACCEL_CODES + INPUT_CODES[:2]):
        sx, sz = derive_sled_acceleration(t, vals)
        derived = {SLED_AXES[0]: sx, SLED_AXES[1]: sz}
    meta = {"test": TEST_NAME, "rig": RIG, "source": "nbdl", "synthetic": False, "run": run,
            "subject": "human volunteer", "provenance": PROVENANCE,
            "input_channels": [c for c in INPUT_CODES if c in channels] + list(derived),
            "units_declared": dict(units_declared), "arcgen_channels": dict(arcgen),
            "sled_peak_g": sled_peak_g,
            "accel_frames": {**{c: "sled" for c in T1_ACCEL_CODES},
                             **{c: HEAD_ACCEL_FRAME for c in HEAD_ACCEL_CODES}},
            "displacement_origins": {**{c: "sled" for c in INPUT_CODES[:2]},
                                     **{c: HEAD_DISP_ORIGIN for c in HEAD_DISP_CODES}},
            "filter": "as processed by the data's authors (not stated); filter class 0 in the codes",
            "polarity": "SAE J211 (converted from the distributed x fwd / z up / flexion-positive frame: "
                        "z and y-rotation channels negated)"}
    if derived:
        meta["derived_channels"] = {code: _derived_sled_note(axis) for code, axis in zip(SLED_AXES, "XZ")}
    rec = TestRecord(f"{TEST_NAME}_{run}", t.copy(), metadata=meta)
    for code in codes:
        values, si = channels[code]
        rec.add(code, values, si)
    for code, values in derived.items():
        rec.add(code, values, "m/s^2")
    return rec


def _derived_sled_note(axis: str) -> dict:
    """What the metadata says of a derived sled acceleration channel (axis X or Z)."""
    return {"estimate": True, "measured": False,
            "what": f"sled (frame) acceleration {axis}, SAE J211, derived: T1 AC{axis} - "
                    f"d2(T1 DS{axis})/dt2 (the T1 displacements are sled-relative)",
            "from": [f"11SPIN0100HMAC{axis}0", f"11SPIN0100HMDS{axis}0"],
            "filter": f"CFC {SLED_CFC} (SAE J211) on both before differentiating; "
                      "second derivative by central differences",
            "accel_frame": "sled axes (T1 accelerations taken as given in the sled axes)",
            "function": "thor_twin.io.nbdl.derive_sled_acceleration"}


def read_nbdl_corridors(folder, units: dict[str, str] | None = None,
                        sled_peak_g: float = 15.0) -> dict[str, Corridor]:
    """The ARCGen characteristic averages and corridors (``*_PointWiseAvg.mat``) by code, SI."""
    folder = Path(folder)
    out = {}
    for name, (code, unit) in DECLARED_UNITS.items():
        path = folder / f"{name}_PointWiseAvg.mat"
        if not path.is_file():
            continue
        unit = (units or {}).get(name, unit)
        mat = _loadmat(path)
        arrays = {}
        for key in ("pointAvg", "innerCorr", "outerCorr"):
            a = mat.get(key)
            if a is None or np.ndim(a) != 2 or np.shape(a)[1] != 2:
                raise FileFormatError(f"{path}: variable {key!r} missing or not N x 2")
            arrays[key] = np.asarray(a, dtype=np.float64)
        t = _time_s(arrays["pointAvg"][:, 0], f"{path}: pointAvg time")
        for key in ("innerCorr", "outerCorr"):
            if not np.allclose(arrays[key][:, 0], arrays["pointAvg"][:, 0]):
                raise FileFormatError(f"{path}: {key} is not on the time base of pointAvg")
        conv = {k: to_si(v[:, 1], unit)[0] for k, v in arrays.items()}
        check_plausible(conv["pointAvg"], code, unit, str(path), sled_peak_g)
        conv = {k: v * j211_sign(code) for k, v in conv.items()}
        out[code] = Corridor(code=code, t=t, average=conv["pointAvg"], inner=conv["innerCorr"],
                             outer=conv["outerCorr"], unit=si_unit_of(unit))
    return out


def import_nbdl(folder, out, units: dict[str, str] | None = None, overwrite: bool = False,
                sled_peak_g: float = 15.0) -> Path:
    """Write one bag per run and ``manifest.yaml`` into ``out`` (an atomic folder)."""
    import yaml

    from .atomic import atomic_dir
    from .bag import write_test_bag

    folder, out = Path(folder), Path(out)
    records = read_nbdl(folder, units, sled_peak_g)
    corridors = read_nbdl_corridors(folder, units, sled_peak_g)
    with atomic_dir(out, overwrite=overwrite) as tmp:
        entries = []
        for rec in records:
            write_test_bag(tmp / rec.name, rec)
            entries.append({"bag": rec.name, "run": rec.metadata["run"], "samples": int(rec.t.size),
                            "rate_hz": round(rec.rate_hz, 6), "duration_s": float(rec.t[-1] - rec.t[0]),
                            "channels": {c: rec.channels[c].unit for c in rec.codes}})
        manifest = {
            "family": TEST_NAME, "rig": RIG, "synthetic": False, "source_folder": str(folder),
            "provenance": PROVENANCE,
            "units_declared": records[0].metadata["units_declared"],
            "units_stored": "SI (m/s^2, rad/s^2, m, rad)",
            "input_channels": records[0].metadata["input_channels"],
            "derived_channels": records[0].metadata.get("derived_channels", {}),
            "corridors": {c: {"file": f"{records[0].metadata['arcgen_channels'][c]}_PointWiseAvg.mat",
                              "unit": cor.unit} for c, cor in corridors.items()},
            "filter": records[0].metadata["filter"], "polarity": records[0].metadata["polarity"],
            "runs": entries,
        }
        (tmp / "manifest.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False, allow_unicode=True))
    return out
