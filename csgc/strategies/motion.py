"""Helpers the strategies share to drive the Contact-force Controller.

The strategies reach the controller only through its port (``ctx.port``, a
:class:`csgc.control.port.ControllerPort`); it takes
:class:`csgc.control.inputs.ControllerInputs`, of which strategies change only the fields
they own with :func:`update_inputs`. Control modules
are imported lazily so that importing the strategies (the compiler does) never pulls in
PlaCo or pinocchio.

Frames: the controller's world (odometry) frame; hand frames follow robot.yaml
(x approach, y along the handle, z closing direction).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

HANDS = ("left_hand", "right_hand")


def hands_of(ctx: Any) -> tuple[str, ...]:
    """The hands the current phase's primitive uses (``dual``: both; ``single``: one)."""
    phase = ctx.phase
    if phase.arms == "single":
        return (f"{phase.hand}_hand",)
    return HANDS


def update_inputs(ctx: Any, **changes: Any) -> None:
    """Replace some fields of the controller's current inputs (others are kept)."""
    ctx.port.update_inputs(**changes)


def hand_target(T: np.ndarray) -> Any:
    from csgc.control.inputs import HandTarget

    return HandTarget(np.asarray(T, dtype=float), "world")


def set_hand_targets(ctx: Any, targets: dict[str, np.ndarray]) -> None:
    """Put the given hands at world poses; the other hands keep their current target."""
    current = dict(ctx.port.inputs.hand_targets or {})
    current.update({h: hand_target(T) for h, T in targets.items()})
    update_inputs(ctx, hand_targets=current)


def release_hand_targets(ctx: Any, hands: tuple[str, ...]) -> None:
    """The given hands go back to the standing (walk-frame) poses."""
    current = dict(ctx.port.inputs.hand_targets or {})
    for h in hands:
        current.pop(h, None)
    update_inputs(ctx, hand_targets=current or None)


def set_fingers(ctx: Any, hands: tuple[str, ...], closed: bool) -> None:
    """Command the fingers of ``hands`` fully closed (they stop on a handle) or open."""
    desc = ctx.robot
    current = dict(ctx.port.inputs.finger_targets or {})
    for h in hands:
        current[h] = np.asarray(desc.hands[h].closed if closed else desc.hands[h].open, float)
    update_inputs(ctx, finger_targets=current)


def walk_to(ctx: Any, pose: tuple[float, float, float]) -> None:
    """Queue a walk to the mid-feet pose (x, y, yaw) (world)."""
    from csgc.control.inputs import WalkCommand

    update_inputs(ctx, walk=WalkCommand(target_pose=tuple(float(v) for v in pose)))


def measured_frame(ctx: Any, frame: str) -> np.ndarray:
    """A robot frame from the encoders, IMU and odometry (4x4, world): the controller's
    last state estimate; before its first tick, the pose the solver commands."""
    return ctx.port.measured_frame(frame)


def measured_hand(ctx: Any, hand: str) -> np.ndarray:
    """The hand (grasp) frame from the encoders, IMU and odometry (4x4, world)."""
    return ctx.port.measured_frame(ctx.port.hand_frame_name(hand))


def reference_hand(ctx: Any, hand: str) -> np.ndarray:
    """The hand frame the whole-body solver commands (4x4, world)."""
    return ctx.port.reference_frame(ctx.port.hand_frame_name(hand))


def mid_feet_pose(ctx: Any) -> tuple[float, float, float]:
    """Current mid-feet pose (x, y, yaw) where the controller placed the feet (world; while
    walking, the feet's latest placements)."""
    feet = ctx.port.placed_feet()
    l, r = feet["left"], feet["right"]
    yl, yr = l.yaw, r.yaw
    yaw = yl + 0.5 * math.atan2(math.sin(yr - yl), math.cos(yr - yl))
    return ((l.x + r.x) / 2.0, (l.y + r.y) / 2.0, yaw)


def standing_hand(ctx: Any, hand: str) -> np.ndarray:
    """The hand's standing pose on the current feet (4x4, world): where it goes when the
    phase sets no target for it."""
    from csgc.control.controller import walk_frame

    feet = ctx.port.placed_feet()
    T_walk = walk_frame(feet["left"].T_world_sole(), feet["right"].T_world_sole())
    return T_walk @ ctx.port.standing_hand_offset(hand)


def heading_drift(ctx: Any) -> float:
    """How far the IMU's heading has turned from the controller's odometry heading (rad).

    The controller takes its heading from its own footstep plan; feet that twist on the
    floor turn the real robot away from it. The IMU (with the offset the controller set
    at its reset) measures the real heading in the same world frame.
    """
    return ctx.port.heading_drift(ctx.frame.imu_quat_wxyz)


def turn_about(x: float, y: float, cx: float, cy: float, a: float) -> tuple[float, float]:
    """The point (x, y) turned by ``a`` (rad) about (cx, cy), in the floor plane (m)."""
    c, s = math.cos(a), math.sin(a)
    dx, dy = x - cx, y - cy
    return cx + c * dx - s * dy, cy + s * dx + c * dy


def relocalise_by_heading(ctx: Any, belief: Any) -> float:
    """Re-express an object belief in the controller's (odometry) frame after the robot's
    real heading drifted from it: the object is turned by the drift's change since the
    belief was last corrected, about the mid-feet point. Returns the change (rad)."""
    drift = heading_drift(ctx)
    change = math.remainder(drift - belief.heading_drift_rad, math.tau)
    x0, y0, _ = mid_feet_pose(ctx)
    belief.x, belief.y = turn_about(belief.x, belief.y, x0, y0, -change)
    belief.yaw = math.remainder(belief.yaw - change, math.tau)
    belief.heading_drift_rad = drift
    return change


VISION_MIN_SIGHTINGS = 3
"""Recognitions needed to re-locate an object by sight (10 Hz camera: 0.3 s)."""
VISION_MAX_SPREAD_M = 0.03
"""...whose positions scatter by less than this (m, standard deviation)."""


def relocalise_by_vision(ctx: Any, name: str, since: float) -> dict[str, Any] | None:
    """Set object ``name``'s belief to the head camera's mean recognition of it since
    ``since`` (s; standing-still images only, see
    :class:`csgc.estimators.object_pose.SightingLog`): the pose relative to the robot
    that the camera measured, in the odometry frame. Returns the change
    (``shift_m`` (dx, dy), ``turn_deg``, ``n``, ``spread_m``) or None (too few images, or
    too scattered; the belief is kept). The belief is then consistent with the present
    odometry: its heading-drift stamp is set to the drift now."""
    log = ctx.sightings
    if log is None:
        return None
    fix = log.fix(name, since, min_count=VISION_MIN_SIGHTINGS)
    if fix is None or fix.spread_m > VISION_MAX_SPREAD_M:
        return None
    belief = ctx.beliefs[name]
    shift = (fix.x - belief.x, fix.y - belief.y)
    turn = math.remainder(fix.yaw - belief.yaw, math.tau)
    belief.x, belief.y, belief.z, belief.yaw = fix.x, fix.y, fix.z, fix.yaw
    belief.heading_drift_rad = heading_drift(ctx)
    return {"shift_m": [round(shift[0], 4), round(shift[1], 4)],
            "turn_deg": round(math.degrees(turn), 3), "n": fix.n,
            "spread_m": round(fix.spread_m, 4)}


def relocalise(ctx: Any, name: str, since: float, heading_fallback: bool) -> dict[str, Any]:
    """Re-locate object ``name``'s belief: by sight when the camera saw it since ``since``
    (:func:`relocalise_by_vision`), else (when ``heading_fallback``) by the heading drift
    (:func:`relocalise_by_heading`). Emits ``belief_relocalised`` with what was done and
    returns its fields (``by`` is "vision", "heading" or "none")."""
    fields = relocalise_by_vision(ctx, name, since)
    if fields is not None:
        fields = {"by": "vision", **fields}
    elif heading_fallback:
        change = relocalise_by_heading(ctx, ctx.beliefs[name])
        fields = {"by": "heading", "heading_change_deg": round(math.degrees(change), 4)}
    else:
        fields = {"by": "none"}
    ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name, object=name, **fields,
             belief=[round(v, 4) for v in ctx.beliefs[name].as_list()])
    return fields


def position_error(T_a: np.ndarray, T_b: np.ndarray) -> float:
    """Distance between two frames' origins (m)."""
    return float(np.linalg.norm(np.asarray(T_a)[:3, 3] - np.asarray(T_b)[:3, 3]))


def hand_force_world(ctx: Any, hand: str) -> np.ndarray:
    """Force the environment applies on the hand (N, world), from the wrist F/T sensor,
    rotated with the measured sensor frame."""
    return hand_wrench_world(ctx, hand)[1]


def hand_wrench_world(ctx: Any, hand: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(p_sensor (3,), f (3,), n (3,)): the wrist wrench the environment applies on the
    hand, world axes, moment about the sensor point."""
    raw = np.asarray(ctx.frame.wrench[hand], dtype=float)
    T = ctx.port.measured_frame(ctx.port.sensor_frame_name(hand))
    return T[:3, 3].copy(), T[:3, :3] @ raw[:3], T[:3, :3] @ raw[3:]


MAX_ZERO_CHANGE_N = 5.0
"""A wrist zeroing that would move the force offset by more than this (N) is skipped: the
zero drifts about 1 N in ten minutes (docs/noise.md), so such a reading is a touch."""


def zero_wrists(ctx: Any, hands: tuple[str, ...]) -> None:
    """Zero the wrist F/T sensors of ``hands``, which must be free and still (before a
    grasp closes, at the pre-grasp pose): their mean reading over the last 0.1 s becomes
    the offset subtracted from then on (:class:`csgc.control.wrist_offsets.WristOffsets`);
    ``ctx.frame`` is re-read with the new offsets. A hand whose reading is far from its
    last zero (:data:`MAX_ZERO_CHANGE_N`) keeps its offset. Logs ``wrist_zeroed``."""
    port = ctx.port
    skipped = {h: round(port.wrist_zero_change(h), 3) for h in hands
               if port.wrist_zero_change(h) > MAX_ZERO_CHANGE_N}
    zeroed, frame = port.zero_wrists([h for h in hands if h not in skipped], ctx.t)
    if frame is not None:
        ctx.frame = frame
    ctx.emit(ctx.t, "wrist_zeroed", task=ctx.task.name, offsets=zeroed,
             **({"skipped_change_n": skipped} if skipped else {}))


class HandMotion:
    """Moves hands along min-jerk trajectories, feeding the controller every tick.

    Trajectories start at the pose the whole-body solver commands now, so switching
    phases never makes a hand target jump.
    """

    def __init__(self) -> None:
        from csgc.strategies.trajectory import PoseTrajectory, duration_for

        self._traj_cls, self._duration_for = PoseTrajectory, duration_for
        self.trajs: dict[str, Any] = {}

    def move(self, ctx: Any, goals: dict[str, np.ndarray], speed_mps: float = 0.15,
             min_s: float = 0.6) -> None:
        for h, T in goals.items():
            start = reference_hand(ctx, h)
            self.trajs[h] = self._traj_cls(start, T, ctx.t,
                                           self._duration_for(start, T, speed_mps, min_s))
        self.tick(ctx)

    def tick(self, ctx: Any) -> None:
        if self.trajs:
            set_hand_targets(ctx, {h: tr.at(ctx.t) for h, tr in self.trajs.items()})

    def done(self, ctx: Any) -> bool:
        return all(tr.done(ctx.t) for tr in self.trajs.values())

    def goal(self, hand: str) -> np.ndarray:
        return self.trajs[hand].T_goal


def corrected_hand_targets(ctx: Any, goals: dict[str, np.ndarray],
                           correction: dict[str, np.ndarray], gain_per_s: float,
                           max_correction_m: float) -> tuple[dict[str, np.ndarray], dict[str, float]]:
    """One tick of the measured-hand correction: each hand's commanded position is
    ``goal + correction``, the correction integrating the measured hand's position error
    (``gain_per_s`` times the error per second, norm at most ``max_correction_m``; updated
    in place). Returns the targets (4x4, world) and each hand's position error (m). The
    arms' tracking leaves the commanded hands 1-4 cm short of a far goal."""
    dt = float(ctx.port.dt)
    targets, errors = {}, {}
    for h, goal in goals.items():
        e = goal[:3, 3] - measured_hand(ctx, h)[:3, 3]
        errors[h] = float(np.linalg.norm(e))
        c = correction[h] + gain_per_s * dt * e
        n = float(np.linalg.norm(c))
        if n > max_correction_m:
            c *= max_correction_m / n
        correction[h] = c
        T = goal.copy()
        T[:3, 3] += c
        targets[h] = T
    return targets, errors


HOLD_DAMPING_RATIO = 4.0
"""Damping ratio of the hand impedance while the hands hold an object (dimensionless):
welded to a grounded object, the default (1.2) rings and grows."""


def hold_grounded_object(ctx: Any, hands: tuple[str, ...]) -> None:
    """Controller inputs for hands that close on an object the ground also holds: no
    hand-force ZMP term (it would feed back on the robot's own lean) and a well-damped
    hand impedance (stiffness and virtual mass of the configuration)."""
    import dataclasses as _dc

    gains = _dc.replace(ctx.port.config.hand_gains, damping_ratio=HOLD_DAMPING_RATIO)
    current = dict(ctx.port.inputs.hand_gains or {})
    current.update({h: gains for h in hands})
    update_inputs(ctx, hand_force_in_zmp=False, hand_gains=current)


def free_hands(ctx: Any, hands: tuple[str, ...]) -> None:
    """Undo :func:`hold_grounded_object` once the hands let go."""
    current = dict(ctx.port.inputs.hand_gains or {})
    current.update({h: ctx.port.config.hand_gains for h in hands})
    update_inputs(ctx, hand_force_in_zmp=True, hand_gains=current)
