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
down). Between steps (``dbl-f-manip``) the robot re-grips to re-place its feet in
front of the object (:meth:`PivotCheck._regrip`: open, hands off and down, walk, hands
back on the bars, close, grasp checked by the finger encoders; the shelf's belief is
turned with the IMU's heading drift while the hands are off, :meth:`PivotCheck._follow_heading`). After every grasp and
step the belief is re-located from where the closed hands hold the bars
(:func:`relocalise_from_bars`), and the world objective is followed in the odometry
frame through the IMU's heading drift (:func:`track_objective`). The step (which corner, how far to turn) comes from the object kind's planner
(:meth:`csgc.strategies.kinds.shelf.ShelfBehaviour.plan_pivot_step`).

Frames: the controller's world (odometry) frame, z up; metres, radians, seconds.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy

_TILTED_STEADY = ("dbl-l-manip", "dbl-p-manip")
_TILT_TRANSITIONS = ("dbl-f->dbl-l", "dbl-f->dbl-p", "dbl-l->dbl-l", "dbl-l->dbl-p",
                     "dbl-p->dbl-l")
_PUT_DOWN_TRANSITIONS = ("dbl-l->dbl-f", "dbl-p->dbl-f")

TILT_DEG = 3.5
"""Tilt of a pivoting step (deg): small, the shelf must never be near falling over."""
TILT_S = 1.2
"""Duration of the tilt and of the put-down (s)."""
TURN_RAD_PER_S = math.radians(8.0)
"""Mean turning rate about the corner (rad/s)."""
SETTLE_S = 0.3
"""Hold after each motion before the phase reports (s)."""
STANCE_TOLERANCE_M = 0.04
STANCE_TOLERANCE_RAD = math.radians(5.0)
"""Between steps the robot re-grips to a new stance only when the shelf's stance is this
far from where it stands (a re-grip costs ~15 s; the hands reach the bars from 2-4 cm
off, measured)."""
MIN_IMPROVEMENT = 0.3
"""Inside the tolerances, more steps are taken only if one or two steps toward the goal
can cut the error (position + turn_weight * yaw) by this fraction: the steps are coarse
(3-8 deg) and the belief lives in the odometry, which is a couple of centimetres off."""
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
REGRIP_INWARD_STEP_M = 0.01
"""Each re-closing comes in this much further inwards (m)."""
"""Re-closings after a failed one (each backs off and comes in again, the force that stops
the correction raised by REGRIP_STOP_FORCE_N each time) before ``contact-lost``."""
CONVERGED_FRACTION = 0.6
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
                not self.motion.done(ctx.t - OBJECT_SERVO_WAIT_S):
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
        stance = self.kind.stance(ctx.object, belief, motion.hands_of(ctx))
        here = motion.mid_feet_pose(ctx)
        far = math.hypot(stance[0] - here[0], stance[1] - here[1]) > STANCE_TOLERANCE_M
        turned = abs(math.remainder(stance[2] - here[2], math.tau)) > STANCE_TOLERANCE_RAD
        if far or turned:
            # the feet re-place with the grip loosened (see REGRIP_OPEN_S)
            self.stance = stance
            # where the closed hands hold the bars now: they come back there to re-close
            # (the shelf stands still meanwhile), not onto the grasp frames of the belief,
            # which misplaces the bars in the jaws by the grasp's own offset (a jaw then
            # met the side panel: fail2, measured)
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
        ctx.publish(object_pose=[round(pose[0], 4), round(pose[1], 4),
                                 round(math.degrees(pose[2]), 2)],
                    pose_error_m=round(err_m, 4), pose_error_deg=round(math.degrees(err_rad), 2),
                    pivot_steps=self.mem["steps"])
        tol_m = float(ctx.objective.tolerance_m)
        tol_rad = math.radians(float(ctx.objective.tolerance_deg))
        self.converged = False
        if err_m <= CONVERGED_FRACTION * tol_m and err_rad <= CONVERGED_FRACTION * tol_rad:
            self.converged = True
        elif err_m <= tol_m and err_rad <= tol_rad:
            # inside the tolerances: done unless one or two more steps toward the goal
            # itself can still cut the error (a run at seed 0 stopped at 9.5 cm / 4.1 deg
            # of its 10 cm because the path-following next step could not, and the
            # shelf was 12.8 cm off in truth)
            w = float(self.kind.turn_weight_m)
            best = self.kind.best_cost_toward(ctx.object, pose, goal)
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
        step = self.kind.plan_pivot_step(ctx.object, (belief.x, belief.y, belief.yaw),
                                         self.mem["path"], self.mem["last_corner"])
        self.mem["step"] = step
        ctx.emit(ctx.t, "pivot_step", task=ctx.task.name, corner=step.corner,
                 turn_deg=round(math.degrees(step.turn_rad), 2),
                 pose_after=[round(v, 4) for v in step.pose_after])
        return "done" if self.first else "not-converged"


    def _to(self, ctx, stage: str) -> None:
        ctx.emit(ctx.t, "regrip_stage", task=ctx.task.name, stage=stage,
                 after_s=round(ctx.t - self.t_stage, 3))
        self.stage, self.t_stage = stage, ctx.t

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
            self.hand_motion.move(ctx, self.back_poses, speed_mps=0.15, min_s=REGRIP_MOVE_S)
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
                                  speed_mps=0.35, min_s=REGRIP_MOVE_S)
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
                belief = ctx.beliefs[ctx.object_name]
                self.stance = self.kind.stance(ctx.object, belief, hands)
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
            self.hand_motion.move(ctx, self.back_poses, speed_mps=0.3)
            self._to(ctx, "reach")
            return None
        if self.stage == "reach":
            self.hand_motion.tick(ctx)
            if not self.hand_motion.done(ctx):
                return None
            motion.zero_wrists(ctx, hands)  # off the bars, still: before this grasp too
            self.hand_motion.move(ctx, self.hold_poses, speed_mps=0.08, min_s=REGRIP_MOVE_S)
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
