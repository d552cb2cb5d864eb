"""What the robot measures: ``read_sensors`` turns MuJoCo sensor data into a ``SensorFrame``.

A ``SensorFrame`` holds only what real sensors on the robot would give: joint and finger
encoders, four 6-axis force/torque sensors and a trunk IMU. It never holds ground truth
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
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from csgc.robots import HAND_NAMES, WRENCH_SENSOR_NAMES
from csgc.sim.robot import RobotHandles


@dataclass(frozen=True)
class SensorFrame:
    """One reading of every robot sensor at sim time ``t`` (s).

    ``q``/``dq``: body joints (rad, rad/s) in ``RobotDescription.joint_names`` order.
    ``hand_q``: hand -> finger angles (rad) in ``hands[hand].joints`` order.
    ``wrench``: key in ``WRENCH_SENSOR_NAMES`` -> [fx, fy, fz, tx, ty, tz] (N, N m), the wrench
    the environment applies on the robot, in the sensor frame (see module docstring).
    """

    t: float
    q: np.ndarray
    dq: np.ndarray
    hand_q: dict[str, np.ndarray]
    wrench: dict[str, np.ndarray]
    imu_quat_wxyz: np.ndarray
    imu_gyro: np.ndarray
    imu_acc: np.ndarray


def _vec(data: mujoco.MjData, adr: int, n: int) -> np.ndarray:
    return np.array(data.sensordata[adr : adr + n], dtype=float)


def environment_wrench(model: mujoco.MjModel, data: mujoco.MjData, handles: RobotHandles, key: str) -> np.ndarray:
    """Wrench the environment applies beyond sensor ``key``, in the sensor frame (N, N m).

    Computed from MuJoCo's force/torque sensor (parent -> child subtree) with the static
    weight of the child subtree removed (see module docstring).
    """
    force_name, torque_name = handles.wrench_sensors[key]
    f_parent = _vec(data, handles.sensor_adr[force_name], 3)
    t_parent = _vec(data, handles.sensor_adr[torque_name], 3)
    site = handles.site_ids[handles.wrench_sites[key]]
    body = handles.body_ids[key]
    rot = data.site_xmat[site].reshape(3, 3)  # world <- sensor
    weight = model.body_subtreemass[body] * model.opt.gravity  # world frame, N
    lever = data.subtree_com[body] - data.site_xpos[site]  # world frame, m
    weight_s = rot.T @ weight
    torque_weight_s = rot.T @ np.cross(lever, weight)
    force = -f_parent - weight_s
    torque = -t_parent - torque_weight_s
    return np.concatenate([force, torque])


def read_sensors(model: mujoco.MjModel, data: mujoco.MjData, handles: RobotHandles, noise=None) -> SensorFrame:
    """Read every robot sensor after ``mj_step``/``mj_forward``; optionally pass through noise.

    ``noise`` is a ``csgc.sim.noise.SensorNoise`` (seeded Gaussian noise and dropout) or None.
    """
    handles.require_bound()
    adr = handles.sensor_adr
    q = np.array([data.sensordata[adr[s]] for s in handles.jointpos_sensors])
    dq = np.array([data.sensordata[adr[s]] for s in handles.jointvel_sensors])
    hand_q = {h: np.array([data.sensordata[adr[s]] for s in handles.hand_jointpos_sensors[h]]) for h in HAND_NAMES}
    wrench = {k: environment_wrench(model, data, handles, k) for k in WRENCH_SENSOR_NAMES}
    quat_s, gyro_s, acc_s = handles.imu_sensors
    frame = SensorFrame(
        t=float(data.time),
        q=q,
        dq=dq,
        hand_q=hand_q,
        wrench=wrench,
        imu_quat_wxyz=_vec(data, adr[quat_s], 4),
        imu_gyro=_vec(data, adr[gyro_s], 3),
        imu_acc=_vec(data, adr[acc_s], 3),
    )
    return frame if noise is None else noise.apply(frame)
