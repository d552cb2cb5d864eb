"""Contact / grasp strategies (``sep->dbl-*`` transitions: OR contacts appear).

Motion Generator: move the hands from their pre-grasp poses onto the grasp frames, then
close the fingers (they stop on the handle). Transition Condition (paper Sec. IV-B,
Fig. 9 gamma/delta): once the finger encoders stop moving, the grasp state estimator
classifies each hand as the nearest reference posture (``success``, ``fail1``,
``fail2``); ``contact`` when every hand is ``success``, else ``grasp-failed`` (the
recovery arc releases and re-grasps).

On success the hands' poses in the object frame are remembered (``memory.grasp``),
so later phases can track the object through the hands. Every grasp, whatever its
outcome, is recorded with what its searches found (:mod:`csgc.strategies.grasp_attempts`):
the evidence of "object not found where believed". Before the hands move on, their wrist
F/T sensors are zeroed (free and still at the pre-grasp poses; :func:`motion.zero_wrists`).

Guarded approach (object kinds with ``approach_search_m > 0``, e.g. a door, whose knob
moves when touched): the hands go on past the grasp frames by up to that distance and
stop at the first touch (the wrist force against the approach rises by
``CONTACT_FORCE_N``); they then back off by the kind's ``touch_backoff_m`` (where the
first touch happens relative to a centred handle is the kind's geometry), and close. A handle the believed pose misplaces a little
(a door pushed open by a failed grasp) is found by touch.

Search along the handle (object kinds with ``bar_search_m > 0``, e.g. the basket, whose
long bars fix the hands across the bar but not along it): with the jaws open around the
bars the hands slide together along the kind's ``bar_search_dir`` (object frame) by up
to that distance and stop at the first touch (the wrist force against the slide rises
by ``CONTACT_FORCE_N``); where the hand is then, relative to a centred grasp, is the
kind's geometry (``bar_touch_m``), so the belief of the object is moved by the
difference (its position along the bars was known only through the robot's odometry),
and the hands go to the corrected grasp frames and close.

Search across the handle (object kinds with ``depth_search_m > 0``, e.g. the basket,
whose bars the hands take from opposite sides): the bar-search fixes the belief along
the bars only, and the jaws do not centre a bar along the approach (a bar 2 cm out of
the jaws' centre reads fail2, 2 cm in a deep grasp far from success). So, before the
bar-search, the open hands go on along their approach axes by up to that distance,
each stopping where its bar meets the palm (:class:`csgc.strategies.touch_search.TouchSearch`);
where each hand is then, beyond its grasp frame, against :func:`depth_touch_m` (the robot's palm)
tells how far along its approach the bar really is; the belief moves by the hands' mean
and the hands go to the corrected grasp frames and close.
"""

from __future__ import annotations

import numpy as np

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.grasp_attempts import GraspAttempt, Search, attempts
from csgc.strategies.registry import register_strategy
from csgc.strategies.stages import Stages

CLOSE_TIMEOUT_S = 2.0
"""Longest wait for the fingers to stop after closing (s)."""
SERVO_GAIN = 4.0
"""Integral gain of the measured-hand correction before closing (1/s; kinds with
``grasp_servo_s``)."""
SERVO_MAX_CORRECTION_M = 0.05
SERVO_TOLERANCE_M = 0.005
SERVO_STOP_FORCE_N = 6.0
"""The correction stops when a wrist force changes by this much (N): a hand pushing a
tall shelf's bar at 1 m tips it over from ~30 N."""
CONTACT_FORCE_N = 1.0
"""Guarded approach: wrist force against the approach axis that means a touch (N); below
the 1.2 N that starts a door with 1 N m of hinge friction moving."""
GUARD_ARMED_AFTER_M = 0.005
"""The guard counts touches once the hand has moved this far along its approach (m): the
wrist reading jumps by up to ~2.6 N for ~50 ms as the approach starts (the hand's start
from rest), while the handle is still ``pre_grasp_m`` ahead."""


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

    def __init__(self) -> None:
        self.stage = Stages(("approach", "bar-search", "depth-search", "close"))

    def enter(self, ctx) -> None:
        from csgc.estimators import GraspStateEstimator
        from csgc.strategies import motion
        from csgc.strategies.kinds import behaviour_for

        self.hands = motion.hands_of(ctx)
        motion.zero_wrists(ctx, self.hands)  # free and still at the pre-grasp poses
        self.kind = behaviour_for(ctx.object["kind"])
        self.motion = motion.HandMotion()
        belief = ctx.beliefs[ctx.object_name]
        self.grasps = self.kind.grasp_frames(ctx.object, belief, self.hands)
        self.search_m = float(self.kind.approach_search_m)
        self.attempt = GraspAttempt(t=ctx.t, believed=belief.as_list(), handles_m={
            h: [float(v) for v in T[:3, 3]] for h, T in self.grasps.items()})
        goals = self.grasps
        if self.search_m > 0.0:
            self.attempt.searches.append(Search("approach", self.search_m))
            goals = {h: _moved_along_approach(T, self.search_m) for h, T in self.grasps.items()}
            # the wrist reading along the approach before any touch (hand weight, bias)
            self.force_bias = {h: self._push_on_hand(ctx, h) for h in self.hands}
            self.approach_start = {h: motion.measured_hand(ctx, h)[:3, 3].copy()
                                   for h in self.hands}
            self.touched: dict[str, float] = {}
        # kinds with ``grasp_servo_s > 0`` (the shelf): before the jaws close, the command
        # is corrected by the measured hands' error until they are on the grasp frames
        self.servo_s = float(self.kind.grasp_servo_s)
        self.servo_t0: float | None = None
        self.bar_search_m = float(self.kind.bar_search_m)
        self.bar_searched = False
        self.depth_search_m = float(self.kind.depth_search_m)
        self.depth_searched = False
        self.search = None
        self.motion.move(ctx, goals, speed_mps=0.08)
        self.classifiers = {
            h: GraspStateEstimator.for_hand(ctx.robot.grasp_references, h,
                                            ctx.robot.hands[h].joints) for h in self.hands}
        self.stage.go("approach", ctx.t)

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        self.motion.tick(ctx)
        if self.stage.is_("bar-search"):
            if self.search.tick(ctx):
                self._end_bar_search(ctx)
            return None
        if self.stage.is_("depth-search"):
            if self.search.tick(ctx):
                self._end_depth_search(ctx)
            return None
        if self.stage.is_("approach"):
            if self.search_m > 0.0:
                self._guard(ctx)
            # across the bars first: a hand 2.8 cm out of its bar had its fingertips
            # short of the notch, and its slide along the bar met nothing (measured)
            if self.motion.done(ctx) and self.stage.elapsed(ctx.t) > 0.2 and \
                    self.depth_search_m > 0.0 and not self.depth_searched:
                self._start_depth_search(ctx)
                return None
            if self.motion.done(ctx) and self.stage.elapsed(ctx.t) > 0.2 and \
                    self.bar_search_m > 0.0 and not self.bar_searched:
                self._start_bar_search(ctx)
                return None
            if self.motion.done(ctx) and self.stage.elapsed(ctx.t) > 0.2 and \
                    self.servo_s > 0.0 and self.servo_t0 is None:
                self.servo_t0 = ctx.t
                self.correction = {h: np.zeros(3) for h in self.hands}
                self.servo_f0 = {h: motion.hand_force_world(ctx, h) for h in self.hands}
            if self.servo_t0 is not None and not self._servo(ctx):
                return None
            if self.motion.done(ctx) and self.stage.elapsed(ctx.t) > 0.2:
                errors = {h: motion.position_error(motion.measured_hand(ctx, h), self.grasps[h])
                          for h in self.hands}
                ctx.emit(ctx.t, "grasp_closing", task=ctx.task.name, hand_error_m=errors)
                self.attempt.hand_error_m = dict(errors)
                motion.set_fingers(ctx, self.hands, closed=True)
                motion.hold_grounded_object(ctx, self.hands)
                self.stage.go("close", ctx.t)
            return None
        for h, est in self.classifiers.items():
            est.update(ctx.t, np.asarray(ctx.frame.hand_q[h], dtype=float))
        settled = all(e.ready for e in self.classifiers.values())
        if not settled and self.stage.elapsed(ctx.t) < CLOSE_TIMEOUT_S:
            return None
        states = {h: e.estimate() for h, e in self.classifiers.items()}
        labels = {h: s["grasp_state"] for h, s in states.items()}
        self.attempt.t, self.attempt.labels = ctx.t, dict(labels)
        attempts(ctx.memory).append(self.attempt)
        ctx.publish(grasp_state=labels,
                    grasp_distances={h: s["grasp_distances"] for h, s in states.items()})
        # for the report (Fig. 9 gamma/delta): what the classifier compared, per hand
        ctx.emit(ctx.t, "grasp_classified", task=ctx.task.name, phase=ctx.phase.name,
                 t_close=self.stage.t0, hands={
                     h: {"label": s["grasp_state"], "distances_rad": s["grasp_distances"],
                         "stable": s["grasp_stable"],
                         "q_rad": [float(v) for v in ctx.frame.hand_q[h]],
                         "references_rad": {
                             lab: [float(v) for v in ref] for lab, ref in
                             zip(self.classifiers[h].labels, self.classifiers[h].reference_angles)}}
                     for h, s in states.items()})
        if all(label == "success" for label in labels.values()):
            T_wo = ctx.beliefs[ctx.object_name].T_world_object()
            ctx.memory.grasp = {
                h: np.linalg.inv(T_wo) @ motion.measured_hand(ctx, h) for h in self.hands}
            ctx.memory.grasp_hands = self.hands
            return "contact"
        ctx.memory.release_reason = "grasp-failed"
        ctx.memory.grasp_failures = ctx.memory.grasp_failures + 1
        if self.kind.relocalise_on_failed_grasp:
            relocalise_from_closed_hands(ctx, self.kind, self.hands, labels)
        return "grasp-failed"

    def _servo(self, ctx) -> bool:
        """One tick of the measured-hand correction; True when done (on the frames, or
        out of time). The commanded hands stop 2-4 cm short of the shelf's bars (the
        arms' tracking), and a bar that far out in the jaws read fail2 (measured)."""
        from csgc.strategies import motion

        targets, errors = motion.corrected_hand_targets(
            ctx, {h: self.grasps[h] for h in self.hands}, self.correction, SERVO_GAIN,
            SERVO_MAX_CORRECTION_M)
        worst = max(errors.values(), default=0.0)
        touched = max(float(np.linalg.norm(motion.hand_force_world(ctx, h) - self.servo_f0[h]))
                      for h in self.hands)
        if touched > SERVO_STOP_FORCE_N:
            # a hand presses on the object: close here rather than shove it
            motion.set_hand_targets(ctx, {h: motion.reference_hand(ctx, h) for h in self.hands})
            return True
        motion.set_hand_targets(ctx, targets)
        return worst <= SERVO_TOLERANCE_M or ctx.t - self.servo_t0 >= self.servo_s

    def _push_on_hand(self, ctx, hand: str) -> float:
        """Wrist force against the hand's approach axis (N; > 0 pushes the hand back)."""
        from csgc.strategies import motion

        T = motion.measured_hand(ctx, hand)
        return -float(motion.hand_force_world(ctx, hand) @ T[:3, 0])

    def _guard(self, ctx) -> None:
        """Stop each searching hand where it touches the handle, then back it off."""
        from csgc.strategies import motion

        for h in self.hands:
            if h in self.touched:
                continue
            T = motion.measured_hand(ctx, h)
            if float((T[:3, 3] - self.approach_start[h]) @ T[:3, 0]) < GUARD_ARMED_AFTER_M:
                continue
            push = self._push_on_hand(ctx, h) - self.force_bias[h]
            if push < CONTACT_FORCE_N:
                continue
            self.touched[h] = ctx.t
            back = _moved_along_approach(motion.measured_hand(ctx, h),
                                         -float(self.kind.touch_backoff_m))
            self.motion.move(ctx, {h: back}, speed_mps=0.08, min_s=0.3)
            beyond = float((back[:3, 3] - self.grasps[h][:3, 3]) @ back[:3, 0])
            self.attempt.searches[0].touched_m[h] = beyond
            ctx.emit(ctx.t, "grasp_touch", task=ctx.task.name, hand=h, force_n=push,
                     beyond_grasp_m=beyond)


    # ------------------------------------------------------------ search along the bars
    def _bar_direction(self, ctx) -> np.ndarray:
        R = ctx.beliefs[ctx.object_name].T_world_object()[:3, :3]
        d = R @ np.asarray(self.kind.bar_search_dir, dtype=float)
        return d / np.linalg.norm(d)

    def _start_bar_search(self, ctx) -> None:
        from csgc.strategies.touch_search import TouchSearch

        d = self._bar_direction(ctx)
        self.bar_dir = d
        speed = float(self.kind.bar_search_speed_mps)
        self.search = TouchSearch(ctx, self.motion, self.grasps, {h: d for h in self.hands},
                                  self.bar_search_m, speed)
        self.stage.go("bar-search", ctx.t)

    def _end_bar_search(self, ctx) -> None:
        """All hands touched (or the slide is over): move the belief along the bars by
        the measured offset and go to the corrected grasps."""
        d = self.bar_dir
        belief = ctx.beliefs[ctx.object_name]
        touched = self.search.touched
        self.attempt.searches.append(Search("along-bars", self.bar_search_m, dict(touched)))
        if touched:
            shift = float(np.mean(list(touched.values()))) - float(self.kind.bar_touch_m)
            belief.x += shift * float(d[0])
            belief.y += shift * float(d[1])
            ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name, by="bar-touch",
                     touched_at_m=dict(touched), shift_m=shift, belief=belief.as_list())
        else:
            ctx.emit(ctx.t, "bar_touch_not_found", task=ctx.task.name,
                     searched_m=self.bar_search_m)
        self.bar_searched = True
        self._approach_corrected(ctx, belief, speed_mps=0.03)

    def _approach_corrected(self, ctx, belief, speed_mps: float) -> None:
        """After a touch search: the hands go to the grasp frames of the corrected belief
        (m/s) and the approach goes on from there."""
        self.grasps = self.kind.grasp_frames(ctx.object, belief, self.hands)
        self.motion.move(ctx, self.grasps, speed_mps=speed_mps, min_s=0.5)
        self.stage.go("approach", ctx.t)

    # ------------------------------------------------------------ search across the bars
    def _start_depth_search(self, ctx) -> None:
        """The open hands go on along their approach axes (each towards the object's
        inside) until the bar meets the palm."""
        from csgc.strategies.touch_search import TouchSearch

        dirs = {h: self.grasps[h][:3, 0].copy() for h in self.hands}
        speed = float(self.kind.depth_search_speed_mps)
        self.search = TouchSearch(ctx, self.motion, self.grasps, dirs, self.depth_search_m,
                                  speed)
        self.stage.go("depth-search", ctx.t)

    def _end_depth_search(self, ctx) -> None:
        """Each touching hand found its bar ``touched - depth_touch_m`` further along its
        approach than believed: the object moved by that along the approach. The belief
        moves by the mean of what the hands imply (horizontal part; the hands approach
        from opposite sides, so a hand's tracking error along its approach is averaged
        out with the other's) and the hands go to the corrected grasps."""
        belief = ctx.beliefs[ctx.object_name]
        touched = self.search.touched
        self.attempt.searches.append(Search("across-bars", self.depth_search_m, dict(touched)))
        if touched:
            expected = depth_touch_m(ctx.robot)
            moves = [(s - expected) * self.search.dirs[h] for h, s in touched.items()]
            shift = np.mean(moves, axis=0)
            shift[2] = 0.0
            belief.x += float(shift[0])
            belief.y += float(shift[1])
            ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name, by="depth-touch",
                     touched_at_m=dict(touched), shift_m=[float(v) for v in shift[:2]],
                     belief=belief.as_list())
        else:
            ctx.emit(ctx.t, "depth_touch_not_found", task=ctx.task.name,
                     searched_m=self.depth_search_m)
        self.depth_searched = True
        # straight back along the approach, the bar between the open jaws: approach speed
        self._approach_corrected(ctx, belief, speed_mps=0.08)


def relocalise_from_closed_hands(ctx, kind, hands: tuple[str, ...],
                                 labels: dict[str, str]) -> bool:
    """After a failed grasp: move the belief of the object (position only, heading kept)
    so that its bars sit where the hands that did close on a bar (``success``) hold
    them: the bar's centre from the hand's measured pose and its two jaw encoders
    (:func:`csgc.strategies.kinds.shelf.handle_in_hand`), against the kind's
    ``bar_frames`` at the belief. The mean over those hands; nothing when none closed
    on its bar or their jaw angles fit no two-jaw contact (a jaw blocked on a panel's
    edge). The re-grasp that follows then goes to the corrected grasps. Returns whether
    the belief moved."""
    from csgc.strategies import motion
    from csgc.strategies.geometry import handle_in_hand

    belief = ctx.beliefs[ctx.object_name]
    believed = kind.bar_frames(ctx.object, belief, hands)
    radius = 0.5 * float(ctx.robot.handle_diameter_m)
    shifts, in_hand = [], {}
    for h in hands:
        if labels.get(h) != "success":
            continue
        q = np.asarray(ctx.frame.hand_q[h], dtype=float)
        fit = handle_in_hand(ctx.robot.hand_geometry, radius, float(q[0]), float(q[1]))
        if fit is None:
            continue
        T = motion.measured_hand(ctx, h)
        bar = T[:3, 3] + T[:3, :3] @ np.array([fit[0], 0.0, fit[1]])
        shifts.append(bar[:2] - believed[h][:2, 3])
        in_hand[h] = [round(100 * float(v), 2) for v in fit]
    if not shifts:
        return False
    shift = np.mean(shifts, axis=0)
    before = belief.as_list()
    belief.x += float(shift[0])
    belief.y += float(shift[1])
    # measured in the present odometry frame: the heading drift from here on is what a
    # later re-location corrects
    belief.heading_drift_rad = motion.heading_drift(ctx)
    ctx.emit(ctx.t, "belief_relocalised", task=ctx.task.name, by="failed-grasp-bars",
             hands=sorted(in_hand), bar_in_hand_cm=in_hand,
             shift_m=[round(float(v), 4) for v in shift], before=before,
             belief=belief.as_list())
    return True


def depth_touch_m(robot) -> float:
    """How far past a centred grasp (m, along the approach) the open hand is when a bar
    meets its palm: the robot's ``hand_geometry.palm_to_grasp_m`` less the radius of its
    reference handle (``handle_diameter_m``; the task file gives no bar diameters)."""
    return float(robot.hand_geometry.palm_to_grasp_m) - 0.5 * float(robot.handle_diameter_m)


def _moved_along_approach(T: np.ndarray, distance_m: float) -> np.ndarray:
    """``T`` moved ``distance_m`` along its own x (approach) axis."""
    out = np.array(T, dtype=float, copy=True)
    out[:3, 3] += distance_m * out[:3, 0]
    return out
