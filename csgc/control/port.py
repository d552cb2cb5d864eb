"""The port between the Manipulation Strategies and the Contact-force Controller.

The strategies see the controller only through a :class:`ControllerPort`: what the
controller knows of the robot after its last tick (:class:`StateEstimate`: measured and
reference frames, the IMU's heading drift, the placed feet, whether it walks) and a
narrow set of commands (the :class:`~csgc.control.inputs.ControllerInputs` fields: hand
targets, forces and gains, fingers, walk requests, payload; stopping a walk; resetting a
hand's admittance; zeroing the wrist sensors). Nothing else of the controller is
reachable from a strategy.

Frames: the controller's world (odometry) frame, z up; poses are 4x4 homogeneous
transforms, metres, radians. Hands are named ``left_hand`` / ``right_hand``; feet
``left`` / ``right``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np

if TYPE_CHECKING:  # the controller pulls in PlaCo; the port's users need not
    from csgc.control.controller import ContactForceController, ControllerConfig
    from csgc.control.footsteps import Footstep
    from csgc.control.inputs import ControllerInputs


@dataclass(frozen=True)
class StateEstimate:
    """What the controller knows of the robot after a tick (encoders, IMU, leg odometry;
    never the simulator).

    Attributes:
        t: controller time of the tick (s).
        T_world_trunk: the measured trunk pose (4x4).
        com: the measured centre of mass (3,) (m).
        measured: measured frames by robot frame name (4x4): trunk, feet, hands, wrist
            sensors, camera.
        placed_feet: where the feet stand in the plan (``left``/``right`` ->
            :class:`~csgc.control.footsteps.Footstep`; while walking, each foot's last
            placement).
        walking: whether a walk is under way.
        R_imu_trunk, imu_yaw_offset: the IMU's mounting on the trunk (3x3) and the offset
            (rad) from the IMU's heading to the controller's world heading, set at reset;
            :meth:`heading_drift` uses them.
    """

    t: float
    T_world_trunk: np.ndarray
    com: np.ndarray
    measured: Mapping[str, np.ndarray]
    placed_feet: Mapping[str, Any]
    walking: bool
    R_imu_trunk: np.ndarray
    imu_yaw_offset: float

    def heading_drift(self, imu_quat_wxyz: Any) -> float:
        """How far the IMU's heading (reading ``imu_quat_wxyz``, w x y z) has turned from
        the odometry's heading of the trunk (rad, wrapped to [-pi, pi]): feet that twist
        on the floor turn the real robot away from the footstep plan's heading."""
        return _heading_drift(imu_quat_wxyz, self.R_imu_trunk, self.imu_yaw_offset,
                              self.T_world_trunk)


def _heading_drift(imu_quat_wxyz: Any, R_imu_trunk: np.ndarray, yaw_offset: float,
                   T_world_trunk: np.ndarray) -> float:
    from csgc.control.state_estimation import quat_wxyz_to_matrix, yaw_of

    R_trunk_imu = quat_wxyz_to_matrix(imu_quat_wxyz) @ R_imu_trunk
    measured = yaw_of(R_trunk_imu) + yaw_offset
    return math.remainder(measured - yaw_of(np.asarray(T_world_trunk)[:3, :3]), math.tau)


class ControllerPort:
    """The strategies' view of one :class:`~csgc.control.controller.ContactForceController`.

    Reading: :meth:`state` (None before the first tick), :meth:`measured_frame`,
    :meth:`reference_frame`, the hands' and wrist sensors' frames, :meth:`placed_feet`,
    :attr:`walking`, :meth:`walk_hand_frame`, :meth:`standing_hand_offset`,
    :meth:`hand_forces_world`, :attr:`inputs`, :attr:`dt`, :attr:`config`.
    Commanding: :meth:`set_inputs` / :meth:`update_inputs`, :meth:`stop_walk`,
    :meth:`reset_admittance`, :meth:`wrist_zero_change` / :meth:`zero_wrists`.
    """

    def __init__(self, controller: ContactForceController) -> None:
        self._ctl = controller

    # ------------------------------------------------------------------ configuration
    @property
    def dt(self) -> float:
        """Control period (s)."""
        return self._ctl.dt

    @property
    def config(self) -> ControllerConfig:
        """The controller's tuning (gait timing, step limits, default hand gains); read only."""
        return self._ctl.cfg

    # ------------------------------------------------------------------ state
    def state(self) -> StateEstimate | None:
        """The estimate of the last tick, or None before the first tick."""
        ctl = self._ctl
        est = ctl.estimated
        if est is None:
            return None
        return StateEstimate(t=ctl.t, T_world_trunk=est.T_world_trunk, com=est.com,
                             measured=est.frames, placed_feet=ctl.placed_feet,
                             walking=ctl.walking, R_imu_trunk=ctl.est.R_imu_trunk,
                             imu_yaw_offset=ctl.est.yaw_offset)

    def measured_frame(self, frame: str) -> np.ndarray:
        """A robot frame (by its robot.yaml name) in the last tick's measured configuration
        (4x4); before the first tick, the pose the whole-body solver commands."""
        est = self._ctl.estimated
        if est is not None and frame in est.frames:
            return np.asarray(est.frames[frame])
        return self.reference_frame(frame)

    def reference_frame(self, frame: str) -> np.ndarray:
        """A robot frame where the whole-body solver commands it (4x4)."""
        return np.asarray(self._ctl.wb.T_world(frame))

    def hand_frame_name(self, hand: str) -> str:
        """The robot frame of ``hand``'s grasp frame."""
        return self._ctl.frames[hand]

    def sensor_frame_name(self, hand: str) -> str:
        """The robot frame of ``hand``'s wrist F/T sensor."""
        return self._ctl.sensor_frames[hand]

    def heading_drift(self, imu_quat_wxyz: Any) -> float:
        """:meth:`StateEstimate.heading_drift` of the last tick's estimate; 0 before it."""
        ctl = self._ctl
        if ctl.estimated is None:
            return 0.0
        return _heading_drift(imu_quat_wxyz, ctl.est.R_imu_trunk, ctl.est.yaw_offset,
                              ctl.estimated.T_world_trunk)

    def placed_feet(self) -> dict[str, Footstep]:
        """Where the feet stand now in the plan (see :attr:`StateEstimate.placed_feet`)."""
        return self._ctl.placed_feet

    @property
    def walking(self) -> bool:
        """Whether a walk is under way."""
        return self._ctl.walking

    def walk_hand_frame(self) -> np.ndarray:
        """The frame the ``"walk"`` hand targets ride on now (4x4)."""
        return self._ctl.walk_hand_frame()

    def standing_hand_offset(self, hand: str) -> np.ndarray:
        """``hand``'s standing pose in the walking frame of the feet (4x4)."""
        return self._ctl.default_hands[hand]

    def hand_forces_world(self) -> Mapping[str, np.ndarray]:
        """The filtered force (3,) (N) the environment applies on each hand, last tick."""
        return self._ctl.status.hand_forces_world

    # ------------------------------------------------------------------ commands
    @property
    def inputs(self) -> ControllerInputs:
        """The inputs in force (hand targets, forces, gains, fingers, walk, payload)."""
        return self._ctl.inputs

    def set_inputs(self, inputs: ControllerInputs) -> None:
        """Replace the controller's inputs (validated by the controller)."""
        self._ctl.set_inputs(inputs)

    def update_inputs(self, **changes: Any) -> None:
        """Replace some fields of the inputs in force (the others are kept)."""
        self._ctl.set_inputs(dataclasses.replace(self._ctl.inputs, **changes))

    def stop_walk(self) -> None:
        """End the walk under way at the next feasible step (the feet come together)."""
        self._ctl.stop_walk()

    def reset_admittance(self, hand: str) -> None:
        """Zero ``hand``'s admittance displacement (its reference pose is taken as is)."""
        self._ctl.admittance[hand].reset()

    def wrist_zero_change(self, hand: str) -> float:
        """How far (N) zeroing ``hand``'s wrist sensor now would move its force offset."""
        return self._ctl.wrist_offsets.change_if_zeroed(hand)

    def zero_wrists(self, hands: list[str], t: float) -> tuple[dict, Any]:
        """Zero the wrist F/T sensors of ``hands`` at time ``t`` (s) (their mean reading of
        the last 0.1 s becomes the offset); returns (the offsets by hand, the last sensor
        frame re-read with them, or None before any reading)."""
        offsets = self._ctl.wrist_offsets
        zeroed = offsets.zero(hands, t)
        return zeroed, (offsets.corrected_last() if offsets.last_raw is not None else None)
