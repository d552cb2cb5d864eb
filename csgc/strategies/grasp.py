"""Contact / grasp strategies (``sep->dbl-*`` transitions: OR contacts appear).

Motion Generator: move the hands from their pre-grasp poses onto the grasp frames, then
close the fingers (they stop on the handle). Transition Condition (paper Sec. IV-B,
Fig. 9 gamma/delta): once the finger encoders stop moving, the grasp state estimator
classifies each hand as the nearest reference posture (``success``, ``fail1``,
``fail2``); ``contact`` when every hand is ``success``, else ``grasp-failed`` (the
recovery arc releases and re-grasps).

On success the hands' poses in the object frame are remembered (``memory["grasp"]``),
so later phases can track the object through the hands.
"""

from __future__ import annotations

import numpy as np

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy

CLOSE_TIMEOUT_S = 2.0
"""Longest wait for the fingers to stop after closing (s)."""


@register_strategy
class Grasp(ManipulationStrategy):
    name = "grasp"
    family = "grasp"
    description = "close the hands on the handles; classify the grasp by hand joint angles"
    serves = (
        PhasePattern("sep->dbl-f"),
        PhasePattern("sep->dbl-l"),
        PhasePattern("sep->dbl-p"),
    )
    outcomes = frozenset({"contact", "grasp-failed"})
    estimators = ("grasp_state",)
    implemented = True

    def enter(self, ctx) -> None:
        from csgc.estimators import GraspStateEstimator
        from csgc.strategies import motion
        from csgc.strategies.kinds import behaviour_for

        self.hands = motion.hands_of(ctx)
        self.kind = behaviour_for(ctx.object["kind"])
        self.motion = motion.HandMotion()
        belief = ctx.beliefs[ctx.object_name]
        self.grasps = self.kind.grasp_frames(ctx.object, belief, self.hands)
        self.motion.move(ctx, self.grasps, speed_mps=0.08)
        self.classifiers = {
            h: GraspStateEstimator.for_hand(ctx.robot.grasp_references, h,
                                            ctx.robot.hands[h].joints) for h in self.hands}
        self.stage, self.t_stage = "approach", ctx.t

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        self.motion.tick(ctx)
        if self.stage == "approach":
            if self.motion.done(ctx) and ctx.t - self.t_stage > 0.2:
                errors = {h: motion.position_error(motion.measured_hand(ctx, h), self.grasps[h])
                          for h in self.hands}
                ctx.emit(ctx.t, "grasp_closing", task=ctx.task.name, hand_error_m=errors)
                motion.set_fingers(ctx, self.hands, closed=True)
                motion.hold_grounded_object(ctx, self.hands)
                self.stage, self.t_stage = "close", ctx.t
            return None
        for h, est in self.classifiers.items():
            est.update(ctx.t, np.asarray(ctx.frame.hand_q[h], dtype=float))
        settled = all(e.ready for e in self.classifiers.values())
        if not settled and ctx.t - self.t_stage < CLOSE_TIMEOUT_S:
            return None
        states = {h: e.estimate() for h, e in self.classifiers.items()}
        labels = {h: s["grasp_state"] for h, s in states.items()}
        ctx.publish(grasp_state=labels,
                    grasp_distances={h: s["grasp_distances"] for h, s in states.items()})
        if all(label == "success" for label in labels.values()):
            T_wo = ctx.beliefs[ctx.object_name].T_world_object()
            ctx.memory["grasp"] = {
                h: np.linalg.inv(T_wo) @ motion.measured_hand(ctx, h) for h in self.hands}
            ctx.memory["grasp_hands"] = self.hands
            return "contact"
        ctx.memory["release_reason"] = "grasp-failed"
        ctx.memory["grasp_failures"] = ctx.memory.get("grasp_failures", 0) + 1
        return "grasp-failed"
