"""Standing on the servos, and what the F/T sensors and IMU measure (ground truth used to check)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from csgc.robots import load_robot
from csgc.sim.robot import apply_joint_targets, build_robot_only_model, set_initial_posture
from csgc.sim.sensors import read_sensors

pytestmark = pytest.mark.physics
G = 9.81


@pytest.fixture(scope="module")
def desc():
    return load_robot("hrp2box")


@pytest.fixture(scope="module")
def model_handles(desc):
    return build_robot_only_model(desc)


def _tilt_deg(data, body) -> float:
    return float(np.degrees(np.arccos(np.clip(data.xmat[body].reshape(3, 3)[2, 2], -1, 1))))


@pytest.fixture(scope="module")
def stood(model_handles, desc):
    """Stand 10 s of sim time on the servos holding the standing posture; record the trunk."""
    model, handles = model_handles
    data = mujoco.MjData(model)
    set_initial_posture(model, data, handles)
    z0 = data.xpos[handles.root_body_id][2]
    heights, tilts = [], []
    q_stand = np.array(desc.standing_q())
    for _ in range(int(10.0 / model.opt.timestep)):
        apply_joint_targets(data, handles, q_stand)
        mujoco.mj_step(model, data)
        heights.append(data.xpos[handles.root_body_id][2])
        tilts.append(_tilt_deg(data, handles.root_body_id))
    return data, z0, np.array(heights), np.array(tilts)


def test_stands_ten_seconds(stood):
    data, z0, heights, tilts = stood
    assert data.time == pytest.approx(10.0)
    assert np.max(np.abs(heights - z0)) < 0.02
    assert np.max(tilts) < 2.0


def test_ankle_sensors_measure_the_weight(stood, model_handles):
    model, handles = model_handles
    data = stood[0]
    frame = read_sensors(model, data, handles)
    weight = float(model.body_subtreemass[handles.root_body_id]) * -model.opt.gravity[2]
    fz = frame.wrench["left_foot"][2] + frame.wrench["right_foot"][2]
    assert fz == pytest.approx(weight, rel=0.02)
    assert frame.wrench["left_foot"][2] == pytest.approx(frame.wrench["right_foot"][2], rel=0.05)
    # the centre of pressure under each foot lies inside the sole (sensor frame: torque about
    # the sensor origin, SOLE_FROM_ANKLE_FT below it)
    for foot in ("left_foot", "right_foot"):
        f, t = frame.wrench[foot][:3], frame.wrench[foot][3:]
        depth = 0.045
        cop_x = (-t[1] - f[0] * depth) / f[2]
        cop_y = (t[0] - f[1] * depth) / f[2]
        assert -0.10 < cop_x < 0.14 and abs(cop_y) < 0.07
    # still hands read (nearly) nothing: their own weight is compensated
    for hand in ("left_hand", "right_hand"):
        assert np.linalg.norm(frame.wrench[hand][:3]) < 0.2


def test_imu_reads_upright_and_gravity(stood, model_handles):
    model, handles = model_handles
    frame = read_sensors(model, stood[0], handles)
    assert abs(frame.imu_quat_wxyz[0]) > np.cos(np.radians(2.0) / 2)
    assert frame.imu_acc[2] == pytest.approx(G, rel=0.01)
    assert np.linalg.norm(frame.imu_gyro) < 0.05
    assert frame.t == pytest.approx(10.0)


def test_sensor_frame_has_no_ground_truth(stood, model_handles, desc):
    model, handles = model_handles
    frame = read_sensors(model, stood[0], handles)
    assert set(vars(frame)) == {
        "t",
        "q",
        "dq",
        "hand_q",
        "wrench",
        "imu_quat_wxyz",
        "imu_gyro",
        "imu_acc",
        "tau",
    }
    assert frame.q.shape == (len(desc.joint_names),)  # body joints only, no free-joint pose
    assert frame.tau.shape == (len(desc.torque_joints),)  # the servos' torques, no more
    assert np.allclose(frame.q, desc.standing_q(), atol=0.02)
    assert set(frame.hand_q) == {"left_hand", "right_hand"}


@pytest.mark.parametrize("hand", ["left_hand", "right_hand"])
def test_wrist_sensor_reads_external_force_in_its_frame(model_handles, desc, hand):
    """A known force applied on the hand body is read back (rotated to world) within 3%."""
    model, handles = model_handles
    data = mujoco.MjData(model)
    q = np.array(desc.standing_q())
    side = hand.split("_")[0]
    q[desc.joint_names.index(f"{side}_elbow")] = -1.2  # forearm forward: a tilted sensor frame
    q[desc.joint_names.index(f"{side}_wrist_yaw")] = 0.7
    set_initial_posture(model, data, handles, q)
    body = handles.body_ids[hand]
    force = np.array([12.0, -25.0, 18.0])
    mujoco.mj_step(model, data)
    data.xfrc_applied[body, :3] = force
    for _ in range(int(1.0 / model.opt.timestep)):
        apply_joint_targets(data, handles, q)
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)
    frame = read_sensors(model, data, handles)
    site = handles.site_ids[handles.wrench_sites[hand]]
    rot = data.site_xmat[site].reshape(3, 3)
    assert not np.allclose(rot, np.eye(3), atol=0.1)  # the test really exercises the rotation
    measured_world = rot @ frame.wrench[hand][:3]
    assert np.linalg.norm(measured_world - force) < 0.03 * np.linalg.norm(force)
    # torque about the sensor origin: the force acts at the hand body's COM
    lever = data.xipos[body] - data.site_xpos[site]
    assert (
        np.linalg.norm(rot @ frame.wrench[hand][3:] - np.cross(lever, force))
        < 0.03 * np.linalg.norm(np.cross(lever, force)) + 0.02
    )


@pytest.fixture(scope="module")
def hung(desc):
    """The robot hung in the air by a weld of its trunk to the world, in a twisted posture."""
    from csgc.sim.robot import add_floor, add_robot, compile_spec

    spec = mujoco.MjSpec()
    add_floor(spec)
    handles = add_robot(spec, desc, base_xyz=(0.0, 0.0, 1.5), base_yaw=0.6)
    spec.add_equality(
        type=mujoco.mjtEq.mjEQ_WELD,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
        name1=handles.root_body,
        solref=[0.004, 1.0],
    )  # stiff, critically damped hanger
    model = compile_spec(spec)
    handles.bind(model)
    data = mujoco.MjData(model)
    q = np.array(desc.standing_q())
    for name, value in {
        "left_ankle_pitch": 0.5,
        "left_ankle_roll": 0.3,
        "right_ankle_roll": -0.4,
        "left_wrist_pitch": 0.8,
        "right_wrist_yaw": 1.0,
        "right_wrist_roll": -0.7,
        "right_shoulder_pitch": -1.2,
    }.items():
        q[desc.joint_names.index(name)] = value
    data.qpos[handles.qpos_adr] = q
    for _ in range(int(2.0 / model.opt.timestep)):
        apply_joint_targets(data, handles, q)
        mujoco.mj_step(model, data)
    return model, data, handles


def test_free_hands_and_feet_read_zero_in_any_orientation(hung):
    model, data, handles = hung
    frame = read_sensors(model, data, handles)
    for key, wrench in frame.wrench.items():
        assert np.linalg.norm(wrench[:3]) < 0.1, key
        assert np.linalg.norm(wrench[3:]) < 0.01, key


def test_ankle_sensor_reads_a_push_on_the_sole(hung):
    """A known force at the sole centre is read in the ankle sensor frame, torque about it."""
    model, data, handles = hung
    data = mujoco.MjData(model)
    mujoco.mj_copyData(data, model, hung[1])
    foot = handles.body_ids["left_foot"]
    force = np.array([-15.0, 10.0, 120.0])  # a floor-like push, mostly upward
    sole = data.xpos[model.body("left_foot").id].copy()
    for _ in range(int(0.5 / model.opt.timestep)):
        data.xfrc_applied[foot, :3] = force
        # xfrc_applied acts at the body COM: add the moment that moves it to the sole centre
        data.xfrc_applied[foot, 3:] = np.cross(
            data.xpos[model.body("left_foot").id] - data.xipos[foot], force
        )
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)
    frame = read_sensors(model, data, handles)
    site = handles.site_ids[handles.wrench_sites["left_foot"]]
    rot = data.site_xmat[site].reshape(3, 3)
    assert np.linalg.norm(rot @ frame.wrench["left_foot"][:3] - force) < 0.03 * np.linalg.norm(
        force
    )
    lever = data.xpos[model.body("left_foot").id] - data.site_xpos[site]
    expected_torque = np.cross(lever, force)
    assert np.linalg.norm(
        rot @ frame.wrench["left_foot"][3:] - expected_torque
    ) < 0.03 * np.linalg.norm(expected_torque)
    assert (
        np.linalg.norm(sole - data.xpos[model.body("left_foot").id]) < 0.04
    )  # the stiff leg servos held it
