"""OE reaction force and rising/landing detection (ref. [10], Fig. 9 alpha) on synthetic lifts."""

import numpy as np
import pytest

from csgc.estimators import OEReactionEstimator
from est_synthetic import G, lift_dataset

RISE_TOL_S = 1.0  # at 2 cm/s: detection must come after the true event and within this delay
SLOPE_WINDOW_M = 0.008  # the estimator's default hand travel for the force/height slope


def tolerance_s(speed_m_s: float) -> float:
    """Detection delay bound: the slope window's travel time + persistence + filtering."""
    return SLOPE_WINDOW_M / speed_m_s + 0.2 + 0.1


def run(samples, **kw):
    est = OEReactionEstimator(**kw)
    trace = []
    for s in samples:
        est.update(s["t"], s["p"], s["f"])
        trace.append((s["t"], est.estimate()))
    return est, trace


@pytest.mark.parametrize("mass_kg, speed", [(7.7, 0.02), (4.0, 0.01), (12.0, 0.04)])
def test_rising_and_landing_detected_at_the_right_time(mass_kg, speed):
    W = mass_kg * G
    data, t_lift, t_touch = lift_dataset(W, np.random.default_rng(21), speed_m_s=speed)
    est, trace = run(data)
    e = est.estimate()
    assert e["rising"] and e["landed"]
    assert t_lift <= e["rising_time_s"] <= t_lift + tolerance_s(speed)
    assert t_lift <= e["rising_onset_s"] <= e["rising_time_s"]
    assert abs(e["weight_n"] - W) / W < 0.02
    assert t_touch <= e["landing_time_s"] <= t_touch + tolerance_s(speed)
    # while lifted and held (between detection + weight window and touchdown) the OE reaction is ~0
    held = [x["oe_reaction_force_n"] for t, x in trace if e["rising_time_s"] + 0.6 < t < t_touch - 0.2]
    assert held and max(abs(v) for v in held) < 0.05 * W
    # before the weight is known there is no OE reaction estimate
    assert trace[10][1]["oe_reaction_force_n"] is None and not trace[10][1]["rising"]


def test_heavier_object_lifts_later_and_weighs_more():
    """No hard-coding: the detection time and the weight follow the generating mass."""
    times, weights = [], []
    for m in (5.0, 10.0):
        data, t_lift, _ = lift_dataset(m * G, np.random.default_rng(22))
        est, _ = run(data)
        times.append(est.estimate()["rising_time_s"])
        weights.append(est.estimate()["weight_n"])
    assert times[1] > times[0] + 1.0
    assert weights[1] == pytest.approx(2 * weights[0], rel=0.03)


def test_no_rising_on_noise_alone_or_on_an_object_that_never_lifts():
    rng = np.random.default_rng(23)
    # empty hands rising: only noise
    data, _, _ = lift_dataset(0.0, rng, rise_travel_m=0.1)
    est, _ = run(data)
    assert not est.estimate()["rising"]
    # object too heavy to lift within the travel: the force keeps growing
    data, _, _ = lift_dataset(400.0, rng, rise_travel_m=0.1)
    est, _ = run(data)
    assert not est.estimate()["rising"]
    assert est.estimate()["oe_reaction_force_n"] is None


def test_pause_while_loading_is_not_taken_for_rising():
    """The force stops growing because the hands stop, not because the object lifted."""
    W = 7.7 * G
    data, t_lift, _ = lift_dataset(W, np.random.default_rng(24), pause=(0.025, 2.0))
    est, _ = run(data)
    e = est.estimate()
    assert e["rising"]
    assert t_lift <= e["rising_time_s"] <= t_lift + RISE_TOL_S


def test_weight_hint_gives_the_oe_reaction_during_loading():
    W = 7.7 * G
    data, t_lift, _ = lift_dataset(W, np.random.default_rng(25))
    est = OEReactionEstimator(weight_hint_n=W)
    for s in data:
        est.update(s["t"], s["p"], s["f"])
        if abs(s["t"] - (0.5 + 0.5 * (t_lift - 0.5))) < 1e-9:  # halfway through the loading
            mid = est.estimate()["oe_reaction_force_n"]
    assert mid == pytest.approx(W / 2, abs=2.0)
    assert est.ready


def test_grasp_already_carrying_the_weight_rises_as_soon_as_the_hands_rise():
    """A stiff grasp may take the whole weight before the lift: saturated from the start."""
    W = 7.7 * G
    data, t_lift, t_touch = lift_dataset(W, np.random.default_rng(26), preloaded=True)
    est, _ = run(data)
    e = est.estimate()
    assert e["rising"]
    assert t_lift <= e["rising_time_s"] <= t_lift + tolerance_s(0.02)
    assert e["weight_n"] == pytest.approx(W, rel=0.02)
    # a static hold with the weight in the hands (hands not rising) is not rising
    static = [s for s in data if s["t"] < t_lift]
    assert not run(static)[0].estimate()["rising"]
