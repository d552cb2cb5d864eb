"""Mass and COM from hand wrenches (Harada 2005) on synthetic holds with known values."""

import math

import numpy as np
import pytest

from csgc.estimators import MassComEstimator, SensorTare, hand_wrench_on_object_world
from est_synthetic import G, carry_dataset, rot_x, rot_z


def run(samples, **kw):
    est = MassComEstimator(gravity_m_s2=G, **kw)
    for s in samples:
        est.update(s["t"], s["p"], s["R"], s["f"], s["n"])
    return est, est.estimate()


@pytest.mark.parametrize("mass, com", [(7.7, (0.05, 0.01, 0.10)), (4.0, (-0.08, 0.03, -0.04)), (12.0, (0.0, -0.05, 0.2))])
def test_noiseless_recovers_mass_and_full_com(mass, com):
    est, e = run(carry_dataset(mass, com, np.random.default_rng(1)))
    assert est.ready
    assert abs(e["mass_kg"] - mass) / mass < 1e-3
    assert e["com_observable"] == [True, True, True]
    assert np.max(np.abs(np.array(e["com_m"]) - com)) < 1e-3
    # the fast transport phase was gated out
    assert est.rejected_samples > 100


def test_realistic_noise_mass_within_one_percent_and_com_within_its_uncertainty():
    mass, com = 7.7, np.array([0.05, 0.01, 0.10])
    est, e = run(carry_dataset(mass, com, np.random.default_rng(2), force_noise_n=0.5, moment_noise_nm=0.05))
    assert abs(e["mass_kg"] - mass) / mass < 0.01
    assert 0 < e["mass_std_kg"] < 0.02
    err = np.abs(np.array(e["com_m"]) - com)
    std = np.array(e["com_std_m"])
    assert np.all(err < 0.002)  # 2 mm
    assert np.all(err < 4 * std + 1e-4)  # the reported uncertainty is honest


def test_level_hold_does_not_observe_the_vertical_com_offset():
    mass, com = 7.7, (0.05, 0.01, 0.10)
    _, e = run(carry_dataset(mass, com, np.random.default_rng(3), tilt_deg=0.0, include_transport=False))
    assert e["com_observable"] == [True, True, False]
    assert e["com_std_m"][2] is None  # infinite
    assert abs(e["com_m"][0] - com[0]) < 1e-3 and abs(e["com_m"][1] - com[1]) < 1e-3
    assert e["com_m"][2] == 0.0  # the prior


def test_without_gating_the_transport_biases_the_estimate():
    mass, com = 7.7, (0.05, 0.01, 0.10)
    data = carry_dataset(mass, com, np.random.default_rng(4))
    # read the estimate halfway through the transport (while the object has been accelerating)
    data = [s for s in data if s["t"] < s["phase_T"] + 0.75]
    _, gated = run(data)
    _, ungated = run(data, max_speed_m_s=1e9, max_angular_speed_rad_s=1e9)
    # the upward acceleration adds m*a to the hands' force: |F|/g overestimates the mass
    err_g = abs(gated["mass_kg"] - mass) / mass
    err_u = abs(ungated["mass_kg"] - mass) / mass
    assert err_g < 1e-3 and err_u > 5 * err_g


def test_rotating_the_scene_about_the_vertical_rotates_the_com_estimate():
    mass, com = 6.0, np.array([0.06, -0.02, 0.08])
    Q = rot_z(math.radians(70.0))
    shift = np.array([1.5, -2.0, 0.0])
    _, e0 = run(carry_dataset(mass, com, np.random.default_rng(5)))
    _, e1 = run(carry_dataset(mass, com, np.random.default_rng(5), Q_world_scene=Q, p_world_scene=shift))
    # hold axes = world axes at the first sample: the estimate turns with the scene
    assert np.allclose(e1["com_m"], Q @ np.array(e0["com_m"]), atol=1e-6)
    assert np.allclose(e1["com_world_m"], Q @ np.array(e0["com_world_m"]) + shift, atol=1e-6)
    # hold axes given as the (rotated) trunk axes: the estimate in that frame is unchanged
    _, e2 = run(carry_dataset(mass, com, np.random.default_rng(5), Q_world_scene=Q, p_world_scene=shift), R_world_axes0=Q)
    assert np.allclose(e2["com_m"], e0["com_m"], atol=1e-6)
    assert e1["mass_kg"] == pytest.approx(e0["mass_kg"], rel=1e-9)


def test_raw_sensor_readings_with_offsets_through_tare_and_conversion():
    """Readings in sensor frames, reaction sign, constant offsets removed by the tare."""
    mass, com = 7.7, np.array([0.04, 0.0, 0.06])
    rng = np.random.default_rng(6)
    data = carry_dataset(mass, com, rng)
    f_off = np.array([[1.5, -2.0, 3.0], [-0.7, 0.4, -2.5]])
    n_off = np.array([[0.1, 0.05, -0.2], [0.0, -0.1, 0.3]])
    tare = SensorTare()
    for _ in range(50):  # before contact: only the offsets (plus noise)
        tare.add(f_off + rng.normal(scale=0.01, size=(2, 3)), n_off + rng.normal(scale=0.001, size=(2, 3)))
    est = MassComEstimator(gravity_m_s2=G)
    for s in data:
        R = s["R"]
        f_sensor = -np.einsum("kji,kj->ki", R, s["f"]) + f_off  # force on the hand, sensor frame
        n_sensor = -np.einsum("kji,kj->ki", R, s["n"]) + n_off
        f_w, n_w = hand_wrench_on_object_world(f_sensor, n_sensor, R, tare=tare)
        est.update(s["t"], s["p"], R, f_w, n_w)
    e = est.estimate()
    assert abs(e["mass_kg"] - mass) / mass < 2e-3
    assert np.max(np.abs(np.array(e["com_m"]) - com)) < 2e-3
    # without the tare the offsets bias the mass
    est2 = MassComEstimator(gravity_m_s2=G)
    for s in data:
        R = s["R"]
        f_sensor = -np.einsum("kji,kj->ki", R, s["f"]) + f_off
        n_sensor = -np.einsum("kji,kj->ki", R, s["n"]) + n_off
        est2.update(s["t"], s["p"], R, *hand_wrench_on_object_world(f_sensor, n_sensor, R))
    assert abs(est2.estimate()["mass_kg"] - mass) / mass > 0.01


def test_not_ready_before_enough_samples_and_reset():
    data = carry_dataset(5.0, (0, 0, 0.1), np.random.default_rng(7))
    est = MassComEstimator(gravity_m_s2=G, min_samples=20)
    assert not est.ready and est.estimate()["mass_kg"] is None
    for s in data[:10]:
        est.update(s["t"], s["p"], s["R"], s["f"], s["n"])
    assert not est.ready
    est.reset()
    assert est.n_samples == 0


def test_hold_frame_follows_the_hands_rotation():
    est = MassComEstimator()
    p = np.array([[0, 0.2, 1.0], [0, -0.2, 1.0]])
    R0 = np.array([rot_x(-1.0), rot_x(1.0)])
    est.hold_frame(p, R0)
    Rt = rot_z(0.3)
    o, R_hold = est.hold_frame(p, np.einsum("ij,kjl->kil", Rt, R0))
    assert np.allclose(R_hold, Rt) and np.allclose(o, [0, 0, 1.0])


def test_true_com_expressed_in_the_hold_frame_matches_the_estimate_and_explicit_frames_work():
    mass, com = 7.7, np.array([0.05, 0.01, 0.10])
    data = carry_dataset(mass, com, np.random.default_rng(8), include_transport=False)
    est, e = run(data)
    assert np.allclose(est.express_in_hold_frame(data[-1]["com_world"]), e["com_m"], atol=1e-3)
    # an explicit frame 0.1 m along the hold frame's x axis: the COM shifts by -0.1 in x
    est2 = MassComEstimator(gravity_m_s2=G)
    for s in data:
        o, R_hold = est2.hold_frame(s["p"], s["R"])
        est2.update(s["t"], s["p"], s["R"], s["f"], s["n"], p_world_frame=o + R_hold[:, 0] * 0.1, R_world_frame=R_hold)
    assert np.allclose(est2.estimate()["com_m"], com - [0.1, 0.0, 0.0], atol=1e-3)
