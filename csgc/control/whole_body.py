"""Full-body posture by PlaCo's KinematicsSolver (paper Sec. V-B, module (4)).

Tasks (all soft, weighted; the feet dominate): both soles (pose), COM (position), trunk
orientation, both hands (pose), a posture regularisation toward the standing posture,
and a velocity regularisation. Finger joints are masked (they have their own servos).
The solver advances the reference configuration by one control period per call (``solve
(True)`` integrates the joint velocities over ``dt``); the joint part is the servo target.

A QP failure, a non-finite result, or a foot/COM left farther than a tolerance from its
target raises :class:`csgc.control.errors.WholeBodySolveError` with the task errors and the
configuration: the robot never silently keeps a stale posture.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import placo

from csgc.control.errors import WholeBodySolveError
from csgc.control.payload import Payload, PayloadAttachment
from csgc.control.placo_robot import humanoid_robot


@dataclass(frozen=True)
class WholeBodyWeights:
    """Soft-task weights and the failure tolerances (m, rad)."""

    foot_position: float = 1000.0
    foot_orientation: float = 1000.0
    com: float = 100.0
    trunk_orientation: float = 10.0
    hand_position: float = 100.0
    hand_orientation: float = 10.0
    posture: float = 1e-2
    regularization: float = 1e-4
    foot_tolerance_m: float = 0.01
    com_tolerance_m: float = 0.03


@dataclass
class WholeBodyTargets:
    """Targets in the world (odometry) frame: 4x4 poses, (3,) COM, 3x3 trunk rotation."""

    T_world_left_foot: np.ndarray
    T_world_right_foot: np.ndarray
    com_world: np.ndarray
    R_world_trunk: np.ndarray
    T_world_left_hand: np.ndarray
    T_world_right_hand: np.ndarray


class WholeBodySolver:
    """Differential IK of the whole body on a private PlaCo ``HumanoidRobot``.

    Args:
        urdf_path: model file (same one MuJoCo loads); joint_names: the servo order;
        finger_joints: joints masked out; frames: dict with keys trunk, left_foot,
        right_foot, left_hand, right_hand (frame names); posture: joint -> standing angle;
        dt: control period (s); weights: :class:`WholeBodyWeights`.
    """

    def __init__(self, urdf_path: str, joint_names: tuple[str, ...], finger_joints: tuple[str, ...],
                 frames: dict[str, str], posture: dict[str, float], dt: float,
                 weights: WholeBodyWeights | None = None) -> None:
        self.w = weights or WholeBodyWeights()
        self.frames = dict(frames)
        self.joint_names = tuple(joint_names)
        self.robot = humanoid_robot(str(urdf_path))  # without PlaCo's head-frames note
        self._q_idx = np.array([self.robot.get_joint_offset(j) for j in self.joint_names])
        self._v_idx = np.array([self.robot.get_joint_v_offset(j) for j in self.joint_names])
        self.posture = dict(posture)
        self.t = 0.0
        r = self.robot
        for j in self.joint_names:
            r.set_joint(j, self.posture.get(j, 0.0))
        r.update_kinematics()
        s = placo.KinematicsSolver(r)
        s.mask_fbase(False)
        s.enable_velocity_limits(True)
        s.dt = dt
        for j in finger_joints:
            s.mask_dof(j)
        w = self.w
        I4 = np.eye(4)
        self.left_foot = s.add_frame_task(frames["left_foot"], I4)
        self.left_foot.configure("left_foot", "soft", w.foot_position, w.foot_orientation)
        self.right_foot = s.add_frame_task(frames["right_foot"], I4)
        self.right_foot.configure("right_foot", "soft", w.foot_position, w.foot_orientation)
        self.com = s.add_com_task(np.zeros(3))
        self.com.configure("com", "soft", w.com)
        self.trunk = s.add_orientation_task(frames["trunk"], np.eye(3))
        self.trunk.configure("trunk", "soft", w.trunk_orientation)
        self.left_hand = s.add_frame_task(frames["left_hand"], I4)
        self.left_hand.configure("left_hand", "soft", w.hand_position, w.hand_orientation)
        self.right_hand = s.add_frame_task(frames["right_hand"], I4)
        self.right_hand.configure("right_hand", "soft", w.hand_position, w.hand_orientation)
        self.joints = s.add_joints_task()
        self.joints.set_joints({j: self.posture.get(j, 0.0) for j in self.joint_names})
        self.joints.configure("posture", "soft", w.posture)
        s.add_regularization_task(w.regularization)
        self.solver = s
        # the feet's position sub-tasks, fetched once (each .position() call builds a new
        # Python wrapper of the same task); read by the per-tick tolerance check
        self._left_foot_position = self.left_foot.position()
        self._right_foot_position = self.right_foot.position()
        self.payload = PayloadAttachment(r, frames["left_hand"], frames["right_hand"])

    # ------------------------------------------------------------------ state
    def reset(self, q_joints: np.ndarray, T_world_left_foot: np.ndarray) -> None:
        """Start from joint angles ``q_joints`` with the left sole at ``T_world_left_foot``."""
        r = self.robot
        q = r.state.q
        q[self._q_idx] = q_joints
        r.state.q = q
        r.update_kinematics()
        r.set_T_world_frame(self.frames["left_foot"], T_world_left_foot)
        r.update_kinematics()

    def transform_base(self, C_world: np.ndarray) -> None:
        """Move the reference configuration rigidly: ``T_world_base <- C @ T_world_base``."""
        r = self.robot
        r.set_T_world_fbase(C_world @ np.array(r.get_T_world_fbase()))
        r.update_kinematics()

    def set_payload(self, payload: Payload | None) -> None:
        self.payload.attach(payload)
        self.robot.update_kinematics()

    @property
    def total_mass(self) -> float:
        return float(self.robot.total_mass())

    def joint_targets(self) -> np.ndarray:
        return self.robot.state.q[self._q_idx].copy()

    def T_world(self, frame: str) -> np.ndarray:
        return np.array(self.robot.get_T_world_frame(frame))

    def com_world(self) -> np.ndarray:
        return np.array(self.robot.com_world())

    def gravity_torques(self, support_weights: dict[str, float]) -> np.ndarray:
        """Joint torques (N m, servo order) holding the reference posture against gravity.

        ``support_weights``: sole frame name -> share of the weight it carries (sums to 1).
        A convex combination of the single-support static equilibria is itself a static
        equilibrium, so double support is the weighted sum. The payload in the model is
        included.
        """
        tau = None  # over all dofs; indexed once
        for frame, w in support_weights.items():
            if w > 0:
                t = w * self.robot.static_gravity_compensation_torques(frame)
                tau = t if tau is None else tau + t
        return np.zeros(len(self.joint_names)) if tau is None else tau[self._v_idx]

    def external_force_torques(self, forces_world: dict[str, np.ndarray]) -> np.ndarray:
        """Joint torques (N m, servo order) the servos need against forces on frames.

        ``forces_world``: frame name -> (3,) force the environment applies on that frame
        (N, world). Static: ``tau = -J^T f`` (J the world-aligned translational Jacobian
        of the frame in the reference configuration); only the joints between the base
        and the frame take it (the legs feel it through the contacts, not modelled here).
        """
        total = None  # sum over the frames of J^T f (all dofs); negated and indexed once
        for frame, f in forces_world.items():
            J = self.robot.frame_jacobian(frame, "local_world_aligned")[:3, :]
            jf = J.T @ np.asarray(f, dtype=float)
            total = jf if total is None else total + jf
        if total is None:
            return np.zeros(len(self.joint_names))
        return -total[self._v_idx]

    # ------------------------------------------------------------------ solve
    def task_errors(self) -> dict[str, float]:
        return {
            "left_foot": float(self.left_foot.position().error_norm()),
            "right_foot": float(self.right_foot.position().error_norm()),
            "left_foot_orientation": float(self.left_foot.orientation().error_norm()),
            "right_foot_orientation": float(self.right_foot.orientation().error_norm()),
            "com": float(self.com.error_norm()),
            "trunk": float(self.trunk.error_norm()),
            "left_hand": float(self.left_hand.position().error_norm()),
            "right_hand": float(self.right_hand.position().error_norm()),
        }

    def set_targets(self, tg: WholeBodyTargets) -> None:
        self.left_foot.T_world_frame = tg.T_world_left_foot
        self.right_foot.T_world_frame = tg.T_world_right_foot
        self.com.target_world = tg.com_world
        self.trunk.R_world_frame = tg.R_world_trunk
        self.left_hand.T_world_frame = tg.T_world_left_hand
        self.right_hand.T_world_frame = tg.T_world_right_hand

    def solve(self, tg: WholeBodyTargets, t: float = float("nan"), check: bool = True) -> np.ndarray:
        """One differential-IK step toward ``tg``; returns joint targets (rad, servo order).

        Raises:
            WholeBodySolveError: QP failure, non-finite result, or a foot/COM error above
                the tolerance after the step (when ``check``).
        """
        self.set_targets(tg)
        r = self.robot
        try:
            self.solver.solve(True)
        except Exception as exc:  # placo raises a generic RuntimeError/QPError
            raise WholeBodySolveError(f"QP failed: {exc}", self.task_errors(),
                                      np.array(r.state.q), t) from exc
        r.update_kinematics()
        q = r.state.q
        # a finite sum means every entry is finite (NaN and inf propagate); an overflowing
        # sum of finite entries falls through to the element-wise check
        if not math.isfinite(q.sum()) and not np.isfinite(q).all():
            raise WholeBodySolveError("non-finite configuration", {}, np.array(q), t)
        if check:
            w = self.w
            e_l = self._left_foot_position.error_norm()
            e_r = self._right_foot_position.error_norm()
            e_c = self.com.error_norm()
            if e_l > w.foot_tolerance_m or e_r > w.foot_tolerance_m or e_c > w.com_tolerance_m:
                errs = self.task_errors()
                name = max(("left_foot", "right_foot"), key=lambda n: errs[n])
                reason = (f"{name} error {errs[name]:.4f} m > {w.foot_tolerance_m} m"
                          if errs[name] > w.foot_tolerance_m else
                          f"com error {errs['com']:.4f} m > {w.com_tolerance_m} m")
                raise WholeBodySolveError(reason, errs, np.array(q), t)
        return q[self._q_idx]  # (fancy indexing copies)

    def converge(self, tg: WholeBodyTargets, iterations: int = 200) -> np.ndarray:
        """Iterate the IK on fixed targets (at start-up); the final state is checked."""
        dt = self.solver.dt
        self.solver.dt = 0.02
        try:
            for _ in range(iterations):
                self.solve(tg, check=False)
        finally:
            self.solver.dt = dt
        return self.solve(tg, check=True)
