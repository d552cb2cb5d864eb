"""Grasp frames of the object kinds, from the robot-visible object model only.

The robot knows the shape and kinematics of the objects (paper Sec. VI-A, Fig. 6): the
task file's geometry fields plus the handle conventions of each kind (documented in
``docs/sim-model.md``; the bar diameter is the robot's reference handle, 0.032 m). From
them this module computes, in the object frame, where a hand must be for a good grasp:

- ``T_object_grasp(model, handle)``: 4x4 pose of the hand (grasp) frame on a handle,
  robot.yaml's hand convention: x = approach (palm to fingertips), y = along the bar,
  z = x cross y (closing direction);
- ``handles_for(model, hands)``: which handle each hand takes;
- ``T_world_object(x, y, yaw)``: the object frame in the world (origin on the floor).

The door's knob rides on the leaf: its frame depends on the hinge angle
(``hinge_rad``, positive = opening in the ``opens`` direction). Nothing here reads the
simulator; a test checks these frames against the simulated handle sites.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from csgc.control.smallmath import rot_z, wrap_angle

BAR_STANDOFF_CART_M = 0.05
"""The cart's push bar axis lies this far behind the deck's -x end (m)."""
GRIP_INSET_M = 0.2
"""Cart grips sit (handle_width - inset)/2 off the centre line (m): the hands keep clear
of the posts at the bar's ends."""
SHELF_BAR_STANDOFF_M = 0.06
"""The shelf's vertical grip bars stand this far in front of its front face (m)."""
SHELF_BAR_INSET_M = 0.06
"""...and this far in from its side edges (m)."""
KNOB_STANDOFF_M = 0.06
"""The door knob bars stand this far off the leaf's faces (m)."""


def rotation_from_axes(approach: np.ndarray, bar: np.ndarray) -> np.ndarray:
    """Hand rotation with x = approach, y = bar, z = x cross y (columns, object frame)."""
    # on floats: several calls a tick, on 3-vectors (numpy's per-call cost dominates)
    ax, ay, az = np.asarray(approach, dtype=float).tolist()
    bx, by, bz = np.asarray(bar, dtype=float).tolist()
    na, nb = math.sqrt(ax * ax + ay * ay + az * az), math.sqrt(bx * bx + by * by + bz * bz)
    ax, ay, az, bx, by, bz = ax / na, ay / na, az / na, bx / nb, by / nb, bz / nb
    return np.array(((ax, bx, ay * bz - az * by),
                     (ay, by, az * bx - ax * bz),
                     (az, bz, ax * by - ay * bx)))


def make_T(R: np.ndarray, p: Any) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def T_world_object(x: float, y: float, yaw: float) -> np.ndarray:
    """Object frame in the world: origin on the floor at (x, y), rotated ``yaw`` (rad)."""
    return make_T(rot_z(yaw), [x, y, 0.0])


def handles_for(model: Mapping[str, Any], hands: tuple[str, ...]) -> dict[str, str]:
    """Handle each hand grasps: ``left_hand`` -> ``left`` etc.; the door's ``front`` knob."""
    if model["kind"] == "door":
        return {h: "front" for h in hands}
    return {h: h.split("_")[0] for h in hands}


def T_object_grasp(model: Mapping[str, Any], handle: str, hinge_rad: float = 0.0) -> np.ndarray:
    """Pose of the hand frame of a good grasp on ``handle``, in the object frame (4x4)."""
    kind = model["kind"]
    side = {"left": 1.0, "right": -1.0}.get(handle)
    if kind == "cart":
        L = model["size_m"][0]
        y = side * (model["handle_width_m"] - GRIP_INSET_M) / 2.0
        p = [-L / 2.0 - BAR_STANDOFF_CART_M, y, model["handle_height_m"]]
        return make_T(rotation_from_axes([1, 0, 0], [0, 1, 0]), p)
    if kind == "basket":
        p = [0.0, side * model["handles"]["spacing_m"] / 2.0, model["handles"]["height_m"]]
        return make_T(rotation_from_axes([0, -side, 0], [side, 0, 0]), p)
    if kind == "shelf":
        L, W, _ = model["size_m"]
        p = [-L / 2.0 - SHELF_BAR_STANDOFF_M, side * (W / 2.0 - SHELF_BAR_INSET_M),
             model["grasp_height_m"]]
        return make_T(rotation_from_axes([1, 0, 0], [0, 0, 1]), p)
    if kind == "door":
        return T_object_hinge(model) @ T_hinge_knob(model, hinge_rad)
    raise ValueError(f"no grasp frames for object kind '{kind}'")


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
