"""The push-pull's re-try around a fixed obstacle (paper Sec. V-C (b-1)): a mixin of
:class:`csgc.strategies.push.PushPull`, whose state (``path``, ``goal``, ``hands``,
``resistance``, ``turning``, ``push_force_n``, the walk schedule) it uses.

While the plan travels, :class:`csgc.strategies.obstacle_detection.BlockedPushDetector`
watches the measured push (wrist forces) against the estimated resistance and the
believed pose against the plan. When the push is blocked, the robot, in the same phase
and without letting go:

1. stops the walk and takes the plan back to where the object is (the hands stop
   pressing: the hold has no push force reference); the resistance estimator goes back
   to its state of before the contact (:data:`ROLLBACK_S`);
2. estimates the contact point from the believed pose and the hands' wrenches averaged
   over the last :data:`WRENCH_WINDOW_S` (:func:`csgc.strategies.obstacle_location.locate_contact`)
   and publishes it (world frame, with its stated bounds);
3. re-plans the Objective Motion around every contact met so far
   (:func:`csgc.strategies.detour.plan_detour`) to the same goal: after backing off by
   the arms and :data:`STOP_HOLD_S` for the walk to stop, each leg of the detour is walked
   on its own; its end (world-fixed, through ``ctx.odometry_map``) is expressed in the
   odometry frame when the leg starts, so the heading drift of the legs before (the feet
   twist while the robot side-steps with the cart; the map takes the drift in while the
   robot stands) does not turn the rest of the way (measured on the bundled task: the
   whole detour as one walk ended 7.5 cm beside the goal, the belief 1 cm from it).

Events: ``push_blocked`` (the detection), ``resistance_rolled_back``,
``obstacle_estimated``, ``push_replanned``, ``detour_leg`` (each leg planned).
At most :data:`MAX_REPLANS` re-plans per phase; an object without a ``size_m`` footprint
is only stopped (no detour is planned) and the push goes on to its plan's end.

Frames: the controller's world (odometry) frame, z up; the published point is in the
world frame (through ``ctx.odometry_map`` when there is one). m, s, N.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

WRENCH_WINDOW_S = 0.5
"""The hands' wrenches are averaged over this long before the detection (s)."""
STOP_HOLD_S = 1.5
"""The object holds this long after backing off before the detour, for the walk to stop (s)."""
LEG_SETTLE_S = 0.3
"""The robot stands this long after a leg's walk before the next leg is planned (s): the
odometry map takes in the leg's heading drift meanwhile."""
MAX_REPLANS = 2
ROBOT_HALF_WIDTH_M = 0.3
"""Half-width (m) of the pushing robot's swept region about its mid-feet line (the body's
0.27 m plus some sway; csgc.strategies.walk_obstacles.WALL_CLEARANCE_M's 0.40 m
includes more)."""
ROBOT_BEHIND_M = 0.25
"""How far the robot's region reaches behind its mid-feet point (m): the heels, the step."""
WATCH_MIN_SPEED_FRACTION = 0.5
"""The blocked-push watch runs while the plan travels at least this fraction of its speed."""
SNAPSHOT_PERIOD_S = 0.25
"""While travelling, the resistance estimator's state is kept this often (s)..."""
ROLLBACK_S = 0.8
"""...and on a detection it goes back to the state of at least this long before the
detector's onset (s): the contact began up to the detector's window (0.6 s) before the
onset, and the estimator's samples span its own window (0.4 s) centred 0.2 s back
(measured: the samples of a blocked push's first half second took a 8.4 N resistance
estimate to 9.8 N)."""


class BlockedPushRecovery:
    """Methods of the push-pull; see the module docstring."""

    def _enter_obstacle_watch(self, ctx) -> None:
        from csgc.strategies.obstacle_detection import BlockedPushDetector

        self.blocked = BlockedPushDetector()
        self.contacts: list = []
        self.replans = 0
        self._wrenches: deque = deque()
        self._legs: list[tuple[float, float, float]] = []
        self._stood_since: float | None = None
        self._snapshots: deque = deque()  # (t, resistance estimator state)

    @property
    def detour_pending(self) -> bool:
        """True while legs of a detour remain to be planned."""
        return bool(self._legs)

    @staticmethod
    def _to_world(ctx, pose) -> tuple[float, float, float]:
        x, y, yaw = (float(v) for v in pose)
        return (x, y, yaw) if ctx.odometry_map is None else ctx.odometry_map.to_world(x, y, yaw)

    @staticmethod
    def _to_odometry(ctx, pose) -> tuple[float, float, float]:
        x, y, yaw = pose
        return (x, y, yaw) if ctx.odometry_map is None else ctx.odometry_map.to_odometry(x, y, yaw)

    def _advance_detour(self, ctx) -> None:
        """Plan the next leg of the detour once the last one has ended and the robot
        stands: from the plan's end to the leg's world-fixed end, in the odometry frame of
        now; the last leg's end is the goal (``self.goal`` is re-expressed with it)."""
        if ctx.port.walking:
            self._stood_since = None
            return
        if self._stood_since is None:
            self._stood_since = ctx.t
        if not self._legs or ctx.t < self.path.t_end or ctx.t - self._stood_since < LEG_SETTLE_S:
            return
        from csgc.strategies.push import DEFAULT_TURN_RATE_RAD_S, RAMP_S
        from csgc.strategies.push_path import travel_duration

        target = np.array(self._to_odometry(ctx, self._legs.pop(0)))
        if not self._legs:
            self.goal = target.copy()
        tm = ctx.port.config.timing
        period = tm.single_support_s + tm.double_support_s
        lead_in = tm.start_delay_s + tm.start_shift_s
        T = travel_duration(self.path.end, target, self.speed, DEFAULT_TURN_RATE_RAD_S,
                            ctx.port.config.limits, period, RAMP_S)
        self.path.hold(lead_in + 0.05)
        self.path.travel(tuple(target), T, RAMP_S)
        self.t_walk = self.path.segments[-1].t_start - lead_in
        self.walk_sent = False
        ctx.emit(ctx.t, "detour_leg", task=ctx.task.name, target=target.tolist(),
                 legs_left=len(self._legs), t_end=self.path.t_end)

    def _watch_blocked(self, ctx) -> bool:
        """Feed the detector; on a detection stop and re-plan. True when it re-planned."""
        from csgc.strategies import motion

        travelling = (self.path.segment_at(ctx.t) == "travel"
                      and self.path.speed_scale_at(ctx.t) >= WATCH_MIN_SPEED_FRACTION
                      and self.resistance.force_ready)
        if not travelling or self.replans >= MAX_REPLANS:
            self.blocked.reset()
            self._wrenches.clear()
            return False
        if not self._snapshots or ctx.t - self._snapshots[-1][0] >= SNAPSHOT_PERIOD_S:
            self._snapshots.append((ctx.t, self.resistance.snapshot()))
            while len(self._snapshots) > 2 and \
                    self._snapshots[1][0] <= ctx.t - 2.0 * ROLLBACK_S:
                self._snapshots.popleft()
        sample = [motion.hand_wrench_world(ctx, h) for h in self.hands]
        self._wrenches.append((ctx.t, sample))
        while self._wrenches and self._wrenches[0][0] < ctx.t - WRENCH_WINDOW_S:
            self._wrenches.popleft()
        d = self.path.direction_at(ctx.t)
        belief = ctx.beliefs[ctx.object_name]
        fired = self.blocked.update(ctx.t, self._measured_push_n(ctx, d), self.push_force_n,
                                    self.path.pose_at(ctx.t)[:2], (belief.x, belief.y), d)
        if not fired:
            return False
        adv = self.blocked.advances()
        ctx.emit(ctx.t, "push_blocked", task=ctx.task.name, onset_t=self.blocked.onset_t,
                 push_force_n=self.blocked.filtered_n, expected_n=self.push_force_n,
                 bound_n=self.blocked.bound_n(self.push_force_n),
                 planned_advance_m=adv[0], believed_advance_m=adv[1],
                 belief=belief.as_list())
        ctx.port.stop_walk()
        self._roll_back_resistance(ctx)
        self._replan_around(ctx, d)
        return True

    def _roll_back_resistance(self, ctx) -> None:
        """Forget the resistance samples of the blocked push (:data:`ROLLBACK_S`)."""
        old = [(t, s) for t, s in self._snapshots if t <= self.blocked.onset_t - ROLLBACK_S]
        if not old:
            return
        t, state = old[-1]
        n_before = self.resistance.n_samples
        self.resistance.restore(state)
        ctx.emit(ctx.t, "resistance_rolled_back", task=ctx.task.name, to_t=t,
                 samples_dropped=n_before - self.resistance.n_samples)

    def _locate(self, ctx, d):
        from csgc.strategies.obstacle_location import locate_contact

        belief = ctx.beliefs[ctx.object_name]
        P = np.mean([[p for p, _, _ in s] for _, s in self._wrenches], axis=0)
        F = -np.mean([[f for _, f, _ in s] for _, s in self._wrenches], axis=0)  # on the object
        N = -np.mean([[n for _, _, n in s] for _, s in self._wrenches], axis=0)
        size = ctx.object["size_m"]
        est = self.resistance.estimate()["resistance_force_n"]
        turn = self.turning.estimate()["resistance_moment_nm"]
        f_res = float(est) if est is not None and math.isfinite(est) else self.push_force_n
        m_res = float(turn) if turn is not None and math.isfinite(turn) else 0.0
        return locate_contact((belief.x, belief.y, belief.yaw), float(size[0]) / 2,
                              float(size[1]) / 2, d,
                              self.kind.turning_axis_world(ctx.object, belief), P, F, N,
                              f_res, m_res)

    def _replan_around(self, ctx, d) -> None:
        from csgc.strategies.detour import obstacle_box, plan_detour
        from csgc.strategies.push import RAMP_S
        from csgc.strategies.push_path import ObjectPath

        belief = ctx.beliefs[ctx.object_name]
        here = np.array([belief.x, belief.y, belief.yaw])
        now = self.path.pose_at(ctx.t)
        self.path = ObjectPath(ctx.t, tuple(now))
        self.blocked.reset()
        size = ctx.object.get("size_m")
        if size is None or self.goal is None:  # no footprint to plan with: stop there
            self.path.travel(tuple(here), 2.0, RAMP_S)
            self.replans = MAX_REPLANS
            self.walk_sent = True
            return
        contact = self._locate(ctx, d)
        self.contacts.append(contact)
        xy_world = contact.xy
        if ctx.odometry_map is not None:
            xy_world = np.array(ctx.odometry_map.to_world(float(contact.xy[0]),
                                                          float(contact.xy[1]), 0.0)[:2])
        ctx.publish(obstacle_xy_m=[float(v) for v in xy_world],
                    obstacle_lateral_bound_m=contact.lateral_bound_m,
                    obstacle_along_bound_m=contact.along_bound_m)
        ctx.emit(ctx.t, "obstacle_estimated", task=ctx.task.name,
                 xy=[float(v) for v in xy_world], normal=contact.normal.tolist(),
                 offset_m=contact.offset_m, lateral_bound_m=contact.lateral_bound_m,
                 along_bound_m=contact.along_bound_m,
                 obstacle_force_n=contact.obstacle_force_n.tolist(),
                 samples=len(self._wrenches))
        # the object's footprint and the robot's region behind it, object frame
        mid_x = float(self.T_object_mid[0, 3])
        half_w = max(float(size[1]) / 2, ROBOT_HALF_WIDTH_M)
        footprint = (min(mid_x - ROBOT_BEHIND_M, -float(size[0]) / 2), float(size[0]) / 2,
                     -half_w, half_w)
        detour = plan_detour(here, self.goal, contact.normal,
                             [obstacle_box(c) for c in self.contacts], footprint)
        first = detour.waypoints[0]
        T0 = max(2.0, float(np.linalg.norm(first[:2] - now[:2])) / self.speed + RAMP_S)
        self.path.travel(tuple(first), T0, RAMP_S)  # by the arms: the walk is stopping
        self.path.hold(STOP_HOLD_S)
        self.walk_sent = True  # each leg sends its own walk (_advance_detour)
        # the legs' ends, world-fixed (the obstacle and the goal do not move with the
        # odometry): each leg is walked on its own, and the next one is expressed in the
        # odometry frame when the robot stands, the heading drift of the last taken in
        self._legs = [self._to_world(ctx, w) for w in detour.waypoints[1:]]
        self.replans += 1
        ctx.emit(ctx.t, "push_replanned", task=ctx.task.name, side=detour.side,
                 waypoints=[w.tolist() for w in detour.waypoints],
                 min_clearance_m=detour.min_clearance_m, contacts=len(self.contacts))
