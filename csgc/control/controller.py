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

The controller never reads simulator truth: only a :class:`csgc.sim.sensors.SensorFrame`
(duck-typed: ``t, q, wrench, imu_quat_wxyz, imu_gyro``) and its inputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from csgc.control.com_preview import ZmpPreviewController, compute_preview_gains
from csgc.control.errors import InvalidControllerInput
from csgc.control.footsteps import (
    LEFT, RIGHT, Footstep, FootstepModifier, StepLimits, plan_by_velocity, plan_to_pose,
    transform_footsteps,
)
from csgc.control.hand_impedance import HandAdmittance, ImpedanceGains
from csgc.control.inputs import ControllerInputs, HandTarget, WalkCommand
from csgc.control.payload import Payload, PayloadAttachment, T_world_hands_frame
from csgc.control.stabilizer import FootDampingControl, StabilizerGains, TiltDamper, WalkingStabilizer
from csgc.control.smallmath import rot_z, wrap_angle
from csgc.control.state_estimation import KinematicStateEstimator, quat_wxyz_to_matrix, yaw_of
from csgc.control.walking_schedule import GaitTiming, WalkingSchedule
from csgc.control.whole_body import WholeBodySolver, WholeBodyTargets, WholeBodyWeights
from csgc.control.wrist_offsets import WristOffsets
from csgc.control.zmp import GRAVITY, foot_pressure_centre

HANDS = ("left_hand", "right_hand")
FEET = {LEFT: "left_foot", RIGHT: "right_foot"}
_EYE4 = np.eye(4)


@dataclass(frozen=True)
class ControllerConfig:
    """Tunables of :class:`ContactForceController` (units in each field's name/comment)."""

    preview_time_s: float = 1.6
    hand_gains: ImpedanceGains = ImpedanceGains.uniform(1000.0)
    wrench_cutoff_hz: float = 5.0
    contact_force_n: float = 30.0  # a foot carrying more is in contact (odometry, ZMP)
    stabilizer: StabilizerGains = StabilizerGains()
    timing: GaitTiming = GaitTiming()
    limits: StepLimits = StepLimits()
    weights: WholeBodyWeights = WholeBodyWeights()
    zmp_hand_cutoff_hz: float = 1.0  # low-pass of the hand-wrench ZMP compensation
    hand_force_in_zmp: bool = True  # Harada term on/off (off only for comparisons)
    servo_sag_compensation: bool = True  # add gravity torque / kp to the servo targets
    max_sag_compensation_rad: float = 0.08
    hand_force_servo_compensation: bool = True  # arms' servo targets also hold the hand forces
    hand_force_servo_cutoff_hz: float = 1.0  # ...their slow part only (a fast loop rings at 5-9 Hz)
    # Experimental, off: heading from the IMU and re-anchoring the plan on the measured
    # feet at each landing. In trials it chased the per-step yaw oscillation of carrying
    # and made the walk worse; kept for study, not validated.
    imu_heading: bool = False  # base heading from the IMU (else from the reference)
    landing_correction: bool = False  # re-anchor the feet on their measured poses at landing
    max_landing_correction: tuple[float, float] = (0.01, 0.03)  # landed-foot residual clip (m, rad)
    max_heading_correction_rad: float = 0.15
    # Position-only landing correction (on by default, see docs/notes/odometry.md): once a
    # landed foot carries load in double support, its position relative to the stance
    # foot is measured (encoders + IMU tilt; the odometry shift cancels in the difference)
    # and its planned placement is moved there over ``landing_ramp_s`` (the IK foot target
    # never jumps). The odometry then anchors on where the foot is, not where it was
    # planned; headings are kept. Odometry error of a 1.5 m walk 4.8 -> 0.8 cm (7.7 kg:
    # 7.0 -> 0.7 cm); at 20 N per hand 3.5 -> 2.6 cm: the soles' creep under the push
    # (MuJoCo soft friction, unseen by leg kinematics) no longer cancels the landing error.
    landing_position_correction: bool = True
    landing_ramp_s: float = 0.15  # the correction is blended in over this (s)
    landing_measure_delay_s: float = 0.03  # after touch-down, before measuring (s)
    max_landing_position_correction_m: float = 0.03  # per landing, per axis (clip)
    payload_ramp_s: float = 1.0  # a new payload estimate is blended into the model over this
    tilt_damping_s: float = 0.05  # sole tilt per trunk angular velocity (s); 0 disables
    foot_damping_gain: float = 1.0  # ankle damping control (rad/s per m of CoP error); 0 disables


@dataclass
class ControllerStatus:
    """Diagnostics of the last tick (controller world frame)."""

    t: float = 0.0
    walking: bool = False
    swing: str | None = None
    com_ref: np.ndarray = field(default_factory=lambda: np.zeros(3))
    com_cmd: np.ndarray = field(default_factory=lambda: np.zeros(3))
    com_meas: np.ndarray = field(default_factory=lambda: np.zeros(3))
    zmp_ref: np.ndarray = field(default_factory=lambda: np.zeros(2))
    zmp_meas: np.ndarray | None = None
    stabilizer_offset: np.ndarray = field(default_factory=lambda: np.zeros(2))
    hand_forces_world: dict[str, np.ndarray] = field(default_factory=dict)
    hand_displacement: dict[str, np.ndarray] = field(default_factory=dict)
    zmp_compensation: np.ndarray = field(default_factory=lambda: np.zeros(2))
    task_errors: dict[str, float] = field(default_factory=dict)


def _planar(T: np.ndarray, side: str) -> Footstep:
    return Footstep(side, float(T[0, 3]), float(T[1, 3]), yaw_of(T[:3, :3]))


def walk_frame(T_left: np.ndarray, T_right: np.ndarray) -> np.ndarray:
    """Walking frame: on the ground between the soles, yaw the soles' mean (4x4)."""
    yl, yr = yaw_of(T_left), yaw_of(T_right)
    yaw = yl + 0.5 * wrap_angle(yr - yl)
    c, s = math.cos(yaw), math.sin(yaw)
    T = _EYE4.copy()  # element-wise fill: this runs several times per tick
    T[0, 0], T[0, 1], T[0, 3] = c, -s, (T_left[0, 3] + T_right[0, 3]) / 2.0
    T[1, 0], T[1, 1], T[1, 3] = s, c, (T_left[1, 3] + T_right[1, 3]) / 2.0
    return T


class ContactForceController:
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

    @property
    def walking(self) -> bool:
        return self.schedule is not None

    def camera_pose(self) -> np.ndarray | None:
        """The head camera frame's pose (4x4, odometry frame) in the last tick's measured
        configuration (robot.yaml ``sensors.camera``), or None without a camera or before
        the first tick."""
        est = getattr(self, "estimated", None)
        if self.camera is None or est is None:
            return None
        T = np.array(est.frames[self.camera.body], dtype=float)
        T[:3, 3] += T[:3, :3] @ np.asarray(self.camera.xyz, dtype=float)
        return T

    @property
    def placed_feet(self) -> dict[str, Footstep]:
        """Where the feet stand now in the plan (side -> :class:`Footstep`, world): while
        walking, the last placement of each foot (a swinging foot: where it took off);
        standing, the final feet. (``feet`` holds a walk's START feet until it ends.)"""
        if self.schedule is None:
            return dict(self.feet)
        return self.schedule.planar_feet_at(self.t)

    def finger_targets(self) -> dict[str, np.ndarray]:
        """Finger servo targets per hand (rad); open unless the inputs say otherwise."""
        ft = self.inputs.finger_targets or {}
        return {h: np.array(ft[h], dtype=float) if h in ft else self._open_fingers[h].copy()
                for h in HANDS}

    # ------------------------------------------------------------------ walking
    def _start_walk(self, cmd: WalkCommand, t_start: float) -> None:
        left, right = self.feet[LEFT], self.feet[RIGHT]
        lim = self.cfg.limits
        if cmd.target_pose is not None:
            steps = plan_to_pose(left, right, np.asarray(cmd.target_pose, float), lim)
        elif cmd.footsteps is not None:
            steps = list(cmd.footsteps)
        else:
            period = self.cfg.timing.single_support_s + self.cfg.timing.double_support_s
            steps = plan_by_velocity(left, right, np.asarray(cmd.velocity, float), period,
                                     cmd.n_steps, lim)
        if not steps:
            return
        z0 = self._standing_zmp
        self.schedule = WalkingSchedule(left, right, steps, t_start, self.cfg.timing, z0)
        self._schedule_orig = WalkingSchedule(left, right, steps, t_start, self.cfg.timing, z0)
        self._hand_shift_prev = {h: np.zeros(3) for h in HANDS}
        self._last_phase = None
        n = int(np.ceil((self.schedule.t_end - t_start) / self.dt)) + self._gains.horizon + 2
        self._zmp_grid_t0 = t_start
        self._zmp_grid = self.schedule.zmp_reference(t_start + self.dt * np.arange(n))
        self._zmp_grid_stale_from = None

    def stop_walk(self) -> None:
        """Stop walking soon: the step under way is finished, the next two land where
        their foot already stands (marking time), the rest and any queued walks are
        dropped. A strategy calls it when its phase ends early (e.g. a tumbling object
        released while the footsteps still followed its planned path). The two steps in
        place keep the ZMP sway the COM preview (1.6 s) already rides on; dropping every
        step at once jumped the ZMP reference (whole-body COM error > 3 cm, measured)."""
        self._pending_walks.clear()
        sch = self.schedule
        if sch is None:
            return
        first = sch.first_future_step(self.t)
        if first is None:
            return
        keep = max(first + 2, 1)
        for s in (sch, getattr(self, "_schedule_orig", None)):
            if s is None:
                continue
            steps = s.steps[:keep]
            for i in range(first, len(steps)):
                placed = [fs for fs in steps[:i] if fs.side == steps[i].side]
                steps[i] = placed[-1] if placed else s.start_feet[steps[i].side]
            s.steps = steps
            s._build()
        self._rebuild_zmp_grid()

    def _rebuild_zmp_grid(self) -> None:
        """The footstep ZMP of the schedule on the control grid, from the walk's start to
        its end plus a horizon (after the footsteps changed)."""
        sch = self.schedule
        n = int(np.ceil((sch.t_end - self._zmp_grid_t0) / self.dt)) + self._gains.horizon + 2
        self._zmp_grid = sch.zmp_reference(self._zmp_grid_t0 + self.dt * np.arange(n))
        self._zmp_grid_stale_from = None

    def _refresh_zmp_window(self, t: float) -> None:
        """After a placement correction (timing unchanged): recompute only the grid samples
        read at ``t`` (now and the horizon); the later ones are marked stale and recomputed
        when a tick first reaches them (:meth:`_zmp_horizon`). Each sample is the same
        pointwise interpolation of the schedule as in :meth:`_rebuild_zmp_grid`."""
        sch, g = self.schedule, self._zmp_grid
        n = g.shape[0]
        if n != int(np.ceil((sch.t_end - self._zmp_grid_t0) / self.dt)) + self._gains.horizon + 2:
            self._rebuild_zmp_grid()  # the timing changed after all
            return
        i0 = max(0, int(round((t - self._zmp_grid_t0) / self.dt)))
        i1 = n if i0 + self._gains.horizon + 1 >= n else i0 + self._gains.horizon + 1
        i0 = min(i0, n - 1)
        g = self._zmp_grid = g.copy()  # views of the previous grid handed out stay as they were
        g[i0:i1] = sch.zmp_reference(self._zmp_grid_t0 + self.dt * np.arange(i0, i1))
        self._zmp_grid_stale_from = i1 if i1 < n else None

    def _zmp_horizon(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(reference now (2,), references at t+dt .. t+N dt (N, 2)) of the footstep ZMP."""
        N = self._gains.horizon
        if self.schedule is None:
            z = self._standing_zmp
            return z, np.broadcast_to(z, (N, 2))
        i = int(round((t - self._zmp_grid_t0) / self.dt))
        i = max(0, i)
        g = self._zmp_grid
        stale = self._zmp_grid_stale_from
        if stale is not None and (i + N + 1 > stale):
            # samples from ``stale`` on predate the last placement correction
            g[stale:] = self.schedule.zmp_reference(self._zmp_grid_t0 + self.dt * np.arange(stale, g.shape[0]))
            self._zmp_grid_stale_from = None
        if i + N + 1 > g.shape[0]:
            last = g[-1]
            return (g[min(i, g.shape[0] - 1)], np.broadcast_to(last, (N, 2)))
        return g[i], g[i + 1 : i + 1 + N]

    def _modify_footsteps(self, t: float) -> None:
        """Footstep modifier: at a landing, shift the future footsteps with the hands."""
        sch = self.schedule
        first = sch.first_future_step(t)
        if first is None:
            return
        hl = self.wb.T_world(self.frames["left_hand"])[:2, 3]
        hr = self.wb.T_world(self.frames["right_hand"])[:2, 3]
        shift, dyaw, pivot = self.modifier.absorb(
            self.admittance["left_hand"].displacement[:2], self.admittance["right_hand"].displacement[:2],
            hl, hr)
        if not np.any(shift) and dyaw == 0.0:
            return
        sch.replace_future_steps(t, transform_footsteps(sch.steps[first:], shift, dyaw, pivot))
        self._rebuild_zmp_grid()

    # ------------------------------------------------------------------ tick
    def _hand_nominal(self, h: str, T_walk: np.ndarray) -> np.ndarray:
        """Hand ``h``'s target before the admittance (4x4, a new array): its input target,
        in the world or on ``T_walk``, else its default pose on ``T_walk``."""
        targets = self.inputs.hand_targets or {}
        ht: HandTarget | None = targets.get(h)
        if ht is None:
            return T_walk @ self.default_hands[h]
        return np.array(ht.T, dtype=float) if ht.frame == "world" else T_walk @ ht.T

    def _hand_frame(self, feet_T, com_ref_xy, T_walk=None) -> np.ndarray:
        """The frame the "walk" hand targets ride on: heading of the feet, origin moving
        with the preview COM reference (smooth, unlike the mid-feet point, which moves
        only in single support and would swing the arms' mass against the ZMP)."""
        T = (walk_frame(feet_T[LEFT], feet_T[RIGHT]) if T_walk is None else T_walk).copy()
        # the lean that balances the hand forces is not a hand motion: take it out
        lean = self._comp_lean if self.cfg.hand_force_in_zmp else 0.0
        T[:2, 3] = np.asarray(com_ref_xy)[:2] - lean - T[:2, :2] @ self._com_in_walk
        return T

    def walk_hand_frame(self) -> np.ndarray:
        """The frame ``"walk"`` hand targets ride on now (4x4, controller world): standing,
        the feet's heading with its origin on the COM reference (as the targets are
        solved); walking, the walking frame of the placed feet."""
        feet_T = {s: f.T_world_sole() for s, f in self.feet.items()}
        if self.schedule is None:
            return self._hand_frame(feet_T, np.asarray(self.status.com_ref)[:2])
        return walk_frame(feet_T[LEFT], feet_T[RIGHT])

    def _targets(self, feet_T, com_xy, disp, com_ref_xy=None, T_walk=None) -> WholeBodyTargets:
        if T_walk is None:
            T_walk = walk_frame(feet_T[LEFT], feet_T[RIGHT])
        T_hands = self._hand_frame(feet_T, com_xy if com_ref_xy is None else com_ref_xy, T_walk)
        hands = {}
        for h in HANDS:
            T = self._hand_nominal(h, T_hands)  # (a new array)
            T[:3, 3] += disp[h]
            hands[h] = T
        return WholeBodyTargets(
            T_world_left_foot=feet_T[LEFT], T_world_right_foot=feet_T[RIGHT],
            com_world=np.array([com_xy[0], com_xy[1], self.com_height]),
            R_world_trunk=T_walk[:3, :3], T_world_left_hand=hands["left_hand"],
            T_world_right_hand=hands["right_hand"])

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

    def _advance_schedule(self, t: float) -> tuple:
        """Start a queued walk when standing; track the walking phase at ``t``.

        Returns ``(schedule or None, planned sole poses {side: 4x4}, swing side or None,
        placed feet {side: Footstep})`` in the controller world. Sets ``_landed_now``
        (a swing just ended this tick); with ``follow_hands`` a new double support
        shifts the footsteps not yet started by the hands' displacement.
        """
        if self.schedule is None and self._pending_walks:
            self._start_walk(self._pending_walks.pop(0), t)
        sch = self.schedule
        if sch is None:
            self._landed_now = False
            return None, {s: f.T_world_sole() for s, f in self.feet.items()}, None, self.feet
        feet_T, swing = sch.feet_at(t)
        placed = sch.planar_feet_at(t)
        phase = sch.phase_at(t)
        # phases are rebuilt when footsteps change: compare them by start time
        # (the key of the same phase object is kept: round(x, 9) is not cheap)
        if phase is not self._last_phase_obj:
            self._last_phase_obj = phase
            self._last_phase_key = (round(phase.t_start, 9), phase.swing)
        key = self._last_phase_key
        new_phase = key != self._last_phase
        self._landed_now = (new_phase and self._last_phase is not None
                            and phase.swing is None and self._last_phase[1] is not None)
        if self.inputs.follow_hands and new_phase and phase.swing is None:
            self._modify_footsteps(t)
            feet_T, swing = sch.feet_at(t)
        self._last_phase = key
        return sch, feet_T, swing, placed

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

    def _correct_landings(self, t: float, est, fz: dict[str, float], swing: str | None) -> bool:
        """While walking, the configured landing correction; True when the plan changed.

        With ``landing_correction`` and ``imu_heading`` a landing re-anchors both feet
        (:meth:`_correct_landing`); else, with ``landing_position_correction``, the landed
        foot's placement moves to its measured position (:meth:`_correct_landing_position`).
        """
        cfg = self.cfg
        if cfg.landing_correction and cfg.imu_heading and self._landed_now:
            self._correct_landing(t, est)
            return True
        return cfg.landing_position_correction and self._correct_landing_position(t, est, fz, swing)

    def _filter_hand_forces(self, est, w) -> None:
        """Wrist forces to the world (measured sensor frames), low-passed twice.

        ``_hand_force_f`` (N, world) is filtered at ``wrench_cutoff_hz``; ``_hand_force_servo``,
        its slower copy at ``hand_force_servo_cutoff_hz``, feeds the servo compensation.
        """
        # (on Python floats: R @ f and the two first-order filters, per hand)
        a, b = self._alpha, self._servo_force_alpha
        for h in HANDS:
            (r00, r01, r02, _), (r10, r11, r12, _), (r20, r21, r22, _), _ = \
                est.frames[self.sensor_frames[h]].tolist()
            wx, wy, wz = np.asarray(w[h][:3], dtype=float).tolist()
            fx, fy, fz_ = self._hand_force_f[h].tolist()
            fx += a * ((r00 * wx + r01 * wy + r02 * wz) - fx)
            fy += a * ((r10 * wx + r11 * wy + r12 * wz) - fy)
            fz_ += a * ((r20 * wx + r21 * wy + r22 * wz) - fz_)
            self._hand_force_f[h] = np.array((fx, fy, fz_))
            sx, sy, sz = self._hand_force_servo[h].tolist()
            self._hand_force_servo[h] = np.array((sx + b * (fx - sx), sy + b * (fy - sy), sz + b * (fz_ - sz)))

    def _hand_admittance(self, t: float, sch) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """Hand admittance on the filtered wrist forces: ``(displacement per hand (3,) m,
        world; each hand's share of the modelled payload weight (3,) N, world)``.

        The force reference is the input's plus the payload share (the modelled payload's
        weight is expected, not a force error). Walking with ``follow_hands``, the
        displacement the modified footsteps carried the hands by is taken out.
        """
        disp = {}
        w_share = np.zeros(3)
        if self._payload is not None:
            w_share[2] = -0.5 * self._payload.mass_kg * GRAVITY
        refs = self.inputs.hand_forces_ref
        for h in HANDS:
            f_ref = (np.asarray(refs[h], dtype=float) + w_share) if h in refs else w_share
            disp[h] = self.admittance[h].update(self._hand_force_f[h], f_ref)
        if sch is not None and self.inputs.follow_hands:
            self._absorb_walk_frame_shift(t)
            disp = {h: self.admittance[h].displacement for h in HANDS}
        return disp, w_share

    def _com_preview(self, t: float, est) -> tuple[np.ndarray, np.ndarray]:
        """One step of the COM preview control: ``(footstep ZMP reference now (2,), COM
        reference (2,))`` (m, world).

        The preview tracks ``scale * reference + offset``: the footstep ZMP shifted for
        the hand forces (Harada), low-passed at ``zmp_hand_cutoff_hz`` (the preview holds
        them constant over its horizon; a fast loop through the COM and the arms could
        ring). ``_comp_lean`` is the COM shift this asks for standing still.
        """
        zmp_now, zmp_future = self._zmp_horizon(t)
        if self.cfg.hand_force_in_zmp:
            raw_scale, raw_ox, raw_oy = self._hand_force_zmp_terms(est)
            b = self._comp_alpha
            self._comp_scale += b * (raw_scale - self._comp_scale)
            ox, oy = self._comp_offset.tolist()
            self._comp_offset = np.array((ox + b * (raw_ox - ox), oy + b * (raw_oy - oy)))
        sc, off = self._comp_scale, self._comp_offset
        # Standing still the COM sits at sc * ref + off, so the lean (COM minus the
        # reference) is (sc - 1) ref + off; the offset alone holds moments about the
        # world origin, which the scale's term cancels.
        self._comp_lean = np.array(((sc - 1.0) * float(zmp_now[0]) + float(off[0]),
                                    (sc - 1.0) * float(zmp_now[1]) + float(off[1])))
        self.preview.step(zmp_now, zmp_future, sc, off)
        return zmp_now, self.preview.com

    def _hand_force_zmp_terms(self, est) -> tuple[float, float, float]:
        """Unfiltered ``(scale, offset x (m), offset y (m))`` of the ZMP reference for the
        hand forces: the hand forces at the measured hand positions, on the ground z = 0
        (:class:`csgc.control.zmp.HandForceZmpCompensation.from_hand_forces`).

        Neutral ``(1, 0, 0)`` when the phase turned the term off (hands holding a
        grounded object). With a payload in the model (its weight is the model's, in the
        COM) only the residual counts: each hand's force minus its share of the modelled
        payload weight (``0.5 m g`` down), i.e. what else pushes on the hands (a carried
        cart's resistance). Wrist torques are left out: the object acts on balance
        through forces at the grasp points.
        """
        if not self.inputs.hand_force_in_zmp:
            return 1.0, 0.0, 0.0
        share_z = 0.0
        if self._payload is not None and self._payload.mass_kg > 0:
            share_z = -0.5 * self._payload.mass_kg * GRAVITY
        # (written out on Python floats: it runs every tick)
        nx = ny = fz_hands = 0.0
        for h in HANDS:
            hx, hy, hz = est.frames[self.frames[h]][:3, 3].tolist()
            fx_, fy_, fz_ = self._hand_force_f[h].tolist()
            fz_ -= share_z
            nx += hz * fx_ - hx * fz_
            ny += hz * fy_ - hy * fz_
            fz_hands += fz_
        mg = self.wb.total_mass * GRAVITY
        return (mg - fz_hands) / mg, -nx / mg, -ny / mg

    def _measured_zmp(self, est, w) -> tuple[dict, np.ndarray | None]:
        """Centres of pressure and ZMP from the foot F/T sensors on the estimated soles.

        Returns ``({side: (x, y) m, world, or None below contact_force_n}, ZMP (2,) m or
        None when the feet carry less than contact_force_n in total)``.
        """
        cfg = self.cfg
        cops = {}
        num_x = num_y = den = 0.0
        for s_, key in ((LEFT, "left_foot"), (RIGHT, "right_foot")):
            x, y, f = foot_pressure_centre(w[key], est.frames[self.sensor_frames[key]])
            cops[s_] = (x, y) if f > cfg.contact_force_n else None
            if f > 0.0:
                num_x += f * x
                num_y += f * y
                den += f
        zmp_meas = np.array([num_x / den, num_y / den]) if den >= cfg.contact_force_n else None
        return cops, zmp_meas

    def _trunk_tilt_rate(self, frame, est) -> tuple[float, float]:
        """The gyro damping's sole tilt (rad) from the trunk's angular velocity about the
        world x and y axes: ``R_world_trunk @ R_imu_trunk^T @ omega`` through
        :class:`TiltDamper` (called every tick: the damper filters)."""
        gx, gy, gz = np.asarray(frame.imu_gyro, dtype=float).tolist()
        (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = self._R_trunk_imu_rows
        ox, oy, oz = (a00 * gx + a01 * gy + a02 * gz, a10 * gx + a11 * gy + a12 * gz,
                      a20 * gx + a21 * gy + a22 * gz)  # in the trunk frame
        (t00, t01, t02, _), (t10, t11, t12, _) = est.T_world_trunk[:2].tolist()
        return self.tilt_damper.update_xy((t00 * ox + t01 * oy + t02 * oz,
                                           t10 * ox + t11 * oy + t12 * oz))

    def _tilt_soles(self, frame, est, fz, feet_T, swing, placed, cops, zmp_now) -> dict:
        """The sole targets tilted by the gyro damping of the rocking mode and the ankle
        damping control; returns a new dict ``{side: 4x4}`` (``feet_T`` is not changed).

        Each supporting sole takes its load share of the gyro tilt, smoothed at 10 Hz
        (load transfers do not jerk the ankles). The ankle damping drives each loaded
        sole's measured CoP toward its plan placement in double support, toward the
        reference ZMP clipped into the sole (``_cop_box``) in single support.
        """
        cfg = self.cfg
        tilt_x, tilt_y = self._trunk_tilt_rate(frame, est)
        fz_tot = max(fz[LEFT], 0.0) + max(fz[RIGHT], 0.0)
        feet_T = dict(feet_T)
        # (per sole, on Python floats: two components each)
        zmp_x, zmp_y = zmp_now.tolist()
        box_x, box_y = self._cop_box.tolist()
        for s_, key in ((LEFT, "left_foot"), (RIGHT, "right_foot")):
            total_x = total_y = 0.0
            if cfg.tilt_damping_s > 0:
                share = max(fz[s_], 0.0) / fz_tot if (s_ != swing and fz_tot > cfg.contact_force_n) else 0.0
                sx, sy = self._sole_tilt[s_]
                sx += self._tilt_alpha * (share * tilt_x - sx)
                sy += self._tilt_alpha * (share * tilt_y - sy)
                self._sole_tilt[s_] = (sx, sy)
                total_x, total_y = total_x + sx, total_y + sy
            if cfg.foot_damping_gain > 0:
                cop, desired = cops[s_], None
                if cop is not None and s_ != swing:
                    cx, cy = placed[s_].x, placed[s_].y
                    if swing is None:
                        desired = (cx, cy)
                    else:  # single support: the stance sole carries the whole reference ZMP
                        desired = (cx + min(max(zmp_x - cx, -box_x), box_x),
                                   cy + min(max(zmp_y - cy, -box_y), box_y))
                    # CoP measured on the estimated sole; compare in the plan's frame
                    T_sole = est.frames[self.frames[key]]
                    cop = (cop[0] - (T_sole[0, 3] - cx), cop[1] - (T_sole[1, 3] - cy))
                dx, dy = self.foot_damping[s_].update_xy(cop, desired)
                total_x, total_y = total_x + dx, total_y + dy
            if total_x != 0.0 or total_y != 0.0:
                feet_T[s_] = TiltDamper.tilt_sole(feet_T[s_], (total_x, total_y), 1.0)
        return feet_T

    def _servo_targets(self, feet_T, swing, zmp_now, w_share) -> np.ndarray:
        """Servo targets (rad): ``q_ref`` plus the servos' static deflection, gravity torque
        / kp, clipped to ``max_sag_compensation_rad`` (``servo_sag_compensation``).

        The soles' load shares come from the reference ZMP (open loop: shares from the
        measured forces would close a fast loop through the servos). Without a payload in
        the model the arms also hold the slow part of the measured hand forces (minus
        ``w_share``, N): with kp 600 N m/rad an arm is only ~1 kN/m stiff at the hand.
        """
        cfg = self.cfg
        if not cfg.servo_sag_compensation:
            return self.q_ref
        if swing is not None:
            share_left = 0.0 if swing == LEFT else 1.0
        else:
            zmp_x, zmp_y = zmp_now.tolist()
            plx, ply = feet_T[LEFT][:2, 3].tolist()
            prx, pry = feet_T[RIGHT][:2, 3].tolist()
            dx, dy = plx - prx, ply - pry
            zx, zy = zmp_x - prx, zmp_y - pry
            share_left = min(1.0, max(0.0, float(zx * dx + zy * dy) / max(float(dx * dx + dy * dy), 1e-9)))
        shares = {self.frames["left_foot"]: share_left, self.frames["right_foot"]: 1 - share_left}
        tau = self.wb.gravity_torques(shares)
        if cfg.hand_force_servo_compensation and self._payload is None:
            # (with a payload in the model the arms' load is in the gravity torques;
            # the residual beyond it is left to the arm servos)
            tau += self.wb.external_force_torques(
                {self.frames[h]: self._hand_force_servo[h] - w_share for h in HANDS})
        sag = tau / self._kp
        lim = cfg.max_sag_compensation_rad
        return self.q_ref + np.minimum(np.maximum(sag, -lim), lim)

    def _end_walk(self, sch: WalkingSchedule) -> None:
        """The walk ``sch`` is over: its final feet become the standing feet."""
        self.feet = sch.final_feet
        self._standing_zmp = (self.feet[LEFT].xy + self.feet[RIGHT].xy) / 2.0
        self.schedule = None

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

    def _correct_landing(self, t: float, est) -> None:
        """At a landing, put both feet of the plan where they are measured.

        The stance foot keeps its position (odometry assumes it did not slide) but takes
        its measured heading (IMU + kinematics); the landed foot takes its measured pose.
        The COM reference turns with the stance foot. The footsteps to come stay where
        they are in the world, so the walk steers back onto its path.
        """
        sch = self.schedule
        ph = sch.phase_at(t)
        if ph.step_index < 0:
            return
        landed = sch.steps[ph.step_index]
        stance_side = RIGHT if landed.side == LEFT else LEFT
        placed = sch.planar_feet_at(t)
        P_s = placed[stance_side]
        max_d, max_yaw = self.cfg.max_landing_correction
        T_s = est.frames[self.frames[FEET[stance_side]]]
        max_h = self.cfg.max_heading_correction_rad
        dyaw = float(np.clip(wrap_angle(yaw_of(T_s[:3, :3]) - P_s.yaw), -max_h, max_h))
        # rigid part: the whole body turned by dyaw about the stance foot
        C = np.eye(4)
        C[:3, :3] = rot_z(dyaw)
        C[:2, 3] = P_s.xy - C[:2, :2] @ P_s.xy
        landed_rigid = C @ landed.T_world_sole()
        # residual of the landed foot beyond the rigid turn (tracking errors), small
        T_l = est.frames[self.frames[FEET[landed.side]]]
        d_l = np.clip(T_l[:2, 3] - landed_rigid[:2, 3], -max_d, max_d)
        dyaw_l = float(np.clip(wrap_angle(yaw_of(T_l[:3, :3]) - yaw_of(landed_rigid[:3, :3])),
                               -max_yaw, max_yaw))
        new = {
            stance_side: Footstep(stance_side, P_s.x, P_s.y, wrap_angle(P_s.yaw + dyaw)),
            landed.side: Footstep(landed.side, float(landed_rigid[0, 3] + d_l[0]),
                                  float(landed_rigid[1, 3] + d_l[1]),
                                  wrap_angle(yaw_of(landed_rigid[:3, :3]) + dyaw_l)),
        }
        # the reference configuration turns rigidly too, so the IK does not have to move
        self.wb.transform_base(C)
        sch.correct_placements(t, new)
        self._schedule_orig.correct_placements(t, new)
        # the COM reference turns with the body about the stance foot
        self.preview.transform(rot_z(dyaw)[:2, :2], P_s.xy)
        self._rebuild_zmp_grid()
        self.landing_corrections.append((t, dyaw, *d_l, dyaw_l))

    def _correct_landing_position(self, t: float, est, fz: dict[str, float],
                                  swing: str | None) -> bool:
        """Position-only landing correction; True when the plan changed this tick.

        At a landing the landed step is remembered. Once that foot is loaded (more than
        ``contact_force_n``, ``landing_measure_delay_s`` after touch-down) and while both
        feet are on the ground, its position is measured relative to the stance foot: the
        difference of the two soles in the estimated configuration (encoders, IMU tilt,
        the reference heading), which does not depend on the odometry's anchors. The
        landed step's placement then moves from the plan to ``stance placement +
        measured difference`` linearly over ``landing_ramp_s``. Headings are not touched.
        The footsteps to come stay where they are in the world, so the next step takes up
        the difference and the walk steers back onto its plan. The same shift is applied
        to the unmodified schedule so the footstep modifier's hand shift is unaffected.
        """
        sch, cfg = self.schedule, self.cfg
        if self._landed_now:
            ph = sch.phase_at(t)
            self._landing_ramp = None
            if ph.step_index >= 0:
                self._landing_ramp = {"sch": sch, "index": ph.step_index, "t_land": t,
                                      "side": sch.steps[ph.step_index].side, "t_meas": None}
        r = self._landing_ramp
        if r is None:
            return False
        if r["sch"] is not sch or r["index"] >= len(sch.steps):
            self._landing_ramp = None
            return False
        side = r["side"]
        if r["t_meas"] is None:
            if swing is not None:  # the next swing started before the foot was loaded
                self._landing_ramp = None
                return False
            if t - r["t_land"] < cfg.landing_measure_delay_s - 1e-9 or fz[side] < cfg.contact_force_n:
                return False
            stance = RIGHT if side == LEFT else LEFT
            placed = sch.planar_feet_at(t)
            T_l = est.frames[self.frames[FEET[side]]]
            T_s = est.frames[self.frames[FEET[stance]]]
            lim = cfg.max_landing_position_correction_m
            dx = placed[stance].x + (T_l[0, 3] - T_s[0, 3]) - placed[side].x
            dy = placed[stance].y + (T_l[1, 3] - T_s[1, 3]) - placed[side].y
            r["delta"] = (min(max(float(dx), -lim), lim), min(max(float(dy), -lim), lim))
            r["from"] = placed[side]
            orig = self._schedule_orig
            r["from_orig"] = orig.steps[r["index"]] if r["index"] < len(orig.steps) else None
            r["t_meas"] = t
            self.landing_corrections.append((t, 0.0, *r["delta"], 0.0))
        ramp = cfg.landing_ramp_s
        a = 1.0 if ramp <= 0 else min(1.0, (t - r["t_meas"] + self.dt) / ramp)
        dx, dy = r["delta"]
        f = r["from"]
        new = {side: Footstep(side, f.x + a * dx, f.y + a * dy, f.yaw)}
        new_orig = {}
        fo = r["from_orig"]
        if fo is not None:
            new_orig[side] = Footstep(side, fo.x + a * dx, fo.y + a * dy, fo.yaw)
        sch.correct_placements(t, new)
        if new_orig:
            self._schedule_orig.correct_placements(t, new_orig)
        self._refresh_zmp_window(t)
        if a >= 1.0:
            self._landing_ramp = None
        return True

    def _payload_com_world(self) -> np.ndarray:
        T = T_world_hands_frame(self.wb.T_world(self.frames["left_hand"]),
                                self.wb.T_world(self.frames["right_hand"]))
        return T[:3, :3] @ np.asarray(self._payload.com_in_hands_frame, float) + T[:3, 3]

    def _absorb_walk_frame_shift(self, t: float) -> None:
        """Move the admittance rest points by what the modified footsteps moved the hands.

        The hands' nominal targets ride on the walking frame; once the footsteps are
        shifted, the part of the walking-frame motion due to the modification is taken
        out of the admittance displacement, so the hands' absolute targets stay
        continuous and the springs relax as the feet catch up (paper: the robot follows
        the object's actual motion).
        """
        fm, _ = self.schedule.feet_at(t)
        fo, _ = self._schedule_orig.feet_at(t)
        Wm, Wo = walk_frame(fm[LEFT], fm[RIGHT]), walk_frame(fo[LEFT], fo[RIGHT])
        # the hands ride on the COM reference, which lags the feet; the feet-based frames
        # give the same total shift once the COM has caught up
        for h in HANDS:
            delta = self._hand_nominal(h, Wm)[:3, 3] - self._hand_nominal(h, Wo)[:3, 3]
            self.admittance[h].shift(delta - self._hand_shift_prev[h])
            self._hand_shift_prev[h] = delta
