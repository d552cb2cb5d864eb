"""Behaviour of the ``door``: where to stand while the knob swings, and the hinge geometry.

The door's frame never moves; what moves is the leaf about the hinge axis, so the
robot's belief of a door is its hinge angle (``ObjectBelief.hinge_rad``, positive =
opening towards ``opens``), estimated from the hand that holds the knob (the hand is
welded to the leaf, so its position on the knob's circle gives the angle; the simulator
is never read).

Stance while opening (push doors): the hand that holds the knob stays at a comfortable
place in the walking frame, ``reach_m`` ahead of the mid-feet point and ``lateral_m`` to
the hand's side, and the robot's heading turns with the leaf once the hinge angle passes
``turn_start_deg`` (``turn_gain`` degrees of heading per degree of hinge), so the body
goes straight through the doorway first and then turns with the leaf. The numbers were
chosen so that the body (0.26 m deep, 0.54 m wide with the arms) keeps at least 3 cm
from the leaf and 5 cm from the jambs of a 0.9 m door opened by the right hand from its
free edge (hinge on the left); other doors get the same rule, mirrored by the side of
the hand.

Frames: the controller's world (odometry) frame, z up, metres and radians.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from csgc.control.smallmath import rot_z, wrap_angle
from csgc.strategies.geometry import make_T, rotation_from_axes
from csgc.strategies.kinds.base import ObjectBehaviour, ObjectBelief

KNOB_STANDOFF_M = 0.06
"""The door knob bars stand this far off the leaf's faces (m)."""


def T_object_hinge(model: Mapping[str, Any]) -> np.ndarray:
    """The door's hinge frame in the object frame: on the hinge axis, z up, axes of the
    object frame (x through the doorway)."""
    sign = 1.0 if model["hinge_side"] == "left" else -1.0
    return make_T(np.eye(3), [0.0, sign * model["width_m"] / 2.0, 0.0])


def hinge_direction(model: Mapping[str, Any]) -> float:
    """+1 if a positive hinge angle turns the leaf counter-clockwise about z (seen from
    above), else -1. Opening ``push`` moves the free edge to +x."""
    left = model["hinge_side"] == "left"
    push = model["opens"] == "push"
    # hinge left: the free edge is at -y of the hinge; turning it towards +x is a
    # counter-clockwise turn about z.
    return (1.0 if left else -1.0) * (1.0 if push else -1.0)


def T_hinge_knob(model: Mapping[str, Any], hinge_rad: float) -> np.ndarray:
    """The front (robot-side) knob's grasp frame in the hinge frame at ``hinge_rad``."""
    sign = 1.0 if model["hinge_side"] == "left" else -1.0
    closed = make_T(
        rotation_from_axes([1, 0, 0], [0, 1, 0]),
        [-(model["thickness_m"] / 2.0 + KNOB_STANDOFF_M),
         -sign * model["width_m"] + sign * model["knob_offset_m"], model["knob_height_m"]])
    return make_T(rot_z(hinge_direction(model) * hinge_rad), [0, 0, 0]) @ closed


def hinge_angle_from_knob(model: Mapping[str, Any], p_object_knob: np.ndarray) -> float:
    """Hinge angle (rad) that puts the front knob at ``p_object_knob`` (object frame)."""
    hinge = T_object_hinge(model)[:3, 3]
    closed = T_hinge_knob(model, 0.0)[:3, 3]
    a0 = math.atan2(closed[1], closed[0])
    d = np.asarray(p_object_knob, dtype=float)[:2] - hinge[:2]
    a = math.atan2(d[1], d[0])
    return hinge_direction(model) * wrap_angle(a - a0)



class DoorBehaviour(ObjectBehaviour):
    """Stance and hinge geometry of a door (see the module docstring).

    Attributes:
        reach_m: knob ahead of the mid-feet point along the robot's heading (m).
        lateral_m: knob beside the mid-feet point, towards the holding hand's side (m).
        turn_start_deg: hinge angle after which the heading turns with the leaf (deg).
        turn_gain: heading change per hinge angle change beyond ``turn_start_deg``.
        max_turn_deg: the heading never turns more than this from the closed door's (deg).
    """

    kind = "door"
    relocalise_heading = True
    approach_search_m = 0.15
    """The grasp approach goes on past the knob's believed pose by up to this (m): the
    knob moves when touched, so it is found by touch (see :mod:`csgc.strategies.grasp`)."""
    touch_backoff_m = 0.008
    """Hand travel back after the first touch (m): the open jaws' tips reach 0.052 m past
    the grasp point and the leaf's face is 0.06 m behind the bar, so the tips touch the
    leaf when the bar is 8 mm past the grasp point (robot.yaml's hand)."""
    reach_m = 0.38
    lateral_m = 0.24
    turn_start_deg = 25.0
    turn_gain = 1.1
    max_turn_deg = 60.0
    cuts_doorway = True

    def handle_of(self, model: Mapping[str, Any], hand: str) -> str:
        """Every hand takes the front (robot-side) knob."""
        return "front"

    def T_object_grasp(self, model: Mapping[str, Any], handle: str,
                       hinge_rad: float = 0.0) -> np.ndarray:
        """The front knob's grasp frame, riding on the leaf at ``hinge_rad``."""
        return T_object_hinge(model) @ T_hinge_knob(model, hinge_rad)

    def walk_obstacles(self, name: str, model: Mapping[str, Any], belief: ObjectBelief) -> list:
        """The door's jambs and its leaf at the believed hinge angle."""
        from csgc.strategies.walk_obstacles import door_jambs, door_leaf

        return [*door_jambs(name, model, belief), door_leaf(name, model, belief)]

    # ---------------------------------------------------------------- leaf geometry
    @staticmethod
    def T_object_leaf(model: Mapping[str, Any], hinge_rad: float) -> np.ndarray:
        """The leaf frame in the object frame (4x4): on the hinge axis, turned by the
        hinge angle (equal to the hinge frame when the door is closed)."""
        return T_object_hinge(model) @ make_T(rot_z(hinge_direction(model) * hinge_rad),
                                              [0.0, 0.0, 0.0])

    @staticmethod
    def opening_sign(model: Mapping[str, Any]) -> float:
        """+1 if opening turns the leaf counter-clockwise seen from above, else -1."""
        return hinge_direction(model)

    def knob_frame(self, model: Mapping[str, Any], belief: ObjectBelief,
                   hinge_rad: float) -> np.ndarray:
        """World pose (4x4) of the front knob's grasp frame at ``hinge_rad``."""
        return belief.T_world_object() @ T_object_hinge(model) @ T_hinge_knob(model, hinge_rad)

    @staticmethod
    def hinge_point(model: Mapping[str, Any], belief: ObjectBelief) -> np.ndarray:
        """A point (3,) of the hinge axis (world), at the believed door pose."""
        return (belief.T_world_object() @ T_object_hinge(model))[:3, 3]

    def knob_tangent(self, model: Mapping[str, Any], belief: ObjectBelief,
                     hinge_rad: float) -> np.ndarray:
        """Unit direction (3,) the knob moves in when the hinge angle grows (world)."""
        p = self.knob_frame(model, belief, hinge_rad)[:3, 3]
        hinge = self.hinge_point(model, belief)
        r = p - hinge
        r[2] = 0.0
        t = hinge_direction(model) * np.cross([0.0, 0.0, 1.0], r)
        return t / np.linalg.norm(t)

    def knob_radius(self, model: Mapping[str, Any]) -> float:
        """Horizontal distance from the hinge axis to the front knob's grasp point (m)."""
        return float(np.linalg.norm(T_hinge_knob(model, 0.0)[:2, 3]))

    def hinge_angle_from_hand(self, model: Mapping[str, Any], belief: ObjectBelief,
                              T_world_hand: np.ndarray) -> float:
        """Hinge angle (rad) from the measured pose (world) of the hand holding the knob.

        The grasp put the hand's grasp point on the knob's bar (the jaws centre the bar
        between them), and the hand then turns with the leaf: the angle is the one that
        puts the front knob where the hand is (:func:`hinge_angle_from_knob`). A grasp
        point off the bar centre by ``e`` along the knob's path biases it by ``e / r``
        (r ~ 0.83 m: 1 cm is 0.7 deg).
        """
        T_ow = np.linalg.inv(belief.T_world_object())
        p = (T_ow @ np.append(np.asarray(T_world_hand, dtype=float)[:3, 3], 1.0))[:3]
        return float(hinge_angle_from_knob(model, p))

    # ---------------------------------------------------------------- stance
    def heading_turn(self, hinge_rad: float) -> float:
        """Heading change (rad, in the opening sense) the stance takes at ``hinge_rad``."""
        extra = max(0.0, math.degrees(hinge_rad) - self.turn_start_deg) * self.turn_gain
        return math.radians(min(extra, self.max_turn_deg))

    def stance_at(self, model: Mapping[str, Any], belief: ObjectBelief,
                  hands: tuple[str, ...], hinge_rad: float) -> tuple[float, float, float]:
        """Mid-feet pose (x, y, yaw) to hold the knob from when the door is at
        ``hinge_rad``."""
        knob = self.knob_frame(model, belief, hinge_rad)[:3, 3]
        yaw = belief.yaw + hinge_direction(model) * self.heading_turn(hinge_rad)
        side = -1.0 if hands[0].startswith("right") else 1.0
        c, s = math.cos(yaw), math.sin(yaw)
        ahead, beside = self.reach_m, side * self.lateral_m
        return (float(knob[0] - (c * ahead - s * beside)),
                float(knob[1] - (s * ahead + c * beside)), float(yaw))

    def stance(self, model: Mapping[str, Any], belief: ObjectBelief,
               hands: tuple[str, ...]) -> tuple[float, float, float]:
        """Where to reach the knob from: the opening stance at the believed angle."""
        return self.stance_at(model, belief, hands, belief.hinge_rad)


__all__ = ["DoorBehaviour"]
