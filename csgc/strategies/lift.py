"""Lift-up strategies: holding, rising (``dbl-f->co``), carrying (``co-manip``) and
landing (``co->dbl-f``).

Rising is detected by the saturation of the estimated OE reaction force while the
lifting force increases (paper ref. [10], Fig. 9 alpha). In ``co-manip`` the object's
mass and COM are estimated from the hands' wrenches (ref. [1]) and added to the
whole-body model, so the walking Motion Generator is the robot's own.

The phases of a dual-arm lift-up, as run here (world = the controller's odometry frame,
z up; forces are the hands' forces ON the object, from the wrist F/T sensors):

- ``dbl-f1-manip`` (:class:`HoldForLift`): the grasp is closed, the object rests on its
  support. The hands are made stiff vertically (so the lifting force follows the hands'
  rise closely) and the OE reaction estimator starts on the resting wrenches.
- ``dbl-f1->co`` (:class:`Rise`): the hand targets rise at ``RISE_SPEED_M_S``; the
  lifting force grows while the support still carries the object and saturates at its
  weight when it leaves the support: ``rising``.
- ``co-manip`` (:class:`Carry`): lift clear (and to the kind's planned reach ahead of the
  feet), hold level then tilted about the line through the hands (the tilt makes the
  vertical COM observable), estimate mass and COM
  (published as ``mass_kg``, ``com_m`` in the object's frame), put them in the
  whole-body model, walk with the hands riding on the walking frame to the stance that
  puts the object, where the hands hold it, on the objective's place pose: in legs of at
  most ``WALK_SEGMENT_M`` (facing the way to go, turning in place before and after),
  re-expressing the place's support for the IMU-measured heading drift between legs;
  ``done`` on arrival.
- ``co->dbl-f2`` (:class:`Land`): lower the hands at ``LAND_SPEED_M_S`` until the OE
  reaction reappears (``landing``).
- ``dbl-f2-manip`` (:class:`HoldForLift` again): take the payload out of the model,
  restore the hands' default gains, ``done`` (then the generic release).

Every phase keeps ``ctx.beliefs[object]`` on the object as the hands carry it (through
``ctx.memory.grasp``, the hands' poses in the object frame at the grasp) and returns
``contact-lost`` if a hand's fingers close past the handle (the grasp slipped off) or
open back from it (the hand let go), read from the hand encoders.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.geometry import rotate_about_line  # noqa: F401
from csgc.strategies.held_object import (  # noqa: F401  (also imported from here)
    _hands_and_kind,
    carrying_frame,
    feed_oe,
    finger_angles,
    FINGER_OPEN_FRACTION,
    FINGER_SLIP_FRACTION,
    grip_lost,
    held_stance,
    HORIZONTAL_STIFFNESS_N_M,
    object_frame_from_hands,
    place_target,
    set_holding_gains,
    shifted_forward,
    shifted_up,
    update_belief,
    VERTICAL_STIFFNESS_N_M,
    world_hand_targets,
    wrenches_on_object,
)
from csgc.strategies.registry import register_strategy
from csgc.strategies.stages import Stages

GRAVITY_M_S2 = 9.81
HOLD_S = 0.5
"""Time the hands hold the resting object before rising (s)."""
RISE_SPEED_M_S = 0.02
RISE_MAX_M = 0.10
"""The hands rise at most this far (m) before the lift counts as failed."""
CLEARANCE_M = 0.05
"""Vertical clearance (m) of the object's bottom above its support, lifted and over the
place's support before landing."""
SETTLE_S = 1.2
ESTIMATION_HOLD_S = 1.5
"""Quasi-static hold (s) at each inclination for the mass / COM estimation."""
TILT_RAD = math.radians(10.0)
"""Inclination of the tilted hold about the line through the hands (rad)."""
LAND_SPEED_M_S = 0.02
LAND_EXTRA_M = 0.05
"""How far below the expected landing height the hands may go (m) before giving up."""
PAYLOAD_RAMP_WAIT_S = 1.2
WALK_SEGMENT_M = 0.3
"""The carry walk goes to the place stance in legs of at most this length (m). Between
legs, standing, the robot compares its IMU heading with its odometry heading: feet that
twist on the floor under the load turn the real robot away from its plan (measured: 29
deg over a 1.3 m sideways walk with 12 kg, which left the basket 0.5 m from the cart).
The support's belief is re-expressed for the drift and the rest of the walk re-planned,
so the drift of one leg (a few degrees) is all that bends the path."""
WALK_SEGMENT_YAW_RAD = math.radians(30.0)
"""...and turns of at most this much per leg (rad)."""
ARRIVE_TOL_M = 0.04
ARRIVE_TOL_RAD = math.radians(2.0)
"""The carry walk has arrived when the stance is this close (m, rad); the arms make up
the rest (``MAX_PLACE_CORRECTION_M``). With 2 cm the last legs of paper task 2 alternated
2.4 cm either side of the stance until ``MAX_WALK_LEGS`` (six legs, 23 s)."""
MAX_WALK_LEGS = 16
MAX_PLACE_CORRECTION_M = 0.05
"""Largest horizontal shift (m) of the held object by the arms after the carry walk,
onto its place (the rest of what the feet missed)."""
PLACE_CORRECTION_MIN_M = 0.003
"""...made only when the held object is at least this far from its place (m)."""
MAX_REACH_CORRECTION_M = 0.06
"""Largest shift (m) of the held object towards the kind's reach as it is lifted."""
FORWARD_WALK = True
"""Carry walks longer than ``SIDESTEP_MAX_M`` face the way to go and walk forwards,
turning in place before and after."""
SIDESTEP_MAX_M = 0.3
FACE_TOL_RAD = math.radians(5.0)




class _LiftPhase(ManipulationStrategy):
    """Shared set-up of the lift-up phases (hands, kind, grasp fingers)."""

    family = "lift"
    implemented = True

    def _setup(self, ctx) -> None:
        self.hands, self.kind = _hands_and_kind(ctx)
        fingers = ctx.memory.lift_fingers
        if fingers is None:
            fingers = ctx.memory.lift_fingers = finger_angles(ctx, self.hands)
        self.fingers = fingers

    def _lost(self, ctx) -> str | None:
        if grip_lost(ctx, self.hands, self.fingers):
            ctx.memory.release_reason = "contact-lost"
            ctx.emit(ctx.t, "contact_lost", task=ctx.task.name, phase=ctx.phase.name)
            return "contact-lost"
        return None


# ---------------------------------------------------------------------- strategies
@register_strategy
class HoldForLift(_LiftPhase):
    name = "hold"
    description = "hold the grasped object resting on the environment (before rising, after landing)"
    serves = (PhasePattern("dbl-f-manip", primitive="lift-up"),)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("oe_reaction",)

    def enter(self, ctx) -> None:
        from csgc.strategies import motion
        from csgc.strategies.kinds import ObjectBelief

        nxt = ctx.task.next_phase(ctx.phase.name, "done")
        # the hold before releasing (dbl-f2) follows a landing; the one before rising does not
        self.after_landing = nxt is not None and ctx.task.phase(nxt).key.endswith("->sep")
        if not self.after_landing:
            ctx.memory.lift_fingers = None  # a new grasp: its finger angles
        self._setup(ctx)
        self.t0 = ctx.t
        if self.after_landing:
            # the object rests on its new support: out of the model, default compliance
            motion.update_inputs(ctx, payload=None)
            set_holding_gains(ctx, self.hands, False)
            self.oe = None
        else:
            motion.set_hand_targets(ctx, world_hand_targets(ctx, self.hands))
            set_holding_gains(ctx, self.hands, True)
            self.oe = ctx.estimator("oe_reaction")
            b = ctx.beliefs[ctx.object_name]
            # expressed now in the odometry frame (from the hands): the heading drift so far
            ctx.memory.lifted_from = ObjectBelief(b.x, b.y, b.yaw, b.z,
                                                     heading_drift_rad=motion.heading_drift(ctx))

    def tick(self, ctx) -> str | None:
        lost = self._lost(ctx)
        if lost:
            return lost
        if self.oe is not None:
            feed_oe(ctx, self.hands, self.oe)
        wait = PAYLOAD_RAMP_WAIT_S if self.after_landing else HOLD_S
        return "done" if ctx.t - self.t0 >= wait else None


@register_strategy
class Rise(_LiftPhase):
    name = "rise"
    description = "raise the hands with increasing lifting force until rising is detected"
    serves = (PhasePattern("dbl-f->co"),)
    outcomes = frozenset({"rising", "contact-lost"})
    estimators = ("oe_reaction",)

    def enter(self, ctx) -> None:
        self._setup(ctx)
        self.oe = ctx.estimator("oe_reaction")
        self.start = world_hand_targets(ctx, self.hands)
        self.t0 = ctx.t

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        lost = self._lost(ctx)
        if lost:
            return lost
        rise = min(RISE_SPEED_M_S * (ctx.t - self.t0), RISE_MAX_M)
        motion.set_hand_targets(ctx, shifted_up(self.start, rise))
        feed_oe(ctx, self.hands, self.oe)
        update_belief(ctx, self.hands, self.kind)
        if self.oe.rising:
            est = self.oe.estimate()
            ctx.publish(rising_time_s=est["rising_time_s"], lifting_force_n=est["lifting_force_n"])
            ctx.memory.rise_m = rise
            return "rising"
        if rise >= RISE_MAX_M and ctx.t - self.t0 > RISE_MAX_M / RISE_SPEED_M_S + 1.0:
            ctx.memory.release_reason = "contact-lost"
            ctx.emit(ctx.t, "rising_not_detected", task=ctx.task.name,
                     lifting_force_n=self.oe.estimate()["lifting_force_n"])
            return "contact-lost"
        return None


@register_strategy
class Carry(_LiftPhase):
    name = "carry"
    description = "walk with the object; its estimated mass and COM in the whole-body model"
    serves = (PhasePattern("co-manip"),)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("mass_com",)

    def __init__(self) -> None:
        self.stage = Stages(("lift", "settle", "level", "tilt", "tilt-hold", "untilt", "model", "walk",
                             "place-shift", "arrive"))

    def enter(self, ctx) -> None:
        from csgc.control.payload import Payload
        from csgc.strategies import motion

        self._setup(ctx)
        self.oe = ctx.estimator("oe_reaction")
        self.mass = ctx.estimator("mass_com")
        self.motion = motion.HandMotion()
        weight = self.oe.weight_n
        if math.isfinite(weight) and weight > 0:  # a first guess while the estimate converges
            motion.update_inputs(ctx, payload=Payload(weight / GRAVITY_M_S2))
        self.goal = place_target(ctx, self.kind)
        belief = ctx.beliefs[ctx.object_name]
        support_z = ctx.memory.lifted_from.z if ctx.memory.lifted_from is not None else belief.z
        self.carry_z_gain = max(support_z, self.goal.z) + CLEARANCE_M - belief.z
        lifted = shifted_up(world_hand_targets(ctx, self.hands), max(self.carry_z_gain, 0.0))
        self.motion.move(ctx, shifted_forward(lifted, self._reach_correction(ctx)), speed_mps=0.05)
        self._stage(ctx, "lift")

    def _reach_correction(self, ctx) -> np.ndarray:
        """World shift (3,) that brings the held object to the kind's reach in front of the
        mid-feet point as it is lifted clear.

        The stance was planned for the object at ``reach_for`` ahead; the touch along the
        bars found it where the odometry misplaced the robot (4 cm closer, measured). The
        carry stance keeps the held offset (:func:`held_stance`): holding the object at the
        planned reach keeps the robot as far from the place's support as planned (4 cm
        closer, the released hands came down on the cart's deck edge and shoved the cart).
        """
        from csgc.strategies import motion

        reach = self.kind.reach_for(ctx.object)
        if reach is None:
            return np.zeros(3)
        x, y, yaw = motion.mid_feet_pose(ctx)
        b = ctx.beliefs[ctx.object_name]
        grasps = self.kind.grasp_frames(ctx.object, b, self.hands)
        mid = np.mean([T[:3, 3] for T in grasps.values()], axis=0)
        ahead = math.cos(yaw) * (mid[0] - x) + math.sin(yaw) * (mid[1] - y)
        shift = max(-MAX_REACH_CORRECTION_M, min(MAX_REACH_CORRECTION_M, reach - ahead))
        ctx.emit(ctx.t, "carry_reach", task=ctx.task.name, held_ahead_m=ahead, shift_m=shift)
        return np.array([shift * math.cos(yaw), shift * math.sin(yaw), 0.0])

    def _place_correction(self, ctx) -> np.ndarray | None:
        """World shift (3,) of the hands that brings the held object (its belief, dead
        reckoned through the hands) horizontally onto its place, or None if it is there.

        The carry walk stops within ``ARRIVE_TOL_M`` of the stance, or after
        ``MAX_WALK_LEGS``: small sideways legs are not walked precisely (measured, paper
        task 2: the last six legs alternated 2.4 cm either side of the stance and the
        basket was let down 2.5 cm beside its place on the cart). The arms make up the
        rest, at most ``MAX_PLACE_CORRECTION_M``.
        """
        goal = self._relocalised_goal(ctx)
        b = ctx.beliefs[ctx.object_name]
        d = np.array([goal.x - b.x, goal.y - b.y, 0.0])
        n = float(np.linalg.norm(d))
        if n < PLACE_CORRECTION_MIN_M:
            return None
        if n > MAX_PLACE_CORRECTION_M:
            d *= MAX_PLACE_CORRECTION_M / n
        ctx.emit(ctx.t, "carry_place_shift", task=ctx.task.name, residual_m=n,
                 shift_m=[float(v) for v in d[:2]])
        return d

    def _stage(self, ctx, stage: str) -> None:
        self.stage.go(stage, ctx.t)
        ctx.emit(ctx.t, "carry_stage", task=ctx.task.name, stage=stage)

    def _feed_mass(self, ctx) -> None:
        p, f, n = wrenches_on_object(ctx, self.hands)
        from csgc.strategies import motion

        R = np.array([motion.measured_hand(ctx, h)[:3, :3] for h in self.hands])
        T_wo = object_frame_from_hands(ctx, self.hands)
        self.mass.update(ctx.t, p, R, f, n, p_world_frame=T_wo[:3, 3], R_world_frame=T_wo[:3, :3])

    def _tilted(self, ctx, angle: float) -> dict[str, np.ndarray]:
        targets = world_hand_targets(ctx, self.hands)
        pa, pb = (targets[h][:3, 3] for h in ("right_hand", "left_hand"))
        return {h: rotate_about_line(T, pa, pb, angle) for h, T in targets.items()}

    def _publish_and_model(self, ctx) -> None:
        from csgc.control.payload import Payload, T_world_hands_frame
        from csgc.strategies import motion

        est = self.mass.estimate()
        com_world = np.asarray(est["com_world_m"], dtype=float)
        T_root = motion.measured_frame(ctx, ctx.robot.frames.trunk)  # the root link (paper's Table I)
        com_root = T_root[:3, :3].T @ (com_world - T_root[:3, 3])
        ctx.publish(mass_kg=est["mass_kg"], com_m=est["com_m"], mass_std_kg=est["mass_std_kg"],
                    com_std_m=est["com_std_m"], mass_com_samples=est["n_samples"],
                    com_root_m=[float(v) for v in com_root])
        T_h = T_world_hands_frame(motion.measured_hand(ctx, "left_hand"),
                                  motion.measured_hand(ctx, "right_hand"))
        com_hands = T_h[:3, :3].T @ (com_world - T_h[:3, 3])
        motion.update_inputs(ctx, payload=Payload(float(est["mass_kg"]), tuple(float(v) for v in com_hands)))
        self.oe.set_weight_hint(float(est["mass_kg"]) * GRAVITY_M_S2)

    def _start_walk(self, ctx) -> None:
        from csgc.control.inputs import HandTarget
        from csgc.strategies import motion

        # hands ride on the walking frame, where they are now
        F = carrying_frame(ctx)
        targets = world_hand_targets(ctx, self.hands)
        current = dict(ctx.port.inputs.hand_targets or {})
        for h, T in targets.items():
            current[h] = HandTarget(np.linalg.inv(F) @ T, "walk")
        motion.update_inputs(ctx, hand_targets=current)
        self.motion = motion.HandMotion()
        self.walk_from = motion.mid_feet_pose(ctx)
        self.walk_legs = 0
        self._walk_leg(ctx)

    def _relocalised_goal(self, ctx) -> Any:
        """The place pose again, after re-expressing its reference (the support's belief,
        or the pose the object was lifted from) for the heading drift measured so far."""
        from csgc.strategies import motion

        place = ctx.objective.place_on
        ref = ctx.beliefs.get(place.object) if place is not None else ctx.memory.lifted_from
        if ref is not None:
            change = motion.relocalise_by_heading(ctx, ref)
            if abs(change) > 1e-4:
                ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name, by="imu-heading",
                         object=place.object if place is not None else "lifted_from",
                         change_deg=math.degrees(change))
        return place_target(ctx, self.kind)

    def _walk_leg(self, ctx) -> bool:
        """Plan the next leg of the carry walk (True), or False if the stance is reached."""
        from csgc.strategies import motion

        self.goal = self._relocalised_goal(ctx)
        here = motion.mid_feet_pose(ctx)
        stance = held_stance(ctx.beliefs[ctx.object_name], here, self.goal)
        d = np.array(stance[:2]) - np.array(here[:2])
        dyaw = math.remainder(stance[2] - here[2], math.tau)
        dist = float(np.linalg.norm(d))
        if (dist <= ARRIVE_TOL_M and abs(dyaw) <= ARRIVE_TOL_RAD) or self.walk_legs >= MAX_WALK_LEGS:
            return False
        if FORWARD_WALK and dist > SIDESTEP_MAX_M:
            # far: face the way to go and walk forwards (turns are legs of their own)
            face = math.remainder(math.atan2(d[1], d[0]) - here[2], math.tau)
            if abs(face) > FACE_TOL_RAD:
                turn = max(-WALK_SEGMENT_YAW_RAD, min(WALK_SEGMENT_YAW_RAD, face))
                target = (float(here[0]), float(here[1]), float(here[2] + turn))
            else:
                frac = min(1.0, WALK_SEGMENT_M / dist)
                target = (float(here[0] + frac * d[0]), float(here[1] + frac * d[1]),
                          float(here[2] + face))
        elif FORWARD_WALK and dist <= ARRIVE_TOL_M:
            turn = max(-WALK_SEGMENT_YAW_RAD, min(WALK_SEGMENT_YAW_RAD, dyaw))
            target = (float(here[0]), float(here[1]), float(here[2] + turn))
        else:
            frac = min(1.0, WALK_SEGMENT_M / max(dist, 1e-9), WALK_SEGMENT_YAW_RAD / max(abs(dyaw), 1e-9))
            target = (float(here[0] + frac * d[0]), float(here[1] + frac * d[1]),
                      float(here[2] + frac * dyaw))
        motion.walk_to(ctx, target)
        self.walk_legs += 1
        ctx.emit(ctx.t, "walk_planned", task=ctx.task.name, target=list(target),
                 stance=list(stance), place=self.goal.as_list(), leg=self.walk_legs)
        return True

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        lost = self._lost(ctx)
        if lost:
            return lost
        self.motion.tick(ctx)
        update_belief(ctx, self.hands, self.kind)
        dt_stage = self.stage.elapsed(ctx.t)
        if self.stage.is_("lift", "settle"):
            feed_oe(ctx, self.hands, self.oe)  # finishes the weight measurement after rising
        if self.stage.is_("level", "tilt", "tilt-hold", "untilt"):
            self._feed_mass(ctx)
        if self.stage.is_("lift"):
            if self.motion.done(ctx):
                self._stage(ctx, "settle")
        elif self.stage.is_("settle"):
            if dt_stage >= SETTLE_S:
                self._stage(ctx, "level")
        elif self.stage.is_("level"):
            if dt_stage >= ESTIMATION_HOLD_S:
                self.motion.move(ctx, self._tilted(ctx, TILT_RAD), min_s=1.0)
                self._stage(ctx, "tilt")
        elif self.stage.is_("tilt"):
            if self.motion.done(ctx):
                self._stage(ctx, "tilt-hold")
        elif self.stage.is_("tilt-hold"):
            if dt_stage >= ESTIMATION_HOLD_S + 0.3:
                self.motion.move(ctx, self._tilted(ctx, -TILT_RAD), min_s=1.0)
                self._stage(ctx, "untilt")
        elif self.stage.is_("untilt"):
            if self.motion.done(ctx) and dt_stage >= 1.3:
                self._publish_and_model(ctx)
                self._stage(ctx, "model")
        elif self.stage.is_("model"):
            if dt_stage >= PAYLOAD_RAMP_WAIT_S:
                self._start_walk(ctx)
                self._stage(ctx, "walk")
        elif self.stage.is_("walk"):
            if ctx.port.walking or dt_stage < 0.05:
                return None
            if self._walk_leg(ctx):  # standing between two legs: re-plan the rest
                self.stage.restart(ctx.t)
                return None
            # stop riding on the walking frame: the hands stay where they are
            held = world_hand_targets(ctx, self.hands)
            motion.set_hand_targets(ctx, held)
            here = motion.mid_feet_pose(ctx)
            ctx.memory.carried_m = math.hypot(here[0] - self.walk_from[0], here[1] - self.walk_from[1])
            shift = self._place_correction(ctx)
            if shift is not None:
                self.motion.move(ctx, shifted_forward(held, shift), speed_mps=0.02, min_s=0.8)
                self._stage(ctx, "place-shift")
            else:
                self._stage(ctx, "arrive")
        elif self.stage.is_("place-shift"):
            if self.motion.done(ctx) and dt_stage >= 1.0:
                self._stage(ctx, "arrive")
        elif self.stage.is_("arrive"):
            if dt_stage >= 0.5:
                ctx.publish(carried_m=ctx.memory.carried_m)
                return "done"
        return None


@register_strategy
class Land(_LiftPhase):
    name = "land"
    description = "lower the object until the OE reaction force reappears (landing)"
    serves = (PhasePattern("co->dbl-f"),)
    outcomes = frozenset({"landing", "contact-lost"})
    estimators = ("oe_reaction",)

    def enter(self, ctx) -> None:
        self._setup(ctx)
        self.oe = ctx.estimator("oe_reaction")
        mass = ctx.estimates.get("mass_kg")
        if mass:
            self.oe.set_weight_hint(float(mass) * GRAVITY_M_S2)
        self.start = world_hand_targets(ctx, self.hands)
        goal = place_target(ctx, self.kind)
        belief = ctx.beliefs[ctx.object_name]
        self.max_drop = max(belief.z - goal.z, 0.0) + LAND_EXTRA_M
        self.t0 = ctx.t

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        lost = self._lost(ctx)
        if lost:
            return lost
        drop = min(LAND_SPEED_M_S * (ctx.t - self.t0), self.max_drop)
        motion.set_hand_targets(ctx, shifted_up(self.start, -drop))
        feed_oe(ctx, self.hands, self.oe)
        update_belief(ctx, self.hands, self.kind)
        if self.oe.landed:
            est = self.oe.estimate()
            ctx.publish(landing_time_s=est["landing_time_s"])
            return "landing"
        if drop >= self.max_drop and ctx.t - self.t0 > self.max_drop / LAND_SPEED_M_S + 1.0:
            ctx.memory.release_reason = "contact-lost"
            ctx.emit(ctx.t, "landing_not_detected", task=ctx.task.name)
            return "contact-lost"
        return None
