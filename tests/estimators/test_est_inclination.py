"""Inclination from hand orientations and tumbling detection (Fig. 9 beta)."""

import math

import numpy as np
import pytest

from csgc.estimators import InclinationEstimator
from est_synthetic import axis_angle, rot_x, rot_z, small_random_rotation

RATE_HZ = 200.0


def hands_for(R_obj, rng, noise_deg=0.3):
    """Two hands rigidly attached to the object, with small orientation noise."""
    R_h = [rot_x(-math.pi / 2) @ rot_z(0.2), rot_x(math.pi / 2)]
    return np.array([small_random_rotation(rng, math.radians(noise_deg)) @ R_obj @ Rh for Rh in R_h])


def run(theta_deg_of_t, T, rng, axis=(0.0, 1.0, 0.0), yaw_rate=0.2, **kw):
    """Object yawing on the floor (pushed around) while tilting by theta(t) about ``axis``."""
    est = InclinationEstimator(**kw)
    trace = []
    R_base = rot_z(0.7)
    for t in np.arange(0.0, T, 1.0 / RATE_HZ):
        yaw = rot_z(yaw_rate * t)
        R_obj = axis_angle(yaw @ np.asarray(axis), math.radians(theta_deg_of_t(t))) @ yaw @ R_base
        est.update(float(t), hands_for(R_obj, rng))
        trace.append((float(t), est.estimate()))
    return est, trace


def tumble(t0=2.0, rate=1.5):
    """Inclination 0 until t0, then growing quadratically (an accelerating tumble), deg."""
    return lambda t: 0.0 if t < t0 else min(20.0, 10.0 * ((t - t0) / rate) ** 2)


@pytest.mark.parametrize("threshold", [5.0, 8.0])
def test_tumbling_detected_shortly_after_the_threshold_crossing(threshold):
    est, trace = run(tumble(), 5.0, np.random.default_rng(31), threshold_deg=threshold, release_deg=threshold - 2)
    t_cross = 2.0 + 1.5 * math.sqrt(threshold / 10.0)  # true crossing of the threshold
    e = est.estimate()
    assert e["tumbling"]
    assert t_cross <= e["tumbling_time_s"] <= t_cross + 0.3  # filter lag + minimum duration
    # inclination tracks the truth (after the filter settles) and ignores the yaw
    for t, x in trace:
        if t in (1.0, 2.5, 4.5):
            assert x["inclination_deg"] == pytest.approx(tumble()(t), abs=1.0)


def test_no_detection_on_noise_yaw_sway_below_threshold_or_a_short_spike():
    rng = np.random.default_rng(32)
    est, trace = run(lambda t: 0.0, 3.0, rng, yaw_rate=0.5)
    assert not est.tumbling and max(x["inclination_deg"] for _, x in trace) < 1.0
    est, _ = run(lambda t: 4.0 * math.sin(2 * math.pi * t), 4.0, rng)
    assert not est.tumbling
    est, _ = run(lambda t: 12.0 if 1.0 <= t < 1.03 else 0.0, 3.0, rng)
    assert not est.tumbling


def test_tilt_axis_and_reference_reset():
    rng = np.random.default_rng(33)
    est, _ = run(lambda t: 6.0, 1.0, rng, axis=(1.0, 0.0, 0.0), yaw_rate=0.0)
    # the first sample was already tilted: it is the reference, so no inclination
    assert est.estimate()["inclination_deg"] < 1.0
    est = InclinationEstimator()
    est.set_reference(hands_for(np.eye(3), rng, 0.0))
    est.update(0.0, hands_for(axis_angle([1, 0, 0], math.radians(6.0)), rng, 0.0))
    e = est.estimate()
    assert e["inclination_raw_deg"] == pytest.approx(6.0, abs=1e-6)
    assert np.allclose(e["tilt_axis_world"], [1, 0, 0], atol=1e-6)
    assert est.confidence == pytest.approx(1.0)


def test_disagreeing_hands_lower_the_confidence():
    est = InclinationEstimator(max_hand_disagreement_deg=5.0)
    R0 = np.array([np.eye(3), np.eye(3)])
    est.update(0.0, R0)
    est.update(0.01, np.array([np.eye(3), axis_angle([0, 1, 0], math.radians(4.0))]))
    assert est.estimate()["hand_disagreement_deg"] == pytest.approx(4.0, abs=1e-6)
    assert est.confidence == pytest.approx(0.2, abs=1e-6)
