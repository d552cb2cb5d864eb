"""Base and COM estimation from encoders, IMU and leg odometry (no simulator truth).

The controller never reads the simulator's free-joint pose. It rebuilds the robot's
configuration from what a real HRP-2 has:

- joint angles from the encoders;
- trunk tilt (roll, pitch) from the IMU orientation; the heading is taken from the
  controller's own reference (the IMU's yaw would drift on a real robot);
- the base position from leg odometry: the feet in contact are assumed to stay where the
  controller placed them, so the base is translated until the measured feet (weighted by
  their normal forces) sit on their anchors.

World frame: the controller's odometry frame, z up, ground at z = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import placo

from csgc.control.footsteps import rot2


def quat_wxyz_to_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def yaw_of(R: np.ndarray) -> float:
    return float(np.arctan2(R[1, 0], R[0, 0]))


def rot_z(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def replace_yaw(R: np.ndarray, yaw: float) -> np.ndarray:
    """``R`` with its heading replaced by ``yaw`` (tilt kept)."""
    return rot_z(yaw - yaw_of(R)) @ R


@dataclass
class EstimatedState:
    """What the estimator publishes each tick (world = odometry frame, m, rad).

    Attributes:
        com: (3,) COM; T_world_trunk: 4x4; frames: name -> 4x4 of the frames asked for
        (feet, sensors, hands) in the measured configuration.
    """

    com: np.ndarray
    T_world_trunk: np.ndarray
    frames: dict[str, np.ndarray]


class KinematicStateEstimator:
    """Measured-configuration kinematics on a private PlaCo robot.

    Args:
        urdf_path: the robot model file; joint_names: encoder order;
        trunk_frame, imu_frame: frame names; foot_frames: side -> sole frame name;
        extra_frames: other frames whose measured pose is published (sensor frames...).
    """

    def __init__(self, urdf_path: str, joint_names: tuple[str, ...], trunk_frame: str,
                 imu_frame: str, foot_frames: dict[str, str], extra_frames: tuple[str, ...] = ()):
        self.robot = placo.HumanoidRobot(str(urdf_path))
        self.joint_names = tuple(joint_names)
        self.trunk_frame = trunk_frame
        self.foot_frames = dict(foot_frames)
        self.frame_names = tuple(dict.fromkeys((*foot_frames.values(), *extra_frames)))
        self._q_idx = np.array([self.robot.get_joint_offset(j) for j in self.joint_names])
        self.robot.update_kinematics()
        T_trunk_imu = np.linalg.inv(self.robot.get_T_world_frame(trunk_frame)) @ \
            self.robot.get_T_world_frame(imu_frame)
        self.R_imu_trunk = T_trunk_imu[:3, :3].T
        self.yaw_offset = 0.0  # controller world heading minus the IMU's heading (rad)

    def update(self, q_joints: np.ndarray, imu_quat_wxyz: np.ndarray, yaw_ref: float | None,
               foot_anchors: dict[str, np.ndarray], foot_weights: dict[str, float]) -> EstimatedState:
        """Estimate the configuration.

        Args:
            q_joints: encoder angles (rad) in ``joint_names`` order.
            imu_quat_wxyz: IMU orientation in the world (w, x, y, z).
            yaw_ref: the controller's reference trunk heading (rad), used instead of the
                IMU's heading; None keeps the IMU heading (plus ``yaw_offset``).
            foot_anchors: side -> (3,) sole position where the controller placed that foot.
            foot_weights: side -> weight (e.g. measured normal force, N); feet with weight
                0 are ignored; all zero falls back to equal weights.
        """
        r = self.robot
        q = r.state.q
        q[self._q_idx] = q_joints
        R_imu = quat_wxyz_to_matrix(imu_quat_wxyz) @ self.R_imu_trunk
        if yaw_ref is None:
            R_world_trunk = rot_z(self.yaw_offset) @ R_imu
        else:
            R_world_trunk = replace_yaw(R_imu, yaw_ref)
        T = np.eye(4)
        T[:3, :3] = R_world_trunk
        q[:3] = 0.0
        q[3:7] = _matrix_to_quat_xyzw(R_world_trunk)
        r.state.q = q
        r.update_kinematics()
        frames = {name: r.get_T_world_frame(name) for name in self.frame_names}
        sides = [s for s in foot_anchors if foot_weights.get(s, 0.0) > 0.0] or list(foot_anchors)
        total = sum(max(foot_weights.get(s, 1.0), 1e-9) for s in sides)
        shift = np.zeros(3)
        for s in sides:
            wi = max(foot_weights.get(s, 1.0), 1e-9) / total
            shift += wi * (foot_anchors[s] - frames[self.foot_frames[s]][:3, 3])
        for Tf in frames.values():
            Tf[:3, 3] += shift
        T[:3, 3] = shift
        return EstimatedState(com=r.com_world() + shift, T_world_trunk=T, frames=frames)


def _matrix_to_quat_xyzw(R: np.ndarray) -> np.ndarray:
    tr = np.trace(R)
    if tr > 0:
        s = np.sqrt(tr + 1.0) * 2
        w, x, y, z = 0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2]) * 2
        w, x, y, z = (R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s
    elif R[1, 1] > R[2, 2]:
        s = np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2]) * 2
        w, x, y, z = (R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s
    else:
        s = np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1]) * 2
        w, x, y, z = (R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q)
