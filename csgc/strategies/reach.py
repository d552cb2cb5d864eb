"""Reach / approach strategies (``sep1-manip``: the reaching half of the sep phases).

Motion Generator (paper Sec. IV-B): walk with the footstep planner to a stance in front
of the object along a shortest path that keeps clear of the known objects and the room's
walls (:mod:`csgc.strategies.walk_path`: planned from the beliefs when the walk starts,
the rest of the path re-checked against the beliefs at every waypoint and replanned
when it no longer keeps clear), then bring the hands by full-body IK to their pre-grasp
poses (the grasp frames moved back along the approach axis). Manip. Info: the object's pose, from
the head camera's visual recognition (:mod:`csgc.estimators.object_pose`, as the paper's)
before the walk and again at the stance; where the camera does not see it, the robot's
belief (the task file's pose, dead reckoning through the hands while it held the object,
re-expressed for the IMU-measured heading drift). Transition Condition: ``done``
when the measured hands are at their pre-grasp poses.
"""

from __future__ import annotations

import math

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy
from csgc.strategies.stages import Stages

STANCE_TOLERANCE_M = 0.03
STANCE_TOLERANCE_RAD = math.radians(3.0)
HAND_TOLERANCE_M = 0.02
SETTLE_S = 0.5
"""Standing still after the walk before the hands move (s): the head camera takes its
images of the object meanwhile (10 Hz)."""
LOOK_S = 0.5
"""Images of the object this old (s) may locate it when the reach starts."""
REACH_VIA_FRACTION = 0.25
"""A hand whose straight way up to its pre-grasp pose would pass through another known
object (the table the basket waits on) first rises to the pre-grasp height this fraction
of the way there, then moves on at that height."""


def reach_vias(ctx, goals: dict, samples: int = 20) -> dict:
    """Via poses (4x4, world) for the hands whose straight way from their commanded pose
    to ``goals`` passes over another known object's footprint below its top (the task
    file's model at the robot's belief; :func:`csgc.strategies.clearance.over_object`).
    The hrp2box's standing hands hang 0.6 m up, below a 0.8 m table's deck: straight up
    and forward to a basket's handles, the thumbs met the deck's edge (measured)."""
    import numpy as np

    from csgc.strategies import motion
    from csgc.strategies.clearance import over_object

    others = [(m, ctx.beliefs.get(n)) for n, m in (ctx.objects or {}).items()
              if n != ctx.object_name]
    vias = {}
    for h, goal in goals.items():
        start = motion.reference_hand(ctx, h)
        a, b = start[:3, 3], np.asarray(goal)[:3, 3]
        hits = any(over_object(m, bel, a[:2] + s * (b[:2] - a[:2]), a[2] + s * (b[2] - a[2]))
                   for s in np.linspace(0.0, 1.0, samples) for m, bel in others)
        if hits and b[2] > a[2]:
            T = np.asarray(goal, dtype=float).copy()
            T[:2, 3] = a[:2] + REACH_VIA_FRACTION * (b[:2] - a[:2])
            vias[h] = T
    return vias


@register_strategy
class Reach(ManipulationStrategy):
    name = "reach"
    family = "reach"
    description = "walk to the object and bring the hands to their pre-contact poses"
    serves = (PhasePattern("sep-manip", role="reach"),)
    outcomes = frozenset({"done", "way-blocked"})
    """``way-blocked``: no path to the stance keeps clear of the known objects and the
    walls (:func:`csgc.strategies.walk_path.plan_walk`), at the start of the walk or on
    a replan at a waypoint; the robot does not walk on (no graph arc takes this outcome:
    the task ends with the reason, which names the obstacles closing the way)."""
    estimators = ()
    implemented = True

    def __init__(self) -> None:
        self.stage = Stages(("walk", "settle", "rise", "reach"))

    def enter(self, ctx) -> None:
        from csgc.strategies import motion
        from csgc.strategies.kinds import behaviour_for

        self.hands = motion.hands_of(ctx)
        self.kind = behaviour_for(ctx.object["kind"])
        self.motion = motion.HandMotion()
        belief = ctx.beliefs[ctx.object_name]
        # Where the object is, before the walk is planned: by sight if the camera saw it
        # in the last LOOK_S (the paper's visual recognition), else re-expressed for the
        # heading drift acquired so far (it turned the odometry about where the robot
        # stands now; walked with, the true path would bend off the planned one).
        motion.relocalise(ctx, ctx.object_name, ctx.t - LOOK_S,
                          heading_fallback=self.kind.relocalise_heading)
        stance = self.kind.stance(ctx.object, belief, self.hands)
        motion.set_fingers(ctx, motion.HANDS, closed=False)
        motion.release_hand_targets(ctx, motion.HANDS)
        here = motion.mid_feet_pose(ctx)
        far = math.hypot(stance[0] - here[0], stance[1] - here[1]) > STANCE_TOLERANCE_M
        turned = abs(math.remainder(stance[2] - here[2], math.tau)) > STANCE_TOLERANCE_RAD
        self.stage.go("walk", ctx.t)
        self.stance = stance
        self.walk_plan, self.walks_done = None, 0
        self.blocked = False
        if far:
            # a path among the known objects and the walls, from the beliefs now
            if not self._plan_walk(ctx, here, replan=False):
                return
            self._start_next_walk(ctx)
        elif turned:
            motion.walk_to(ctx, stance)
            ctx.emit(ctx.t, "walk_planned", task=ctx.task.name, target=list(stance))
        self.walk_started = far or turned

    def _plan_walk(self, ctx, here, replan: bool) -> bool:
        """Plan the walk from ``here`` to the stance (:mod:`csgc.strategies.walk_path`);
        False (and the refusal set up) when no path exists."""
        from csgc.strategies.walk_path import WALLS, plan_walk, world_obstacles

        limits = ctx.port.config.limits
        plan = plan_walk(here, self.stance, world_obstacles(ctx), limits)
        if plan.blocked:
            objects = [f"'{n}'" for n in plan.blocked_by if n != WALLS]
            if WALLS in plan.blocked_by:
                objects.append("the walls")
            names = ", ".join(objects[:-1]) + (" and " if len(objects) > 1 else "") + objects[-1]
            verb = "close" if len(objects) > 1 or WALLS in plan.blocked_by else "closes"
            ctx.emit(ctx.t, "walk_refused", task=ctx.task.name, target=list(self.stance),
                     start=list(here), blocked_by=list(plan.blocked_by), replan=replan)
            self.failure_reason = (
                f"no path keeps clear of the known objects and walls from "
                f"({here[0]:.2f}, {here[1]:.2f}) m to the stance at "
                f"({self.stance[0]:.2f}, {self.stance[1]:.2f}) m: {names} {verb} the way")
            self.blocked, self.walk_started = True, False
            return False
        self.walk_plan, self.walks_done = plan, 0
        ctx.emit(ctx.t, "walk_path", task=ctx.task.name, target=list(self.stance),
                 path=[[round(x, 3), round(y, 3)] for x, y in plan.path],
                 walks=[[round(v, 3) for v in t] for t in plan.targets],
                 length_m=round(plan.length_m, 3), replan=replan)
        return True

    def _start_next_walk(self, ctx) -> None:
        from csgc.strategies import motion

        target = self.walk_plan.targets[self.walks_done]
        motion.walk_to(ctx, target)
        ctx.emit(ctx.t, "walk_planned", task=ctx.task.name, target=list(target),
                 **({} if self.walks_done == len(self.walk_plan.targets) - 1
                    else {"via_for": list(self.stance)}))
        self.walks_done += 1
        self.stage.restart(ctx.t)

    def _next_walk(self, ctx) -> str | None:
        """At a waypoint: re-check the rest of the path against the beliefs now (replan
        when it no longer keeps clear) and start the next walk; ``way-blocked`` when no
        path remains; None otherwise."""
        from csgc.strategies import motion
        from csgc.strategies.walk_path import legs_clear, world_obstacles

        here = motion.mid_feet_pose(ctx)
        rest = self.walk_plan.remaining(self.walks_done, here)
        if not legs_clear(rest, world_obstacles(ctx)):
            if not self._plan_walk(ctx, here, replan=True):
                return "way-blocked"
        self._start_next_walk(ctx)
        return None

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        if self.blocked:
            return "way-blocked"
        if self.stage.is_("walk"):
            # the controller starts a queued walk at its next step
            if ctx.port.walking or (self.walk_started and self.stage.elapsed(ctx.t) < 0.05):
                return None
            if self.walk_plan is not None and self.walks_done < len(self.walk_plan.targets):
                return self._next_walk(ctx)
            self.stage.go("settle", ctx.t)
            return None
        if self.stage.is_("settle"):
            if self.stage.elapsed(ctx.t) < SETTLE_S:
                return None
            belief = ctx.beliefs[ctx.object_name]
            # at the stance, standing still: look at the object (else the walk's heading
            # drift is corrected)
            motion.relocalise(ctx, ctx.object_name, self.stage.t0,
                              heading_fallback=self.kind.relocalise_heading)
            self.goals = self.kind.pre_grasp_frames(ctx.object, belief, self.hands)
            vias = reach_vias(ctx, self.goals)
            if vias:
                ctx.emit(ctx.t, "reach_via", task=ctx.task.name, hands=sorted(vias))
                self.motion.move(ctx, {**self.goals, **vias})
                self.stage.go("rise", ctx.t)
                return None
            self.motion.move(ctx, self.goals)
            self.stage.go("reach", ctx.t)
            return None
        self.motion.tick(ctx)
        if self.stage.is_("rise"):
            if self.motion.done(ctx):
                self.motion.move(ctx, self.goals)
                self.stage.go("reach", ctx.t)
            return None
        if not self.motion.done(ctx):
            return None
        errors = [motion.position_error(motion.measured_hand(ctx, h), self.motion.goal(h))
                  for h in self.hands]
        if max(errors) < HAND_TOLERANCE_M or self.stage.elapsed(ctx.t) > 3.0 + self.motion_duration():
            ctx.memory.reach_error_m = max(errors)
            return "done"
        return None

    def motion_duration(self) -> float:
        return max(tr.duration for tr in self.motion.trajs.values())
