"""Corridor methods checked against the field's own references: the point-wise method against the
corridors distributed with the NBDL volunteer data, the arc-length method against arcgen-python
(GPL-3, a test-only oracle: thor_twin never imports it)."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import shared_data

from thor_twin.errors import InputDataError, UnknownNameError
from thor_twin.rating import characteristic_corridor
from thor_twin.rating.corridors import CORRIDOR_METHODS, _pchip_eval, _pchip_slopes, arclength_corridor

NBDL_CHANNELS = ("Head_XAccel", "Head_ZAccel", "Head_YrotAccel", "Head_XDisp", "Head_ZDisp", "Head_YrotDisp",
                 "T1_XAccel", "T1_ZAccel", "T1_XDisp", "T1_ZDisp", "T1_YrotDisp")


def _nbdl(channel):
    import scipy.io

    base = shared_data("nbdl_15g_frontal")
    runs = scipy.io.loadmat(base / f"{channel}.mat", squeeze_me=True, struct_as_record=False)["responseCurves"]
    shipped = scipy.io.loadmat(base / f"{channel}_PointWiseAvg.mat")
    return [(r.data[:, 0], r.data[:, 1]) for r in runs], shipped


@pytest.mark.parametrize("channel", NBDL_CHANNELS)
def test_pointwise_reproduces_the_shipped_nbdl_corridors(channel):
    """The *_PointWiseAvg.mat files are mean and mean -/+ 1 sample SD (n - 1) of the 7 runs at
    each time: reproduced to 1e-12 of the signal range (acceptance: 1 %)."""
    curves, shipped = _nbdl(channel)
    cor = characteristic_corridor(curves, k=1.0, method="point-wise")
    assert cor.method == "point-wise" and cor.n_curves == 7
    span = max(y.max() for _, y in curves) - min(y.min() for _, y in curves)
    np.testing.assert_array_equal(cor.t, shipped["pointAvg"][:, 0])
    for ours, key in ((cor.average, "pointAvg"), (cor.lower, "innerCorr"), (cor.upper, "outerCorr")):
        assert np.max(np.abs(ours - shipped[key][:, 1])) <= 1e-12 * span, key
    # population SD (n) would not reproduce them: the check can tell the two apart
    pop = np.array([y for _, y in curves]).std(axis=0)
    assert np.max(np.abs(cor.average + pop - shipped["outerCorr"][:, 1])) > 5e-3 * span


def test_pointwise_on_different_time_bases_and_errors():
    t1 = np.arange(0, 0.2, 1e-3)
    t2 = np.arange(0.01, 0.25, 1e-3)
    cor = characteristic_corridor([(t1, 2 * t1), (t2, 2 * t2 + 1)], method="point-wise")
    assert cor.t[0] == pytest.approx(0.01) and cor.t[-1] <= 0.2 + 1e-12
    np.testing.assert_allclose(cor.average, 2 * cor.t + 0.5, atol=1e-12)
    np.testing.assert_allclose(cor.half_width, np.full(cor.t.size, np.sqrt(0.5)), atol=1e-12)
    with pytest.raises(InputDataError, match="no common time span"):
        characteristic_corridor([(t1, t1), (t1 + 1.0, t1)], method="point-wise")
    with pytest.raises(UnknownNameError, match="point-wise, arc-length"):
        characteristic_corridor([(t1, t1), (t1, t1)], method="ellipse")
    assert CORRIDOR_METHODS == ("point-wise", "arc-length")


def test_pchip_equals_scipy():
    from scipy.interpolate import PchipInterpolator

    rng = np.random.default_rng(1)
    for trial in range(50):
        k = int(rng.integers(3, 7))
        x = np.sort(rng.uniform(0, 1, (3, k)), axis=1)
        y = rng.normal(size=(3, k)) if trial % 2 else np.sort(rng.normal(size=(3, k)), axis=1)
        q = np.tile(np.linspace(x.min(), x.max(), 50), (3, 1))
        ours = _pchip_eval(x, y, _pchip_slopes(x, y), q)
        for i in range(3):
            np.testing.assert_allclose(ours[i], PchipInterpolator(x[i], y[i])(q[i]), rtol=1e-12, atol=1e-12)


def _shifted_family(n=4, seed=2):
    """Pulses whose peaks come at different times and sizes (what registration is for)."""
    rng = np.random.default_rng(seed)
    t = np.arange(0, 0.2, 1e-3)
    return [(t, rng.normal(10, 1) * np.exp(-((t - rng.normal(0.08, 0.008)) / 0.02) ** 2)
             - rng.normal(3, 0.3) * np.exp(-((t - 0.14) / 0.015) ** 2)) for _ in range(n)]


def _arcgen(curves, n_points, n_warp, res=120):
    """arcgen-python on the same curves (its grid has 1/0 where an SD is zero: numpy warns)."""
    arcgen = pytest.importorskip("arcgen.arcgen")
    avg, inner, outer, signals, debug = arcgen.arcgen([np.column_stack(c) for c in curves],
                                                      nResamplePoints=n_points, CorridorRes=res,
                                                      nWarpCtrlPts=n_warp)
    return avg, inner, outer, signals, debug


def _corridor_distance(cor, poly, span):
    """Distance (in value, / span) of ARCGen's corridor points from our nearer bound, away from
    the ends where the envelope turns vertical."""
    sel = (poly[:, 0] > cor.t[0] + 0.1 * (cor.t[-1] - cor.t[0])) & (poly[:, 0] < cor.t[-1] - 0.1 * (cor.t[-1] - cor.t[0]))
    up, lo = np.interp(poly[sel, 0], cor.t, cor.upper), np.interp(poly[sel, 0], cor.t, cor.lower)
    return np.minimum(np.abs(poly[sel, 1] - up), np.abs(poly[sel, 1] - lo)) / span


@pytest.mark.filterwarnings("ignore:divide by zero:RuntimeWarning")
def test_arclength_without_registration_equals_arcgen():
    curves = _shifted_family()
    span = max(y.max() for _, y in curves) - min(y.min() for _, y in curves)
    avg, inner, outer, _, debug = _arcgen(curves, 80, 0)
    cor = arclength_corridor(curves, n_points=80, n_warp=0)
    np.testing.assert_allclose(np.column_stack((cor.t_mean, cor.y_mean)), avg, rtol=0, atol=1e-12 * span)
    np.testing.assert_allclose(np.column_stack((cor.sd_t, cor.sd_y)), debug["stDev"], rtol=0, atol=1e-12 * span)
    # ARCGen traces the same ellipse envelope by marching squares on a 120 x 120 grid
    for poly in (inner, outer):
        assert np.median(_corridor_distance(cor, poly, span)) < 0.003
        assert np.max(_corridor_distance(cor, poly, span)) < 0.02


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore:divide by zero:RuntimeWarning")
def test_arclength_with_registration_agrees_with_arcgen():
    curves = _shifted_family()
    span = max(y.max() for _, y in curves) - min(y.min() for _, y in curves)
    avg, inner, outer, signals, debug = _arcgen(curves, 80, 2)
    # 1. the registration ARCGen found gives ARCGen's mean and SD exactly in our code
    ctrl = [s["warpControlPoints"][1:-1] for s in signals]
    given = arclength_corridor(curves, n_points=80, control_points=([c[:, 0] for c in ctrl], [c[:, 1] for c in ctrl]))
    np.testing.assert_allclose(np.column_stack((given.t_mean, given.y_mean)), avg, rtol=0, atol=1e-9 * span)
    np.testing.assert_allclose(np.column_stack((given.sd_t, given.sd_y)), debug["stDev"], rtol=0, atol=1e-9 * span)
    # 2. our own fit: as good a correlation, and the same average and corridor
    cor = arclength_corridor(curves, n_points=80, n_warp=2)
    reg = cor.registration
    assert reg["converged"] and reg["correlation_after"] > reg["correlation_before"]
    assert reg["correlation_after"] == pytest.approx(debug["warpedMeanCorrScore"], abs=2e-3)
    assert np.max(np.abs(cor.y_mean - avg[:, 1])) < 0.01 * span
    assert np.max(np.abs(cor.t_mean - avg[:, 0])) < 0.01 * 0.2
    for poly in (inner, outer):
        assert np.median(_corridor_distance(cor, poly, span)) < 0.005


def test_registration_sharpens_a_shifted_family():
    """Registration lines up the shifted peaks: the registered average peaks higher than the
    unregistered one (which smears them) and closer to the curves' mean peak."""
    curves = _shifted_family(n=5, seed=4)
    plain = arclength_corridor(curves, n_points=80, n_warp=0)
    reg = arclength_corridor(curves, n_points=80, n_warp=2)
    mean_peak = np.mean([y.max() for _, y in curves])
    assert abs(reg.y_mean.max() - mean_peak) < abs(plain.y_mean.max() - mean_peak)
    assert reg.method == plain.method == "arc-length" and reg.registration["n_warp"] == 2
    with pytest.raises(InputDataError, match="increase strictly"):
        arclength_corridor(curves, control_points=(np.full((5, 1), 0.5), np.full((5, 1), 1.2)))
