"""What the lift's phases share about an object held in both hands: the wrenches the
hands apply on it, its pose from the hands, the grip check by the finger encoders, the
holding gains, the hands' targets in the carrying frame, where the object goes and
where the robot stands to put it there.

Frames: the controller's world (odometry) frame, z up; 4x4 poses, metres, radians,
newtons.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

VERTICAL_STIFFNESS_N_M = 3000.0
"""Hand admittance stiffness along z while the hands hold the object (N/m): the lifting
force follows the rising hands closely and the unmodelled weight sags them little."""
FINGER_SLIP_FRACTION = 0.5
"""A finger that closed this fraction of the way from its grasp angle to the fully
closed angle has nothing between its jaws any more: the handle left the hand."""
FINGER_OPEN_FRACTION = 0.5
"""A finger that opened this fraction of the way from its grasp angle back to the open
angle no longer holds: the hand let go (or was pried open)."""
HORIZONTAL_STIFFNESS_N_M = math.inf
"""Hand admittance stiffness along x and y while both hands hold the object (N/m):
rigid. Two hands welded to one rigid object close a loop through the arms' stiff servos:
a compliant admittance then reacts to the grasp's internal force, which its own motion
creates, and rings (measured: growing +-300 N squeeze oscillations at 400 N/m)."""


def _hands_and_kind(ctx) -> tuple[tuple[str, ...], Any]:
    from csgc.strategies import motion
    from csgc.strategies.kinds import behaviour_for

    return motion.hands_of(ctx), behaviour_for(ctx.object["kind"])


def wrenches_on_object(ctx, hands) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(p (k,3) sensor points, f (k,3) N, n (k,3) N m about the sensor points): what the
    hands apply ON the object (the wrist sensors read the opposite), world axes."""
    from csgc.strategies import motion

    ps, fs, ns = [], [], []
    for h in hands:
        p, f, n = motion.hand_wrench_world(ctx, h)
        ps.append(p)
        fs.append(-f)
        ns.append(-n)
    return np.array(ps), np.array(fs), np.array(ns)


def object_frame_from_hands(ctx, hands) -> np.ndarray:
    """The object's pose (4x4, world) implied by the measured hands and the grasp."""
    from csgc.estimators.filtering import mean_rotation
    from csgc.strategies import motion

    grasp = ctx.memory.grasp
    Ts = [motion.measured_hand(ctx, h) @ np.linalg.inv(grasp[h]) for h in hands]
    T = np.eye(4)
    T[:3, 3] = np.mean([X[:3, 3] for X in Ts], axis=0)
    T[:3, :3] = mean_rotation(np.array([X[:3, :3] for X in Ts]))
    return T


def update_belief(ctx, hands, kind) -> None:
    """Dead-reckon the object's belief through the measured hands (rigid grasp)."""
    from csgc.strategies import motion

    grasp = ctx.memory.grasp
    if not grasp:
        return
    kind.belief_from_hands(ctx.object, ctx.beliefs[ctx.object_name],
                           {h: motion.measured_hand(ctx, h) for h in hands}, grasp)


def finger_angles(ctx, hands) -> dict[str, np.ndarray]:
    return {h: np.asarray(ctx.frame.hand_q[h], dtype=float).copy() for h in hands}


def grip_lost(ctx, hands, grasp_fingers: dict[str, np.ndarray]) -> bool:
    """True if a hand's fingers closed well past their grasp angles (nothing between them)
    or opened well back from them (the hand let go, or was pried open), by the encoders."""
    for h in hands:
        q = np.asarray(ctx.frame.hand_q[h], dtype=float)
        closed = np.asarray(ctx.robot.hands[h].closed, dtype=float)
        opened = np.asarray(ctx.robot.hands[h].open, dtype=float)
        limit = grasp_fingers[h] + FINGER_SLIP_FRACTION * (closed - grasp_fingers[h])
        if np.any(q > limit):
            return True
        if np.any(q < grasp_fingers[h] - FINGER_OPEN_FRACTION * (grasp_fingers[h] - opened)):
            return True
    return False


def set_holding_gains(ctx, hands, holding: bool) -> None:
    """Hands soft horizontally and stiff vertically while holding the object
    (``HORIZONTAL_STIFFNESS_N_M``, ``VERTICAL_STIFFNESS_N_M``), else the controller's
    default gains."""
    import dataclasses

    from csgc.strategies import motion

    default = ctx.port.config.hand_gains
    if not holding:
        gains = default
    else:  # keep the damping the grasp chose for a held object
        base = (ctx.port.inputs.hand_gains or {}).get(hands[0], default)
        k_xy = HORIZONTAL_STIFFNESS_N_M
        gains = dataclasses.replace(base, stiffness_n_per_m=(k_xy, k_xy, VERTICAL_STIFFNESS_N_M))
    current = dict(ctx.port.inputs.hand_gains or {})
    current.update({h: gains for h in hands})
    motion.update_inputs(ctx, hand_gains=current)


def world_hand_targets(ctx, hands) -> dict[str, np.ndarray]:
    """The hands' current nominal targets (4x4, world), without the admittance offsets."""
    from csgc.strategies import motion

    out = {}
    targets = ctx.port.inputs.hand_targets or {}
    frame = None
    for h in hands:
        ht = targets.get(h)
        if ht is not None and ht.frame == "world":
            out[h] = np.asarray(ht.T, dtype=float).copy()
        elif ht is not None:
            frame = carrying_frame(ctx) if frame is None else frame
            out[h] = frame @ np.asarray(ht.T, dtype=float)
        else:
            out[h] = motion.reference_hand(ctx, h)
    return out


def carrying_frame(ctx) -> np.ndarray:
    """The frame the controller's ``"walk"`` hand targets ride on now (4x4, world)."""
    return np.asarray(ctx.port.walk_hand_frame())




def shifted_up(targets: dict[str, np.ndarray], dz: float) -> dict[str, np.ndarray]:
    out = {}
    for h, T in targets.items():
        X = T.copy()
        X[2, 3] += dz
        out[h] = X
    return out


def shifted_forward(targets: dict[str, np.ndarray], shift: np.ndarray) -> dict[str, np.ndarray]:
    out = {}
    for h, T in targets.items():
        X = T.copy()
        X[:3, 3] += shift
        out[h] = X
    return out


def feed_oe(ctx, hands, est) -> None:
    from csgc.strategies import motion

    _, f, _ = wrenches_on_object(ctx, hands)
    p = np.array([motion.measured_hand(ctx, h)[:3, 3] for h in hands])
    est.update(ctx.t, p, f)


def place_target(ctx, kind) -> Any:
    """The object's goal pose (ObjectBelief, world) from the objective.

    ``place_on``: on top of the support object (its current belief); otherwise the
    object is put back where it was lifted from.
    """
    from csgc.strategies.kinds import ObjectBelief

    place = ctx.objective.place_on
    if place is not None:
        pose = kind.place_pose(ctx.objects[place.object], ctx.beliefs[place.object],
                               place.offset_xyz, place.yaw_deg)
        if pose is not None:
            return pose
    lifted = ctx.memory.lifted_from
    b = ctx.beliefs[ctx.object_name]
    return lifted or ObjectBelief(b.x, b.y, b.yaw, b.z)


def held_stance(held: Any, here: tuple[float, float, float], goal: Any) -> tuple[float, float, float]:
    """The mid-feet pose (x, y, yaw) that puts the held object (belief ``held``, carried
    rigidly from the mid-feet pose ``here``) on the pose ``goal``.

    The object is where the hands hold it, not where a stance rule would have put it: the
    grasp was made from wherever the odometry had the robot, and the touch along the bars
    moved the belief of the object by what the odometry missed (a 4 cm shorter reach than
    planned put a 12 kg basket 4.6 cm short of its place on the cart, on the deck's edge).
    """
    c, s = math.cos(here[2]), math.sin(here[2])
    dx, dy = held.x - here[0], held.y - here[1]
    rel = (c * dx + s * dy, -s * dx + c * dy)  # the object in the mid-feet frame
    yaw = math.remainder(goal.yaw - (held.yaw - here[2]), math.tau)
    c, s = math.cos(yaw), math.sin(yaw)
    return (goal.x - (c * rel[0] - s * rel[1]), goal.y - (s * rel[0] + c * rel[1]), yaw)
