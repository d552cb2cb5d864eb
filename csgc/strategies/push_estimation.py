"""The push-pull's Manip. Info: the resistance estimators and their identification
turns, the inclination (tumbling) detector, the unexpected-contact watch, the measured
push and its vanishing, and what is published (a mixin of
:class:`csgc.strategies.push.PushPull`, whose state it uses).

Frames: the controller's world (odometry) frame, z up; metres, radians, newtons.
"""

from __future__ import annotations

import math

import numpy as np

PLANNED_TURN_MIN_RAD_S = math.radians(3.0)
"""A planned heading change counts as a turn for the moment estimate above this rate (rad/s)."""
PUBLISH_PERIOD_S = 1.0
FORCE_VANISH_FRACTION = 0.15
FORCE_VANISH_PERSIST_S = 1.0
FORCE_REF_CUTOFF_HZ = 0.5
"""Low-pass of the estimated push force before it becomes the hands' reference (Hz)."""
CONTACT_WATCH_AFTER_S = 1.5
"""The unexpected-contact watch starts this long into the cruise (s): the hands' force
settles after the speed ramp (measured: up to 7.6 N above the estimate just after it)."""


class PushEstimation:
    """Methods of the push-pull; see the module docstring."""

    def _enter_estimators(self, ctx) -> None:
        from csgc import estimators
        from csgc.strategies import motion

        # the force from every moving sample; the moment only from the samples where the
        # plan turns the object (the identification wiggle, a commanded turn): while it is
        # pushed straight, the heading's small wobble comes with the forward push's own
        # moment, not the turning resistance, and would bias the fit (measured: 0.57 N m
        # instead of 0.8 with a 15 N resistance)
        self.resistance = ctx.estimator("resistance", moment_model="steady")
        if ctx.memory.turning_estimator is None:
            ctx.memory.turning_estimator = estimators.create(
                "resistance", moment_model=self.kind.moment_model)
        self.turning = ctx.memory.turning_estimator
        self.inclination = ctx.estimator(
            "inclination",
            threshold_deg=float(self.kind.tumbling_threshold_deg),
            release_deg=float(self.kind.tumbling_release_deg))
        self.inclination.reset()
        self.inclination.set_reference(
            np.array([motion.measured_hand(ctx, h)[:3, :3] for h in self.hands]))
        self.can_tumble = ctx.task.next_phase(ctx.phase.name, "tumbling") is not None
        self.push_force_n = 0.0  # low-passed estimate used as the hands' reference
        self._roll_point: np.ndarray | None = None  # wheels' odometry point (m, world)
        self._last_ref: np.ndarray | None = None
        self._next_publish = ctx.t
        self._published_ready = False
        self._weak_force_since: float | None = None
        from csgc.strategies.unexpected_contact import UnexpectedContactDetector

        tm = ctx.port.config.timing  # the watch averages over one gait cycle (two steps)
        self.contact_watch = UnexpectedContactDetector(
            window_s=2.0 * (tm.single_support_s + tm.double_support_s))
        self._contact_started_t: float | None = None
        self._cruise_since: float | None = None
        self._expected_push_n = 0.0

    def _watch_contact(self, ctx) -> None:
        """Feed the unexpected-contact detector (:mod:`csgc.strategies.unexpected_contact`)
        at cruise speed, from ``CONTACT_WATCH_AFTER_S`` after the cruise began with the
        resistance known: the hands' force along the planned direction against the
        resistance estimate, and across it (positive to the left); log the changes as
        events."""
        cruising = self.resistance.force_ready and self.path.speed_scale_at(ctx.t) >= 0.95
        watch = self.contact_watch
        if not cruising and not watch.in_contact:
            watch.reset_filter()
            self._cruise_since = None
            return
        if self._cruise_since is None:
            self._cruise_since = ctx.t
        if ctx.t - self._cruise_since < CONTACT_WATCH_AFTER_S and not watch.in_contact:
            return
        if not watch.in_contact:
            F = self.resistance.estimate()["resistance_force_n"]
            if F is not None and math.isfinite(F):
                self._expected_push_n = max(float(F), 0.0)
        d = self.path.direction_at(ctx.t)
        push = self._measured_push_n(ctx, d)
        lateral = self._measured_push_n(ctx, np.array([-d[1], d[0]]))
        change = watch.update(ctx.t, push, self._expected_push_n, lateral)
        if change is None:
            return
        belief = ctx.beliefs[ctx.object_name]
        if change == "started":
            self._contact_started_t = ctx.t
            ctx.memory.unexpected_contacts = ctx.memory.unexpected_contacts + 1
            ctx.emit(ctx.t, "unexpected_contact", task=ctx.task.name,
                     push_force_n=watch.filtered_n, expected_n=self._expected_push_n,
                     lateral_n=watch.lateral_excess_n(),
                     excess_n=watch.excess_n(self._expected_push_n),
                     bound_n=watch.bound_n(self._expected_push_n), belief=belief.as_list(),
                     objective_changed=False)
        else:
            ctx.emit(ctx.t, "unexpected_contact_ended", task=ctx.task.name,
                     duration_s=ctx.t - (self._contact_started_t or ctx.t),
                     belief=belief.as_list())

    def _update_estimators(self, ctx) -> None:
        from csgc.strategies import motion

        self._watch_contact(ctx)
        p, f, n, R = [], [], [], []
        for h in self.hands:
            p_s, f_on_hand, n_on_hand = motion.hand_wrench_world(ctx, h)
            p.append(p_s)
            f.append(-f_on_hand)  # the hand's action on the object
            n.append(-n_on_hand)
            R.append(motion.measured_hand(ctx, h)[:3, :3])
        belief = ctx.beliefs[ctx.object_name]
        ref = self.kind.turning_axis_world(ctx.object, belief)
        p, f, n = np.array(p), np.array(f), np.array(n)
        # while the object touches something unexpected the hands feel both: no samples
        learning = not self.contact_watch.in_contact
        if learning and self._plan_turns(ctx.t):
            self.turning.update(ctx.t, p, f, n, p_world_ref=ref)
        ref_force = ref
        if self.kind.rolls_along_x:
            # wheels: the rolling resistance acts along the object's forward axis. The
            # force estimator gets the wheels' odometry (the turning axis' motion along
            # that axis only), so it weighs the hands' force along the rolling direction:
            # the gait's sway slides a lightly resisted cart sideways, and that sideways
            # motion (resisted by the side friction) is not the rolling resistance
            x_obj = np.array([math.cos(belief.yaw), math.sin(belief.yaw), 0.0])
            if self._roll_point is None:
                self._roll_point, self._last_ref = ref.copy(), ref.copy()
            self._roll_point = self._roll_point + float((ref - self._last_ref) @ x_obj) * x_obj
            self._last_ref = ref.copy()
            ref_force = self._roll_point
        if learning:
            self.resistance.update(ctx.t, p, f, n, p_world_ref=ref_force)
        self.inclination.update(ctx.t, np.array(R))
        if self.resistance.force_ready:
            F = self.resistance.estimate()["resistance_force_n"]
            if F is not None and math.isfinite(F):
                a = 1.0 - math.exp(-2 * math.pi * FORCE_REF_CUTOFF_HZ * float(ctx.port.dt))
                self.push_force_n += a * (max(F, 0.0) - self.push_force_n)
        if self.turning.estimate()["n_turning_samples"] >= self.turning.min_samples:
            ctx.memory.turning_identified = True

    def _plan_turns(self, t: float) -> bool:
        """True while the plan turns the object: an identification wiggle, or a planned
        heading change faster than ``PLANNED_TURN_MIN_RAD_S`` (the estimator then keeps
        the samples that really turn). A travel that corrects the heading by a few
        degrees on the way is a straight push for this purpose: its turn is slower than
        the gait's heading wobble, whose samples carry the forward push's own moment
        (a resumed push after a re-grasp, correcting 1-2 deg over 1 m, raised the cart's
        Coulomb moment from 0.821 to 0.877 N m for a 0.8 N m truth)."""
        if self.path.segment_at(t) == "wiggle":
            return True
        a, b = self.path.pose_at(t - 0.02), self.path.pose_at(t + 0.02)
        return abs(math.remainder(b[2] - a[2], math.tau)) / 0.04 > PLANNED_TURN_MIN_RAD_S

    def _measured_push_n(self, ctx, d: np.ndarray) -> float:
        """The force (N) the hands push the object with along the planned horizontal
        direction ``d`` (world, unit), from the controller's measured hand forces (the
        forces on the hands, hence the minus sign)."""
        forces = ctx.port.hand_forces_world()
        return -sum(float(np.dot(forces[h][:2], d)) for h in self.hands if h in forces)

    def _check_force_vanished(self, ctx) -> bool:
        """True when the hands stop feeling the object while pushing it at cruise speed."""
        if self.push_force_n < 2.0 or self.path.speed_scale_at(ctx.t) < 0.95:
            self._weak_force_since = None
            return False
        push = self._measured_push_n(ctx, self.path.direction_at(ctx.t))
        if push >= FORCE_VANISH_FRACTION * self.push_force_n:
            self._weak_force_since = None
            return False
        if self._weak_force_since is None:
            self._weak_force_since = ctx.t
        if ctx.t - self._weak_force_since >= FORCE_VANISH_PERSIST_S:
            ctx.emit(ctx.t, "contact_lost", task=ctx.task.name, reason="hand force vanished",
                     push_force_n=push, expected_n=self.push_force_n)
            return True
        return False

    def _publish(self, ctx, periodic: bool = False) -> None:
        est = self.resistance.estimate()
        if periodic:
            self._next_publish = ctx.t + PUBLISH_PERIOD_S
            if not self.resistance.force_ready:
                return
        if est["resistance_force_n"] is None:
            return
        values = {"resistance_force_n": est["resistance_force_n"],
                  "resistance_force_se_n": est["resistance_force_se_n"],
                  "resistance_samples": est["n_samples"]}
        turn = self.turning.estimate()
        if turn["resistance_moment_model"] is not None:
            values.update(resistance_moment_nm=turn["resistance_moment_nm"],
                          resistance_moment_se_nm=turn["resistance_moment_se_nm"],
                          resistance_moment_model=turn["resistance_moment_model"],
                          resistance_turning_samples=turn["n_turning_samples"])
        ctx.publish(**values)
