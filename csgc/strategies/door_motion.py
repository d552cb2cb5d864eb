"""Door opening: the Motion Generator of push-pull's ``dbl-f-manip`` for a hinge objective.

The hand holds the knob (the grasp strategy closed it and stored the hand's pose in the
door frame, ``ctx.memory.grasp``). Opening is a loop over three stages:

``push``
    The hand's target moves along the knob's circle about the hinge (the door model of
    the task file): a reference angle ``theta_ref`` grows at ``ANGULAR_SPEED_RAD_S`` but
    never leads the measured angle by more than ``MAX_LEAD_RAD``, so a door that resists
    more only slows the motion down. The hand is under impedance (``HAND_STIFFNESS_N_M``
    on every axis, so a door whose real circle differs from the model's pulls the hand
    onto it); along the knob's tangent the reference force is the operational force
    (:class:`csgc.estimators.operational_force.OperationalForceEstimator`, after the
    paper's ref. [7]): it tracks the measured pushing force and rises while the knob is
    slower than desired, so the impedance does not give way to the door's friction and
    damping, whatever they are.
``walk``
    When the body is too far from the stance for the current angle (the door kind's
    :meth:`~csgc.strategies.kinds.door.DoorBehaviour.stance_at`), the push pauses (the
    hand target is held still in the world, the door with it) and the robot walks to the
    stance of an angle a little further on.
``settle``
    After a walk, a short pause before pushing again.

Manip. Info: the hinge angle is estimated from the measured hand (encoders + odometry)
and the door model (:meth:`DoorBehaviour.hinge_angle_from_hand`), never from the
simulator; it is written into ``ctx.beliefs[door].hinge_rad`` every tick. Transition
Condition: ``done`` once the hand, held still near the target, keeps the angle (mean
over ``DONE_HOLD_S``) within half the objective's tolerance; ``contact-lost`` when the fingers no longer read a grasp (the
release arc then re-grasps).

What the hand does to the door is measured about the hinge: the torque of the wrist
wrench (force and moment, the door's reaction turned round) about the believed hinge
axis, divided by the knob radius, is the operational force fed to the estimator. A hand
holding the knob drives the leaf with its force along the path *and* with the moment of
its wrist (its orientation target turns with the leaf): at 1 N m of hinge friction the
tangential force alone measured 0.3 N of the 1.5 N the door took, the rest was moment.

Published: ``hinge_deg`` (the estimated angle, deg, mean over the final hold),
``operational_force_n`` (the operational force reference, N, mean over the pushing),
``pushing_force_measured_n`` (the measured hinge torque over the knob radius, N, mean over
the pushing) and ``hinge_resistance_nm`` (the door's resistance torque while it turns,
N m, fitted with the leaf's inertia from the measured torque and angle by
:class:`csgc.estimators.hinge_resistance.HingeResistanceEstimator`; the simulator keeps
its truth under the same key).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from csgc.strategies.stages import Stages

ANGULAR_SPEED_RAD_S = math.radians(6.0)
"""Speed of the reference hinge angle (rad/s)."""
MAX_LEAD_RAD = math.radians(3.0)
"""The reference angle leads the measured one by at most this (rad)."""
HAND_STIFFNESS_N_M = 400.0
"""Hand impedance stiffness while holding the knob (N/m, every world axis)."""
PUSH_VIRTUAL_MASS_KG = 8.0
"""Virtual mass of that impedance while pushing and walking (kg)."""
HOLD_VIRTUAL_MASS_KG = 1.0
"""...and while the door is held at the target before the release (kg): light, so the
admittance damps the few-hertz ringing of the door's inertia against the stiff arm
servos (tens of newtons), which the release would otherwise throw into the door."""
MAX_PUSH_FORCE_N = 60.0
"""Bound of the operational force (N)."""
STANCE_TOLERANCE_M = 0.09
"""Walk when the mid-feet point is this far from the stance of the current angle (m)."""
STANCE_TOLERANCE_RAD = math.radians(10.0)
"""...or the heading this far from it (rad)."""
WALK_AHEAD_RAD = math.radians(3.0)
"""A walk goes to the stance of the measured angle plus this (rad)."""
SETTLE_S = 0.3
"""Pause after a walk before pushing again (s)."""
DONE_HOLD_S = 1.0
"""The hand is held still this long and the angle averaged over it before ``done`` (s)."""
HOLD_BEFORE_TARGET_RAD = math.radians(0.5)
"""The push stops and the hand is held once the angle is this close below the target."""
VELOCITY_TAU_S = 0.05
"""Low-pass time constant of the hand velocity from differentiated positions (s)."""
MAX_TOUCH_SHIFT_M = 0.15
"""The door frame is re-anchored on the grasped knob only if that moves it less (m)."""
LOST_GRASP_S = 0.2
"""The fingers must read "no grasp" this long before the contact counts as lost (s)."""


class HingeOpening:
    """Opens a door held by one hand to ``objective.hinge_deg`` (see the module docstring).

    ``enter(ctx)`` once when ``dbl-f-manip`` starts, then ``tick(ctx)`` every control tick
    until it returns ``"done"`` or ``"contact-lost"``.
    """

    def __init__(self) -> None:
        self.stage = Stages(("push", "walk", "settle", "hold"))

    def enter(self, ctx: Any) -> None:
        from csgc.estimators import GraspStateEstimator
        from csgc.strategies import motion
        from csgc.strategies.kinds import behaviour_for
        from csgc.strategies.kinds.capabilities import Hinged

        self.hand = motion.hands_of(ctx)[0]
        self.kind: Hinged = behaviour_for(ctx.object["kind"])
        self.model = ctx.object
        self.belief = ctx.beliefs[ctx.object_name]
        grasp = (ctx.memory.grasp or {})
        if self.hand not in grasp:
            raise RuntimeError("door opening entered without a grasp in ctx.memory.grasp")
        # The hand is on the knob now: that locates the door better than odometry did.
        # Its believed angle is kept and the door frame is moved (in the floor plane) so
        # that the model's knob is where the hand is.
        T_wh = motion.measured_hand(ctx, self.hand)
        knob = self.kind.knob_frame(self.model, self.belief, self.belief.hinge_rad)
        shift = (T_wh[:3, 3] - knob[:3, 3])[:2]
        if float(np.linalg.norm(shift)) <= MAX_TOUCH_SHIFT_M:
            self.belief.x += float(shift[0])
            self.belief.y += float(shift[1])
            ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name, by="knob-touch",
                     shift_m=[float(v) for v in shift])
        T_object_hand = np.linalg.inv(self.belief.T_world_object()) @ T_wh
        ctx.memory.grasp = {**grasp, self.hand: T_object_hand}
        # the hinge angle where the hand closed, and the hand in the leaf frame (fixed
        # while the grasp holds)
        self.hinge_at_grasp = self._measure(ctx)
        self.T_leaf_hand = np.linalg.inv(
            self.kind.T_object_leaf(self.model, self.hinge_at_grasp)) @ T_object_hand
        self.target = math.radians(float(ctx.objective.hinge_deg))
        self.tolerance = math.radians(float(ctx.objective.tolerance_deg))
        self.radius = self.kind.knob_radius(self.model)
        self.force = ctx.estimator("operational_force", initial_force_n=0.0, min_force_n=0.0,
                                   max_force_n=MAX_PUSH_FORCE_N)
        self.force.reset()
        self.grasp_check = GraspStateEstimator.for_hand(
            ctx.robot.grasp_references, self.hand, ctx.robot.hands[self.hand].joints)
        self._set_gains(ctx, PUSH_VIRTUAL_MASS_KG)
        motion.update_inputs(ctx, follow_hands=False)
        self.theta = self._measure(ctx)
        self.theta_ref = self.theta
        self._p_prev = motion.measured_hand(ctx, self.hand)[:3, 3].copy()
        self._t_prev = ctx.t
        self.velocity = np.zeros(3)
        self.stage.go("push", ctx.t)
        self._held: list[float] = []
        self._push_time = self._push_ref_sum = self._push_meas_sum = 0.0
        self.resistance = ctx.estimator("hinge_resistance")
        self.resistance.reset()
        self._lost_since: float | None = None
        self.walks = 0
        ctx.emit(ctx.t, "door_opening_started", task=ctx.task.name,
                 hinge_deg=math.degrees(self.theta), target_deg=math.degrees(self.target))

    def _set_gains(self, ctx: Any, virtual_mass_kg: float) -> None:
        from csgc.control.hand_impedance import ImpedanceGains
        from csgc.strategies import motion

        motion.update_inputs(ctx, hand_gains={self.hand: ImpedanceGains.uniform(
            HAND_STIFFNESS_N_M, damping_ratio=motion.HOLD_DAMPING_RATIO,
            virtual_mass_kg=virtual_mass_kg)})

    # ---------------------------------------------------------------- estimation
    def _measure(self, ctx: Any) -> float:
        from csgc.strategies import motion

        T_wh = motion.measured_hand(ctx, self.hand)
        theta = self.kind.hinge_angle_from_hand(self.model, self.belief, T_wh)
        self.belief.hinge_rad = theta
        return theta

    def _hinge_torque(self, ctx: Any) -> float:
        """Torque (N m) the hand applies to the leaf about the believed hinge axis,
        positive opening: from the wrist wrench (world) the door's reaction is turned
        round, force and moment, and taken about the hinge line."""
        from csgc.strategies import motion

        p_sensor, f_on_hand, n_on_hand = motion.hand_wrench_world(ctx, self.hand)
        hinge = self.kind.hinge_point(self.model, self.belief)
        r = p_sensor - hinge
        tz = -(r[0] * f_on_hand[1] - r[1] * f_on_hand[0]) - n_on_hand[2]
        return self.kind.opening_sign(self.model) * float(tz)

    def _hand_velocity(self, ctx: Any) -> np.ndarray:
        from csgc.strategies import motion

        p = motion.measured_hand(ctx, self.hand)[:3, 3]
        dt = ctx.t - self._t_prev
        if dt > 1e-9:
            raw = (p - self._p_prev) / dt
            a = min(1.0, dt / VELOCITY_TAU_S)
            self.velocity = self.velocity + a * (raw - self.velocity)
        self._p_prev, self._t_prev = p.copy(), ctx.t
        return self.velocity

    def _hand_goal(self, ctx: Any, theta: float) -> np.ndarray:
        """World pose for the hand that turns the leaf to ``theta`` from where it is.

        Position: the measured hand turned about the (believed) hinge axis by ``theta``
        minus the measured angle, so the target stays on the circle the knob really
        follows (a believed hinge a few centimetres off would otherwise press the hand
        radially against the door, more and more as the door opens). Orientation: the
        model's at ``theta``.
        """
        from csgc.strategies import motion

        T_model = (self.belief.T_world_object() @ self.kind.T_object_leaf(self.model, theta)
                   @ self.T_leaf_hand)
        hinge = self.kind.hinge_point(self.model, self.belief)
        p = motion.measured_hand(ctx, self.hand)[:3, 3]
        turn = self.kind.opening_sign(self.model) * (theta - self.theta)
        c, s = math.cos(turn), math.sin(turn)
        r = p[:2] - hinge[:2]
        goal = T_model.copy()
        goal[:2, 3] = hinge[:2] + np.array([c * r[0] - s * r[1], s * r[0] + c * r[1]])
        goal[2, 3] = T_model[2, 3]
        return goal

    # ---------------------------------------------------------------- tick
    def tick(self, ctx: Any) -> str | None:
        from csgc.strategies import motion

        self.theta = theta = self._measure(ctx)
        v = self._hand_velocity(ctx)
        if self._grasp_lost(ctx):
            ctx.memory.release_reason = "contact-lost"
            ctx.emit(ctx.t, "door_grasp_lost", task=ctx.task.name, hinge_deg=math.degrees(theta))
            return "contact-lost"
        tangent = self.kind.knob_tangent(self.model, self.belief, theta)
        remaining = self.target - theta
        pushing = self.stage.is_("push") and remaining > 0.0
        desired_speed = ANGULAR_SPEED_RAD_S * self.radius if pushing else 0.0
        torque = self._hinge_torque(ctx)
        self.force.update(ctx.t, (torque / self.radius) * tangent, tangent, v, desired_speed)
        push_n = self.force.reference_force_n
        motion.update_inputs(ctx, hand_forces_ref={self.hand: -push_n * tangent})
        dt = ctx.port.dt
        if pushing:
            self._push_time += dt
            self._push_ref_sum += push_n * dt
            self._push_meas_sum += self.force.measured_force_n * dt
        self.resistance.update(ctx.t, theta, torque)

        if self.stage.is_("walk"):
            if ctx.port.walking or self.stage.elapsed(ctx.t) < 0.05:
                return None
            self.stage.go("settle", ctx.t)
            return None
        if self.stage.is_("settle"):
            if self.stage.elapsed(ctx.t) >= SETTLE_S:
                # the walk may have twisted the real heading away from the odometry's
                change = motion.relocalise_by_heading(ctx, self.belief)
                self.theta = theta = self._measure(ctx)
                ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name,
                         heading_change_deg=math.degrees(change), hinge_deg=math.degrees(theta))
                self.stage.go("push", ctx.t)
                self.theta_ref = theta
            return None

        if self._needs_walk(ctx, theta):
            goal = min(theta + WALK_AHEAD_RAD, self.target)
            stance = self.kind.stance_at(self.model, self.belief, (self.hand,), goal)
            # the hand holds the leaf where it is while the feet move: a fixed world target
            # (the measured hand is no reference while walking: odometry shakes it)
            motion.set_hand_targets(ctx, {self.hand: self._hand_goal(ctx, theta)})
            motion.walk_to(ctx, stance)
            self.walks += 1
            ctx.emit(ctx.t, "walk_planned", task=ctx.task.name, target=list(stance),
                     hinge_deg=math.degrees(theta))
            self.stage.go("walk", ctx.t)
            return None

        if self.stage.is_("hold"):
            return self._hold(ctx, theta)
        dt = ctx.port.dt
        step = ANGULAR_SPEED_RAD_S * dt
        self.theta_ref = min(self.theta_ref + step, theta + MAX_LEAD_RAD, self.target)
        motion.set_hand_targets(ctx, {self.hand: self._hand_goal(ctx, self.theta_ref)})
        if remaining < HOLD_BEFORE_TARGET_RAD:
            # close enough: stop steering on the measurement and hold the hand still
            motion.set_hand_targets(ctx, {self.hand: self._hand_goal(ctx, theta)})
            self._set_gains(ctx, HOLD_VIRTUAL_MASS_KG)
            self.stage.go("hold", ctx.t)
            self._held = []
        return None

    def _hold(self, ctx: Any, theta: float) -> str | None:
        """Hand held still: ``done`` if the angle, averaged over ``DONE_HOLD_S``, is within
        half the tolerance; else back to pushing (or pulling) towards the target."""
        self._held.append(theta)
        if self.stage.elapsed(ctx.t) < DONE_HOLD_S:
            return None
        mean = float(np.mean(self._held))
        if abs(self.target - mean) >= self.tolerance / 2.0:
            self._set_gains(ctx, PUSH_VIRTUAL_MASS_KG)
            self.stage.go("push", ctx.t)
            self.theta_ref = theta
            return None
        T = max(self._push_time, 1e-9)
        ctx.publish(hinge_deg=math.degrees(mean),
                    operational_force_n=self._push_ref_sum / T,
                    pushing_force_measured_n=self._push_meas_sum / T,
                    **{k: v for k, v in self.resistance.estimate().items() if k != "moving_s"})
        ctx.emit(ctx.t, "door_opened", task=ctx.task.name, hinge_deg=math.degrees(mean),
                 walks=self.walks)
        return "done"

    def _needs_walk(self, ctx: Any, theta: float) -> bool:
        """True when the body is too far from the stance of angle ``theta``."""
        from csgc.strategies import motion

        here = motion.mid_feet_pose(ctx)
        stance = self.kind.stance_at(self.model, self.belief, (self.hand,), theta)
        far = math.hypot(stance[0] - here[0], stance[1] - here[1]) > STANCE_TOLERANCE_M
        turned = abs(math.remainder(stance[2] - here[2], math.tau)) > STANCE_TOLERANCE_RAD
        if not (far or turned) or self.target - theta <= math.radians(2.0):
            return False
        # ...and the walk would move it (right after a walk the body stands ahead of the
        # stance of the angle the door is at, at the stance of a larger one)
        ahead = self.kind.stance_at(self.model, self.belief, (self.hand,),
                                    min(theta + WALK_AHEAD_RAD, self.target))
        return (math.hypot(ahead[0] - here[0], ahead[1] - here[1]) > STANCE_TOLERANCE_M / 2
                or abs(math.remainder(ahead[2] - here[2], math.tau)) > STANCE_TOLERANCE_RAD / 2)

    def _grasp_lost(self, ctx: Any) -> bool:
        self.grasp_check.update(ctx.t, np.asarray(ctx.frame.hand_q[self.hand], dtype=float))
        if self.grasp_check.estimate()["grasp_state"] == "success":
            self._lost_since = None
            return False
        if self._lost_since is None:
            self._lost_since = ctx.t
        return ctx.t - self._lost_since >= LOST_GRASP_S

