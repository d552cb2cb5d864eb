"""Carried-object mass properties and their insertion into a PlaCo/pinocchio model.

The object's mass and COM (estimated on line by the strategies, never simulator truth)
are given in the *hands frame*: origin at the midpoint of the two hand (grasp) frames,
``y`` horizontal from the right hand to the left hand, ``z`` up (world vertical), ``x =
y x z`` (horizontal, forward for a box held in front). Half of the mass is attached to
each hand's parent joint at that COM, so the whole-body COM and the static balance include
the object. The model's inertias are live in pinocchio: changes apply at the next
kinematics update.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from csgc.control.errors import InvalidControllerInput


@dataclass(frozen=True)
class Payload:
    """Mass (kg) and COM (m, hands frame, see module doc) of a carried object."""

    mass_kg: float
    com_in_hands_frame: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not np.isfinite(self.mass_kg) or self.mass_kg < 0:
            raise InvalidControllerInput(f"payload mass must be >= 0, got {self.mass_kg}")


def T_world_hands_frame(T_world_left_hand: np.ndarray, T_world_right_hand: np.ndarray) -> np.ndarray:
    """4x4 pose of the hands frame (module doc) from the two hand frames."""
    pl, pr = T_world_left_hand[:3, 3], T_world_right_hand[:3, 3]
    y = pl - pr
    y[2] = 0.0
    n = np.linalg.norm(y)
    y = np.array([0.0, 1.0, 0.0]) if n < 1e-6 else y / n
    z = np.array([0.0, 0.0, 1.0])
    x = np.cross(y, z)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2] = x, y, z
    T[:3, 3] = (pl + pr) / 2.0
    return T


class PayloadAttachment:
    """Adds / removes a payload on the hand joints of one PlaCo robot (``placo.RobotWrapper``).

    Args:
        robot: the placo robot whose ``model.inertias`` are changed in place.
        left_hand_frame, right_hand_frame: the hand frame names.
    """

    def __init__(self, robot, left_hand_frame: str, right_hand_frame: str) -> None:
        self.robot = robot
        self.frames = (left_hand_frame, right_hand_frame)
        model = robot.model
        self.joint_ids = tuple(int(model.frames[model.getFrameId(f)].parentJoint) for f in self.frames)
        self.joint_frames = tuple(model.names[j] for j in self.joint_ids)
        # pinocchio's Inertia class, taken from the model (placo brings pinocchio)
        self._Inertia = type(model.inertias[0])
        self._original = tuple(self._Inertia(model.inertias[j]) for j in self.joint_ids)
        self.payload: Payload | None = None

    def clear(self) -> None:
        for j, inertia in zip(self.joint_ids, self._original):
            self.robot.model.inertias[j] = self._Inertia(inertia)
        self.payload = None

    def attach(self, payload: Payload | None) -> None:
        """Attach ``payload`` at the hands' current poses (call after update_kinematics)."""
        self.clear()
        if payload is None or payload.mass_kg == 0.0:
            return
        r = self.robot
        T_hands = T_world_hands_frame(r.get_T_world_frame(self.frames[0]),
                                      r.get_T_world_frame(self.frames[1]))
        com_world = T_hands[:3, :3] @ np.asarray(payload.com_in_hands_frame, float) + T_hands[:3, 3]
        half = payload.mass_kg / 2.0
        for j, jname, inertia in zip(self.joint_ids, self.joint_frames, self._original):
            T_world_joint = r.get_T_world_frame(jname)
            c_local = T_world_joint[:3, :3].T @ (com_world - T_world_joint[:3, 3])
            # a small solid sphere (radius 0.1 m) rather than a point, for a well-posed inertia
            added = self._Inertia(half, c_local, np.eye(3) * 0.4 * half * 0.01)
            self.robot.model.inertias[j] = inertia + added
        self.payload = payload
