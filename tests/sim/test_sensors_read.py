"""read_sensors: each SensorFrame field holds its own sensors' data, and the environment
wrenches are the straightforward computation's, to the last bit."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from csgc.robots import load_robot
from csgc.sim.robot import build_robot_only_model, set_initial_posture
from csgc.sim.sensors import SensorFrame, environment_wrenches, read_sensors

pytestmark = pytest.mark.physics


def _reference_wrenches(model, data, handles) -> np.ndarray:
    """environment_wrenches as first written: fancy indexing, the nested (n, 2, 3) stack."""
    raw = data.sensordata[handles.wrench_sensor_idx]
    sites, bodies = handles.wrench_site_idx, handles.wrench_body_idx
    rot = data.site_xmat[sites].reshape(-1, 3, 3)
    gx, gy, gz = model.opt.gravity.tolist()
    weight_wrench = []
    for (px, py, pz), (cx, cy, cz), m in zip(data.site_xpos[sites].tolist(),
                                              data.subtree_com[bodies].tolist(),
                                              model.body_subtreemass[bodies].tolist()):
        wx, wy, wz = m * gx, m * gy, m * gz
        lx, ly, lz = cx - px, cy - py, cz - pz
        weight_wrench.append(((wx, wy, wz), (ly * wz - lz * wy, lz * wx - lx * wz, lx * wy - ly * wx)))
    return -raw - np.matmul(np.array(weight_wrench), rot).reshape(-1, 6)


def test_frame_fields_and_wrenches_over_a_disturbed_stand():
    desc = load_robot("hrp2box")
    model, h = build_robot_only_model(desc)
    data = mujoco.MjData(model)
    set_initial_posture(model, data, h)
    rng = np.random.default_rng(0)
    sd = data.sensordata
    for k in range(300):
        data.ctrl[:] += rng.normal(0.0, 0.02, model.nu)  # move, so nothing stays constant
        data.xfrc_applied[h.root_body_id, :3] = rng.normal(0.0, 30.0, 3)
        mujoco.mj_step(model, data)
        frame = read_sensors(model, data, h)
        assert type(frame) is SensorFrame and frame.t == data.time
        for got, idx in ((frame.q, h.q_sensor_idx), (frame.dq, h.dq_sensor_idx),
                         (frame.imu_quat_wxyz, h.imu_sensor_idx[0]),
                         (frame.imu_gyro, h.imu_sensor_idx[1]), (frame.imu_acc, h.imu_sensor_idx[2])):
            assert got.dtype == float and np.array_equal(got, sd[idx])
        assert frame.tau.shape == (len(desc.torque_joints),)
        assert np.array_equal(frame.tau, data.actuator_force[[
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in desc.torque_joints]])
        assert list(frame.hand_q) == list(h.hand_q_sensor_idx)
        for hand, idx in h.hand_q_sensor_idx.items():
            assert np.array_equal(frame.hand_q[hand], sd[idx])
        ref = _reference_wrenches(model, data, h)
        assert list(frame.wrench) == list(h.wrench_keys)
        for i, key in enumerate(h.wrench_keys):
            assert frame.wrench[key].shape == (6,)
            assert np.array_equal(frame.wrench[key], ref[i])
            assert np.array_equal(np.signbit(frame.wrench[key]), np.signbit(ref[i]))
        assert np.array_equal(environment_wrenches(model, data, h), ref)
