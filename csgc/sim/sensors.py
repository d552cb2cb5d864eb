"""What the robot measures: ``read_sensors`` turns MuJoCo sensor data into a ``SensorFrame``.

A ``SensorFrame`` holds only what real sensors on the robot would give: joint and finger
encoders, four 6-axis force/torque sensors, a trunk IMU and the torque-sensed joints'
torques. It never holds ground truth
(no free-joint pose of the robot, no object state).

Force/torque convention. Each F/T sensor sits between a last link and the body beyond it
(wrist: ``wrist_roll_link`` | ``hand_link``; ankle: ``ankle_roll_link`` | ``foot_link``).
The reported wrench is the wrench the environment (object, floor) applies ON the robot
beyond the sensor, expressed in the sensor frame, torque about the sensor origin:
``[fx, fy, fz, tx, ty, tz]`` in N and N m. Like a real F/T driver with a known tool, the
static weight of the hand (with fingers) or foot beyond the sensor is compensated, so a
foot standing on the floor reads the ground reaction and an empty, still hand reads zero.
Inertial forces of the hand/foot are not compensated (they are small at these speeds).

MuJoCo's ``force``/``torque`` sensors give the wrench the parent applies on the child
subtree; the environment's wrench is, statically, minus that minus the subtree's weight.

IMU: ``imu_quat_wxyz`` is the trunk orientation in the world (as an attitude filter would
give), ``imu_gyro`` the angular velocity (rad/s) and ``imu_acc`` the specific force
(m/s^2, +9.81 along the trunk's z when upright and still), both in the trunk IMU frame.

Joint torques: ``tau`` is the torque (N m) each torque-sensed joint's servo applies
(``RobotDescription.torque_joints``; MuJoCo's ``actuatorfrc``, the position servo's force
after its force range clips it), the stand-in for HRP-2's estimate from the motor
current. Positive along the joint's positive rotation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from csgc.sim.robot import RobotHandles


@dataclass(frozen=True)
class SensorFrame:
    """One reading of every robot sensor at sim time ``t`` (s).

    ``q``/``dq``: body joints (rad, rad/s) in ``RobotDescription.joint_names`` order.
    ``hand_q``: hand -> finger angles (rad) in ``hands[hand].joints`` order.
    ``wrench``: key in ``WRENCH_SENSOR_NAMES`` -> [fx, fy, fz, tx, ty, tz] (N, N m), the wrench
    the environment applies on the robot, in the sensor frame (see module docstring).
    ``tau``: the torque-sensed joints' torques (N m) in ``RobotDescription.torque_joints``
    order; empty for a robot without the sensor.
    """

    t: float
    q: np.ndarray
    dq: np.ndarray
    hand_q: dict[str, np.ndarray]
    wrench: dict[str, np.ndarray]
    imu_quat_wxyz: np.ndarray
    imu_gyro: np.ndarray
    imu_acc: np.ndarray
    tau: np.ndarray = field(default_factory=lambda: np.zeros(0))


def environment_wrenches(
    model: mujoco.MjModel, data: mujoco.MjData, handles: RobotHandles
) -> np.ndarray:
    """Wrenches the environment applies beyond each F/T sensor, shape (4, 6), in sensor frames.

    Rows follow ``handles.wrench_keys``; columns [fx, fy, fz, tx, ty, tz] (N, N m), torque
    about the sensor origin. Computed from MuJoCo's force/torque sensors (parent -> child
    subtree) with the static weight of the child subtree removed (see module docstring).
    """
    sites, bodies = handles.wrench_site_idx, handles.wrench_body_idx
    # (rows of a 2-D array: ``take`` is a faster copy than indexing with an array)
    raw = data.sensordata[handles.wrench_sensor_idx]  # (4, 6): parent on child, sensor frame
    rot = data.site_xmat.take(sites, 0).reshape(-1, 3, 3)  # world <- sensor
    # the subtrees' weights and their torques about the sensors (world) per sensor on
    # Python floats (numpy's per-call cost dominates on 3-vectors; this runs every tick)
    gx, gy, gz = model.opt.gravity.tolist()
    weight_wrench = []  # per sensor: force, torque (world), flat
    for (px, py, pz), (cx, cy, cz), m in zip(data.site_xpos.take(sites, 0).tolist(),
                                              data.subtree_com.take(bodies, 0).tolist(),
                                              model.body_subtreemass[bodies].tolist()):
        wx, wy, wz = m * gx, m * gy, m * gz  # N
        lx, ly, lz = cx - px, cy - py, cz - pz  # lever, m
        weight_wrench += (wx, wy, wz, ly * wz - lz * wy, lz * wx - lx * wz, lx * wy - ly * wx)
    # express in the sensor frames: v_s = R^T v_w (rows: v_w^T R), one stacked product
    # (the same (n, 2, 3) @ (n, 3, 3) product as always: its rounding is BLAS's)
    weight_s = np.matmul(np.array(weight_wrench).reshape(-1, 2, 3), rot).reshape(-1, 6)
    np.negative(raw, out=raw)  # -raw - weight_s, in the copy read above
    raw -= weight_s
    return raw


def environment_wrench(
    model: mujoco.MjModel, data: mujoco.MjData, handles: RobotHandles, key: str
) -> np.ndarray:
    """One row of ``environment_wrenches``: the wrench beyond sensor ``key`` (N, N m)."""
    return environment_wrenches(model, data, handles)[handles.wrench_keys.index(key)]


def read_sensors(
    model: mujoco.MjModel, data: mujoco.MjData, handles: RobotHandles, noise=None
) -> SensorFrame:
    """Read every robot sensor after ``mj_step``/``mj_forward``; optionally pass through noise.

    ``noise`` is a ``csgc.sim.noise.SensorNoise`` (seeded Gaussian noise and dropout) or None.
    """
    handles.require_bound()
    sd = data.sensordata
    wrenches = environment_wrenches(model, data, handles)
    quat_i, gyro_i, acc_i = handles.imu_sensor_idx
    frame = SensorFrame(  # positional (faster): t, q, dq, hand_q, wrench, imu quat, gyro, acc
        float(data.time),
        sd[handles.q_sensor_idx],
        sd[handles.dq_sensor_idx],
        {h: sd[idx] for h, idx in handles.hand_q_sensor_idx.items()},
        dict(zip(handles.wrench_keys, wrenches)),  # rows of the (4, 6) array
        sd[quat_i],
        sd[gyro_i],
        sd[acc_i],
        sd[handles.tau_sensor_idx],
    )
    return frame if noise is None else noise.apply(frame)
