"""Pivot and tumble strategies: graspless manipulation on an edge or a corner.

``dbl-f->dbl-p`` / ``dbl-f->dbl-l`` tilt the object onto a corner or an edge,
``dbl-p-manip`` / ``dbl-l-manip`` rotate it about that contact, the way back puts it
down on its face. In pivot, ``dbl-f2-manip`` checks convergence of the object's
position and orientation: ``done`` when reached, ``not-converged`` loops back to the
tilting transition (paper Sec. VI-A). Manip. Info: inclination (from the hands'
orientations) and the object's pose (the robot's belief, dead reckoning through the
hands that hold the grip bars).

Motion Generator: the hands hold the object rigidly (the grasp of ``memory["grasp"]``),
so a wanted object pose ``T_world_object`` gives both hand targets
``T_world_object @ T_object_hand``; the phases move the object pose along rigid-body
motions about the pivot corner (tilt about a horizontal axis through it, turn about the
vertical through it, tilt back) with minimum-jerk timing, the hands under stiff
impedance. Between steps (``dbl-f-manip``) the robot re-places its feet in front of the
object. The step (which corner, how far to turn) comes from the object kind's planner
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
STANCE_TOLERANCE_M = 0.02
STANCE_TOLERANCE_RAD = math.radians(4.0)
HAND_STIFFNESS_N_PER_M = 4000.0
"""Hand impedance while the hands carry the object's pose (N/m per axis)."""
MIN_GRIP_FORCE_N = 1.0
"""Below this total measured hand force while the object is tilted, the grasp is lost (N)."""


def _pivot_memory(ctx: Any) -> dict[str, Any]:
    return ctx.memory.setdefault("pivot", {"steps": 0, "last_corner": None})


def _update_belief(ctx: Any) -> None:
    """Object pose belief from the measured hands (planar part)."""
    from csgc.strategies import motion
    from csgc.strategies.kinds import behaviour_for

    grasp = ctx.memory.get("grasp")
    if not grasp:
        return
    kind = behaviour_for(ctx.object["kind"])
    measured = {h: motion.measured_hand(ctx, h) for h in grasp}
    kind.belief_from_hands(ctx.object, ctx.beliefs[ctx.object_name], measured, grasp)


def _hands_for_object(ctx: Any, T_world_object: np.ndarray) -> dict[str, np.ndarray]:
    """Hand targets that put the rigidly held object at ``T_world_object``."""
    return {h: T_world_object @ T_oh for h, T_oh in ctx.memory["grasp"].items()}


def _stiff_hands(ctx: Any) -> None:
    from csgc.control.hand_impedance import ImpedanceGains
    from csgc.strategies import motion

    # hands welded to an object the floor holds: well damped, no hand-force ZMP term
    gains = ImpedanceGains.uniform(HAND_STIFFNESS_N_PER_M,
                                   damping_ratio=motion.HOLD_DAMPING_RATIO)
    motion.update_inputs(ctx, hand_gains={h: gains for h in ctx.memory["grasp"]},
                         hand_forces_ref={}, follow_hands=False, payload=None,
                         hand_force_in_zmp=False)


def _grip_force(ctx: Any) -> float:
    from csgc.strategies import motion

    return float(sum(np.linalg.norm(motion.hand_force_world(ctx, h))
                     for h in ctx.memory["grasp"]))


def _objective_pose(ctx: Any) -> tuple[float, float, float]:
    pose = ctx.objective.pose
    return (float(pose.xyz[0]), float(pose.xyz[1]), math.radians(float(pose.yaw_deg)))


class _ObjectMotion:
    """The object pose moved by a rigid rotation about a world line, min-jerk in time."""

    def __init__(self, T_start: np.ndarray, point: np.ndarray, axis: np.ndarray,
                 angle: float, t0: float, duration_s: float) -> None:
        self.T_start, self.point, self.axis = T_start, point, axis
        self.angle, self.t0, self.duration = angle, t0, max(duration_s, 1e-3)

    def at(self, t: float) -> np.ndarray:
        from csgc.strategies.kinds.shelf import rotate_about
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

        motion.set_hand_targets(ctx, _hands_for_object(ctx, self.motion.at(ctx.t)))
        hands = tuple(ctx.memory["grasp"])
        self.inclination.update(ctx.t, np.array([motion.measured_hand(ctx, h)[:3, :3]
                                                 for h in hands]))
        incl = self.inclination.inclination_deg
        if math.isfinite(incl):
            self.max_inclination = max(self.max_inclination, incl)
        _update_belief(ctx)
        if not self.motion.done(ctx.t):
            return None
        self.mem["T_object"] = self.motion.T_end
        return self.finish(ctx)

    def finish(self, ctx) -> str | None:
        """At the end of the motion: ``contact-lost`` if the hands no longer grip."""
        if _grip_force(ctx) < MIN_GRIP_FORCE_N:
            ctx.memory["release_reason"] = "contact-lost"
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
        from csgc.estimators import create
        from csgc.strategies import motion
        from csgc.strategies.kinds import behaviour_for

        self.kind = behaviour_for(ctx.object["kind"])
        self.mem = _pivot_memory(ctx)
        self.first = ctx.phase.states[0].endswith("1")
        _stiff_hands(ctx)
        _update_belief(ctx)
        belief = ctx.beliefs[ctx.object_name]
        if self.first or "inclination" not in self.mem:
            incl = create("inclination", threshold_deg=3 * TILT_DEG)
            incl.set_reference(np.array([motion.measured_hand(ctx, h)[:3, :3]
                                         for h in ctx.memory["grasp"]]))
            self.mem["inclination"] = incl
        # the object stands on its face where the hands say it is (not where the plan
        # said it would be: the hands lag under load, by up to 3 cm measured); the hands
        # hold still where they are, so the arms do not pull against the floor
        T = belief.T_world_object()
        T[2, 3] = 0.0
        self.mem["T_object"] = T
        motion.set_hand_targets(ctx, {h: motion.measured_hand(ctx, h)
                                      for h in ctx.memory["grasp"]})
        pose = (belief.x, belief.y, belief.yaw)
        goal = _objective_pose(ctx)
        if "path" not in self.mem:
            self.mem["path"] = self.kind.pivot_path(pose, goal)
        from csgc.strategies.kinds.shelf import pose_error

        err_m, err_rad = pose_error(pose, goal)
        ctx.publish(object_pose=[round(pose[0], 4), round(pose[1], 4),
                                 round(math.degrees(pose[2]), 2)],
                    pose_error_m=round(err_m, 4), pose_error_deg=round(math.degrees(err_rad), 2),
                    pivot_steps=self.mem["steps"])
        self.converged = (err_m <= ctx.objective.tolerance_m
                          and math.degrees(err_rad) <= ctx.objective.tolerance_deg)
        self.stage, self.t_stage = "settle", ctx.t
        if self.converged and not self.first:
            return
        stance = self.kind.stance(ctx.object, belief, motion.hands_of(ctx))
        here = motion.mid_feet_pose(ctx)
        far = math.hypot(stance[0] - here[0], stance[1] - here[1]) > STANCE_TOLERANCE_M
        turned = abs(math.remainder(stance[2] - here[2], math.tau)) > STANCE_TOLERANCE_RAD
        if far or turned:
            motion.walk_to(ctx, stance)
            self.stage = "walk"
            ctx.emit(ctx.t, "walk_planned", task=ctx.task.name, target=list(stance))

    def tick(self, ctx) -> str | None:
        if self.stage == "walk":
            if ctx.controller.walking or ctx.t - self.t_stage < 0.05:
                return None
            self.stage, self.t_stage = "settle", ctx.t
            return None
        if ctx.t - self.t_stage < SETTLE_S:
            return None
        if self.converged and not self.first:
            from csgc.strategies import motion

            motion.hold_grounded_object(ctx, tuple(ctx.memory["grasp"]))
            return "done"
        _update_belief(ctx)
        belief = ctx.beliefs[ctx.object_name]
        step = self.kind.plan_pivot_step(ctx.object, (belief.x, belief.y, belief.yaw),
                                         self.mem["path"], self.mem["last_corner"])
        self.mem["step"] = step
        ctx.emit(ctx.t, "pivot_step", task=ctx.task.name, corner=step.corner,
                 turn_deg=round(math.degrees(step.turn_rad), 2),
                 pose_after=[round(v, 4) for v in step.pose_after])
        return "done" if self.first else "not-converged"


def _corner_world(ctx: Any, T_object: np.ndarray, corner: int) -> np.ndarray:
    from csgc.strategies.kinds.shelf import bottom_corners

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
