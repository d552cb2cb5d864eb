"""Estimators sampled at their own rate (``rate_hz``) below the control rate."""

import math

import numpy as np
import pytest

from csgc.estimators import InclinationEstimator, ResistanceEstimator
from est_synthetic import push_dataset, rot_x, rot_y, small_random_rotation


def test_rate_takes_one_call_per_period_at_a_fixed_tick():
    est = ResistanceEstimator(rate_hz=50.0)
    taken = [est._due(k * 0.002) for k in range(100)]  # 500 Hz calls
    assert [k for k, due in enumerate(taken) if due] == list(range(0, 100, 10))
    est.reset()  # forgets the schedule: the next call is taken
    assert est._due(0.5) and not est._due(0.51)
    assert all(ResistanceEstimator()._due(k * 0.002) for k in range(5))  # no rate: every call


@pytest.mark.parametrize("bad", [0.0, -5.0, math.inf, math.nan])
def test_rate_must_be_positive_and_finite(bad):
    with pytest.raises(ValueError, match="rate_hz"):
        ResistanceEstimator(rate_hz=bad)
    with pytest.raises(ValueError, match="rate_hz"):
        InclinationEstimator(rate_hz=bad)


def test_resistance_at_50_hz_agrees_with_every_tick_within_the_standard_errors():
    """A 500 Hz push fed to a full-rate and a 50 Hz estimator: the same force and moment
    within their standard errors (the 50 Hz one has a tenth of the samples)."""
    data = push_dataset(7.5, 0.8, np.random.default_rng(21), rate_hz=500.0,
                        moment_model="coulomb", turn_rate_amp_rad_s=0.1)
    full, slow = ResistanceEstimator(), ResistanceEstimator(rate_hz=50.0)
    for s in data:
        full.update(s["t"], s["p"], s["f"], s["n"])
        slow.update(s["t"], s["p"], s["f"], s["n"])
    a, b = full.estimate(), slow.estimate()
    assert b["resistance_moment_model"] == a["resistance_moment_model"] == "coulomb"
    n_a, n_b = a["n_samples"], b["n_samples"]
    assert n_b == pytest.approx(n_a / 10, rel=0.05)
    for key in ("resistance_force", "resistance_moment"):
        unit = "_n" if key == "resistance_force" else "_nm"
        va, vb = a[key + unit], b[key + unit]
        se = math.hypot(a[key + "_se" + unit], b[key + "_se" + unit])
        assert abs(va - vb) < 3 * se, (key, va, vb, se)
    assert b["resistance_force_n"] == pytest.approx(7.5, rel=0.02)
    assert b["resistance_moment_nm"] == pytest.approx(0.8, rel=0.03)


def test_skipped_calls_change_nothing_and_estimate_returns_a_copy():
    data = push_dataset(7.5, 0.8, np.random.default_rng(22), rate_hz=500.0)
    est = ResistanceEstimator(rate_hz=50.0, moment_model="steady")
    for s in data[:2000]:
        est.update(s["t"], s["p"], s["f"], s["n"])
    before = est.estimate()
    before["resistance_force_world_n"][0] = 99.0  # the caller's copy
    s = data[1999]  # the last one taken was data[1990]: the next is due at data[2000]
    est.update(s["t"] + 0.001, s["p"] * 0 + 5.0, s["f"] * 0 + 80.0, s["n"])  # skipped
    after = est.estimate()
    assert after["resistance_force_world_n"][0] != 99.0
    assert after["n_samples"] == est.n_samples
    assert after == {**before, "resistance_force_world_n": after["resistance_force_world_n"]}


def test_inclination_at_50_hz_detects_the_same_tumble_within_a_period():
    rng = np.random.default_rng(23)
    full = InclinationEstimator()
    slow = InclinationEstimator(rate_hz=50.0)
    R_h = [rot_x(-math.pi / 2), rot_x(math.pi / 2)]
    for k in range(2000):  # 4 s at 500 Hz, tilting from 2 s at 6 deg/s
        t = k * 0.002
        theta = 0.0 if t < 2.0 else math.radians(6.0 * (t - 2.0))
        R = np.array([small_random_rotation(rng, math.radians(0.2)) @ rot_y(theta) @ r
                      for r in R_h])
        full.update(t, R)
        slow.update(t, R)
    a, b = full.estimate(), slow.estimate()
    assert a["tumbling"] and b["tumbling"]
    assert abs(b["tumbling_time_s"] - a["tumbling_time_s"]) <= 0.02 + 0.02
    assert b["inclination_deg"] == pytest.approx(a["inclination_deg"], abs=0.3)
