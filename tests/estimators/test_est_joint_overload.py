"""Joint overload from measured torques, on synthetic torque traces with known answers."""

import numpy as np
import pytest

from csgc import estimators
from csgc.estimators import EstimatorInputError, JointOverloadEstimator

JOINTS = ("r_shoulder_pitch", "r_elbow", "r_wrist_roll")
EFFORT = {"r_shoulder_pitch": 40.0, "r_elbow": 30.0, "r_wrist_roll": 15.0}
RATE_HZ = 500.0


def make(**kw):
    args = dict(joints=JOINTS, effort_nm=EFFORT, fraction=0.8, hold_s=0.5,
                watch=("r_shoulder_pitch", "r_elbow"))
    args.update(kw)
    return JointOverloadEstimator(**args)


def feed(est, tau_of_t, T, noise_nm=0.0, seed=0):
    rng = np.random.default_rng(seed)
    for t in np.arange(0.0, T, 1.0 / RATE_HZ):
        tau = np.asarray(tau_of_t(float(t)), float) + rng.normal(0.0, noise_nm, len(JOINTS))
        est.update(float(t), tau)
    return est.estimate()


def ramp_elbow(t0, peak_nm):
    """Shoulder at 10 N m; elbow ramps from 5 N m at t0 to ``peak_nm`` over 1 s and stays."""
    def tau(t):
        elbow = 5.0 + (peak_nm - 5.0) * min(1.0, max(0.0, t - t0))
        return [10.0, -elbow, 20.0]  # the sign does not matter: |tau| is judged
    return tau


@pytest.mark.parametrize("peak_nm", [27.0, 29.5])
def test_overload_fires_hold_s_after_the_threshold_crossing(peak_nm):
    e = feed(make(), ramp_elbow(1.0, peak_nm), 4.0, noise_nm=0.05, seed=3)
    t_cross = 1.0 + (0.8 * 30.0 - 5.0) / (peak_nm - 5.0)  # |elbow| reaches 24 N m
    assert e["overloaded"] and e["overload_joint"] == "r_elbow"
    assert e["overload_onset_s"] == pytest.approx(t_cross, abs=0.02)
    assert e["overload_time_s"] == pytest.approx(t_cross + 0.5, abs=0.02)
    assert e["peak_torque_ratio"] == pytest.approx(peak_nm / 30.0, abs=0.01)
    assert e["peak_torque_joint"] == "r_elbow"


def test_below_the_threshold_or_too_short_does_not_fire():
    e = feed(make(), ramp_elbow(1.0, 23.0), 4.0)  # peak 0.77 of the effort
    assert not e["overloaded"] and e["overload_joint"] is None
    assert e["peak_torque_ratio"] == pytest.approx(23.0 / 30.0)
    # above the threshold in bursts of 0.4 s, 0.1 s below between them: never 0.5 s on end
    burst = lambda t: [10.0, 26.0 if (t % 0.5) < 0.4 else 20.0, 0.0]  # noqa: E731
    e = feed(make(), burst, 5.0)
    assert not e["overloaded"] and e["peak_torque_ratio"] == pytest.approx(26.0 / 30.0)


def test_unwatched_joints_are_not_judged_and_reset_forgets():
    wrist_high = lambda t: [10.0, 5.0, 15.0]  # noqa: E731  the wrist at its full effort
    est = make()
    e = feed(est, wrist_high, 2.0)
    assert not e["overloaded"] and e["peak_torque_joint"] == "r_shoulder_pitch"
    e = feed(make(watch=None), wrist_high, 2.0)
    assert e["overloaded"] and e["overload_joint"] == "r_wrist_roll"
    est = make()
    feed(est, ramp_elbow(0.0, 29.0), 3.0)
    assert est.overloaded
    est.reset()
    assert not est.ready and not est.overloaded and est.estimate()["peak_torque_ratio"] is None


def test_fraction_and_hold_come_from_the_arguments():
    e = feed(make(fraction=0.5, hold_s=1.0), lambda t: [21.0 if t >= 1.0 else 0.0, 0, 0], 3.0)
    assert e["overloaded"] and e["overload_joint"] == "r_shoulder_pitch"
    assert e["overload_time_s"] == pytest.approx(2.0, abs=0.003)


def test_bad_inputs_are_refused():
    with pytest.raises(EstimatorInputError):
        make(fraction=0.0)
    with pytest.raises(EstimatorInputError):
        make(hold_s=0.0)
    with pytest.raises(EstimatorInputError):
        make(watch=("left_elbow",))
    with pytest.raises(EstimatorInputError):
        make(effort_nm={"r_shoulder_pitch": 40.0})  # no effort for the elbow
    est = make()
    with pytest.raises(EstimatorInputError):
        est.update(0.0, [1.0, 2.0])
    with pytest.raises(EstimatorInputError):
        est.update(0.0, [1.0, float("nan"), 0.0])
    est.update(1.0, [0.0, 0.0, 0.0])
    with pytest.raises(EstimatorInputError):
        est.update(0.5, [0.0, 0.0, 0.0])


def test_registered_by_name():
    est = estimators.create("joint_overload", joints=JOINTS, effort_nm=EFFORT, fraction=0.8,
                            hold_s=0.5)
    assert isinstance(est, JointOverloadEstimator) and not est.ready
