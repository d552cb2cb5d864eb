"""Reach / approach strategies (``sep1-manip``: the reaching half of the sep phases).

Motion Generator (paper Sec. IV-B): walk with the footstep planner to a stance in front
of the object, then bring the hands by full-body IK to their pre-grasp poses (the grasp
frames moved back along the approach axis). Manip. Info: the object's pose, here the
robot's belief (the task file's pose, then dead reckoning through the hands while it
held the object; the paper used visual recognition). Transition Condition: ``done``
when the measured hands are at their pre-grasp poses.
"""

from __future__ import annotations

import math

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy

STANCE_TOLERANCE_M = 0.03
STANCE_TOLERANCE_RAD = math.radians(3.0)
HAND_TOLERANCE_M = 0.02
SETTLE_S = 0.4


@register_strategy
class Reach(ManipulationStrategy):
    name = "reach"
    family = "reach"
    description = "walk to the object and bring the hands to their pre-contact poses"
    serves = (PhasePattern("sep-manip", role="reach"),)
    outcomes = frozenset({"done"})
    estimators = ()
    implemented = True

    def enter(self, ctx) -> None:
        from csgc.strategies import motion
        from csgc.strategies.kinds import behaviour_for

        self.hands = motion.hands_of(ctx)
        self.kind = behaviour_for(ctx.object["kind"])
        self.motion = motion.HandMotion()
        belief = ctx.beliefs[ctx.object_name]
        stance = self.kind.stance(ctx.object, belief, self.hands)
        motion.set_fingers(ctx, motion.HANDS, closed=False)
        motion.release_hand_targets(ctx, motion.HANDS)
        here = motion.mid_feet_pose(ctx)
        far = math.hypot(stance[0] - here[0], stance[1] - here[1]) > STANCE_TOLERANCE_M
        turned = abs(math.remainder(stance[2] - here[2], math.tau)) > STANCE_TOLERANCE_RAD
        self.stage, self.t_stage = "walk", ctx.t
        if far or turned:
            motion.walk_to(ctx, stance)
            ctx.emit(ctx.t, "walk_planned", task=ctx.task.name, target=list(stance))
        self.walk_started = far or turned

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        if self.stage == "walk":
            # the controller starts a queued walk at its next step
            if ctx.controller.walking or (self.walk_started and ctx.t - self.t_stage < 0.05):
                return None
            self.stage, self.t_stage = "settle", ctx.t
            return None
        if self.stage == "settle":
            if ctx.t - self.t_stage < SETTLE_S:
                return None
            belief = ctx.beliefs[ctx.object_name]
            if self.kind.relocalise_heading:
                change = motion.relocalise_by_heading(ctx, belief)
                ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name,
                         heading_change_deg=math.degrees(change), belief=belief.as_list())
            self.motion.move(ctx, self.kind.pre_grasp_frames(ctx.object, belief, self.hands))
            self.stage, self.t_stage = "reach", ctx.t
            return None
        self.motion.tick(ctx)
        if not self.motion.done(ctx):
            return None
        errors = [motion.position_error(motion.measured_hand(ctx, h), self.motion.goal(h))
                  for h in self.hands]
        if max(errors) < HAND_TOLERANCE_M or ctx.t - self.t_stage > 3.0 + self.motion_duration():
            ctx.memory["reach_error_m"] = max(errors)
            return "done"
        return None

    def motion_duration(self) -> float:
        return max(tr.duration for tr in self.motion.trajs.values())
