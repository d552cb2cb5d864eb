"""Operational force update for a door-like constraint (ref. [7] idea)."""

import numpy as np
import pytest

from csgc.estimators import OperationalForceEstimator

DT = 0.005


def simulate(resistance_n, damping_n_s_m=40.0, v_des=0.1, T=6.0, stiffness_n_m=800.0, rng=None, spike_t=None, **kw):
    """Hand under impedance pushing a door: measured force = f_ref + K (x_cmd - x);
    the door moves when that force exceeds its resistance: f = F_r + b v."""
    est = OperationalForceEstimator(**kw)
    d = np.array([0.0, 1.0, 0.0])
    x = x_cmd = 0.0
    refs, errors = [], []
    for k in range(int(T / DT)):
        t = k * DT
        x_cmd += v_des * DT
        f_ref = est.estimate()["operational_force_n"]
        f = f_ref + stiffness_n_m * (x_cmd - x)
        v = max(0.0, (f - resistance_n) / damping_n_s_m)
        x += v * DT
        f_meas = f + (rng.normal(scale=0.5) if rng is not None else 0.0)
        if spike_t is not None and abs(t - spike_t) < DT / 2:
            f_meas += 500.0
        est.update(t, f_meas * d, d, velocity_world=v * d, desired_speed_m_s=v_des)
        refs.append(est.estimate()["operational_force_n"])
        errors.append(x_cmd - x)
    return est, np.array(refs), np.array(errors)


@pytest.mark.parametrize("resistance", [8.0, 20.0])
def test_reference_converges_to_the_force_the_motion_needs(resistance):
    est, refs, errors = simulate(resistance, rng=np.random.default_rng(51))
    needed = resistance + 40.0 * 0.1
    assert refs[-1] == pytest.approx(needed, rel=0.05)
    assert est.ready
    # the impedance tracking error is removed as the reference adapts
    assert abs(errors[-1]) < 0.2 * abs(errors).max()


def test_update_is_rate_limited_and_bounded():
    est, refs, _ = simulate(20.0, max_rate_n_s=10.0, max_force_n=15.0, spike_t=3.0)
    assert np.max(np.abs(np.diff(refs))) <= 10.0 * DT + 1e-9
    assert refs.max() <= 15.0 and refs.min() >= 0.0
    assert refs[-1] == pytest.approx(15.0)  # saturated: the door needs more than the bound
