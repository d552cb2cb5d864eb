"""Object-kind knowledge the Motion Generators use: where to stand, where the hands go.

One :class:`ObjectBehaviour` per object kind (``cart``, ``basket``, ``shelf``, ``door``),
registered by kind name, so a new kind is a new file. Everything is computed from the
robot-visible object model (the task file without ``sim``) and the robot's *belief* of
the object's pose (:class:`ObjectBelief`, initialised from the task file and updated
from the hands while they hold the object, i.e. dead reckoning through the robot's own
kinematics; the simulator's state is never read).

Frames: the controller's world (odometry) frame, z up, metres and radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, Mapping

import numpy as np

from csgc.strategies.object_frames import T_object_grasp, T_world_object, handles_for


@dataclass
class ObjectBelief:
    """The robot's estimate of an object's planar pose (world) and joint state.

    Attributes:
        x, y: object frame origin (m, world). yaw: heading (rad). hinge_rad: door angle.
        z: height of the object frame origin (m); 0 on the floor.
        heading_drift_rad: the robot's heading drift (IMU minus odometry) already
            corrected in this belief (see ``motion.relocalise_by_heading``).
    """

    x: float
    y: float
    yaw: float
    z: float = 0.0
    hinge_rad: float = 0.0
    heading_drift_rad: float = 0.0

    @classmethod
    def from_model(cls, model: Mapping[str, Any]) -> "ObjectBelief":
        xyz = model["pose"]["xyz"]
        return cls(float(xyz[0]), float(xyz[1]), math.radians(model["pose"]["yaw_deg"]),
                   float(xyz[2]))

    def T_world_object(self) -> np.ndarray:
        T = T_world_object(self.x, self.y, self.yaw)
        T[2, 3] = self.z
        return T

    def set_from_T(self, T: np.ndarray) -> None:
        self.x, self.y, self.z = float(T[0, 3]), float(T[1, 3]), float(T[2, 3])
        self.yaw = math.atan2(T[1, 0], T[0, 0])

    def as_list(self) -> list[float]:
        return [self.x, self.y, self.yaw]


class ObjectBehaviour:
    """Default behaviour of an object kind; subclasses override what differs.

    Attributes:
        kind: the object kind served.
        reach_m: horizontal distance from the mid-feet point to the grasp points'
            midpoint along the approach direction when reaching (m).
        pre_grasp_m: how far the hands wait behind the grasp frames along the approach
            before the grasp (m).
    """

    kind: ClassVar[str] = ""
    reach_m: ClassVar[float] = 0.40
    pre_grasp_m: ClassVar[float] = 0.08
    relocalise_heading: ClassVar[bool] = False
    """Reach re-expresses the belief after the walk for the IMU-measured heading drift."""

    def grasp_frames(self, model: Mapping[str, Any], belief: ObjectBelief,
                     hands: tuple[str, ...]) -> dict[str, np.ndarray]:
        """World pose (4x4) of each hand's good grasp."""
        T_wo = belief.T_world_object()
        handles = handles_for(model, hands)
        return {h: T_wo @ T_object_grasp(model, handles[h], belief.hinge_rad) for h in hands}

    def pre_grasp_frames(self, model: Mapping[str, Any], belief: ObjectBelief,
                         hands: tuple[str, ...]) -> dict[str, np.ndarray]:
        """The grasp frames moved back along their approach axis by ``pre_grasp_m``."""
        out = {}
        for h, T in self.grasp_frames(model, belief, hands).items():
            P = T.copy()
            P[:3, 3] -= self.pre_grasp_m * T[:3, 0]
            out[h] = P
        return out

    def heading(self, model: Mapping[str, Any], belief: ObjectBelief,
                grasps: Mapping[str, np.ndarray]) -> float:
        """Heading (rad) the robot faces while manipulating: the mean approach direction."""
        a = sum(T[:3, 0] for T in grasps.values())
        return math.atan2(a[1], a[0])

    def stance(self, model: Mapping[str, Any], belief: ObjectBelief,
               hands: tuple[str, ...]) -> tuple[float, float, float]:
        """Mid-feet pose (x, y, yaw) to reach the object from."""
        grasps = self.grasp_frames(model, belief, hands)
        yaw = self.heading(model, belief, grasps)
        mid = np.mean([T[:3, 3] for T in grasps.values()], axis=0)
        return (float(mid[0] - self.reach_m * math.cos(yaw)),
                float(mid[1] - self.reach_m * math.sin(yaw)), yaw)

    def belief_from_hands(self, model: Mapping[str, Any], belief: ObjectBelief,
                          T_world_hands: Mapping[str, np.ndarray],
                          T_object_hands: Mapping[str, np.ndarray]) -> None:
        """Update ``belief`` from the measured hands while they hold the object rigidly.

        ``T_object_hands``: each hand's pose in the object frame when the grasp closed.
        The object pose is the average of what each hand implies (planar part).
        """
        # T_wo = T_wh T_oh^-1 with the rigid inverse, on floats (this runs every tick):
        # its origin R_wh (-R_oh^T p_oh) + p_wh and its x axis R_wh (row 0 of R_oh)
        x = y = z = c = s = 0.0
        for h, T_wh in T_world_hands.items():
            (a0, a1, a2, ax), (a3, a4, a5, ay), (a6, a7, a8, az), _ = np.asarray(T_wh).tolist()
            (r0, r1, r2, px), (r3, r4, r5, py), (r6, r7, r8, pz), _ = \
                np.asarray(T_object_hands[h]).tolist()
            qx = -(r0 * px + r3 * py + r6 * pz)  # -R_oh^T p_oh
            qy = -(r1 * px + r4 * py + r7 * pz)
            qz = -(r2 * px + r5 * py + r8 * pz)
            x += a0 * qx + a1 * qy + a2 * qz + ax
            y += a3 * qx + a4 * qy + a5 * qz + ay
            z += a6 * qx + a7 * qy + a8 * qz + az
            c += a0 * r0 + a1 * r1 + a2 * r2
            s += a3 * r0 + a4 * r1 + a5 * r2
        n = len(T_world_hands)
        belief.x, belief.y, belief.z = x / n, y / n, z / n
        belief.yaw = math.atan2(s / n, c / n)


_KINDS: dict[str, ObjectBehaviour] = {}


def register_behaviour(cls: type[ObjectBehaviour]) -> type[ObjectBehaviour]:
    """Class decorator: register an object kind's behaviour (duplicates refused)."""
    if cls.kind in _KINDS:
        raise ValueError(f"object kind behaviour '{cls.kind}' is already registered")
    _KINDS[cls.kind] = cls()
    return cls


def behaviour_for(kind: str) -> ObjectBehaviour:
    """The registered behaviour of ``kind``; the error lists the known kinds."""
    try:
        return _KINDS[kind]
    except KeyError:
        raise KeyError(f"no behaviour for object kind '{kind}'; known: "
                       f"{', '.join(sorted(_KINDS))}") from None
