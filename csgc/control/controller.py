"""The Contact-force Controller (paper Sec. V-B, Fig. 5): one controller, inputs per phase.

Each tick (``control_dt``, 500 Hz by default), one method each, in this order
(:meth:`ContactForceController.step`):

1. walking schedule (``_advance_schedule``): a walk command becomes footsteps
   (:mod:`.footsteps`) and a schedule (:mod:`.walking_schedule`); with ``follow_hands``
   the footsteps not yet started are shifted by the hands' displacement at every landing
   (footstep modifier);
2. state estimation (``_estimate``) from encoders + IMU + leg odometry on the placed feet
   (:mod:`.state_estimation`), then the landing corrections (``_correct_landings``);
3. wrist wrenches rotated to the world with the measured kinematics, low-passed
   (``_filter_hand_forces``);
4. hand admittance (``_hand_admittance``): force error -> hand displacement
   (:mod:`.hand_impedance`);
5. COM (``_com_preview``): preview control (:mod:`.com_preview`) of the ZMP whose
   reference is the footstep ZMP shifted for the measured hand forces (Harada,
   :mod:`.zmp`), beyond the modelled payload's weight when one is in the model;
6. stabilizer: DCM (measured COM) and ZMP (foot F/T, ``_measured_zmp``) feedback on the
   COM target; sole tilts by gyro and ankle damping (``_tilt_soles``);
7. full-body posture by PlaCo (:mod:`.whole_body`), with the payload in the model, and
   the servo targets with the servos' static deflection (``_servo_targets``).

The parts live in one module each, mixed into :class:`ContactForceController`:
walking and the ZMP window (:mod:`.walk_control`), the landing corrections
(:mod:`.landing_correction`), the hands (:mod:`.hand_control`), balance and the servo
targets (:mod:`.balance_control`); the tuning in :mod:`.controller_config`, the walking
frame in :mod:`.walk_frame`. Strategies reach it only through :attr:`port`
(:mod:`.port`).

The controller never reads simulator truth: only a :class:`csgc.sim.sensors.SensorFrame`
(duck-typed: ``t, q, wrench, imu_quat_wxyz, imu_gyro``) and its inputs.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from csgc.control.balance_control import BalanceControl
from csgc.control.com_preview import ZmpPreviewController, compute_preview_gains
from csgc.control.controller_config import ControllerConfig, ControllerStatus
from csgc.control.errors import InvalidControllerInput
from csgc.control.footsteps import LEFT, RIGHT, Footstep, FootstepModifier
from csgc.control.hand_control import HandControl
from csgc.control.hand_impedance import HandAdmittance
from csgc.control.inputs import ControllerInputs, WalkCommand
from csgc.control.landing_correction import LandingCorrection
from csgc.control.payload import Payload, PayloadAttachment, T_world_hands_frame
from csgc.control.port import ControllerPort
from csgc.control.smallmath import rot_z
from csgc.control.stabilizer import FootDampingControl, TiltDamper, WalkingStabilizer
from csgc.control.state_estimation import (EstimatedState, KinematicStateEstimator,
                                           quat_wxyz_to_matrix, yaw_of)
from csgc.control.walk_control import WalkControl
from csgc.control.walk_frame import HANDS, _planar, walk_frame
from csgc.control.walking_schedule import WalkingSchedule
from csgc.control.whole_body import WholeBodySolver
from csgc.control.wrist_offsets import WristOffsets

__all__ = ["ContactForceController", "ControllerConfig", "ControllerStatus", "walk_frame"]



class ContactForceController(WalkControl, LandingCorrection, HandControl, BalanceControl):
    """Contact-force Controller for one robot.

    Args:
        desc: the :class:`csgc.robots.RobotDescription`.
        control_dt: control period (s); >= 200 Hz is expected, 500 Hz is the default.
        config: :class:`ControllerConfig`.
    """

    def __init__(self, desc, control_dt: float = 0.002, config: ControllerConfig | None = None):
        if not 0.0 < control_dt <= 0.005 + 1e-12:
            raise InvalidControllerInput(f"control_dt must be in (0, 0.005] s, got {control_dt}")
        self.desc = desc
        self.dt = float(control_dt)
        self.cfg = config or ControllerConfig()
        fr = desc.frames
        self.frames = {"trunk": fr.trunk, "left_foot": fr.left_foot, "right_foot": fr.right_foot,
                       "left_hand": fr.left_hand, "right_hand": fr.right_hand}
        self.sensor_frames = {k: desc.sensors.wrench[k].frame for k in desc.sensors.wrench}
        self.camera = desc.sensors.camera
        camera_frames = () if self.camera is None else (self.camera.body,)
        #: the wrist F/T zeroing (csgc.control.wrist_offsets): readings pass through it
        #: before the controller and the strategies see them
        self.wrist_offsets = WristOffsets(HANDS)
        posture = dict(zip(desc.joint_names, desc.standing_q()))
        self.wb = WholeBodySolver(str(desc.urdf_path), desc.joint_names, desc.hand_joint_names,
                                  self.frames, posture, self.dt, self.cfg.weights)
        self.est = KinematicStateEstimator(
            str(desc.urdf_path), desc.joint_names, fr.trunk, fr.imu,
            {LEFT: fr.left_foot, RIGHT: fr.right_foot},
            extra_frames=(*self.sensor_frames.values(), fr.left_hand, fr.right_hand,
                          *camera_frames))
        self._kp = np.array([desc.gains_for(j).kp for j in desc.joint_names])
        self._R_trunk_imu_rows = self.est.R_imu_trunk.T.tolist()  # IMU frame -> trunk frame
        self.admittance = {h: HandAdmittance(self.dt, self.cfg.hand_gains) for h in HANDS}
        self._open_fingers = {h: np.asarray(desc.hands[h].open, dtype=float) for h in HANDS}
        self.modifier = FootstepModifier()
        self.inputs = ControllerInputs()
        self.status = ControllerStatus()
        #: the last tick's state estimate (None before the first tick); strategies read
        #: it through :attr:`port`
        self.estimated: EstimatedState | None = None
        self.port = ControllerPort(self)
        self._gains = None
        self._reset_done = False

    # ------------------------------------------------------------------ set-up
    def reset(self, frame, start_pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
              q_servo: np.ndarray | None = None) -> None:
        """Initialise on the robot standing still; ``start_pose`` = mid-feet (x, y, yaw) (world).

        The start pose is what the caller declares (e.g. the task file), not a measurement.
        ``q_servo`` are the servo targets currently applied (the command history, default
        the measured angles): the reference posture starts there, so the first command
        does not jump by the servos' static deflection.
        """
        q = np.asarray(frame.q, dtype=float)
        # with sag compensation the reference is the measured posture (the servo targets
        # then come back as reference + deflection); without, the current servo targets
        q_ref = q if (q_servo is None or self.cfg.servo_sag_compensation) else np.asarray(q_servo, dtype=float)
        feet = self._start_feet(frame, q, start_pose)
        self.feet = feet  # last placed feet (planar)
        spacing = float(np.linalg.norm(feet[LEFT].xy - feet[RIGHT].xy))
        if abs(spacing - self.cfg.limits.foot_spacing_m) > 1e-3:
            self.cfg = replace(self.cfg, limits=replace(self.cfg.limits, foot_spacing_m=spacing))
        self._reset_walking()
        self.t0 = float(frame.t)
        self.k = 0
        self.t = self.t0
        self.wb.reset(q_ref, feet[LEFT].T_world_sole())
        self.wb.set_payload(None)
        self._payload: Payload | None = None  # what the model carries now
        self._payload_goal: Payload | None = None
        self._payload_from: Payload | None = None
        self._payload_alpha = 1.0
        com = self.wb.com_world()
        self._reset_balance(com)
        self._reset_hands(feet, com)
        self.inputs = ControllerInputs()
        targets = self._targets(feet_T={s: f.T_world_sole() for s, f in feet.items()},
                                com_xy=com[:2], disp={h: np.zeros(3) for h in HANDS})
        self.q_cmd = self.wb.converge(targets)
        self.preview.reset(self.wb.com_world()[:2])
        # standing: keep the ZMP where the COM is (no start-up motion); walks end between the feet
        self._standing_zmp = self.wb.com_world()[:2].copy()
        self._reset_done = True

    def _start_feet(self, frame, q: np.ndarray, start_pose) -> dict[str, Footstep]:
        """The feet (side -> planar :class:`Footstep`, world) of the measured standing
        posture ``q`` (rad) placed so that their mid-point and mean heading are
        ``start_pose`` (x m, y m, yaw rad); sets the estimator's IMU yaw offset to match.
        """
        probe = self.est.update(q, frame.imu_quat_wxyz, 0.0, {LEFT: np.zeros(3)}, {LEFT: 1.0})
        Tl, Tr = probe.frames[self.frames["left_foot"]], probe.frames[self.frames["right_foot"]]
        W = walk_frame(Tl, Tr)
        # the IMU heading in the controller's world: the probe frame has the trunk at yaw 0
        imu_trunk_yaw = yaw_of(quat_wxyz_to_matrix(frame.imu_quat_wxyz) @ self.est.R_imu_trunk)
        self.est.yaw_offset = float(start_pose[2]) - yaw_of(W[:3, :3]) - imu_trunk_yaw
        S = np.eye(4)
        S[:3, :3] = rot_z(start_pose[2])
        S[:2, 3] = start_pose[:2]
        M = S @ np.linalg.inv(W)  # maps the probe frame to the declared start
        return {side: _planar(M @ T, side) for side, T in ((LEFT, Tl), (RIGHT, Tr))}

    def _reset_walking(self) -> None:
        """No walk under way or queued, no landing correction under way."""
        self.schedule: WalkingSchedule | None = None
        self._schedule_orig: WalkingSchedule | None = None
        self._pending_walks: list[WalkCommand] = []
        self._last_walk_cmd = None
        self._hand_shift_prev = {h: np.zeros(3) for h in HANDS}
        self._landed_now = False
        self._last_phase = None
        self._last_phase_obj, self._last_phase_key = None, None
        self.landing_corrections: list[tuple] = []
        self._landing_ramp: dict | None = None  # position correction under way
        self._zmp_grid_stale_from: int | None = None  # see _refresh_zmp_window

    def _reset_balance(self, com: np.ndarray) -> None:
        """COM preview, stabilizer, sole tilt and ankle damping, started at the model's
        COM ``com`` (3,) (m, world); its height becomes the walking COM height."""
        self.com_height = float(com[2])
        if self._gains is None or abs(self._gains.com_height_m - self.com_height) > 0.02:
            self._gains = compute_preview_gains(self.dt, self.com_height, self.cfg.preview_time_s)
        self.preview = ZmpPreviewController(self._gains, com[:2])
        self.stabilizer = WalkingStabilizer(self.dt, self.com_height, self.cfg.stabilizer)
        self.tilt_damper = TiltDamper(self.dt, self.cfg.tilt_damping_s)
        self._sole_tilt = {LEFT: (0.0, 0.0), RIGHT: (0.0, 0.0)}  # smoothed gyro tilt per sole (rad)
        self.foot_damping = {s_: FootDampingControl(self.dt, self.cfg.foot_damping_gain) for s_ in (LEFT, RIGHT)}
        # the filter constants as Python floats (numpy scalars cost more per operation)
        self._tilt_alpha = float(1.0 - np.exp(-2 * np.pi * 10.0 * self.dt))
        half = np.array([self.desc.foot.length_m, self.desc.foot.width_m]) / 2 - 0.02
        self._cop_box = half  # single-support desired CoP kept this far inside the sole (m)

    def _reset_hands(self, feet: dict[str, Footstep], com: np.ndarray) -> None:
        """Default hand poses on the walking frame of ``feet``, the hand admittances at
        rest, the wrist-force filters and the hand-force ZMP compensation at zero."""
        Tw = walk_frame(feet[LEFT].T_world_sole(), feet[RIGHT].T_world_sole())
        self._com_in_walk = Tw[:2, :2].T @ (com[:2] - Tw[:2, 3])
        self.default_hands = {h: np.linalg.inv(Tw) @ self.wb.T_world(self.frames[h]) for h in HANDS}
        for a in self.admittance.values():
            a.reset()
        self._hand_force_f = {h: np.zeros(3) for h in HANDS}
        self._hand_force_servo = {h: np.zeros(3) for h in HANDS}
        self._servo_force_alpha = float(1.0 - np.exp(-2 * np.pi * self.cfg.hand_force_servo_cutoff_hz * self.dt))
        self._alpha = float(1.0 - np.exp(-2 * np.pi * self.cfg.wrench_cutoff_hz * self.dt))
        self._comp_alpha = float(1.0 - np.exp(-2 * np.pi * self.cfg.zmp_hand_cutoff_hz * self.dt))
        self._comp_scale, self._comp_offset = 1.0, np.zeros(2)
        self._comp_lean = np.zeros(2)  # the COM shift the hand-force compensation asks for

    def set_inputs(self, inputs: ControllerInputs) -> None:
        """Switch the phase inputs (takes effect at the next :meth:`step`)."""
        for h in (inputs.hand_targets or {}):
            if h not in HANDS:
                raise InvalidControllerInput(f"unknown hand {h!r}; known: {', '.join(HANDS)}")
        for h, g in inputs.hand_gains.items():
            if h not in HANDS:
                raise InvalidControllerInput(f"unknown hand {h!r}; known: {', '.join(HANDS)}")
            if self.admittance[h].gains != g:  # a change costs matrix exponentials
                self.admittance[h].set_gains(g)
        if inputs.walk is not None and inputs.walk is not self._last_walk_cmd:
            self._pending_walks.append(inputs.walk)
            self._last_walk_cmd = inputs.walk
        if inputs.payload != self._payload_goal:
            # ramp from the payload currently in the model to the new one (no COM jump)
            self._payload_from = self._payload
            self._payload_goal = inputs.payload
            self._payload_alpha = 0.0
        self.inputs = inputs

    def _ramp_payload(self) -> None:
        """Blend the model's payload toward the goal over ``payload_ramp_s``."""
        if self._payload_alpha >= 1.0:
            return
        self._payload_alpha = min(1.0, self._payload_alpha + self.dt / self.cfg.payload_ramp_s)
        a = self._payload_alpha
        m0 = self._payload_from.mass_kg if self._payload_from is not None else 0.0
        goal = self._payload_goal
        m1 = goal.mass_kg if goal is not None else 0.0
        com = (goal.com_in_hands_frame if goal is not None else
               self._payload_from.com_in_hands_frame if self._payload_from is not None else (0, 0, 0))
        mass = (1 - a) * m0 + a * m1
        payload = Payload(mass, tuple(com)) if mass > 0 else None
        # the COM height target follows the mass change (same posture, lower COM), else
        # the IK would stretch the knees to lift the combined COM
        z_before = float(self.wb.com_world()[2])
        self.wb.set_payload(payload)
        self.com_height += float(self.wb.com_world()[2]) - z_before
        self.est_payload(payload)
        self._payload = payload

    def est_payload(self, payload: Payload | None) -> None:
        """The estimator's model carries the same payload (measured COM includes it)."""
        if not hasattr(self, "_est_payload"):
            self._est_payload = PayloadAttachment(self.est.robot, self.frames["left_hand"],
                                                  self.frames["right_hand"])
        # attach at the reference hand poses, expressed through the reference model
        self._est_payload.clear()
        if payload is not None and payload.mass_kg > 0:
            r = self.est.robot
            q = r.state.q
            r.state.q = self.wb.robot.state.q
            r.update_kinematics()
            self._est_payload.attach(payload)
            r.state.q = q
            r.update_kinematics()


    def camera_pose(self) -> np.ndarray | None:
        """The head camera frame's pose (4x4, odometry frame) in the last tick's measured
        configuration (robot.yaml ``sensors.camera``), or None without a camera or before
        the first tick."""
        est = self.estimated
        if self.camera is None or est is None:
            return None
        T = np.array(est.frames[self.camera.body], dtype=float)
        T[:3, 3] += T[:3, :3] @ np.asarray(self.camera.xyz, dtype=float)
        return T



    # ------------------------------------------------------------------ walking






    # ------------------------------------------------------------------ tick




    def step(self, frame) -> np.ndarray:
        """One control period; returns the body joint targets (rad, ``joint_names`` order).

        ``frame`` is the tick's :class:`csgc.sim.sensors.SensorFrame` (the only
        measurement read). The steps, in order: the payload ramp, the walking schedule,
        the state estimate, the landing corrections, the wrist forces, the hand
        admittance, the COM preview with the hand forces in the ZMP, the measured ZMP and
        the stabilizer, the sole tilts, the whole-body solve, the servo targets, the end
        of a walk and :attr:`status`. Raises :class:`InvalidControllerInput` before
        :meth:`reset`, and the whole-body solver's errors.
        """
        if not self._reset_done:
            raise InvalidControllerInput("call reset(frame) before step(frame)")
        self.k += 1
        t = self.t0 + self.k * self.dt
        self.t = t
        if self._payload_alpha < 1.0:
            self._ramp_payload()
        sch, feet_T, swing, placed = self._advance_schedule(t)
        w = frame.wrench
        fz = {LEFT: float(w["left_foot"][2]), RIGHT: float(w["right_foot"][2])}
        est, T_walk = self._estimate(frame, fz, feet_T, swing, placed)
        if sch is not None and self._correct_landings(t, est, fz, swing):
            feet_T, swing = sch.feet_at(t)
            placed = sch.planar_feet_at(t)
            T_walk = walk_frame(feet_T[LEFT], feet_T[RIGHT])
        self._filter_hand_forces(est, w)
        disp, w_share = self._hand_admittance(t, sch)
        zmp_now, com_ref = self._com_preview(t, est)
        cops, zmp_meas = self._measured_zmp(est, w)
        offset = self.stabilizer.update(com_ref, self.preview.com_vel, zmp_now, est.com[:2], zmp_meas)
        com_cmd = com_ref + offset
        feet_T = self._tilt_soles(frame, est, fz, feet_T, swing, placed, cops, zmp_now)
        targets = self._targets(feet_T, com_cmd, disp, com_ref, T_walk)
        self.q_ref = self.wb.solve(targets, t)
        self.q_cmd = self._servo_targets(feet_T, swing, zmp_now, w_share)
        if sch is not None and sch.finished(t):
            self._end_walk(sch)
        self._publish_status(t, swing, com_ref, com_cmd, est, zmp_now, zmp_meas, offset, disp)
        return self.q_cmd


    def _estimate(self, frame, fz: dict[str, float], feet_T, swing, placed) -> tuple:
        """State estimate from encoders + IMU, leg odometry anchored on the placed feet
        not swinging (weighted by their vertical force ``fz``, N).

        Returns ``(estimate, walking frame of feet_T (4x4))``; the estimate is also kept in
        ``estimated`` (the measured configuration's frames, for the strategies). The
        heading is the walking frame's unless ``imu_heading``.
        """
        anchors = {s: (placed[s].x, placed[s].y, 0.0) for s in (LEFT, RIGHT) if s != swing}
        weights = {s: max(fz[s], 0.0) for s in anchors}
        T_walk = walk_frame(feet_T[LEFT], feet_T[RIGHT])
        yaw_ref = yaw_of(T_walk[:3, :3])
        est = self.est.update(frame.q, frame.imu_quat_wxyz, None if self.cfg.imu_heading else yaw_ref,
                              anchors, weights)
        self.estimated = est
        return est, T_walk











    def _publish_status(self, t, swing, com_ref, com_cmd, est, zmp_now, zmp_meas, offset,
                        disp) -> None:
        """Fill :attr:`status` with this tick's values (controller world)."""
        st = self.status
        st.t, st.walking, st.swing = t, self.schedule is not None, swing
        st.com_ref = np.array((com_ref[0], com_ref[1], self.com_height))
        st.com_cmd = np.array((com_cmd[0], com_cmd[1], self.com_height))
        st.com_meas = est.com
        st.zmp_ref, st.zmp_meas, st.stabilizer_offset = zmp_now, zmp_meas, offset
        st.hand_forces_world = dict(self._hand_force_f)  # (new arrays every tick, never changed in place)
        st.hand_displacement = disp
        st.zmp_compensation = self._comp_offset.copy()



    def _payload_com_world(self) -> np.ndarray:
        T = T_world_hands_frame(self.wb.T_world(self.frames["left_hand"]),
                                self.wb.T_world(self.frames["right_hand"]))
        return T[:3, :3] @ np.asarray(self._payload.com_in_hands_frame, float) + T[:3, 3]

