"""Pivot and tumble strategies: graspless manipulation on an edge or a corner.

``dbl-f->dbl-p`` / ``dbl-f->dbl-l`` tilt the object onto a corner or an edge,
``dbl-p-manip`` / ``dbl-l-manip`` rotate it about that contact, the way back puts it
down on its face. In pivot, ``dbl-f2-manip`` checks convergence of the object's
position and orientation: ``done`` when reached, ``not-converged`` loops back to the
tilting transition (paper Sec. VI-A). Manip. Info: inclination (from the hands'
orientations) and the object's pose (the robot's belief, dead reckoning through the
hands that hold the grip bars).

Motion Generator: the hands hold the object rigidly (the grasp of ``memory.grasp``),
so a wanted object pose ``T_world_object`` gives both hand targets
``T_world_object @ T_object_hand``; the phases move the object pose along rigid-body
motions about the pivot corner (tilt about a horizontal axis through it, turn about the
vertical through it, tilt back) with minimum-jerk timing, the hands under stiff
impedance, their commanded heights corrected by the measured hands' height errors
(:func:`_lift_corrected`: the arms yield under the weight; faded out as the object is put
down). Between steps (``dbl-f-manip``) the next step is planned (the kind's planner: a
zig-zag of alternating corners for a move along the shelf's x); when it would take the
bars beyond the arms' reach of where the feet stand (:func:`_within_reach`; the first
step after the grasp takes what the reach allows) the robot re-grips to re-place its
feet first, to the stance amid the shelf now and after the next two planned steps
(:meth:`PivotCheck._regrip_stance`: one re-grip serves two steps;
:meth:`PivotCheck._regrip`: open, hands off and down, walk, hands
back on the bars, close, grasp checked by the finger encoders; the shelf's belief is
turned with the IMU's heading drift while the hands are off, :meth:`PivotCheck._follow_heading`). After every grasp and
step the belief is re-located from where the closed hands hold the bars
(:func:`relocalise_from_bars`), and the world objective is followed in the odometry
frame through the IMU's heading drift (:func:`track_objective`); the pose published
(``object_pose``) is the belief mapped back to the world the same way
(:func:`_odometry_to_world`). The step (which corner, how far to turn) comes from the
object kind's planner (:meth:`csgc.strategies.kinds.shelf.ShelfBehaviour.plan_pivot_steps`).

Frames: the controller's world (odometry) frame, z up; metres, radians, seconds.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from csgc.control.smallmath import rot2
from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy

_TILTED_STEADY = ("dbl-l-manip", "dbl-p-manip")
_TILT_TRANSITIONS = ("dbl-f->dbl-l", "dbl-f->dbl-p", "dbl-l->dbl-l", "dbl-l->dbl-p",
                     "dbl-p->dbl-l")
_PUT_DOWN_TRANSITIONS = ("dbl-l->dbl-f", "dbl-p->dbl-f")

TILT_DEG = 3.5
"""Tilt of a pivoting step (deg): small, the shelf must never be near falling over."""
TILT_S = 1.0
"""Duration of the tilt and of the put-down (s)."""
TURN_RAD_PER_S = math.radians(12.0)
"""Mean turning rate about the corner (rad/s)."""
SETTLE_S = 0.2
"""Hold after each motion before the phase reports (s)."""
REACH_SLACK_M = 0.11
"""Between steps the robot re-grips (walks to a new stance, ~12 s) only when the next
step would take a held bar further than this (m, horizontally) from where the hands hold
the bars at the shelf's own stance (``kind.stance``: the bars ``reach_m`` ahead), seen
from where the feet stand, at the step's start or end pose."""
REACH_NEAR_SLACK_M = 0.16
"""...or nearer to the feet than this (m) along the feet's x (the arms bend, they do not
stretch; :func:`_reach_excess`)."""
REACH_SLACK_RAD = math.radians(8.0)
"""...or turn the shelf further than this (rad) from the feet's heading."""
REGRIP_LOOKAHEAD_STEPS = 2
"""A re-grip walks to the stance of the pose midway (position and yaw averaged) between
the shelf now and after this many planned steps, when from there every pose of those
steps is within the reach slack; else to the stance midway through the next step."""
REGRIP_STANCE_SEARCH = ((0.04, math.radians(4.0)), (0.015, math.radians(1.5)),
                        (0.005, math.radians(0.5)))
"""The re-grip's stance search (:func:`_best_stance`): from the stance amid the covered
poses, a 5 x 5 x 5 grid of offsets in x, y (m) and yaw (rad) of these half-widths, each
level centred on the best of the one before."""
MIN_IMPROVEMENT = 0.3
"""Inside the tolerances, another step is taken only if the planned steps cut the error
(position + turn_weight * yaw) by this fraction: the steps are coarse (2-12 deg) and the
belief lives in the odometry, which is a couple of centimetres off."""
HAND_STIFFNESS_N_PER_M = 4000.0
"""Hand impedance while the hands carry the object's pose (N/m per axis)."""
OPEN_HAND_STIFFNESS_N_PER_M = 300.0
"""Hand impedance while the jaws open on the bars before a re-placing walk (N/m per
axis): the arms' pre-load against the shelf is let go softly."""
OPEN_HAND_DAMPING_RATIO = 2.0
REGRIP_OPEN_S = 0.6
"""Between steps the robot re-grips: the jaws open (for this long, s), the hands draw
back off the bars and down to the standing posture, the feet re-place, the hands come
back onto the bars and close. Walking with the hands closed on the bars (the simulator
then welds them) coupled the stepping robot to the shelf: the feet's loads rang between
0 and 1200 N, the soles slid and the robot went 0.6-1.2 m back dragging the shelf while
its odometry saw a few cm forward (measured with the stiff hold, 4000 N/m, and with
compliant hands, 300 N/m, alike)."""
REGRIP_MOVE_S = 0.6
"""Shortest hand motion of the re-grip (s)."""
REGRIP_ARM_SPEED_MPS = 0.75
"""Mean speed (m/s) of the open hands' moves between the backed-off poses and the standing
posture, down for the walk and up again after it (0.35 and 0.30 took 3.3 s each way)."""
REGRIP_BACK_M = 0.06
"""How far the open hands draw back off the bars along their approach (m)."""
REGRIP_SERVO_GAIN = 4.0
"""Integral gain of the measured-hand correction before re-closing (1/s)."""
REGRIP_MAX_CORRECTION_M = 0.05
REGRIP_HAND_TOLERANCE_M = 0.005
"""The jaws close once the measured hands are this near their grasp frames (m)..."""
REGRIP_SERVO_S = 2.0
"""...or after this long (s)..."""
REGRIP_STOP_FORCE_N = 6.0
"""...or at once when a wrist force changes by this much (N): a hand pushing a bar tips
the shelf (~30 N at 1 m for 15 kg)."""
REGRIP_CLOSE_TIMEOUT_S = 2.0
REGRIP_RETRIES = 2
REGRIP_MAX_SHIFT_M = 0.04
"""Largest move of the shelf's belief from the bars felt in the jaws of a failed re-closing (m)."""
REGRIP_INWARD_STEP_M = 0.01
"""Each re-closing comes in this much further inwards (m)."""
"""Re-closings after a failed one (each backs off and comes in again, the force that stops
the correction raised by REGRIP_STOP_FORCE_N each time) before ``contact-lost``."""
CONVERGED_FRACTION = 0.3
"""The pose counts as reached inside this fraction of the objective's tolerances (the
odometry the belief lives in drifts a little), or inside the tolerances when no step
would bring it nearer."""
OBJECT_SERVO_GAIN = 5.0
"""Integral gain of the vertical measured-hand correction while the hands carry the
object's pose (1/s, :func:`_lift_corrected`). Without it the arms yielded under the
shelf's weight (the far hand 0.5-1.2 cm below its target), so a tilt meant for the pivot
corner stayed on the whole back edge: truth probe, 22 kg, tilt 3.3 deg with both back
corners on the floor (183 and 80 N) sliding at the friction limit through the turn, the
shelf turning about the back edge's middle and moving 2.9 of the planned 6.2 cm (see
also :data:`csgc.strategies.kinds.shelf.TILT_AXIS_SKEW_RAD`)."""
OBJECT_SERVO_MAX_M = 0.04
"""Largest correction of one hand (m)."""
OBJECT_SERVO_TOLERANCE_M = 0.004
OBJECT_SERVO_WAIT_S = 1.0
"""After the motion (and ``SETTLE_S``) the phase waits until every measured hand is this
near its target (m), or this much longer (s)."""
PUT_DOWN_SERVO_WAIT_S = 0.2
"""The put-down's wait (s): its correction fades out with the motion, so the measured
hands, yielding as the floor takes the weight, do not come within the tolerance; the check
after it re-locates the shelf from the bars in the jaws and holds the measured hands."""
MIN_GRIP_FORCE_N = 1.0
"""Below this total measured hand force while the object is tilted, the grasp is lost (N)."""


def _pivot_memory(ctx: Any) -> dict[str, Any]:
    return ctx.memory.pivot


def _update_belief(ctx: Any) -> None:
    """Object pose belief from the measured hands (planar part), in the present odometry
    frame (its heading drift stamped with it)."""
    from csgc.strategies import motion
    from csgc.strategies.kinds import behaviour_for

    grasp = ctx.memory.grasp
    if not grasp:
        return
    kind = behaviour_for(ctx.object["kind"])
    measured = {h: motion.measured_hand(ctx, h) for h in grasp}
    belief = ctx.beliefs[ctx.object_name]
    kind.belief_from_hands(ctx.object, belief, measured, grasp)
    # measured in the present odometry frame (see motion.relocalise_by_heading)
    belief.heading_drift_rad = motion.heading_drift(ctx)


def _hands_for_object(ctx: Any, T_world_object: np.ndarray) -> dict[str, np.ndarray]:
    """Hand targets that put the rigidly held object at ``T_world_object``."""
    return {h: T_world_object @ T_oh for h, T_oh in ctx.memory.grasp.items()}


def _stiff_hands(ctx: Any) -> None:
    from csgc.control.hand_impedance import ImpedanceGains
    from csgc.strategies import motion

    # hands welded to an object the floor holds: well damped, no hand-force ZMP term
    gains = ImpedanceGains.uniform(HAND_STIFFNESS_N_PER_M,
                                   damping_ratio=motion.HOLD_DAMPING_RATIO)
    motion.update_inputs(ctx, hand_gains={h: gains for h in ctx.memory.grasp},
                         hand_forces_ref={}, follow_hands=False, payload=None,
                         hand_force_in_zmp=False)


def _soft_hands(ctx: Any) -> None:
    """Compliant hands while the jaws open on the bars."""
    from csgc.control.hand_impedance import ImpedanceGains
    from csgc.strategies import motion

    gains = ImpedanceGains.uniform(OPEN_HAND_STIFFNESS_N_PER_M,
                                   damping_ratio=OPEN_HAND_DAMPING_RATIO)
    motion.update_inputs(ctx, hand_gains={h: gains for h in ctx.memory.grasp},
                         hand_forces_ref={}, follow_hands=False, payload=None,
                         hand_force_in_zmp=False)


def _hold_measured_hands(ctx: Any) -> None:
    """Hand references onto the measured hands, the impedance's displacement zeroed with
    them (no jump, no pre-load against the object)."""
    from csgc.strategies import motion

    hands = tuple(ctx.memory.grasp)
    motion.set_hand_targets(ctx, {h: motion.measured_hand(ctx, h) for h in hands})
    for h in hands:
        ctx.port.reset_admittance(h)


def _bar_offset(ctx: Any, hand: str) -> np.ndarray:
    """The held bar's centre relative to the hand's grasp point (hand frame, (3,), m), from
    the jaw encoders (:func:`csgc.strategies.kinds.shelf.handle_in_hand`); zero when the
    angles fit no two-jaw contact."""
    from csgc.strategies.geometry import handle_in_hand

    q = np.asarray(ctx.frame.hand_q[hand], dtype=float)
    fit = handle_in_hand(ctx.robot.hand_geometry, 0.5 * float(ctx.robot.handle_diameter_m),
                         float(q[0]), float(q[1]))
    if fit is None:
        return np.zeros(3)
    return np.array([fit[0], 0.0, fit[1]])


def _grip_force(ctx: Any) -> float:
    from csgc.strategies import motion

    return float(sum(np.linalg.norm(motion.hand_force_world(ctx, h))
                     for h in ctx.memory.grasp))


def track_objective(ctx: Any) -> Any:
    """The objective pose (a pose in the world) in the controller's (odometry) frame now:
    the world pose mapped by ``ctx.odometry_map`` (:mod:`csgc.strategies.odometry_map`:
    the IMU-measured heading drift integrated about where the robot stood as it turned).
    Odometry position drift (slipping soles) is not observable here and stays
    uncorrected. Kept in ``ctx.memory.objective_odometry`` (an ``ObjectBelief``)."""
    from csgc.strategies.kinds import ObjectBelief

    pose = ctx.objective.pose
    world = (float(pose.xyz[0]), float(pose.xyz[1]), math.radians(float(pose.yaw_deg)))
    omap = ctx.odometry_map
    x, y, yaw = world if omap is None else omap.to_odometry(*world)
    goal = ctx.memory.objective_odometry
    if goal is None:
        goal = ctx.memory.objective_odometry = ObjectBelief(x, y, yaw)
    goal.x, goal.y, goal.yaw = x, y, yaw
    return goal


def _odometry_to_world(ctx: Any, pose: Any) -> tuple[float, float, float]:
    """A planar pose (x, y, yaw) of the odometry frame in the world frame, by
    ``ctx.odometry_map`` (the IMU's heading drift): the robot's estimate of where the pose
    is in the world (the odometry's position drift, unobserved, stays in it)."""
    omap = ctx.odometry_map
    x, y, yaw = (float(v) for v in pose[:3])
    return (x, y, yaw) if omap is None else omap.to_world(x, y, yaw)


def _objective_pose(ctx: Any) -> tuple[float, float, float]:
    goal = track_objective(ctx)
    return (goal.x, goal.y, goal.yaw)


def _backed_off(grasps: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The grasp frames drawn ``REGRIP_BACK_M`` back along their approach axes (4x4,
    world): where the open hands wait off the bars during a re-grip."""
    out = {}
    for h, T in grasps.items():
        B = T.copy()
        B[:3, 3] -= REGRIP_BACK_M * T[:3, 0]
        out[h] = B
    return out


def _lift_corrected(ctx: Any, goals: dict[str, np.ndarray], correction: dict[str, float],
                    scale: float | None = None) -> tuple[dict[str, np.ndarray], dict[str, float]]:
    """One tick of the vertical measured-hand correction while the hands carry the object:
    each hand's commanded height is the goal's plus a correction integrating the measured
    hand's height error (``OBJECT_SERVO_GAIN``, at most ``OBJECT_SERVO_MAX_M``; updated in
    place). Returns the targets (4x4, world) and each hand's height error (m).

    Vertical only: the arms yield under the weight they carry; horizontally the object
    is held by the floor contact too, and a correction there wound up against it
    (2-3 cm, ~100 N at 4000 N/m, and the pivot corner slid, measured).

    With ``scale`` (putting the object down) the correction does not integrate: it is
    ``scale`` times its value when the fading began (kept in ``correction["_start"]``),
    since the weight it made up for passes to the floor."""
    from csgc.strategies import motion

    dt = float(ctx.port.dt)
    targets, errors = {}, {}
    start = correction.setdefault("_start", dict(correction)) if scale is not None else None
    for h, goal in goals.items():
        e = float(goal[2, 3] - motion.measured_hand(ctx, h)[2, 3])
        errors[h] = abs(e)
        if start is not None:
            c = float(scale) * float(start[h])
        else:
            c = float(np.clip(correction[h] + OBJECT_SERVO_GAIN * dt * e,
                              -OBJECT_SERVO_MAX_M, OBJECT_SERVO_MAX_M))
        correction[h] = c
        T = goal.copy()
        T[2, 3] += c
        targets[h] = T
    return targets, errors


class _ObjectMotion:
    """The object pose moved by a rigid rotation about a world line, min-jerk in time."""

    def __init__(self, T_start: np.ndarray, point: np.ndarray, axis: np.ndarray,
                 angle: float, t0: float, duration_s: float) -> None:
        self.T_start, self.point, self.axis = T_start, point, axis
        self.angle, self.t0, self.duration = angle, t0, max(duration_s, 1e-3)

    def at(self, t: float) -> np.ndarray:
        from csgc.strategies.geometry import rotate_about
        from csgc.strategies.trajectory import min_jerk

        s = min_jerk((t - self.t0) / self.duration)
        return rotate_about(self.T_start, self.point, self.axis, s * self.angle)

    def done(self, t: float) -> bool:
        return t >= self.t0 + self.duration + SETTLE_S

    @property
    def T_end(self) -> np.ndarray:
        return self.at(self.t0 + self.duration)


class _RigidObjectPhase(ManipulationStrategy):
    """Common behaviour: move the held object along one :class:`_ObjectMotion`."""

    servo_wait_s = OBJECT_SERVO_WAIT_S
    """Longest wait (s) after the motion for the measured hands to reach their targets."""

    def make_motion(self, ctx: Any, mem: dict[str, Any]) -> _ObjectMotion:
        raise NotImplementedError

    def enter(self, ctx) -> None:
        from csgc.estimators import create

        _stiff_hands(ctx)
        self.mem = _pivot_memory(ctx)
        self.motion = self.make_motion(ctx, self.mem)
        self.inclination = self.mem.get("inclination") or create("inclination",
                                                                 threshold_deg=3 * TILT_DEG)
        self.mem["inclination"] = self.inclination
        self.max_inclination = 0.0

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        track_objective(ctx)
        hands = tuple(ctx.memory.grasp)
        # the correction carries over from phase to phase of a step (tilt, turn, put
        # down): dropped at a phase change, the yielded hands would sag back at once
        correction = self.mem.setdefault("hand_correction", {h: 0.0 for h in hands})
        targets, errors = _lift_corrected(ctx, _hands_for_object(ctx, self.motion.at(ctx.t)),
                                          correction, self.lift_correction_scale(ctx))
        motion.set_hand_targets(ctx, targets)
        self.inclination.update(ctx.t, np.array([motion.measured_hand(ctx, h)[:3, :3]
                                                 for h in hands]))
        incl = self.inclination.inclination_deg
        if math.isfinite(incl):
            self.max_inclination = max(self.max_inclination, incl)
        _update_belief(ctx)
        if not self.motion.done(ctx.t):
            return None
        if max(errors.values()) > OBJECT_SERVO_TOLERANCE_M and \
                not self.motion.done(ctx.t - self.servo_wait_s):
            return None
        self.mem["T_object"] = self.motion.T_end
        return self.finish(ctx)

    def lift_correction_scale(self, ctx) -> float | None:
        """None: the vertical correction integrates; a number in [0, 1]: it is held at
        that fraction of its value at the phase's start (faded out)."""
        return None

    def finish(self, ctx) -> str | None:
        """At the end of the motion: ``contact-lost`` if the hands no longer grip."""
        if _grip_force(ctx) < MIN_GRIP_FORCE_N:
            ctx.memory.release_reason = "contact-lost"
            return "contact-lost"
        return "done"


@register_strategy
class PivotCheck(ManipulationStrategy):
    name = "pivot-check"
    family = "pivot"
    description = "steady on the face between pivot steps; check the objective pose"
    serves = (
        PhasePattern("dbl-f-manip", primitive="pivot"),
        PhasePattern("dbl-f-manip", primitive="pivot-line"),
        PhasePattern("dbl-f-manip", primitive="tumble"),
    )
    outcomes = frozenset({"done", "not-converged", "contact-lost"})
    estimators = ("inclination",)
    implemented = True

    def enter(self, ctx) -> None:
        from csgc.strategies import motion
        from csgc.strategies.kinds import behaviour_for
        from csgc.strategies.kinds.capabilities import Pivotable

        self.kind: Pivotable = behaviour_for(ctx.object["kind"])
        self.mem = _pivot_memory(ctx)
        self.first = ctx.phase.states[0].endswith("1")
        track_objective(ctx)
        # the shelf where the closed hands hold its bars (after the grasp, after a step)
        self._relocalise(ctx)
        _stiff_hands(ctx)
        # the hands hold still where they are, so the arms do not pull against the floor
        _hold_measured_hands(ctx)
        self.mem.pop("hand_correction", None)
        self.stage, self.t_stage = "settle", ctx.t
        self.walked = False
        if self._check(ctx):
            return
        belief = ctx.beliefs[ctx.object_name]
        hands_now = tuple(ctx.memory.grasp)
        pose = (belief.x, belief.y, belief.yaw)
        # a re-grip only when the planned step leaves the arms' reach of where the feet
        # stand (the first step, just grasped, takes what the reach allows)
        free = self.kind.plan_pivot_step(ctx.object, pose, self.mem["path"],
                                         self.mem["last_corner"])
        here = motion.mid_feet_pose(ctx)
        if not self.first and not _within_reach(self.kind, ctx.object, hands_now, here,
                                                (pose, free.pose_after)):
            # the feet re-place with the grip loosened (see REGRIP_OPEN_S)
            self.stance = self._regrip_stance(ctx, belief)
            # the grasp frames of the shelf just re-located from the bars in the jaws:
            # the bars at the jaws' centre, the approach that keeps the outer jaw clear
            # of the side panel (the measured hands, turned a little on the bars, came
            # back 2 cm short: fail2, measured)
            self.hold_poses = self.kind.grasp_frames(ctx.object, belief, hands_now)
            self.hold_nominal = {h: T.copy() for h, T in self.hold_poses.items()}
            _soft_hands(ctx)
            self.walked = True
            self.regrip_tries = 0
            motion.set_fingers(ctx, hands_now, closed=False)
            self.stage = "open"

    def _relocalise(self, ctx) -> None:
        relocalise_from_bars(ctx, self.kind)

    def _plan_step(self, ctx, pose) -> Any:
        """The next step (``kind.plan_pivot_step``) among those whose end pose keeps the
        bars within reach of where the feet stand (:func:`_within_reach`); None when no
        step is."""
        from csgc.strategies import motion

        hands = tuple(ctx.memory.grasp)
        here = motion.mid_feet_pose(ctx)

        def allowed(p1):
            return _within_reach(self.kind, ctx.object, hands, here, (pose, p1))

        return self.kind.plan_pivot_step(ctx.object, pose, self.mem["path"],
                                         self.mem["last_corner"], allowed=allowed)

    def _regrip_stance(self, ctx, belief) -> tuple[float, float, float]:
        """The mid-feet pose (x, y, yaw; odometry frame) a re-grip walks to
        (:func:`_regrip_stance_for` of the shelf now and after each of the next planned
        steps): amid the next ``REGRIP_LOOKAHEAD_STEPS`` steps when they fit the reach
        slack (:func:`_within_reach`), else amid the next one."""
        hands = tuple(ctx.memory.grasp)
        pose = (belief.x, belief.y, belief.yaw)
        steps = self.kind.plan_pivot_steps(ctx.object, pose, self.mem["path"],
                                           self.mem["last_corner"])
        poses = [pose] + [s.pose_after for s in steps]
        last = steps[-1].corner if steps else self.mem["last_corner"]
        while len(poses) < REGRIP_LOOKAHEAD_STEPS + 1:
            nxt = self.kind.plan_pivot_step(ctx.object, poses[-1], self.mem["path"], last)
            poses.append(nxt.pose_after)
            last = nxt.corner
        return _regrip_stance_for(self.kind, ctx.object, hands, poses)

    def _follow_heading(self, ctx) -> bool:
        """While the hands are off the bars: re-express the shelf's belief in the odometry
        frame by the IMU's heading drift since it was last re-located
        (``motion.relocalise_by_heading``), and move the re-grip's grasp and back-off
        frames with it. True when it changed by more than 0.05 deg.

        Measured (18 kg, truth probe): as the jaws opened after a pivot step the robot
        turned 1.25 deg on its soles (IMU drift 1.85 -> 3.10 deg, odometry heading
        unchanged); the frames computed before it put the left bar 2 cm out in the jaws
        (fail2, three times alike, and twice more at the re-grasps after the release)."""
        from csgc.strategies import motion

        belief = ctx.beliefs[ctx.object_name]
        change = motion.relocalise_by_heading(ctx, belief)
        if abs(change) < math.radians(0.05):
            return False
        nominal = self.kind.grasp_frames(ctx.object, belief, tuple(self.hold_poses))
        hold = {h: T.copy() for h, T in nominal.items()}
        # any inward shift of the re-closings so far is kept (in the hold frame)
        for h in hold:
            hold[h][:3, 3] += self.hold_poses[h][:3, 3] - self.hold_nominal[h][:3, 3]
        self.hold_nominal, self.hold_poses = nominal, hold
        self.back_poses = _backed_off(hold)
        ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name, by="heading-drift",
                 heading_change_deg=round(math.degrees(change), 3),
                 belief=[round(v, 4) for v in belief.as_list()])
        return True


    def _check(self, ctx) -> bool:
        """Publish the pose and its error; True when the objective is reached (and this is
        not the first check, which always starts a step)."""
        from csgc.estimators import create
        from csgc.strategies import motion
        from csgc.strategies.geometry import pose_error

        belief = ctx.beliefs[ctx.object_name]
        if self.first or "inclination" not in self.mem:
            incl = create("inclination", threshold_deg=3 * TILT_DEG)
            incl.set_reference(np.array([motion.measured_hand(ctx, h)[:3, :3]
                                         for h in ctx.memory.grasp]))
            self.mem["inclination"] = incl
        # the object stands on its face where the hands say it is (not where the plan
        # said it would be: the hands lag under load, by up to 3 cm measured)
        T = belief.T_world_object()
        T[2, 3] = 0.0
        self.mem["T_object"] = T
        pose = (belief.x, belief.y, belief.yaw)
        goal = _objective_pose(ctx)
        old = self.mem.get("path_goal")
        if old is None or pose_error(old, goal)[0] > 0.02 or pose_error(old, goal)[1] > math.radians(2.0):
            # (re)planned when the goal moved in the odometry frame (heading drift)
            self.mem["path"] = self.kind.pivot_path(pose, goal)
            self.mem["path_goal"] = goal
        err_m, err_rad = pose_error(pose, goal)
        world = _odometry_to_world(ctx, pose)
        ctx.publish(object_pose=[round(world[0], 4), round(world[1], 4),
                                 round(math.degrees(world[2]), 2)],
                    pose_error_m=round(err_m, 4), pose_error_deg=round(math.degrees(err_rad), 2),
                    pivot_steps=self.mem["steps"])
        tol_m = float(ctx.objective.tolerance_m)
        tol_rad = math.radians(float(ctx.objective.tolerance_deg))
        self.converged = False
        if err_m <= CONVERGED_FRACTION * tol_m and err_rad <= CONVERGED_FRACTION * tol_rad:
            self.converged = True
        elif err_m <= tol_m and err_rad <= tol_rad:
            # inside the tolerances: done unless more steps can still cut the error, by
            # the planned sequence (a straight move alternates corners: one step alone
            # turns the shelf away, the next brings it back) or one or two steps toward
            # the goal itself (the path-following sequence can stop short of it)
            steps = self.kind.plan_pivot_steps(ctx.object, pose, self.mem["path"],
                                               self.mem["last_corner"])
            w = float(self.kind.turn_weight_m)
            best = min([d + w * a for d, a in (pose_error(s.pose_after, goal) for s in steps)]
                       + [self.kind.best_cost_toward(ctx.object, pose, goal)])
            self.converged = best >= (1.0 - MIN_IMPROVEMENT) * (err_m + w * err_rad)
        return self.converged and not self.first

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        track_objective(ctx)
        if self.stage != "settle":
            return self._regrip(ctx)
        if ctx.t - self.t_stage < SETTLE_S:
            return None
        if self.converged and not self.first:
            from csgc.strategies import motion

            motion.hold_grounded_object(ctx, tuple(ctx.memory.grasp))
            return "done"
        _update_belief(ctx)
        belief = ctx.beliefs[ctx.object_name]
        if self.walked:
            T = belief.T_world_object()
            T[2, 3] = 0.0
            self.mem["T_object"] = T
        pose = (belief.x, belief.y, belief.yaw)
        step = self._plan_step(ctx, pose) or self.kind.plan_pivot_step(
            ctx.object, pose, self.mem["path"], self.mem["last_corner"])
        self.mem["step"] = step
        ctx.emit(ctx.t, "pivot_step", task=ctx.task.name, corner=step.corner,
                 turn_deg=round(math.degrees(step.turn_rad), 2),
                 pose_after=[round(v, 4) for v in step.pose_after])
        return "done" if self.first else "not-converged"


    def _to(self, ctx, stage: str) -> None:
        ctx.emit(ctx.t, "regrip_stage", task=ctx.task.name, stage=stage,
                 after_s=round(ctx.t - self.t_stage, 3))
        self.stage, self.t_stage = stage, ctx.t

    def _shift_to_bars_in_jaws(self, ctx, labels: dict[str, str]) -> None:
        """After a failed re-closing: where the closed jaws felt the bars (the bar's centre
        from the measured hand and its jaw encoders, :func:`_bar_offset`, for every hand
        whose angles fit a two-jaw contact), the shelf's belief and the re-grip's hold and
        back-off frames are moved by the mean horizontal offset of those bars from the
        hold frames (position only; at most ``REGRIP_MAX_SHIFT_M``). The walk's odometry
        error (soles slipping) misplaces every bar alike."""
        from csgc.strategies import motion

        hands = tuple(self.hold_poses)
        believed = self.kind.bar_frames(ctx.object, ctx.beliefs[ctx.object_name], hands)
        shifts = {}
        for h in hands:
            off = _bar_offset(ctx, h)
            if not off.any():
                continue
            T = motion.measured_hand(ctx, h)
            bar = T[:3, 3] + T[:3, :3] @ off
            shifts[h] = bar[:2] - believed[h][:2, 3]
        if not shifts:
            return
        shift = np.mean(list(shifts.values()), axis=0)
        n = float(np.linalg.norm(shift))
        if n > REGRIP_MAX_SHIFT_M:
            shift *= REGRIP_MAX_SHIFT_M / n
        belief = ctx.beliefs[ctx.object_name]
        belief.x += float(shift[0])
        belief.y += float(shift[1])
        for poses in (self.hold_poses, self.back_poses, self.hold_nominal):
            for T in poses.values():
                T[:2, 3] += shift
        ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name, by="regrip-jaws",
                 labels=labels, shift_m=[round(float(v), 4) for v in shift],
                 hands=sorted(shifts), belief=[round(v, 4) for v in belief.as_list()])

    def _regrip(self, ctx) -> str | None:
        """Re-place the feet between steps: the jaws open around the bars (the hands stay
        there, compliant), the robot walks to the new stance, the hands go back onto the
        bars' grasp frames and close, the grasp is checked by the finger encoders and the
        shelf re-located from the closed hands."""
        from csgc.estimators import GraspStateEstimator
        from csgc.strategies import motion

        hands = tuple(ctx.memory.grasp)
        if self.stage == "open":
            if ctx.t - self.t_stage < REGRIP_OPEN_S:
                return None
            # the open hands draw back off the bars along their approach: left around
            # the bars, the jaws caught them as the body stepped (the soles slid, the
            # odometry missed 11 cm and the shelf turned 4 deg, measured)
            self.hand_motion = motion.HandMotion()
            self.back_poses = _backed_off(self.hold_poses)
            self.hand_motion.move(ctx, self.back_poses, speed_mps=0.25, min_s=REGRIP_MOVE_S)
            # free hands: the default impedance, the hand-force ZMP term back (as a reach)
            motion.free_hands(ctx, hands)
            self._to(ctx, "withdraw")
            return None
        if self.stage == "withdraw":
            self.hand_motion.tick(ctx)
            if not self.hand_motion.done(ctx):
                return None
            # then down to the standing posture for the walk: walking with the hands held
            # out at the bars' poses (world-fixed) the soles slid, 10 cm of odometry error
            # in one 20 cm walk (measured); the walks of the reach carry them this way
            self.hand_motion.move(ctx, {h: motion.standing_hand(ctx, h) for h in hands},
                                  speed_mps=REGRIP_ARM_SPEED_MPS, min_s=REGRIP_MOVE_S)
            self._to(ctx, "lower")
            return None
        if self.stage == "lower":
            self.hand_motion.tick(ctx)
            if not self.hand_motion.done(ctx):
                return None
            motion.release_hand_targets(ctx, hands)
            # the robot twisted on its soles as the arms' pre-load let go (the IMU saw it,
            # the odometry did not): the shelf is re-expressed first, the stance with it
            if self._follow_heading(ctx):
                self.stance = self._regrip_stance(ctx, ctx.beliefs[ctx.object_name])
            motion.walk_to(ctx, self.stance)
            ctx.emit(ctx.t, "walk_planned", task=ctx.task.name, target=list(self.stance))
            self._to(ctx, "walk")
            return None
        if self.stage == "walk":
            if ctx.port.walking or ctx.t - self.t_stage < 0.05:
                return None
            self._to(ctx, "walk-settle")
            return None
        if self.stage == "walk-settle":
            if ctx.t - self.t_stage < SETTLE_S:
                return None
            # and again after the walk (the feet twist as they step)
            self._follow_heading(ctx)
            self.hand_motion = motion.HandMotion()
            self.hand_motion.move(ctx, self.back_poses, speed_mps=REGRIP_ARM_SPEED_MPS)
            self._to(ctx, "reach")
            return None
        if self.stage == "reach":
            self.hand_motion.tick(ctx)
            if not self.hand_motion.done(ctx):
                return None
            motion.zero_wrists(ctx, hands)  # off the bars, still: before this grasp too
            self.hand_motion.move(ctx, self.hold_poses, speed_mps=0.1, min_s=REGRIP_MOVE_S)
            self._to(ctx, "approach")
            return None
        if self.stage == "reopen":
            if ctx.t - self.t_stage < REGRIP_OPEN_S:
                return None
            # come in a little further inwards (toward the other bar) each time: a jaw
            # that met the side panel's edge stopped the hand 2 cm short, thrice alike
            mid = np.mean([T[:3, 3] for T in self.hold_poses.values()], axis=0)
            for h in hands:
                for poses in (self.hold_poses, self.back_poses):
                    T = poses[h]
                    inward = mid - T[:3, 3]
                    inward -= float(inward @ T[:3, 0]) * T[:3, 0]
                    inward[2] = 0.0
                    n = float(np.linalg.norm(inward))
                    if n > 1e-6:
                        T[:3, 3] += REGRIP_INWARD_STEP_M * inward / n
            self.hand_motion.move(ctx, self.back_poses, speed_mps=0.1, min_s=REGRIP_MOVE_S)
            self._to(ctx, "reach")
            return None
        if self.stage == "approach":
            self.hand_motion.tick(ctx)
            if not self.hand_motion.done(ctx):
                return None
            self.correction = {h: np.zeros(3) for h in hands}
            self.servo_f0 = {h: motion.hand_force_world(ctx, h) for h in hands}
            self._to(ctx, "servo")
            return None
        if self.stage == "servo":
            # the measured hands onto the hold poses: the commanded hands stop 1-4 cm
            # away (the arms' tracking; a bar 2.3 cm out in the jaws read fail2, measured),
            # so the command is corrected by the measured error before the jaws close
            targets, errors = motion.corrected_hand_targets(
                ctx, {h: self.hold_poses[h] for h in hands}, self.correction,
                REGRIP_SERVO_GAIN, REGRIP_MAX_CORRECTION_M)
            touched = max(float(np.linalg.norm(motion.hand_force_world(ctx, h)
                                               - self.servo_f0[h])) for h in hands)
            if touched > REGRIP_STOP_FORCE_N * (1 + self.regrip_tries):
                # a hand presses on a bar: close here rather than shove the shelf (it
                # tipped to 15 deg under a correction that ran on, measured)
                motion.set_hand_targets(ctx, {h: motion.reference_hand(ctx, h) for h in hands})
            else:
                motion.set_hand_targets(ctx, targets)
                if max(errors.values()) > REGRIP_HAND_TOLERANCE_M and \
                        ctx.t - self.t_stage < REGRIP_SERVO_S:
                    return None
            ctx.emit(ctx.t, "grasp_closing", task=ctx.task.name, hand_error_m=errors)
            motion.set_fingers(ctx, hands, closed=True)
            motion.hold_grounded_object(ctx, hands)
            self.classifiers = {
                h: GraspStateEstimator.for_hand(ctx.robot.grasp_references, h,
                                                ctx.robot.hands[h].joints) for h in hands}
            self._to(ctx, "close")
            return None
        # close: wait for the fingers to stop, classify the grasp
        for h, est in self.classifiers.items():
            est.update(ctx.t, np.asarray(ctx.frame.hand_q[h], dtype=float))
        settled = all(e.ready for e in self.classifiers.values())
        if not settled and ctx.t - self.t_stage < REGRIP_CLOSE_TIMEOUT_S:
            return None
        labels = {h: e.estimate()["grasp_state"] for h, e in self.classifiers.items()}
        ctx.publish(grasp_state=labels)
        if not all(label == "success" for label in labels.values()):
            if self.regrip_tries >= REGRIP_RETRIES:
                # a failed grasp: the release reads the labels just published; jaws
                # that closed round the bars (one hand fail2, the simulator welded both)
                # open before the hands draw back (drawn back closed, they dragged the
                # shelf: whole-body COM error past 3 cm, measured with the stiff legs)
                ctx.memory.release_reason = "grasp-failed"
                return "contact-lost"
            # open again, back off and come in once more (a jaw that met the side panel
            # reads fail2; the release after it dragged the shelf, measured)
            self.regrip_tries += 1
            self._shift_to_bars_in_jaws(ctx, labels)
            motion.set_fingers(ctx, hands, closed=False)
            motion.free_hands(ctx, hands)
            self._to(ctx, "reopen")
            return None
        self._relocalise(ctx)
        _stiff_hands(ctx)
        _hold_measured_hands(ctx)
        self.mem.pop("hand_correction", None)
        self._to(ctx, "settle")
        return None


def _bars_from_stance(kind: Any, model: Any, hands: tuple[str, ...], pose: Any,
                      feet: Any) -> dict[str, np.ndarray]:
    """The grasp frames' horizontal positions of the shelf at planar ``pose`` seen from the
    mid-feet pose ``feet`` (feet frame: x forward, y left; (2,) per hand, m)."""
    from csgc.strategies.kinds import ObjectBelief

    frames = kind.grasp_frames(model, ObjectBelief(*pose), hands)
    return _seen_from(feet, {h: T[:2, 3] for h, T in frames.items()})


def _seen_from(feet: Any, bars: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Horizontal positions ``bars`` ((2,) per hand, odometry frame, m) in the frame of the
    mid-feet pose ``feet`` (x forward, y left)."""
    R = rot2(-float(feet[2]))
    return {h: R @ (xy - np.asarray(feet[:2], float)) for h, xy in bars.items()}


def _within_reach(kind: Any, model: Any, hands: tuple[str, ...], feet: Any,
                  poses: Any) -> bool:
    """Whether every shelf pose of ``poses`` (planar, odometry frame) keeps each grasp frame
    within ``REACH_SLACK_M`` of where it is at that pose's own stance, seen from the
    mid-feet pose ``feet``, and the shelf's stance heading within ``REACH_SLACK_RAD`` of
    the feet's."""
    return _reach_use(kind, model, hands, feet, poses) <= 1.0


def _reach_refs(kind: Any, model: Any, hands: tuple[str, ...],
                poses: Any) -> list[tuple[float, dict[str, np.ndarray], dict[str, np.ndarray]]]:
    """What :func:`_reach_use` compares the feet with, per shelf pose of ``poses`` (none of
    it depends on the feet): the yaw of the pose's own stance (rad), the bars seen from
    that stance (feet frame, (2,) per hand, m) and the bars in the odometry frame."""
    from csgc.strategies.kinds import ObjectBelief

    refs = []
    for pose in poses:
        belief = ObjectBelief(*pose)
        own = kind.stance(model, belief, hands)
        bars = {h: T[:2, 3] for h, T in kind.grasp_frames(model, belief, hands).items()}
        refs.append((float(own[2]), _seen_from(own, bars), bars))
    return refs


def _reach_use(kind: Any, model: Any, hands: tuple[str, ...], feet: Any,
               poses: Any) -> float:
    """The largest share of the reach slack that the shelf poses ``poses`` use, seen from
    the mid-feet pose ``feet`` (1 on the boundary of :func:`_within_reach`): over the
    poses and the hands, the bar's :func:`_reach_excess` and the heading's offset over
    ``REACH_SLACK_RAD``."""
    return _reach_use_of(_reach_refs(kind, model, hands, poses), feet)


def _reach_use_of(refs: Any, feet: Any) -> float:
    """:func:`_reach_use` from the poses' :func:`_reach_refs`."""
    worst = 0.0
    for own_yaw, nominal, bars in refs:
        worst = max(worst, abs(math.remainder(own_yaw - float(feet[2]), math.tau))
                    / REACH_SLACK_RAD)
        seen = _seen_from(feet, bars)
        worst = max(worst, *(_reach_excess(seen[h] - nominal[h]) for h in bars))
    return worst


def _reach_excess(d: np.ndarray) -> float:
    """How far a bar's offset ``d`` (feet frame, (2,), m: x forward, y left) from where it
    is at the shelf's own stance uses the reach slack: 1 on the boundary, an ellipse of
    half-axes ``REACH_SLACK_M`` forward and sideways, ``REACH_NEAR_SLACK_M`` back toward
    the feet."""
    ax = REACH_SLACK_M if float(d[0]) >= 0.0 else REACH_NEAR_SLACK_M
    return math.hypot(float(d[0]) / ax, float(d[1]) / REACH_SLACK_M)


def _regrip_stance_for(kind: Any, model: Any, hands: tuple[str, ...],
                       poses: Any) -> tuple[float, float, float]:
    """Where a re-grip walks to (mid-feet pose, odometry frame) for the shelf poses
    ``poses`` (now, then after each planned step): the stance (:func:`_best_stance`) that
    keeps as many of the first ``REGRIP_LOOKAHEAD_STEPS + 1`` poses within reach as one
    can; for the first two when none does."""
    best = None
    for n in range(min(REGRIP_LOOKAHEAD_STEPS, len(poses) - 1), 0, -1):
        stance, use = _best_stance(kind, model, hands, poses[:n + 1])
        if use <= 1.0:
            return stance
        best = stance
    return best if best is not None else _stance_covering(kind, model, hands, poses[:1])


def _best_stance(kind: Any, model: Any, hands: tuple[str, ...],
                 poses: Any) -> tuple[tuple[float, float, float], float]:
    """The mid-feet pose that uses the least of the reach slack over ``poses``
    (:func:`_reach_use`), searched coarse to fine about the stance amid them
    (:func:`_stance_covering`, ``REGRIP_STANCE_SEARCH``): the most margin for where the
    walk really puts the feet. Returns the pose and its reach use."""
    centre = _stance_covering(kind, model, hands, poses)
    refs = _reach_refs(kind, model, hands, poses)
    best = (centre, _reach_use_of(refs, centre))
    grid = np.linspace(-1.0, 1.0, 5)
    for half_m, half_rad in REGRIP_STANCE_SEARCH:
        cx, cy, cyaw = best[0]
        for dx in grid * half_m:
            for dy in grid * half_m:
                for dyaw in grid * half_rad:
                    feet = (cx + dx, cy + dy, cyaw + dyaw)
                    use = _reach_use_of(refs, feet)
                    if use < best[1]:
                        best = (feet, use)
    return best


def _stance_covering(kind: Any, model: Any, hands: tuple[str, ...],
                     poses: Any) -> tuple[float, float, float]:
    """The stance (``kind.stance``) of the planar pose amid ``poses``: the position
    midway between the first and the last, the yaw midway between the smallest and the
    largest (a zig-zag's poses swing both ways about its heading)."""
    from csgc.strategies.kinds import ObjectBelief

    a, b = poses[0], poses[-1]
    yaws = [a[2] + math.remainder(p[2] - a[2], math.tau) for p in poses]
    mid = ObjectBelief(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]),
                       0.5 * (min(yaws) + max(yaws)))
    return kind.stance(model, mid, hands)


def relocalise_from_bars(ctx: Any, kind: Any) -> None:
    """After a grasp: the shelf is where the closed hands hold its bars (hand poses from
    the encoders and odometry, the bars in the jaws from the jaw encoders), not where the
    belief put it (dead reckoning through the odometry since the last hold); the
    remembered grasp (``memory.grasp``) is re-expressed on the re-located shelf."""
    from csgc.strategies import motion

    belief = ctx.beliefs[ctx.object_name]
    hands = tuple(ctx.memory.grasp)
    measured = {h: motion.measured_hand(ctx, h) for h in hands}
    offsets = {h: _bar_offset(ctx, h) for h in hands}
    bars = {h: measured[h][:3, :3] @ offsets[h] + measured[h][:3, 3] for h in hands}
    before = belief.as_list()
    moved, turned = kind.belief_from_bars(ctx.object, belief, bars)
    # measured now in the present odometry frame: no heading drift left to correct in it
    belief.heading_drift_rad = motion.heading_drift(ctx)
    T_ow = np.linalg.inv(belief.T_world_object())
    ctx.memory.grasp = {h: T_ow @ measured[h] for h in hands}
    ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name, by="grasped-bars",
             before=[round(v, 4) for v in before], belief=[round(v, 4) for v in belief.as_list()],
             moved_m=round(moved, 4), turned_deg=round(math.degrees(turned), 2),
             bar_in_hand_cm={h: [round(100 * float(v), 2) for v in offsets[h]] for h in hands})


def _corner_world(ctx: Any, T_object: np.ndarray, corner: int) -> np.ndarray:
    from csgc.strategies.geometry import bottom_corners

    c = bottom_corners(ctx.object)[corner]
    return (T_object @ np.array([c[0], c[1], 0.0, 1.0]))[:3]


def _tilt_axis_world(T_object: np.ndarray, step: Any) -> np.ndarray:
    u = np.array([step.tilt_axis_object[0], step.tilt_axis_object[1], 0.0])
    return T_object[:3, :3] @ u


@register_strategy
class Tilt(_RigidObjectPhase):
    name = "tilt"
    family = "pivot"
    description = "tilt the object onto an edge or a corner (OE face -> line/point)"
    serves = tuple(PhasePattern(k) for k in _TILT_TRANSITIONS)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("inclination", "operational_force")
    implemented = True

    def make_motion(self, ctx, mem):
        T0, step = mem["T_object"], mem["step"]
        mem["corner_world"] = _corner_world(ctx, T0, step.corner)
        return _ObjectMotion(T0, mem["corner_world"], _tilt_axis_world(T0, step),
                             math.radians(TILT_DEG), ctx.t, TILT_S)

    def finish(self, ctx):
        ctx.publish(pivot_inclination_deg=round(self.max_inclination, 2))
        return super().finish(ctx)


@register_strategy
class Pivot(_RigidObjectPhase):
    name = "pivot"
    family = "pivot"
    description = "rotate the tilted object about its edge/corner toward the objective pose"
    serves = tuple(PhasePattern(k) for k in _TILTED_STEADY)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("inclination", "operational_force")
    implemented = True

    def make_motion(self, ctx, mem):
        step = mem["step"]
        duration = max(0.6, 1.875 * abs(step.turn_rad) / TURN_RAD_PER_S)
        return _ObjectMotion(mem["T_object"], mem["corner_world"], np.array([0.0, 0.0, 1.0]),
                             step.turn_rad, ctx.t, duration)


@register_strategy
class PutDown(_RigidObjectPhase):
    name = "put-down"
    family = "pivot"
    description = "lower the tilted object back onto its face (OE line/point -> face)"
    serves = tuple(PhasePattern(k) for k in _PUT_DOWN_TRANSITIONS)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("inclination",)
    implemented = True

    servo_wait_s = PUT_DOWN_SERVO_WAIT_S

    def lift_correction_scale(self, ctx) -> float:
        """The lift correction fades out with the put-down (min-jerk, as the motion): kept,
        it held the landed 22 kg shelf's front up at 1.1 deg, and the re-location from the
        bars (which takes it for standing flat) put it 1.9 cm off (truth probe)."""
        from csgc.strategies.trajectory import min_jerk

        m = self.motion
        return 1.0 - min_jerk((ctx.t - m.t0) / m.duration)

    def make_motion(self, ctx, mem):
        T0, step = mem["T_object"], mem["step"]
        # the tilt axis is fixed by the tilt and turned with the object: T0 maps it right
        axis = _tilt_axis_world(T0, step)
        return _ObjectMotion(T0, mem["corner_world"], axis, -math.radians(TILT_DEG), ctx.t,
                             TILT_S)

    def finish(self, ctx):
        mem = self.mem
        mem["steps"] += 1
        mem["last_corner"] = mem["step"].corner
        return "done"
