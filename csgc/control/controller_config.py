"""The Contact-force Controller's tuning (:class:`ControllerConfig`) and the diagnostics
of its last tick (:class:`ControllerStatus`). Frames: the controller's world
(odometry) frame; units in each field's name or comment."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from csgc.control.footsteps import StepLimits
from csgc.control.hand_impedance import ImpedanceGains
from csgc.control.stabilizer import StabilizerGains
from csgc.control.walking_schedule import GaitTiming
from csgc.control.whole_body import WholeBodyWeights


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
