"""Behaviour of the ``shelf``: stance, grasp geometry and pivoting ("walking") geometry.

A shelf is a box (depth ``L`` along its x, width ``W`` along y, height ``H``) standing on
its bottom face; its object frame has its origin at the centre of the bottom face. It is
moved by *pivoting* (paper Sec. V-C (c)): tilt it onto one bottom corner, turn it about
the vertical through that corner, put it down; alternating corners walks it over the
floor like a fridge. Everything here is rigid-body geometry of the task file's
``size_m`` and the robot's belief of the pose; nothing reads the simulator.

Frames: world z up, metres, radians; planar poses are (x, y, yaw) of the object frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from csgc.control.smallmath import rot2
from csgc.strategies.kinds.base import ObjectBehaviour, register_behaviour

TILT_AXIS_SKEW_RAD = math.radians(28.0)
"""The tilt axis is a bottom edge through the pivot corner turned by this much, so that the
other corner of that edge also lifts (point contact instead of line contact): by
0.8 m sin(28 deg) sin(3.5 deg) = 2.3 cm at the pivot's tilt. At 12 deg it was to rise
1.0 cm, and the far hand, yielding ~1 cm under the weight, left it on the floor (truth
probe, 22 kg: both back corners loaded, 183 and 80 N, sliding at the friction limit
through the turn; the shelf spun about the back edge's middle and moved 0 of the planned
4.6 cm). With 28 deg and the pivot's lift correction (22 kg) the steps moved the shelf 6.5, 3.5
and 6.6 cm of the planned 6.2, 2.8 and 6.2 (from the re-locations; 2.9, 1.7, 1.1 and
3.3 cm of 6.2, 4.0, 2.8, 6.2 before); the turns still fall 0.7-1.6 deg short."""


def bottom_corners(model: Mapping[str, Any]) -> np.ndarray:
    """(4, 2) bottom corners in the object frame, order: back-left, back-right,
    front-right, front-left (back = +x, left = +y) (m)."""
    L, W, _ = (float(v) for v in model["size_m"])
    return np.array([[L / 2, W / 2], [L / 2, -W / 2], [-L / 2, -W / 2], [-L / 2, W / 2]])


def axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """3x3 rotation by ``angle`` (rad) about the unit ``axis`` (Rodrigues)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def rotate_about(T: np.ndarray, point: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """The pose ``T`` (4x4, world) rotated by ``angle`` about the world line
    (``point``, ``axis``)."""
    R = axis_angle(axis, angle)
    out = np.eye(4)
    out[:3, :3] = R @ T[:3, :3]
    out[:3, 3] = point + R @ (T[:3, 3] - point)
    return out


def handle_in_hand(geometry: Any, handle_radius_m: float, theta_thumb: float,
                   theta_fingers: float, max_offset_m: float = 0.045) -> tuple[float, float] | None:
    """Where a closed hand holds a round handle, from its two jaw encoders: the handle
    centre's offset from the grasp point in the hand frame, (along the approach x, along
    the closing axis z) (m), or None when the angles fit no two-jaw contact.

    The planar jaw model of :func:`csgc.robots.jaw_contact_angle`: a jaw hinged at
    lateral ``d`` touches a handle centred at depth ``a`` beyond the hinge line and
    lateral ``c`` when ``(d - c) cos t - a sin t = r + rho``; the thumb's hinge is on +z,
    the fingers' on -z. Both jaws on the handle give two linear equations in (a, c).
    Checked against the simulator (bar 1.3 cm beyond the grasp point: 1.28 cm from the
    encoders; 2.2 cm and 0.5 cm: 2.1 and 0.46 cm)."""
    d = float(geometry.hinge_offset_m)
    rho = float(handle_radius_m) + float(geometry.finger_radius_m)
    s1, c1 = math.sin(theta_thumb), math.cos(theta_thumb)
    s2, c2 = math.sin(theta_fingers), math.cos(theta_fingers)
    # thumb: a s1 + c c1 = d c1 - rho ; fingers: a s2 - c c2 = d c2 - rho
    det = -s1 * c2 - c1 * s2
    if abs(det) < 1e-6:
        return None
    b1, b2 = d * c1 - rho, d * c2 - rho
    a = (-b1 * c2 - c1 * b2) / det
    c = (s1 * b2 - s2 * b1) / det
    dx, dz = a - float(geometry.hinge_to_grasp_m), c
    if not (math.isfinite(dx) and math.isfinite(dz)) or abs(dx) > max_offset_m or abs(dz) > max_offset_m:
        return None
    return dx, dz


@dataclass(frozen=True)
class PivotStep:
    """One pivoting step planned on the floor.

    Attributes:
        corner: index into :func:`bottom_corners`.
        turn_rad: rotation about the vertical through the corner (+ = counter-clockwise).
        tilt_axis_object: (2,) unit horizontal tilt axis in the object frame; tilting by a
            positive angle about it (right hand rule, through the corner) lifts the other
            three corners.
        pose_after: planar pose (x, y, yaw) the step leads to.
    """

    corner: int
    turn_rad: float
    tilt_axis_object: tuple[float, float]
    pose_after: tuple[float, float, float]


def tilt_axis(model: Mapping[str, Any], corner: int, toward: int) -> np.ndarray:
    """Unit horizontal tilt axis (object frame, (2,)) through ``corner``: the bottom edge
    from ``corner`` to its neighbour ``toward``, turned by :data:`TILT_AXIS_SKEW_RAD`
    so that every other corner and the centre lie on the rising side, oriented so that a
    positive tilt lifts them."""
    c = bottom_corners(model)
    p = c[corner]
    edge = c[toward] - p
    edge /= np.linalg.norm(edge)
    others = [c[i] - p for i in range(4) if i != corner] + [-p]
    for skew in (TILT_AXIS_SKEW_RAD, -TILT_AXIS_SKEW_RAD):
        u = rot2(skew) @ edge
        crosses = [u[0] * r[1] - u[1] * r[0] for r in others]
        if all(x > 1e-9 for x in crosses):
            # rotating about +z-ish... a positive tilt about u lifts points with u x r > 0
            return u
        if all(x < -1e-9 for x in crosses):
            return -u
    raise ValueError(f"no point-contact tilt axis through corner {corner}")


def pose_after_turn(pose: Sequence[float], corner_object: np.ndarray,
                    turn_rad: float) -> tuple[float, float, float]:
    """Planar pose after turning by ``turn_rad`` about the vertical through a corner."""
    x, y, yaw = pose
    c_w = np.array([x, y]) + rot2(yaw) @ corner_object
    p = c_w + rot2(turn_rad) @ (np.array([x, y]) - c_w)
    return float(p[0]), float(p[1]), float(yaw + turn_rad)


def pose_error(pose: Sequence[float], goal: Sequence[float]) -> tuple[float, float]:
    """(position error (m), |yaw error| (rad)) of a planar pose against the goal."""
    return (math.hypot(goal[0] - pose[0], goal[1] - pose[1]),
            abs(math.remainder(goal[2] - pose[2], math.tau)))


@register_behaviour
class ShelfBehaviour(ObjectBehaviour):
    """The shelf: grasped on its two front bars; pivoted on its back corners.

    Attributes:
        tumbling_threshold_deg, tumbling_release_deg: the push-pull's tumbling detector
            (inclination from the hands' orientations). The hands hold the bars firmly,
            so a shelf pushed above its tipping height tilts only as far as the arms
            yield: measured 0.4 deg, 1.0 deg, 1.5 deg one second apart, and the
            whole-body solve fails at 1.5 deg (arms strained); the default 5 deg never
            fires.
        reach_m: stance distance (m): the bars are high and wide apart; from 0.34 and
            0.40 m the hands stopped 1-2 cm short of the bars, from 0.46 m within 5 mm.
        grip_inward_rad: how far each hand's approach turns inwards about its bar.
        grip_back_m: how far in front of the bars' axes the hands' grasp points stay.
        pivot_corners: corners the robot tilts the shelf onto (back-left, back-right: the
            shelf leans away from the robot, tilted by pushing the bars, the cheap way
            since the hands are high).
        max_turn_rad, min_turn_rad: the largest and smallest turn of one pivoting step
            (13 deg: 10.1 cm of travel; two such steps from a stance amid them keep the
            bars within the pivot's reach slack).
        backward_weight: cost per metre a step moves the shelf backwards (toward the
            robot, which must then step back): allowed, not preferred.
        turn_weight_m: metres of position error one radian of yaw error is worth when
            choosing a step.
        plan_depth, step_cost_m, same_corner_cost_m, swing_rad, swing_weight,
        track_weight, endgame_*: the step planner's costs (:meth:`plan_pivot_steps`).
    """

    kind = "shelf"
    reach_m = 0.46
    retreat_withdraws_raised_hands = False
    """After the release the hands go straight to the standing pose (see
    :func:`csgc.strategies.release._withdraws_raised_hands`): held at the bars' grasp
    orientation while drawn back at 1 m, the arms reached their joint limits."""
    grasp_servo_s: float = 2.0
    """Before closing, the grasp corrects the command by the measured hands' error for up
    to this long (s): the hands stopped 2 and 4 cm short of the bars, a bar that far out
    in the jaws reads fail2 (measured at the pivot's grasp after the push)."""
    tracks_objective_heading = True
    relocalise_on_grasp = True
    """The push re-locates the shelf from the closed hands first
    (:func:`csgc.strategies.pivot.relocalise_from_bars`)."""
    """The push follows the IMU's heading drift of the objective pose
    (:func:`csgc.strategies.pivot.track_objective`): the pivot after it goes on to that pose."""
    relocalise_on_failed_grasp = True
    """A failed grasp re-locates the shelf from the hands that did close on their bar
    (:func:`csgc.strategies.grasp.relocalise_from_closed_hands`). Paper task 3 (truth
    probe, before the reach corrected the heading drift ahead of its walk): after the
    3.4 m walk the belief was 4.9 cm off across the bars; every grasp read left fail2
    (its bar 3.3 cm across the jaws, the outer jaw on the side panel), right success (its
    bar 2.9 cm short of the grasp point along the approach, 1.8 cm across; the jaw fit:
    3.3 and 0.8 cm), and the three re-grasps repeated it. Moved by the right hand's bar,
    the belief was 2.8 cm off, mostly along the approach, and the re-grasp closed both
    hands. With the drift corrected before the walk (2.4 cm off) the first grasp still
    read the same; moved by (-2.2, -2.3) cm, the second closed both hands with the bars
    0.0 / 0.3 cm along and 0.6 / 0.8 cm across in the jaws (seed 0)."""
    relocalise_heading = True
    """The reach re-expresses the shelf's belief by the IMU's heading drift since it was
    last measured (re-located from the bars, or followed through the holding hands up to
    the release): after a failed re-grip the re-reaches met the bars 1.5 cm off, the
    robot having turned 1.35 deg on its soles since (truth probe, 18 kg, fail2 twice)."""
    tumbling_threshold_deg = 1.0
    tumbling_release_deg = 0.6
    grip_back_m: float = 0.0
    grip_inset_m: float = 0.008
    """The hands come onto the bars this far inwards of their axes (toward the other bar,
    across the approach) (m); the closing jaws centre the bar. On the axis, the left
    hand's outer jaw met the side panel's edge now and then and stopped 1-2 cm short
    (fail2); 1 cm further in it closed (measured at re-grips)."""
    grip_inward_rad: float = math.radians(35.0)
    pivot_corners: tuple[int, ...] = (0, 1)
    max_turn_rad: float = math.radians(13.0)
    min_turn_rad: float = math.radians(2.0)
    backward_weight: float = 1.0
    turn_weight_m: float = 0.45
    plan_depth: int = 3
    """Steps looked ahead by the step planner (:meth:`plan_pivot_steps`)."""
    lookahead_steps: float = 3.0
    """How far ahead on the path the planner's target lies, in full steps' travel."""
    step_cost_m: float = 0.01
    """Planner cost of one step (m): of two sequences about as good, the shorter."""
    same_corner_cost_m: float = 0.05
    """Planner cost of pivoting on the corner of the step before (m)."""
    swing_rad: float = math.radians(7.0)
    """Yaw off the path's heading the planner allows for free (rad): about half a full
    step."""
    swing_weight: float = 2.0
    """Planner cost per radian of yaw beyond ``swing_rad`` (m/rad)."""
    track_weight: float = 0.0
    """Planner cost per metre each step's end lies off the path (m/m; 0: off)."""
    endgame_radius_m: float = 0.12
    endgame_swing_rad: float = math.radians(13.0)
    endgame_depth: int = 4
    endgame_turns: int = 9
    """The planner's deeper, coarser search (steps, turns in [-max, max], a swing of
    ``endgame_swing_rad`` for free, no same-corner or backward costs) when its ordinary one
    finds nothing better than the pose now, or the goal is within ``endgame_radius_m``
    (m)."""
    """Planner cost per radian of yaw beyond ``swing_rad`` (m/rad)."""

    def grasp_frames(self, model: Mapping[str, Any], belief: Any,
                     hands: tuple[str, ...]) -> dict[str, np.ndarray]:
        """The bars' grasp frames turned about the (vertical) bar axis so that each hand
        comes from the outer front, pointing inwards by ``grip_inward_rad``, and moved
        back along the approach by ``grip_back_m``.

        Straight on, the outer jaw's hinge lies over the side panel (the bar is 6 cm in
        from the side, the jaws are hinged 5 cm off the hand's centre) and its tip
        reaches the panel's front edge 6 cm behind the bar: the jaw stops on the panel
        and the grasp reads ``fail2`` (measured: both hands blocked, encoders -0.24 rad).
        Turned inwards, the outer jaw moves forward, clear of the panel, and the inner
        jaw reaches into the open shelf. The bar is round, so the grasp is as good."""
        out = self.bar_frames(model, belief, hands)
        if self.grip_inset_m and len(out) > 1:
            mid = np.mean([T[:3, 3] for T in out.values()], axis=0)
            for T in out.values():
                inward = mid - T[:3, 3]
                inward -= float(inward @ T[:3, 0]) * T[:3, 0]
                inward[2] = 0.0
                n = float(np.linalg.norm(inward))
                if n > 1e-9:
                    T[:3, 3] += self.grip_inset_m * inward / n
        return out

    def bar_frames(self, model: Mapping[str, Any], belief: Any,
                   hands: tuple[str, ...]) -> dict[str, np.ndarray]:
        """The grasp frames without ``grip_inset_m``: their origins on the bars' axes
        (moved back by ``grip_back_m``)."""
        frames = super().grasp_frames(model, belief, hands)
        out = {}
        for h, T in frames.items():
            T2 = T.copy()
            sign = -1.0 if h.startswith("left") else 1.0
            # about world +z: left hand turns clockwise, right counter-clockwise
            T2[:3, :3] = axis_angle(np.array([0.0, 0.0, 1.0]), sign * self.grip_inward_rad) @ T[:3, :3]
            T2[:3, 3] -= self.grip_back_m * T2[:3, 0]
            out[h] = T2
        return out

    release_eases_to_measured = True
    """Before opening, the hands' references come back to the measured hands (see
    :class:`csgc.strategies.release.Release`): after the push the references were
    10-13 cm ahead of the hands; kept there, the opened hands sprang forward, shoved the
    tipping shelf (7 deg) and the 15 cm back-off left them at the bars."""
    release_back_off_m: float = 0.15
    """How far the opened hands draw back from the bars (m)."""

    def release_back_off(self, model: Mapping[str, Any], belief: Any,
                         T_hand: np.ndarray) -> tuple[np.ndarray, float]:
        """(direction, distance) the opened hands draw back along: the shelf's own +x
        (straight away from its front), ``release_back_off_m``.

        Along the hand's approach axis (turned ``grip_inward_rad`` inwards) the hand
        also moves outwards, and the open outer jaw, whose tip wraps round the side
        panel's front edge, dragged the panel with it (measured: 10-20 N on the panels
        through the release and the retreat, and the pushed shelf, rocking at 3 deg,
        tipped over). Straight back, both open jaws clear the bar and the panel (the
        outer jaw's tip leaves the panel's edge within 2 cm)."""
        yaw = float(belief.yaw)
        return np.array([math.cos(yaw), math.sin(yaw), 0.0]), float(self.release_back_off_m)

    def belief_from_bars(self, model: Mapping[str, Any], belief: Any,
                         bars_world: Mapping[str, np.ndarray]) -> tuple[float, float]:
        """Re-locate the shelf from where the closed hands hold its bars: the planar rigid
        fit of the bars' model positions (the grasp frames' origins, on the bars' axes,
        object frame) to the measured bar centres (world, by hand). Two bars fix the
        position and the yaw. Sets ``belief``; returns (position change (m), yaw change
        (rad))."""
        from csgc.strategies.kinds.base import ObjectBelief

        hands = tuple(bars_world)
        nominal = self.bar_frames(model, ObjectBelief(0.0, 0.0, 0.0), hands)
        p_o = np.array([nominal[h][:2, 3] for h in hands])
        p_w = np.array([np.asarray(bars_world[h])[:2] for h in hands])
        co, cw = p_o.mean(axis=0), p_w.mean(axis=0)
        a, b = p_o - co, p_w - cw
        yaw = math.atan2(float(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])),
                         float(np.sum(a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1])))
        xy = cw - rot2(yaw) @ co
        moved = math.hypot(float(xy[0]) - belief.x, float(xy[1]) - belief.y)
        turned = math.remainder(yaw - belief.yaw, math.tau)
        belief.x, belief.y, belief.yaw, belief.z = float(xy[0]), float(xy[1]), yaw, 0.0
        return moved, turned

    def pivot_path(self, start: Sequence[float], goal: Sequence[float]) -> "PivotPath":
        """The reference path of the shelf's origin from ``start`` to ``goal`` (planar poses)."""
        return PivotPath(start, goal)

    def plan_pivot_step(self, model: Mapping[str, Any], pose: Sequence[float],
                        path: "PivotPath", last_corner: int | None = None,
                        n_turns: int = 27, lookahead_m: float | None = None,
                        allowed: Any = None) -> PivotStep | None:
        """The first step of the best sequence of up to ``plan_depth`` steps toward the
        goal (receding horizon); the sequence itself is :meth:`plan_pivot_steps`.

        ``allowed``: optional predicate on the first step's end pose (planar, as ``pose``);
        only first steps it accepts are candidates (the later ones are free). None when it
        accepts none."""
        steps = self.plan_pivot_steps(model, pose, path, last_corner, n_turns, lookahead_m,
                                      allowed)
        return steps[0] if steps else None

    def plan_pivot_steps(self, model: Mapping[str, Any], pose: Sequence[float],
                         path: "PivotPath", last_corner: int | None = None,
                         n_turns: int = 27, lookahead_m: float | None = None,
                         allowed: Any = None, depth: int | None = None,
                         endgame: bool = False) -> list[PivotStep]:
        """The best sequence of 1 to ``plan_depth`` steps (corner, turn) from ``pose``.

        Candidates: every sequence of steps over the pivot corners and ``n_turns`` turns in
        [-max_turn_rad, max_turn_rad] (at least ``min_turn_rad``). A sequence ending (after
        any of its steps) at pose p costs the position error of p to the target (m) plus
        ``turn_weight_m`` times its yaw error (rad), plus per step: ``step_cost_m``,
        ``backward_weight`` times how far (m) it moves the shelf toward its front (-x),
        ``same_corner_cost_m`` when it pivots on the corner of the step before (the first
        step: on ``last_corner``), and ``swing_weight`` times how far (rad) it leaves the
        shelf's yaw beyond ``swing_rad`` off the target's (beyond the start's offset when
        that is larger). So a move along the shelf's x alternates the corners (a zig-zag,
        the yaw within +-``swing_rad`` of the path's heading), and near the goal the
        sequence lands on the goal itself, not on the tolerance's edge. The target is the
        goal when the path left beyond the point nearest to the shelf is shorter than
        ``lookahead_m`` (default: ``lookahead_steps`` times the largest step's travel),
        else the path's point that far ahead, with the path's heading there.

        When no such sequence ends better than the pose now (a sideways offset, which
        pivoting on the back corners undoes only over several steps) or the goal is
        within ``endgame_radius_m``, the search is repeated ``endgame_depth`` steps deep
        over ``endgame_turns`` turns, the yaw free within ``endgame_swing_rad``, with no
        same-corner or backward costs (the manoeuvre may back up).

        Returns the steps, their ``pose_after`` chained from ``pose``; [] when ``allowed``
        (a predicate on the first step's end pose) accepts no first step."""
        corners = bottom_corners(model)
        turns = np.linspace(-self.max_turn_rad, self.max_turn_rad, n_turns)
        turns = turns[np.abs(turns) >= self.min_turn_rad - 1e-12]
        cs = np.array([c for c in self.pivot_corners for _ in turns], dtype=int)
        ts = np.array([t for _ in self.pivot_corners for t in turns], dtype=float)
        depth = max(1, int(depth or self.plan_depth))
        if lookahead_m is None:
            lookahead_m = self.lookahead_steps * 2.0 * float(np.linalg.norm(corners[0])) * \
                math.sin(0.5 * self.max_turn_rad)
        s = path.nearest(pose[:2])
        left = path.length - path.length_at(s)
        target = tuple(float(v) for v in (path.goal if left <= lookahead_m else
                                          path.pose_at_length(path.length_at(s) + lookahead_m)))
        ahead = path.points[s:path.index_at_length(path.length_at(s) + lookahead_m) + 1]
        mask = None
        if allowed is not None:
            mask = np.array([bool(allowed(pose_after_turn(pose, corners[c], t)))
                             for c, t in zip(cs, ts)])
            if not mask.any():
                return []
        p, last = tuple(float(v) for v in pose), last_corner
        seq: list[PivotStep] = []
        for level in range(depth):
            costs = self._sequence_costs(model, p, last, cs, ts, target, depth - level,
                                         mask if level == 0 else None, ahead,
                                         0.0 if endgame else 1.0)
            k = int(np.argmin(costs))
            if level == 0 and not endgame and (not costs[k] < self._end_cost(p, target) or (
                    target == path.goal and pose_error(p, target)[0] < self.endgame_radius_m)):
                deep = self.plan_pivot_steps(model, pose, path, last_corner,
                                             self.endgame_turns, lookahead_m, allowed,
                                             self.endgame_depth, endgame=True)
                if deep:
                    return deep
            if level > 0 and not costs[k] < self._end_cost(p, target):
                break  # stopping here is best
            c, t = int(cs[k]), float(ts[k])
            p1 = pose_after_turn(p, corners[c], t)
            toward = 1 - c if c in (0, 1) else 5 - c
            u = tilt_axis(model, c, toward)
            seq.append(PivotStep(c, t, (float(u[0]), float(u[1])), p1))
            p, last = p1, c
        return seq

    def _end_cost(self, p: Sequence[float], target: Sequence[float]) -> float:
        d, a = pose_error(p, target)
        return d + self.turn_weight_m * a

    def _sequence_costs(self, model: Mapping[str, Any], pose: Sequence[float],
                        last: int | None, cs: np.ndarray, ts: np.ndarray,
                        target: Sequence[float], depth: int,
                        mask: np.ndarray | None, ahead: np.ndarray,
                        penalties: float = 1.0) -> np.ndarray:
        """Per first step (index into ``cs``/``ts``): the least cost (as
        :meth:`plan_pivot_steps`) of the sequences of 1..``depth`` steps from ``pose``
        that start with it; inf where ``mask`` is False."""
        corners = bottom_corners(model)
        tx, ty, tyaw = (float(v) for v in target)
        n = len(ts)
        cx, cy = corners[cs, 0], corners[cs, 1]
        ct, st = np.cos(ts), np.sin(ts)

        def off(yaw):
            return np.abs(np.remainder(yaw - tyaw + math.pi, 2 * math.pi) - math.pi)

        x, y, yaw = (np.full(1, float(v)) for v in pose)
        prev_c = np.full(1, -1 if last is None else int(last))
        allow = max(float(self.swing_rad), float(off(np.float64(pose[2]))))
        running = np.zeros(1)
        best = None
        for level in range(depth):
            X, Y, YAW = (a[..., None] for a in (x, y, yaw))
            co, so = np.cos(YAW), np.sin(YAW)
            wx, wy = X + co * cx - so * cy, Y + so * cx + co * cy
            dx, dy = X - wx, Y - wy
            x1, y1 = wx + ct * dx - st * dy, wy + st * dx + ct * dy
            yaw1 = YAW + ts
            back = np.maximum(0.0, -((x1 - X) * co + (y1 - Y) * so))
            excess = np.maximum(0.0, off(yaw1) - allow)
            same = (prev_c[..., None] == cs).astype(float)
            xt = np.min(np.hypot(x1[..., None] - ahead[:, 0], y1[..., None] - ahead[:, 1]),
                        axis=-1) if self.track_weight else 0.0
            if penalties == 0.0:  # the endgame: a wider swing, costed all the same
                excess = np.maximum(0.0, off(yaw1) - self.endgame_swing_rad - allow
                                    + self.swing_rad)
            running = (running[..., None] + self.step_cost_m + self.track_weight * xt
                       + self.swing_weight * excess
                       + penalties * (self.backward_weight * back
                                      + self.same_corner_cost_m * same))
            if level == 0 and mask is not None:
                running = np.where(mask, running, np.inf)
            total = running + np.hypot(x1 - tx, y1 - ty) + self.turn_weight_m * off(yaw1)
            here = total.reshape(n, -1).min(axis=1)
            best = here if best is None else np.minimum(best, here)
            x, y, yaw = x1, y1, yaw1
            prev_c = np.broadcast_to(cs, x.shape)
        return best

    def best_cost_toward(self, model: Mapping[str, Any], pose: Sequence[float],
                         goal: Sequence[float], n_turns: int = 12) -> float:
        """The lowest error (position + ``turn_weight_m`` x yaw, m) that one or two
        pivoting steps (any corners, turns in [min, max]) can bring ``pose`` to at
        ``goal``: what the steps can still do near the goal."""
        corners = bottom_corners(model)
        turns = [float(t) for t in np.linspace(-self.max_turn_rad, self.max_turn_rad, n_turns)
                 if abs(t) >= self.min_turn_rad]

        def cost(p):
            d, a = pose_error(p, goal)
            return d + self.turn_weight_m * a

        best = cost(pose)
        for c in self.pivot_corners:
            for t in turns:
                p1 = pose_after_turn(pose, corners[c], t)
                best = min(best, cost(p1))
                for c2 in self.pivot_corners:
                    for t2 in turns:
                        best = min(best, cost(pose_after_turn(p1, corners[c2], t2)))
        return best


class PivotPath:
    """A cubic Bezier from the start position to the goal, tangent to the shelf's x axis
    (its back, the way pivoting on the back corners moves it) at both ends.

    Args:
        start, goal: planar poses (x, y, yaw), world.
    """

    def __init__(self, start: Sequence[float], goal: Sequence[float], n: int = 200) -> None:
        p0, p3 = np.array(start[:2], float), np.array(goal[:2], float)
        k = 0.39 * float(np.linalg.norm(p3 - p0))
        h0 = np.array([math.cos(start[2]), math.sin(start[2])])
        h3 = np.array([math.cos(goal[2]), math.sin(goal[2])])
        self.ctrl = np.array([p0, p0 + k * h0, p3 - k * h3, p3])
        self.goal = tuple(float(v) for v in goal)
        s = np.linspace(0.0, 1.0, n)
        self.s = s
        self.points = np.array([self._point(v) for v in s])
        seg = np.linalg.norm(np.diff(self.points, axis=0), axis=1)
        self.arc = np.concatenate([[0.0], np.cumsum(seg)])

    def _point(self, s: float) -> np.ndarray:
        b = np.array([(1 - s) ** 3, 3 * s * (1 - s) ** 2, 3 * s * s * (1 - s), s ** 3])
        return b @ self.ctrl

    @property
    def length(self) -> float:
        return float(self.arc[-1])

    def nearest(self, xy: Sequence[float]) -> int:
        """Index of the path sample nearest to ``xy``."""
        return int(np.argmin(np.linalg.norm(self.points - np.asarray(xy, float), axis=1)))

    def length_at(self, i: int) -> float:
        return float(self.arc[i])

    def index_at_length(self, length: float) -> int:
        """Index of the first path sample at least ``length`` along (the last beyond)."""
        return int(min(np.searchsorted(self.arc, length), len(self.arc) - 1))

    def pose_at_length(self, length: float) -> tuple[float, float, float]:
        """Planar pose on the path at arc length ``length`` (the goal beyond the end)."""
        if length >= self.length:
            return self.goal
        i = int(np.searchsorted(self.arc, length))
        i = min(max(i, 1), len(self.arc) - 1)
        d = self.points[i] - self.points[i - 1]
        return float(self.points[i][0]), float(self.points[i][1]), math.atan2(d[1], d[0])
