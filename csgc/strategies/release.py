"""Release strategies: ``dbl-*->sep`` (OR contacts disappear) and ``sep2-manip``
(the releasing half of the sep phases).

``dbl-f->sep`` opens the hands, waits for the fingers to open, and draws the hands back
along their approach axis (``released``); after a failed grasp (the hands hold nothing)
it draws them back first and opens them then. ``sep2-manip`` brings the arms back to the
standing posture (first raising the hands and stepping back when they would come down
over a known object, e.g. the deck a basket was put on) and decides where the graph goes next: ``done`` when the task ended
normally, ``retry`` to re-reach and re-grasp after an error (recovery heuristic),
``switch`` to the next primitive by priority after an error that re-trying cannot fix
(``tumbling``, ``joint-overload``: multi-primitive heuristic).
"""

from __future__ import annotations

import math

import numpy as np

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.kinds.base import DEFAULT_RETREAT_M as RETREAT_M
from csgc.strategies.registry import register_strategy
from csgc.strategies.stages import Stages

OPEN_WAIT_S = 0.5
EASE_MIN_S = 0.5
EASE_SPEED_MPS = 0.25
"""Shortest time the references take to come back to the measured hands (s)."""
RAISED_M = 0.15
"""A hand this much above its standing pose (m) withdraws horizontally before lowering."""
WITHDRAW_FRACTION = 0.75
"""Fraction of the horizontal way to the standing pose done at the raised height (the
lowering without a step back)."""
STEP_BACK_RAISE_M = 0.12
"""Before stepping back, the opened hands rise this much (m), straight up (at a basket's
handles the finger links are 5 cm below the bars). They used to draw back 75% of the way
toward their standing poses at that height too, keeping the grasp orientation: close to
the body at 1.14 m, palms facing each other, both shoulder rolls (1.79 of 1.8 rad), both
wrist rolls (1.3 of 1.3) and the chest pitch (-0.2 of -0.2) sat on their limits for the
7 s of the step back and the lowering, until the whole-body solve escaped them with a
flip of the arms at the 5 rad/s velocity cap (truth probe, paper task 2, t = 177.7 s): the
feet spun 5.7 deg on the floor (the trunk rose 2.9 cm, a sole unloaded in turn), which
the odometry (heading from the plan) never saw, and the shelf of task 3, 3.4 m away, was
then believed 31 cm off (4.6 cm after the reach's IMU heading correction). Drawn back
by the step back instead (:func:`way_down_step_back`), the arms stay as at the grasp:
the robot's true heading then moved 0.2 deg and its feet 0.1 cm from the odometry
over the whole retreat (same probe)."""
STEP_BACK_INCREMENT_M = 0.05
MAX_STEP_BACK_M = 0.4
"""The retreat steps back in increments of this, at most this far (m)."""
SWITCH_REASONS = frozenset({"tumbling", "joint-overload"})
"""Errors answered by switching primitive rather than re-trying the same one."""


@register_strategy
class Release(ManipulationStrategy):
    name = "release"
    family = "release"
    description = "open the hands and move them off the object"
    serves = (
        PhasePattern("dbl-f->sep"),
        PhasePattern("dbl-l->sep"),
        PhasePattern("dbl-p->sep"),
        PhasePattern("co->sep"),
    )
    outcomes = frozenset({"released"})
    estimators = ()
    implemented = True

    def __init__(self) -> None:
        self.stage = Stages(("ease", "back-first", "open", "open-last", "back"))

    def enter(self, ctx) -> None:
        from csgc.strategies import motion

        self.hands = motion.hands_of(ctx)
        update = {"hand_forces_ref": {}, "follow_hands": False}
        motion.update_inputs(ctx, **update)
        # hold the hands where they are: a phase that pushed kept its targets ahead of
        # the hands (force / stiffness); freed by the opening, they jumped forward and
        # shoved the object (a pushed shelf tipped to 10 deg after the release, measured)
        # (the impedance's displacement is part of the measured pose: zero it with them)
        motion.set_hand_targets(ctx, {h: motion.reference_hand(ctx, h) for h in self.hands})
        for h in self.hands:
            ctx.port.reset_admittance(h)
        self.motion = motion.HandMotion()
        self.held = ctx.memory.take_grasp()
        empty = _closed_on_nothing(ctx)
        if _eases_to_measured(ctx) and not empty:
            # the hands' references ran ahead of the hands (10-13 cm after pushing a
            # shelf: the arms yield under the load): still closed (and still holding a
            # grounded object: no hand-force ZMP term, damped impedance, freed only as
            # they open), the references first come back to the measured hands, so the
            # opening hands do not spring forward
            self.motion.move(ctx, {h: motion.measured_hand(ctx, h) for h in self.hands},
                             speed_mps=EASE_SPEED_MPS, min_s=EASE_MIN_S)
            self.stage.go("ease", ctx.t)
            return
        motion.free_hands(ctx, self.hands)
        if empty:
            # the hands hold nothing: draw them back first, so that jaws that closed in
            # front of a handle do not strike it (and move it) as they open
            self.motion.move(ctx, self._backed_off(ctx), speed_mps=0.1)
            self.stage.go("back-first", ctx.t)
            return
        motion.set_fingers(ctx, self.hands, closed=False)
        self.stage.go("open", ctx.t)

    def _backed_off(self, ctx) -> dict:
        """The hands' commanded poses drawn back by ``RETREAT_M`` along their approach
        (or as the object kind says: :func:`_kind_back_off`)."""
        from csgc.strategies import motion

        goals = {}
        for h in self.hands:
            T = motion.reference_hand(ctx, h).copy()
            direction, distance = _kind_back_off(ctx, T)
            T[:3, 3] -= distance * direction
            goals[h] = T
        return goals

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        self.motion.tick(ctx)
        if self.stage.is_("ease"):
            if self.held:
                # still holding: the belief follows the hands (the object moves as the
                # push force fades: 2.5 cm for a pushed shelf, measured)
                kind = _kind_of(ctx)
                measured = {h: motion.measured_hand(ctx, h) for h in self.held}
                belief = ctx.beliefs[ctx.object_name]
                kind.belief_from_hands(ctx.object, belief, measured, self.held)
                if kind.relocalise_heading:
                    # measured in the present odometry frame: the IMU's heading drift
                    # from here on is what a later re-location corrects
                    belief.heading_drift_rad = motion.heading_drift(ctx)
            if self.motion.done(ctx):
                motion.free_hands(ctx, self.hands)
                motion.set_fingers(ctx, self.hands, closed=False)
                self.stage.go("open", ctx.t)
            return None
        if self.stage.is_("back-first"):
            if self.motion.done(ctx):
                motion.set_fingers(ctx, self.hands, closed=False)
                self.stage.go("open-last", ctx.t)
            return None
        if self.stage.is_("open-last"):
            return "released" if self.stage.elapsed(ctx.t) >= OPEN_WAIT_S else None
        if self.stage.is_("open"):
            if self.stage.elapsed(ctx.t) < OPEN_WAIT_S:
                return None
            self.motion.move(ctx, self._backed_off(ctx), speed_mps=0.1)
            self.stage.go("back")
            return None
        return "released" if self.motion.done(ctx) else None


def _closed_on_nothing(ctx) -> bool:
    """Whether the release follows a failed grasp whose hands all closed on air (``fail1``
    in the last published ``grasp_state``). A hand that reads ``success`` or ``fail2``
    has its jaws round something: drawn back closed, it drags the object (a basket moved
    so that the three re-grasps closed on air, measured; the shelf likewise), so those
    hands open first, as after any other release."""
    from csgc.strategies import motion

    if ctx.memory.release_reason != "grasp-failed":
        return False
    labels = (ctx.estimates or {}).get("grasp_state") or {}
    return all(labels.get(h, "fail1") == "fail1" for h in motion.hands_of(ctx))


def _kind_of(ctx):
    from csgc.strategies.kinds import behaviour_for

    return behaviour_for(ctx.object["kind"])


def _kind_back_off(ctx, T_hand) -> tuple:
    """(unit direction (3,), distance (m)) the released hand draws back along (world):
    the object kind's ``release_back_off`` (by default its approach axis, by
    ``RETREAT_M``)."""
    return _kind_of(ctx).release_back_off(ctx.object, ctx.beliefs[ctx.object_name], T_hand)


def _eases_to_measured(ctx) -> bool:
    """Whether the hands' references come back to the measured hands before they open:
    the object kind's ``release_eases_to_measured`` (default False), and always after a
    push stopped on joint overload (the arm yielded under a load at its limit: the
    reference ran ahead of the hand, 65 N on one arm; opened, the hand sprang forward
    and its palm shoved the cart 4.6 cm and turned it 4 deg, measured)."""
    return bool(_kind_of(ctx).release_eases_to_measured) or \
        ctx.memory.release_reason == "joint-overload"


def _lands_on(model, belief, xy: np.ndarray, z: float, z_from: float) -> bool:
    """Whether a hand coming down from height ``z_from`` (m) to world ``xy`` (m) and
    height ``z`` (m) would land on the known object: from above its top onto its
    footprint (:func:`csgc.strategies.clearance.over_object`). Hands beside a taller
    object (a shelf) do not come down onto it."""
    from csgc.strategies.clearance import object_top, over_object

    top = object_top(model, belief)
    return top is not None and z_from >= top and over_object(model, belief, xy, z)


def step_back_distance(ctx, standing: dict[str, np.ndarray],
                       current: dict[str, np.ndarray]) -> float:
    """How far (m) the robot must step back along its heading so that none of its hands,
    lowered from their ``current`` poses to their ``standing`` poses (4x4, world), comes
    down onto a known object (footprint and top from the task file's model, pose from
    the robot's belief): 0 when they are clear; ``MAX_STEP_BACK_M`` at most.

    Putting a basket on a cart's deck leaves the robot against the deck; its standing
    hands (beside the hips, 0.6 m up) then sit at the deck's edge below its top, and the
    way down from the handles swept the right hand into the deck (up to 240 N measured,
    shoving the placed basket 15 cm and turning the robot 10 deg)."""
    from csgc.strategies import motion

    _, _, yaw = motion.mid_feet_pose(ctx)
    back = -np.array([math.cos(yaw), math.sin(yaw)])
    objects = ctx.objects or {}
    beliefs = ctx.beliefs or {}
    d = 0.0
    while d <= MAX_STEP_BACK_M + 1e-9:
        if not any(_lands_on(model, beliefs.get(name), T[:2, 3] + d * back,
                             T[2, 3], current[h][2, 3])
                   for name, model in objects.items() for h, T in standing.items()):
            return d
        d += STEP_BACK_INCREMENT_M
    return MAX_STEP_BACK_M


def way_down_step_back(ctx, raised: dict[str, np.ndarray],
                       standing: dict[str, np.ndarray], samples: int = 21) -> float:
    """How far (m) the robot must step back along its heading so that the straight way
    of each hand from its ``raised`` pose down to its ``standing`` pose (4x4, world; both
    move back with the feet) passes over no known object below its top (footprint and top
    from the task file's model, pose from the robot's belief); ``MAX_STEP_BACK_M`` at
    most. The hands are drawn back by the step back itself, not by the arms."""
    from csgc.strategies import motion

    _, _, yaw = motion.mid_feet_pose(ctx)
    back = -np.array([math.cos(yaw), math.sin(yaw)])
    objects = ctx.objects or {}
    beliefs = ctx.beliefs or {}
    ways = [(np.asarray(raised[h])[:3, 3], np.asarray(standing[h])[:3, 3]) for h in raised]
    s = np.linspace(0.0, 1.0, samples)
    d = 0.0
    while d <= MAX_STEP_BACK_M + 1e-9:
        if not any(_lands_on(model, beliefs.get(name), a[:2] + u * (b[:2] - a[:2]) + d * back,
                             a[2] + u * (b[2] - a[2]), a[2])
                   for name, model in objects.items() for a, b in ways for u in s):
            return d
        d += STEP_BACK_INCREMENT_M
    return MAX_STEP_BACK_M


def _withdraws_raised_hands(ctx) -> bool:
    """Whether raised hands draw back at their height first (the object kind's
    ``retreat_withdraws_raised_hands``, default True).

    A kind says False when nothing lies under its released hands and their grasp
    orientation cannot be held close to the body: the shelf's bars are gripped with the
    approach axis horizontal and turned 35 deg inwards; drawn back at 1 m with that
    orientation, the shoulders and wrists reached their joint limits, and the whole-body
    solve moved the trunk for the hands until the COM error passed 3 cm (measured, the
    retreat after the tumbling release). Such hands go straight to the standing pose,
    position and orientation together."""
    return bool(_kind_of(ctx).retreat_withdraws_raised_hands)


@register_strategy
class Retreat(ManipulationStrategy):
    name = "retreat"
    family = "release"
    description = "step back to the key posture; finish, retry, or switch primitive"
    serves = (PhasePattern("sep-manip", role="release"),)
    outcomes = frozenset({"done", "retry", "switch"})
    estimators = ()
    implemented = True

    def __init__(self) -> None:
        self.stage = Stages(("wait-walk", "raise", "step-back", "withdraw", "lower"))

    def enter(self, ctx) -> None:
        from csgc.strategies import motion

        self.hands = motion.hands_of(ctx)
        motion.update_inputs(ctx, payload=None)
        self.motion = motion.HandMotion()
        self.t0 = ctx.t
        if ctx.port.walking:
            # a phase that ended early (tumbling) left its walk finishing its steps in
            # place: the standing poses are on the feet where that walk ends, which the
            # controller knows only once it has ended (standing poses taken now were on
            # the feet of the walk's start: 20-35 cm behind and turned from the real
            # ones after a pushed shelf turned the stance, measured; the hands pulled to
            # them strained the arms, and the jump back at the next phase failed the
            # whole-body solve). The hands hold their poses until the walk ends.
            self.stage.go("wait-walk")
            return
        self._start(ctx)

    def _start(self, ctx) -> None:
        from csgc.strategies import motion

        self.standing = {h: motion.standing_hand(ctx, h) for h in self.hands}
        now = {h: motion.reference_hand(ctx, h) for h in self.hands}
        self.back_m = step_back_distance(ctx, self.standing, now)
        if self.back_m > 0.0:
            # first straight up, clear of the object's top, keeping the grasp orientation
            # (see STEP_BACK_RAISE_M: drawn back toward the body at that height as well, the
            # arms sat on their joint limits); the step back then takes them back far
            # enough for the straight way down to the standing poses to clear the object
            raised = {}
            for h in self.hands:
                T = now[h].copy()
                T[2, 3] += STEP_BACK_RAISE_M
                raised[h] = T
            self.back_m = max(self.back_m, way_down_step_back(ctx, raised, self.standing))
            self.motion.move(ctx, raised)
            self.stage.go("raise")
            return
        self._lower(ctx)

    def _step_back(self, ctx) -> None:
        """The hands ride on the walking frame where they are (raised) while
        the feet step back ``back_m``; the standing poses are taken again on the new feet.
        That frame sways with the COM (7-10 cm sideways, measured): raised only 8 cm, an
        opened hand swept a basket's bar end. Held still in the world instead, the arms
        reached 15 cm further as the body stepped back and the whole-body solve lost the
        COM (3.0 cm, measured)."""
        from csgc.control.inputs import HandTarget
        from csgc.strategies import motion

        self.motion = motion.HandMotion()
        F_inv = np.linalg.inv(np.asarray(ctx.port.walk_hand_frame()))
        current = dict(ctx.port.inputs.hand_targets or {})
        for h in self.hands:
            current[h] = HandTarget(F_inv @ motion.reference_hand(ctx, h), "walk")
        motion.update_inputs(ctx, hand_targets=current)
        x, y, yaw = motion.mid_feet_pose(ctx)
        back = self.back_m
        motion.walk_to(ctx, (x - back * math.cos(yaw), y - back * math.sin(yaw), yaw))
        ctx.emit(ctx.t, "retreat_step_back", task=ctx.task.name, distance_m=back)
        self.stage.go("step-back")
        self.t_walk = ctx.t

    def _lower(self, ctx, withdraw: bool = True) -> None:
        from csgc.strategies import motion

        self.standing = {h: motion.standing_hand(ctx, h) for h in self.hands}
        # raised hands (e.g. over a cart's deck after putting a basket on it) first draw
        # back toward the body at their height, so that they do not sweep through the
        # support on the straight way down; after a step back they are clear of it
        # already (drawn back a second time at 1.1 m, the whole-body solve lost the COM)
        vias = {}
        if withdraw and _withdraws_raised_hands(ctx):
            for h in self.hands:
                T = motion.reference_hand(ctx, h).copy()
                if T[2, 3] - self.standing[h][2, 3] > RAISED_M:
                    T[:2, 3] += WITHDRAW_FRACTION * (self.standing[h][:2, 3] - T[:2, 3])
                    vias[h] = T
        self.stage.go("withdraw" if vias else "lower")
        self.motion.move(ctx, vias or self.standing)
        self.t0 = ctx.t

    def tick(self, ctx) -> str | None:
        from csgc.strategies import motion

        if self.stage.is_("wait-walk"):
            if not ctx.port.walking:
                self._start(ctx)
            return None
        if self.stage.is_("raise"):
            self.motion.tick(ctx)
            if self.motion.done(ctx):
                self._step_back(ctx)
            return None
        if self.stage.is_("step-back"):
            if ctx.t - self.t_walk > 0.1 and not ctx.port.walking:
                self._lower(ctx, withdraw=False)
            return None
        self.motion.tick(ctx)
        if self.stage.is_("withdraw") and self.motion.done(ctx):
            self.stage.go("lower")
            self.motion.move(ctx, self.standing)
            return None
        if not self.stage.is_("lower") or not self.motion.done(ctx) or ctx.t - self.t0 < 0.5:
            return None
        motion.release_hand_targets(ctx, self.hands)
        reason = ctx.memory.take_release_reason()
        if reason is None:
            return "done"
        ctx.emit(ctx.t, "recovery", task=ctx.task.name, phase=ctx.phase.name, reason=reason)
        if reason in SWITCH_REASONS and ctx.task.next_phase(ctx.phase.name, "switch"):
            return "switch"
        return "retry"
