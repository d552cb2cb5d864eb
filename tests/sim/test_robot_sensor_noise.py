"""The seeded sensor noise model: statistics, determinism, dropout holding the last value."""

from __future__ import annotations

import numpy as np
import pytest

from csgc.sim.noise import CHANNELS, NoiseConfig, SensorNoise
from csgc.sim.sensors import SensorFrame


def _frame(t: float, value: float = 0.0) -> SensorFrame:
    return SensorFrame(
        t=t,
        q=np.full(28, value),
        dq=np.zeros(28),
        hand_q={"left_hand": np.full(2, value), "right_hand": np.zeros(2)},
        wrench={
            k: np.full(6, value) for k in ("left_hand", "right_hand", "left_foot", "right_foot")
        },
        imu_quat_wxyz=np.array([1.0, 0.0, 0.0, 0.0]),
        imu_gyro=np.zeros(3),
        imu_acc=np.array([0.0, 0.0, 9.81]),
    )


def test_gaussian_statistics_per_channel():
    noise = SensorNoise(
        NoiseConfig(q_std=0.01, force_std=2.0, torque_std=0.1, acc_std=0.05, attitude_std=0.01),
        seed=3,
    )
    frames = [noise.apply(_frame(i * 0.002)) for i in range(2000)]
    q = np.array([f.q for f in frames])
    force = np.array([f.wrench["left_foot"][:3] for f in frames])
    torque = np.array([f.wrench["left_foot"][3:] for f in frames])
    assert q.std() == pytest.approx(0.01, rel=0.05) and abs(q.mean()) < 1e-3
    assert force.std() == pytest.approx(2.0, rel=0.05)
    assert torque.std() == pytest.approx(0.1, rel=0.05)
    assert np.array([f.dq for f in frames]).std() == 0.0  # a zero std leaves the channel exact
    quats = np.array([f.imu_quat_wxyz for f in frames])
    assert np.allclose(np.linalg.norm(quats, axis=1), 1.0)
    tilt = 2 * np.arccos(np.clip(quats[:, 0], -1, 1))
    # attitude_std is the roll and pitch error (drawn per read without a time constant);
    # the yaw error comes from the gyro, exact here
    assert np.sqrt(np.mean(tilt**2)) == pytest.approx(0.01 * np.sqrt(2), rel=0.1)


def test_same_seed_same_stream_other_seed_differs():
    cfg = NoiseConfig(q_std=0.01, force_std=1.0, dropout_prob=0.2)
    a = [SensorNoise(cfg, seed=7).apply(_frame(0.0)).q for _ in range(2)]
    b = SensorNoise(cfg, seed=8).apply(_frame(0.0)).q
    assert np.array_equal(a[0], a[1])
    assert not np.array_equal(a[0], b)


def test_random_dropout_repeats_last_value():
    noise = SensorNoise(NoiseConfig(dropout_prob=0.3), seed=1)
    held = 0
    previous = None
    for i in range(1000):
        out = noise.apply(_frame(i * 0.002, value=float(i)))
        if out.q[0] != i:
            held += 1
            assert out.q[0] == previous  # a stale copy of the last delivered value
        previous = out.q[0]
    assert held / 1000 == pytest.approx(0.3, abs=0.05)


def test_forced_dropout_window_holds_one_channel_only():
    noise = SensorNoise(NoiseConfig(), seed=0)
    noise.drop("wrench:left_hand", 0.1, 0.2)
    outs = [noise.apply(_frame(t, value=t)) for t in (0.05, 0.1, 0.15, 0.2)]
    assert [o.wrench["left_hand"][0] for o in outs] == [0.05, 0.05, 0.05, 0.2]
    assert [o.wrench["right_hand"][0] for o in outs] == [0.05, 0.1, 0.15, 0.2]
    assert [o.q[0] for o in outs] == [0.05, 0.1, 0.15, 0.2]
    with pytest.raises(ValueError, match="unknown sensor channel"):
        noise.drop("wrench:nose", 0, 1)
    assert "imu" in CHANNELS and "hand_q:left_hand" in CHANNELS


def test_invalid_config_is_rejected():
    with pytest.raises(ValueError):
        NoiseConfig(force_std=-1.0)
    with pytest.raises(ValueError):
        NoiseConfig(dropout_prob=1.5)


# ---- the datasheet model of ``csgc run --noise`` (figures and sources: docs/noise.md) -----

DATASHEET = NoiseConfig.datasheet()


def test_the_datasheet_model_adds_noise_to_every_sensor_and_says_what():
    figures = DATASHEET.figures()
    for name in ("encoder_step_rad", "force_std", "torque_std", "ft_offset_force_std",
                 "ft_drift_force", "gyro_std", "gyro_bias_std", "acc_std", "acc_bias_std",
                 "attitude_std"):
        assert figures[name] > 0, name
    assert "dropout_prob" not in figures  # lost packets are a fault, not the default
    assert "force_std 0.1 N" in DATASHEET.describe()
    assert NoiseConfig().describe() == "no sensor noise"
    # the documented figures themselves
    assert DATASHEET.encoder_step_rad == pytest.approx(2 * np.pi / 400_000)
    assert DATASHEET.gyro_std == pytest.approx(np.radians(0.007) * np.sqrt(500))
    assert DATASHEET.gyro_bias_std == pytest.approx(np.radians(10.0) / 3600)
    assert DATASHEET.acc_std == pytest.approx(120e-6 * 9.81 * np.sqrt(500))
    assert DATASHEET.attitude_std == pytest.approx(np.radians(0.2))


def test_the_datasheet_model_changes_wrenches_and_gyro_by_the_documented_amount():
    noise = SensorNoise(DATASHEET, seed=11)
    frames, offsets = [], []
    for i in range(4000):
        frames.append(noise.apply(_frame(i * 0.002)))
        offsets.append(noise.ft_offsets["right_hand"].copy())
    force = np.array([f.wrench["right_hand"][:3] for f in frames])
    torque = np.array([f.wrench["right_hand"][3:] for f in frames])
    gyro = np.array([f.imu_gyro for f in frames])
    # white noise: consecutive differences cancel the slowly varying offset and bias
    assert np.diff(force, axis=0).std() / np.sqrt(2) == pytest.approx(0.1, rel=0.05)
    assert np.diff(torque, axis=0).std() / np.sqrt(2) == pytest.approx(0.005, rel=0.05)
    assert np.diff(gyro, axis=0).std() / np.sqrt(2) == pytest.approx(DATASHEET.gyro_std, rel=0.05)
    # the rest is the offset: reading minus offset is the white noise alone
    residual = force - np.array(offsets)[:, :3]
    assert residual.std() == pytest.approx(0.1, rel=0.05) and abs(residual.mean()) < 0.01
    assert gyro.mean(axis=0) == pytest.approx(noise.gyro_bias, abs=1e-4)


def test_the_force_offsets_start_spread_as_documented_and_drift_as_a_random_walk():
    starts = np.array([SensorNoise(DATASHEET, seed=s).ft_offsets["left_hand"] for s in range(400)])
    assert starts[:, :3].std() == pytest.approx(DATASHEET.ft_offset_force_std, rel=0.1)
    assert starts[:, 3:].std() == pytest.approx(DATASHEET.ft_offset_torque_std, rel=0.1)
    # drift: reads 1 s apart; every offset moves by ft_drift * sqrt(1 s) per read
    noise = SensorNoise(DATASHEET, seed=5)
    path = []
    for i in range(1500):
        noise.apply(_frame(float(i)))
        path.append(noise.ft_offsets["left_foot"].copy())
    steps = np.diff(np.array(path), axis=0)
    assert steps[:, :3].std() == pytest.approx(DATASHEET.ft_drift_force, rel=0.05)
    assert steps[:, 3:].std() == pytest.approx(DATASHEET.ft_drift_torque, rel=0.05)
    assert abs(steps[:, :3].mean()) < 0.01  # no trend: a random walk


def test_encoders_are_quantised_to_one_count():
    step = DATASHEET.encoder_step_rad
    noise = SensorNoise(DATASHEET, seed=2)
    rng = np.random.default_rng(0)
    errors = []
    for i in range(200):
        frame = _frame(i * 0.002)
        true_q = rng.uniform(-1.0, 1.0, 28)
        out = noise.apply(SensorFrame(frame.t, true_q, frame.dq, frame.hand_q, frame.wrench,
                                      frame.imu_quat_wxyz, frame.imu_gyro, frame.imu_acc))
        assert np.allclose(np.round(out.q / step) * step, out.q, atol=1e-12)
        errors.append(out.q - true_q)
    errors = np.array(errors)
    assert np.abs(errors).max() <= step / 2 + 1e-12
    assert errors.std() == pytest.approx(step / np.sqrt(12), rel=0.05)


def test_the_attitude_error_levels_in_roll_and_pitch_and_drifts_in_heading():
    import dataclasses

    # no gyro white noise here: the heading error is then exactly the bias integrated
    noise = SensorNoise(dataclasses.replace(DATASHEET, gyro_std=0.0), seed=9)
    roll_pitch = []
    for i in range(20000):  # 1000 s read every 0.05 s: 100 time constants
        out = noise.apply(_frame(i * 0.05))
        roll_pitch.append(noise.attitude_error[:2].copy())
        assert abs(float(np.sum(out.imu_quat_wxyz ** 2)) - 1.0) < 1e-12
    assert np.array(roll_pitch).std() == pytest.approx(DATASHEET.attitude_std, rel=0.15)
    assert noise.attitude_error[2] == pytest.approx(noise.gyro_bias[2] * 0.05 * 19999, rel=1e-9)
    # the reported quaternion carries that error: its yaw is off by it (identity truth)
    w, x, y, z = out.imu_quat_wxyz
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    assert yaw == pytest.approx(noise.attitude_error[2], abs=1e-4)


def test_the_attitude_error_moves_no_faster_than_the_gyro_lets_it():
    # read at the 500 Hz control rate: per read, the roll/pitch error changes by less than
    # the gyro's own white noise integrated over a period (an attitude filter's error)
    noise = SensorNoise(DATASHEET, seed=4)
    errors = []
    for i in range(5000):
        noise.apply(_frame(i * 0.002))
        errors.append(noise.attitude_error[:2].copy())
    assert np.diff(np.array(errors), axis=0).std() < DATASHEET.gyro_std * 0.002


def test_joint_torques_get_a_bias_and_white_noise_from_their_own_stream():
    def frames(config, n=3000):
        noise = SensorNoise(config, seed=4)
        out = []
        for i in range(n):
            f = _frame(i * 0.002)
            out.append(noise.apply(SensorFrame(**{**f.__dict__, "tau": np.full(14, 5.0)})))
        return out

    base = NoiseConfig(q_std=0.01, force_std=0.5)
    with_tau = NoiseConfig(q_std=0.01, force_std=0.5, joint_torque_std=0.2,
                           joint_torque_bias_std=0.5)
    plain, noisy = frames(base), frames(with_tau)
    tau = np.array([f.tau for f in noisy])
    assert np.array_equal(np.array([f.tau for f in plain]), np.full((3000, 14), 5.0))
    bias = tau.mean(axis=0) - 5.0  # constant per joint, drawn once
    assert np.all(np.abs(bias) < 4 * 0.5) and bias.std() > 0.1
    assert np.allclose((tau - tau.mean(axis=0)).std(axis=0), 0.2, rtol=0.1)
    for a, b in zip(plain, noisy):  # the other channels' noise is unchanged
        assert np.array_equal(a.q, b.q)
        assert np.array_equal(a.wrench["left_hand"], b.wrench["left_hand"])
    assert "tau" in CHANNELS
    assert NoiseConfig.datasheet().joint_torque_std > 0
