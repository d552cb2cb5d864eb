"""Hinge resistance fit on a synthetic door: the hand starts and stops a leaf of known
inertia against a known resistance; the fit recovers both, the plain mean does not."""

import numpy as np
import pytest

from csgc.estimators import create
from csgc.estimators.hinge_resistance import HingeResistanceEstimator

DT = 0.002
RESIST_NM = 1.2
INERTIA = 2.7


def _rate_profile(t):
    """Pushes of 2.4 s: 0.3 s up to 0.1 rad/s, 2 s steady, a 0.1 s stop, 1 s at rest."""
    tc = t % 3.4
    if tc < 0.3:
        return 0.1 * tc / 0.3
    if tc < 2.3:
        return 0.1
    if tc < 2.4:
        return 0.1 * (2.4 - tc) / 0.1
    return 0.0


def _run(est, seed=0, noise_nm=0.2, resist=RESIST_NM, inertia=INERTIA):
    rng = np.random.default_rng(seed)
    angle, rate_prev = 0.0, 0.0
    for k in range(int(5 * 3.4 / DT)):
        t = k * DT
        rate = _rate_profile(t)
        acc = (rate - rate_prev) / DT
        rate_prev = rate
        angle += rate * DT
        torque = (resist + inertia * acc) if rate > 0 else 0.5 * resist  # static friction at rest
        est.update(t, angle, torque + noise_nm * rng.standard_normal())
    return est.estimate()


def test_fit_recovers_the_resistance_and_the_inertia():
    e = _run(HingeResistanceEstimator())
    assert e["hinge_resistance_nm"] == pytest.approx(RESIST_NM, rel=0.03)
    assert e["leaf_inertia_kgm2"] == pytest.approx(INERTIA, rel=0.1)
    # the plain mean over the moving ticks is biased by the quick stops (the slow starts
    # and the quick stops do not cancel once the ticks below the threshold are left out)
    assert abs(e["hinge_torque_mean_nm"] - RESIST_NM) > 2 * abs(e["hinge_resistance_nm"] - RESIST_NM)


@pytest.mark.parametrize("resist", [0.5, 3.2])
def test_the_estimate_follows_the_true_resistance(resist):
    e = _run(create("hinge_resistance"), seed=1, resist=resist)
    assert e["hinge_resistance_nm"] == pytest.approx(resist, rel=0.05)


def test_not_ready_and_no_estimate_before_the_leaf_moves():
    est = HingeResistanceEstimator(min_samples_s=1.0)
    for k in range(500):
        est.update(k * DT, 0.3, 0.8)  # held still: no sample
    assert not est.ready
    assert est.estimate()["hinge_resistance_nm"] is None
    angle = 0.3
    for k in range(500, 1500):
        angle += 0.1 * DT
        est.update(k * DT, angle, 1.0)
    assert est.ready and est.estimate()["moving_s"] > 1.0
    # steady turning at a constant torque: the resistance is that torque
    assert est.estimate()["hinge_resistance_nm"] == pytest.approx(1.0, rel=0.01)
