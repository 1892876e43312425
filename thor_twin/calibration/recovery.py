"""The parameter-recovery case of issue 6: lab data made by the twin with known, non-nominal
values of four calibration parameters, to be recovered by calibration.

The data are **synthetic** (``synthetic: true`` in their metadata): the twin itself with the
true values, ideal sensors or the lab's sensor noise (:mod:`thor_twin.instrumentation`, noise
only, seeded). Agreement here shows that the calibration machinery finds parameters the data
determine; it is not validation against reality.
"""
from __future__ import annotations

import numpy as np

# Four calibration parameters of the reference study, at values away from nominal (1.0 / 0.6).
RECOVERY_TRUE = {
    "pelvis_flesh.qs_scale": 1.6,
    "lfj.loading_scale": 0.7,
    "neck.puck_stiffness_scale": 1.8,
    "oc_joint.stiffness_scale": 0.6,
}
# Search ranges (inside the catalog's ranges): the recovery tolerance is 5 % of these.
RECOVERY_RANGES = {
    "pelvis_flesh.qs_scale": (0.5, 2.5),
    "lfj.loading_scale": (0.4, 2.0),
    "neck.puck_stiffness_scale": (0.5, 2.5),
    "oc_joint.stiffness_scale": (0.3, 2.0),
}
RECOVERY_CALIBRATION = ("vdt_10g_70ms", "hia_8g_70ms")
RECOVERY_VALIDATION = ("vdt_10g_40ms",)


def lab_record(test: str, params: dict, noise: bool = False, seed: int = 0, name: str | None = None,
               nuisance: bool = False):
    """A synthetic lab TestRecord of ``test``: the twin with ``params``, ideal sensors, or with
    the lab DAQ's white noise on every channel but the rig input (seeded); ``nuisance``: the
    whole lab nuisance of ``simulate(lab=True, seed=seed)`` instead (sensor gain, bias, noise,
    ADC and response, part-to-part, posture and trigger scatter)."""
    from ..solver import simulate

    rec = simulate(test, params=params, lab=nuisance, seed=seed if nuisance else None).to_record(
        name=name or f"{test}@lab")
    rec.metadata.update({"synthetic": True, "source": "lab", "true_params": dict(params),
                         "note": "synthetic: twin-made recovery data (issue 6)"})
    if nuisance:
        rec.metadata["lab_nuisance"] = f"simulate(lab=True, seed={seed})"
    elif noise:
        rec = _with_sensor_noise(rec, seed)
    return rec


def _with_sensor_noise(rec, seed: int):
    from ..channels import load_channel_map
    from ..instrumentation import SensorConfig

    cmap = load_channel_map()
    config = SensorConfig.lab(seed)
    rng = np.random.default_rng(seed)
    for code, ch in rec.channels.items():
        spec = cmap.find(code)
        if spec is None or spec.group == "input":
            continue
        rms = config.model_for(spec.code, cmap).noise_rms
        if rms > 0:
            ch.values = ch.values + rng.normal(0.0, rms, ch.values.size)
    rec.metadata["sensor_noise"] = f"SensorConfig.lab({seed}) noise_rms per channel, white, seeded"
    return rec


def recovery_space():
    from .space import space_from_args

    return space_from_args([f"{k}:{lo}:{hi}" for k, (lo, hi) in RECOVERY_RANGES.items()])


def recovery_case(noise: bool = False, calibration=RECOVERY_CALIBRATION, validation=RECOVERY_VALIDATION,
                  true=None, nuisance: bool = False, seed: int = 0):
    """(calibration records, validation records, space) of the recovery case (``nuisance``: the
    whole lab nuisance, lab seeds from ``seed``)."""
    true = dict(RECOVERY_TRUE if true is None else true)
    base = 1000 * int(seed)
    cal = [lab_record(t, true, noise=noise, seed=base + i, nuisance=nuisance) for i, t in enumerate(calibration)]
    val = [lab_record(t, true, noise=noise, seed=base + 100 + i, nuisance=nuisance) for i, t in enumerate(validation)]
    return cal, val, recovery_space()


def hidden_truth(seed: int, margin: float = 0.1) -> dict:
    """Hidden true values for the interval check: seed 0 is RECOVERY_TRUE, others uniform in the
    recovery ranges (``margin`` of each range kept clear of its ends), from ``seed``."""
    if int(seed) == 0:
        return dict(RECOVERY_TRUE)
    rng = np.random.default_rng([int(seed), 11])
    return {k: float(lo + (margin + (1 - 2 * margin) * rng.random()) * (hi - lo))
            for k, (lo, hi) in RECOVERY_RANGES.items()}
