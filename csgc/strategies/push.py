"""Push-pull strategies (``dbl-f-manip`` of push-pull: graspless planar motion).

Motion Generator: follow the Objective Motion (relative move, target pose, velocity with
a stop condition, hinge angle) with the hands under impedance; the footsteps follow the
hands. Manip. Info: resistance force and moment (cart), operational force (door),
inclination (shelf), joint overload (:mod:`csgc.strategies.overload_watch`). Transition
Condition: ``done`` when the objective converged, ``tumbling`` when the inclination
detector fires, ``joint-overload`` when an arm joint's torque stays near its limit and a
next primitive exists, ``contact-lost`` when a hand loses its contact (the err state).

How :class:`PushPull` moves a rolling/sliding object (paper Sec. IV-B, VI, ref [12]):

1. the object's planar motion is planned as a function of time
   (:class:`csgc.strategies.push_path.ObjectPath`): a short hold, for kinds that ask for
   it an identification wiggle about the object's turning axis (the cart: its Coulomb
   turning resistance shows only while it turns), then the objective (straight travel
   to the goal pose, or the commanded velocity ramped in and out);
2. every tick the hands' targets are the planned object pose composed with the hands'
   poses in the object frame at the phase start, so the hands carry the object along
   the plan; the hand impedance gets the push force the estimator found as its
   reference force (so the hands do not sag back by force / stiffness, and yield when
   the object meets something unexpected: the paper's cart hitting the door);
3. the walk is planned from the same path (:func:`push_path.footsteps_following`):
   each foot lands beside the stance (the mid-feet pose kept in the object frame) that
   the path reaches then; the footstep modifier (``follow_hands``) shifts the coming
   steps when the hands yield;
4. Manip. Info: the wrist wrenches (on the object, world) feed two resistance
   estimators: the force one (task estimator ``resistance``) with every sample (for a
   wheeled kind, ``rolls_along_x``, against the wheels' odometry: the motion of the
   turning axis along the object's forward axis), and a turning one (kept in
   ``ctx.memory.turning_estimator``, the kind's ``moment_model``, moment about the
   kind's ``turning_axis_world``) only while the plan turns the object (the
   identification wiggle, a planned heading change): pushed straight, the small heading
   wobble of the gait comes with the forward push's own moment, not the turning
   resistance (fed with those samples, the moment came out 0.57 N m for a 0.8 N m truth
   with a 15 N resistance force, 1.07 N m with 4 N). The inclination estimator gets the
   hands' rotation since the phase start; the object belief follows the measured hands;
5. a fixed obstacle (paper Sec. V-C (b-1)): when the push is blocked (the wrist forces
   well above the resistance, the belief not advancing), the robot stops, estimates the
   contact point and re-plans the Objective Motion around it to the same goal, in this
   phase (:mod:`csgc.strategies.push_obstacle`).

A door (``objective.hinge_deg``) is opened by :class:`csgc.strategies.door_motion.HingeOpening`,
to which :class:`PushPull` delegates.
"""

from __future__ import annotations

import math

import numpy as np

from csgc.strategies.base import ManipulationStrategy, PhasePattern, StrategyNotImplemented
from csgc.strategies.kinds.base import DEFAULT_TUMBLING_THRESHOLD_DEG  # noqa: F401
from csgc.strategies.push_obstacle import BlockedPushRecovery
from csgc.strategies.push_estimation import (  # noqa: F401  (also imported from here)
    PushEstimation,
    PLANNED_TURN_MIN_RAD_S,
    PUBLISH_PERIOD_S,
    FORCE_VANISH_FRACTION,
    FORCE_VANISH_PERSIST_S,
    FORCE_REF_CUTOFF_HZ,
    CONTACT_WATCH_AFTER_S,
)
from csgc.strategies.registry import register_strategy

HOLD_BEFORE_S = 0.3
"""Hold at the phase start before moving (s)."""
SETTLE_AFTER_S = 0.6
"""Hold after the plan ends before judging convergence (s)."""
RAMP_S = 1.0
"""Speed ramps of the travel (s)."""
DEFAULT_SPEED_MPS = 0.1
DEFAULT_TURN_RATE_RAD_S = math.radians(10.0)
FOOT_LEAD_S = 0.4
"""A foot lands where the stance will be this long after the landing (s)."""
MAX_CORRECTIONS = 3
DISTANCE_CHORD_M = 0.02
"""The travelled distance (velocity objectives) sums chords at least this long (m)."""
CONTACT_LOST_PERSIST_S = 0.2
"""A hand's fingers must read a non-success posture this long for ``contact-lost`` (s)."""


def _hinge_opening():
    """The door's hinge-opening behaviour (another family member's module), imported lazily."""
    try:
        from csgc.strategies.door_motion import HingeOpening
    except ModuleNotFoundError as exc:
        if exc.name != "csgc.strategies.door_motion":
            raise
        raise StrategyNotImplemented(
            "push-pull with a 'hinge_deg' objective delegates to "
            "csgc.strategies.door_motion.HingeOpening, which is not available yet "
            "(csgc/strategies/door_motion.py is missing)") from exc
    return HingeOpening()


@register_strategy
class PushPull(PushEstimation, BlockedPushRecovery, ManipulationStrategy):
    name = "push-pull"
    family = "push"
    description = "move the object along its objective under hand impedance; footsteps follow"
    serves = (PhasePattern("dbl-f-manip", primitive="push-pull"),)
    outcomes = frozenset({"done", "tumbling", "contact-lost", "joint-overload"})
    estimators = ("resistance", "operational_force", "hinge_resistance", "inclination",
                  "joint_overload")
    implemented = True

    # ------------------------------------------------------------------ enter
    def enter(self, ctx) -> None:
        from csgc.estimators import GraspStateEstimator
        from csgc.strategies import motion

        self.hands = motion.hands_of(ctx)
        self.classifiers = {
            h: GraspStateEstimator.for_hand(ctx.robot.grasp_references, h,
                                            ctx.robot.hands[h].joints) for h in self.hands}
        self._not_success_since: dict[str, float | None] = {h: None for h in self.hands}
        self.delegate = None
        if ctx.objective.kind == "hinge_deg":
            self.delegate = _hinge_opening()
            self.delegate.enter(ctx)
            return
        if ctx.objective.kind not in ("move_by", "pose", "velocity"):
            raise StrategyNotImplemented(
                f"push-pull cannot follow a '{ctx.objective.kind}' objective; "
                "known: move_by, pose, velocity, hinge_deg")
        if ctx.memory.grasp is None:
            raise RuntimeError("push-pull entered without a grasp (memory.grasp is unset)")
        self._enter_motion(ctx)
        self._enter_estimators(ctx)
        from csgc.strategies.overload_watch import OverloadWatch

        self.overload = OverloadWatch.start(ctx)
        self._enter_obstacle_watch(ctx)

    def _enter_motion(self, ctx) -> None:
        from csgc.strategies import motion
        from csgc.strategies.kinds import behaviour_for
        from csgc.strategies.push_path import ObjectPath, T_planar

        self.kind = behaviour_for(ctx.object["kind"])
        if self.kind.relocalise_on_grasp:
            # the object is where the closed hands hold its handles (the shelf's bars)
            from csgc.strategies.pivot import relocalise_from_bars

            relocalise_from_bars(ctx, self.kind)
        belief = ctx.beliefs[ctx.object_name]
        self.start_pose = np.array([belief.x, belief.y, belief.yaw])
        T_wo = T_planar(self.start_pose)
        T_ow = np.linalg.inv(T_wo)
        targets = ctx.port.inputs.hand_targets or {}
        self.T_object_hand = {}
        for h in self.hands:
            ht = targets.get(h)
            T_h = ht.T if (ht is not None and ht.frame == "world") else motion.reference_hand(ctx, h)
            self.T_object_hand[h] = T_ow @ np.asarray(T_h, dtype=float)
        self.T_object_mid = T_ow @ T_planar(motion.mid_feet_pose(ctx))
        obj = ctx.objective
        self.speed = float(obj.speed_mps or DEFAULT_SPEED_MPS)
        self.tol_m = float(obj.tolerance_m)
        self.tol_rad = math.radians(float(obj.tolerance_deg))
        self.path = ObjectPath(ctx.t, tuple(self.start_pose)).hold(HOLD_BEFORE_S)
        amp = math.radians(float(self.kind.identification_yaw_deg))
        if amp > 0 and not ctx.memory.turning_identified:
            self.path.wiggle(amp, float(self.kind.identification_s))
            self.path.hold(0.3)
        self.goal = self._goal(ctx)
        self.world_heading_drift_rad = 0.0
        """IMU heading drift (rad) a world-frame velocity objective was turned by."""
        self._add_objective_motion(ctx)
        self.corrections = 0
        self.distance_m = 0.0
        self._last_belief_xy = self.start_pose[:2].copy()
        motion.hold_grounded_object(ctx, self.hands)
        motion.update_inputs(ctx, follow_hands=True)
        self._schedule_walk(ctx)
        ctx.emit(ctx.t, "push_planned", task=ctx.task.name, start=self.start_pose.tolist(),
                 heading_drift_deg=math.degrees(self.world_heading_drift_rad),
                 goal=None if self.goal is None else self.goal.tolist(),
                 t_end=self.path.t_end,
                 segments=[(s.kind, s.t_start, s.t_end) for s in self.path.segments])

    def _goal(self, ctx) -> np.ndarray | None:
        """The objective's goal pose (x, y, yaw) of the object, or None (velocity).

        ``move_by`` is relative to where the object was when the task's first push
        started (remembered in ``ctx.memory.push_origin``): a push resumed after a
        recovery (contact lost, re-grasp) goes on to the same goal, not a full move
        further.
        """
        obj = ctx.objective
        omap = ctx.odometry_map
        if ctx.memory.push_origin is None:
            # kept in the world frame: the odometry frame turns from the world when the
            # soles twist (a one-armed push of a heavy cart turned the robot 4.8 deg
            # before the switch to both arms; the goal kept in odometry coordinates then
            # lay 9 cm and 5 deg off in the world)
            start = tuple(float(v) for v in self.start_pose)
            ctx.memory.push_origin = start if omap is None else omap.to_world(*start)
        x0, y0, yaw0 = (ctx.memory.push_origin if omap is None
                        else omap.to_odometry(*ctx.memory.push_origin))
        if obj.kind == "pose":
            # a world pose, where the odometry frame has it now (the heading drift)
            pose = (float(obj.pose.xyz[0]), float(obj.pose.xyz[1]), math.radians(obj.pose.yaw_deg))
            return np.array(pose if omap is None else omap.to_odometry(*pose))
        if obj.kind == "move_by":
            dx, dy = float(obj.move_by.xyz[0]), float(obj.move_by.xyz[1])
            # the move's axes in the odometry frame: the object's, or the world's turned
            # by the heading drift
            turn = yaw0 if obj.move_by.frame == "object" else (0.0 if omap is None else omap.yaw)
            c, s = math.cos(turn), math.sin(turn)
            dx, dy = c * dx - s * dy, s * dx + c * dy
            return np.array([x0 + dx, y0 + dy, yaw0 + math.radians(obj.move_by.yaw_deg)])
        return None

    def _add_objective_motion(self, ctx) -> None:
        from csgc.strategies.push_path import travel_duration

        tm = ctx.port.config.timing
        period = tm.single_support_s + tm.double_support_s
        # the walk needs start_delay + start_shift before its first step
        lead_in = tm.start_delay_s + tm.start_shift_s
        t_walk_earliest = ctx.t + 0.05
        if self.path.t_end - lead_in < t_walk_earliest:
            self.path.hold(t_walk_earliest + lead_in - self.path.t_end)
        self.t_travel = self.path.t_end
        obj = ctx.objective
        if self.goal is not None:
            T = travel_duration(self.path.end, self.goal, self.speed, DEFAULT_TURN_RATE_RAD_S,
                                ctx.port.config.limits, period, RAMP_S)
            self.path.travel(tuple(self.goal), T, RAMP_S)
        else:
            v = obj.velocity
            speed = math.hypot(v.vx_mps, v.vy_mps)
            if v.after_s is not None:
                T = max(2 * RAMP_S, float(v.after_s) - (self.t_travel - ctx.t))
            else:
                T = float(v.distance_m) / max(speed, 1e-6) + RAMP_S
            vx, vy = float(v.vx_mps), float(v.vy_mps)
            if v.frame == "world":
                # the world's axes in the odometry frame the path lives in: turned by the
                # odometry's turn from the world (ctx.odometry_map; without it, the
                # IMU-measured heading drift), so the object goes along the world's
                # direction, not the drifted odometry's
                from csgc.strategies import motion

                omap = ctx.odometry_map
                self.world_heading_drift_rad = (motion.heading_drift(ctx) if omap is None
                                                else -omap.yaw)
                c, s = math.cos(self.world_heading_drift_rad), math.sin(self.world_heading_drift_rad)
                vx, vy = c * vx + s * vy, -s * vx + c * vy
            self.path.drive((vx, vy), math.radians(v.wz_dps), v.frame, T, RAMP_S)
        self.t_walk = self.t_travel - lead_in
        self.walk_sent = False

    def _schedule_walk(self, ctx) -> None:
        """Send the walk now if it is time (the controller starts it at its next tick)."""
        if self.walk_sent or ctx.t < self.t_walk - 1e-9:
            return
        from csgc.control.inputs import WalkCommand
        from csgc.strategies import motion
        from csgc.strategies.push_path import footsteps_following

        port = ctx.port
        self.walk_sent = True
        if port.walking:
            ctx.emit(ctx.t, "push_walk_skipped", task=ctx.task.name, reason="still walking")
            return
        steps = footsteps_following(self.path, self.T_object_mid, port.placed_feet(),
                                    ctx.t + port.dt, port.config.timing,
                                    port.config.limits.foot_spacing_m, FOOT_LEAD_S)
        if steps:
            motion.update_inputs(ctx, walk=WalkCommand(footsteps=tuple(steps)))
        ctx.emit(ctx.t, "walk_planned", task=ctx.task.name, n_steps=len(steps),
                 target=None if not steps else [steps[-1].x, steps[-1].y, steps[-1].yaw])

    # ------------------------------------------------------------------ tick
    def tick(self, ctx) -> str | None:
        if self.delegate is not None:  # the door's motion watches its own grasp
            return self.delegate.tick(ctx)
        lost = self._check_contact(ctx)
        self._update_belief(ctx)
        if self.kind.tracks_objective_heading:
            # a later primitive (the shelf's pivot) goes on to the same world pose: the
            # heading drift of this walk is followed while it happens
            from csgc.strategies.pivot import track_objective

            track_objective(ctx)
        self._update_estimators(ctx)
        if lost:
            ctx.port.stop_walk()  # the footsteps followed the object: it no longer follows
            self._publish(ctx)
            return lost
        if self.can_tumble and self.inclination.tumbling:
            ctx.port.stop_walk()  # the footsteps followed the object's planned path
            ctx.memory.release_reason = "tumbling"
            ctx.publish(inclination_deg=self.inclination.inclination_deg,
                        tumbling_time_s=self.inclination.estimate()["tumbling_time_s"])
            self._publish(ctx)
            return "tumbling"
        if self.overload is not None and self.overload.tick(ctx):
            ctx.port.stop_walk()  # the footsteps followed the object's planned path
            self._publish(ctx)
            return "joint-overload"
        self._watch_blocked(ctx)  # a fixed obstacle: stop, locate it, re-plan around it
        self._advance_detour(ctx)
        self._schedule_walk(ctx)
        self._command_hands(ctx)
        if self._check_force_vanished(ctx):
            ctx.port.stop_walk()
            ctx.memory.release_reason = "contact-lost"
            self._publish(ctx)
            return "contact-lost"
        if ctx.t >= self._next_publish:
            self._publish(ctx, periodic=True)
        return self._transition(ctx)

    def _check_contact(self, ctx) -> str | None:
        """``contact-lost`` when a hand's fingers leave the success posture (encoders)."""
        for h, est in self.classifiers.items():
            label, _ = est.classify(np.asarray(ctx.frame.hand_q[h], dtype=float))
            if label == est.success_label:
                self._not_success_since[h] = None
                continue
            if self._not_success_since[h] is None:
                self._not_success_since[h] = ctx.t
            if ctx.t - self._not_success_since[h] >= CONTACT_LOST_PERSIST_S:
                ctx.memory.release_reason = "contact-lost"
                ctx.emit(ctx.t, "contact_lost", task=ctx.task.name, hand=h, fingers=label)
                return "contact-lost"
        return None

    def _update_belief(self, ctx) -> None:
        from csgc.strategies import motion

        belief = ctx.beliefs[ctx.object_name]
        measured = {h: motion.measured_hand(ctx, h) for h in self.hands}
        self.kind.belief_from_hands(ctx.object, belief, measured, ctx.memory.grasp)
        # travelled distance as a chain of >= 2 cm chords (the hands' jitter would add up)
        xy = np.array([belief.x, belief.y])
        step = float(np.linalg.norm(xy - self._last_belief_xy))
        if step >= DISTANCE_CHORD_M:
            self.distance_m += step
            self._last_belief_xy = xy

    def _command_hands(self, ctx) -> None:
        from csgc.strategies import motion
        from csgc.strategies.push_path import T_planar

        T_wo = T_planar(self.path.pose_at(ctx.t))
        motion.set_hand_targets(ctx, {h: T_wo @ self.T_object_hand[h] for h in self.hands})
        d = self.path.direction_at(ctx.t)
        scale = self.path.speed_scale_at(ctx.t)
        share = self.push_force_n * scale / len(self.hands)
        # the force the object applies ON each hand while it is pushed along d
        f_ref = np.array([-share * d[0], -share * d[1], 0.0])
        motion.update_inputs(ctx, hand_forces_ref={h: f_ref.copy() for h in self.hands})

    def _errors(self, ctx) -> tuple[float, float]:
        belief = ctx.beliefs[ctx.object_name]
        target = self.goal if self.goal is not None else self.path.end
        e = target - np.array([belief.x, belief.y, belief.yaw])
        return float(np.linalg.norm(e[:2])), abs(math.remainder(float(e[2]), math.tau))

    def _transition(self, ctx) -> str | None:
        if ctx.t < self.path.t_end + SETTLE_AFTER_S or ctx.port.walking or self.detour_pending:
            return None
        obj = ctx.objective
        err_m, err_rad = self._errors(ctx)
        if obj.kind == "velocity":
            v = obj.velocity
            reached = (v.after_s is not None or self.distance_m >= float(v.distance_m) - self.tol_m)
        else:
            reached = err_m <= self.tol_m and err_rad <= self.tol_rad
        if reached:
            self._publish(ctx)
            if self.overload is not None:
                self.overload.publish(ctx)
            belief = ctx.beliefs[ctx.object_name]
            ctx.emit(ctx.t, "push_converged", task=ctx.task.name, error_m=err_m,
                     error_deg=math.degrees(err_rad), distance_m=self.distance_m,
                     belief=belief.as_list(), corrections=self.corrections,
                     unexpected_contacts=ctx.memory.unexpected_contacts,
                     max_excess_without_contact_n=self.contact_watch.max_excess_n,
                     replans=self.replans,
                     blocked_max_excess_ratio_moving=self.blocked.max_excess_ratio_moving,
                     blocked_min_advance_ratio_forced=(
                         None if not math.isfinite(self.blocked.min_advance_ratio_forced)
                         else self.blocked.min_advance_ratio_forced))
            return "done"
        if self.corrections < MAX_CORRECTIONS:
            self._correct(ctx)
        return None

    def _correct(self, ctx) -> None:
        """Extend the plan by the remaining error (what the hands' compliance and the
        tracking left), walking again if the stance has to move."""
        self.corrections += 1
        belief = ctx.beliefs[ctx.object_name]
        here = np.array([belief.x, belief.y, belief.yaw])
        if self.goal is not None:
            target = self.goal
        else:  # velocity with a distance: continue along the last direction
            v = ctx.objective.velocity
            d = self.path.direction_at(self.path.t_end - RAMP_S)
            remaining = max(0.0, float(v.distance_m) - self.distance_m)
            target = here + np.array([*(remaining * d), 0.0])
        err = target - here
        err[2] = math.remainder(float(err[2]), math.tau)
        new_goal = self.path.end + err
        dist = float(np.linalg.norm(err[:2]))
        T = max(1.5, dist / self.speed + RAMP_S, abs(err[2]) / DEFAULT_TURN_RATE_RAD_S + RAMP_S)
        tm = ctx.port.config.timing
        lead_in = tm.start_delay_s + tm.start_shift_s
        self.path.hold(lead_in + 0.05 if dist > 0.05 else 0.05)
        self.path.travel(tuple(new_goal), T, min(RAMP_S, T / 3))
        self.t_walk = self.path.segments[-1].t_start - lead_in
        self.walk_sent = dist <= 0.05  # small: by the arms alone
        ctx.emit(ctx.t, "push_correction", task=ctx.task.name, error=err.tolist(),
                 walk=not self.walk_sent, t_end=self.path.t_end)

