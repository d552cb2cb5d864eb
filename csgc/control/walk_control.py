"""The walking part of the Contact-force Controller: walk commands become footsteps and a
schedule, the schedule advances every tick, the footstep modifier shifts the steps not
yet started, and the ZMP reference window follows the footsteps (a mixin of
:class:`csgc.control.controller.ContactForceController`, whose state it uses).
"""

from __future__ import annotations

import numpy as np

from csgc.control.footsteps import LEFT, RIGHT, Footstep, plan_by_velocity, plan_to_pose, transform_footsteps
from csgc.control.inputs import WalkCommand
from csgc.control.walk_frame import HANDS, walk_frame
from csgc.control.walking_schedule import WalkingSchedule


class WalkControl:
    """Methods of the controller; see the module docstring."""

    @property
    def walking(self) -> bool:
        return self.schedule is not None

    @property
    def placed_feet(self) -> dict[str, Footstep]:
        """Where the feet stand now in the plan (side -> :class:`Footstep`, world): while
        walking, the last placement of each foot (a swinging foot: where it took off);
        standing, the final feet. (``feet`` holds a walk's START feet until it ends.)"""
        if self.schedule is None:
            return dict(self.feet)
        return self.schedule.planar_feet_at(self.t)

    def _start_walk(self, cmd: WalkCommand, t_start: float) -> None:
        left, right = self.feet[LEFT], self.feet[RIGHT]
        lim = self.cfg.limits
        if cmd.target_pose is not None:
            steps = plan_to_pose(left, right, np.asarray(cmd.target_pose, float), lim)
        elif cmd.footsteps is not None:
            steps = list(cmd.footsteps)
        else:
            period = self.cfg.timing.single_support_s + self.cfg.timing.double_support_s
            steps = plan_by_velocity(left, right, np.asarray(cmd.velocity, float), period,
                                     cmd.n_steps, lim)
        if not steps:
            return
        z0 = self._standing_zmp
        self.schedule = WalkingSchedule(left, right, steps, t_start, self.cfg.timing, z0)
        self._schedule_orig = WalkingSchedule(left, right, steps, t_start, self.cfg.timing, z0)
        self._hand_shift_prev = {h: np.zeros(3) for h in HANDS}
        self._last_phase = None
        n = int(np.ceil((self.schedule.t_end - t_start) / self.dt)) + self._gains.horizon + 2
        self._zmp_grid_t0 = t_start
        self._zmp_grid = self.schedule.zmp_reference(t_start + self.dt * np.arange(n))
        self._zmp_grid_stale_from = None

    def stop_walk(self) -> None:
        """Stop walking soon: the step under way is finished, the next two land where
        their foot already stands (marking time), the rest and any queued walks are
        dropped. A strategy calls it when its phase ends early (e.g. a tumbling object
        released while the footsteps still followed its planned path). The two steps in
        place keep the ZMP sway the COM preview (1.6 s) already rides on; dropping every
        step at once jumped the ZMP reference (whole-body COM error > 3 cm, measured)."""
        self._pending_walks.clear()
        sch = self.schedule
        if sch is None:
            return
        first = sch.first_future_step(self.t)
        if first is None:
            return
        keep = max(first + 2, 1)
        for s in (sch, getattr(self, "_schedule_orig", None)):
            if s is None:
                continue
            steps = s.steps[:keep]
            for i in range(first, len(steps)):
                placed = [fs for fs in steps[:i] if fs.side == steps[i].side]
                steps[i] = placed[-1] if placed else s.start_feet[steps[i].side]
            s.steps = steps
            s._build()
        self._rebuild_zmp_grid()

    def _rebuild_zmp_grid(self) -> None:
        """The footstep ZMP of the schedule on the control grid, from the walk's start to
        its end plus a horizon (after the footsteps changed)."""
        sch = self.schedule
        n = int(np.ceil((sch.t_end - self._zmp_grid_t0) / self.dt)) + self._gains.horizon + 2
        self._zmp_grid = sch.zmp_reference(self._zmp_grid_t0 + self.dt * np.arange(n))
        self._zmp_grid_stale_from = None

    def _refresh_zmp_window(self, t: float) -> None:
        """After a placement correction (timing unchanged): recompute only the grid samples
        read at ``t`` (now and the horizon); the later ones are marked stale and recomputed
        when a tick first reaches them (:meth:`_zmp_horizon`). Each sample is the same
        pointwise interpolation of the schedule as in :meth:`_rebuild_zmp_grid`."""
        sch, g = self.schedule, self._zmp_grid
        n = g.shape[0]
        if n != int(np.ceil((sch.t_end - self._zmp_grid_t0) / self.dt)) + self._gains.horizon + 2:
            self._rebuild_zmp_grid()  # the timing changed after all
            return
        i0 = max(0, int(round((t - self._zmp_grid_t0) / self.dt)))
        i1 = n if i0 + self._gains.horizon + 1 >= n else i0 + self._gains.horizon + 1
        i0 = min(i0, n - 1)
        g = self._zmp_grid = g.copy()  # views of the previous grid handed out stay as they were
        g[i0:i1] = sch.zmp_reference(self._zmp_grid_t0 + self.dt * np.arange(i0, i1))
        self._zmp_grid_stale_from = i1 if i1 < n else None

    def _zmp_horizon(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(reference now (2,), references at t+dt .. t+N dt (N, 2)) of the footstep ZMP."""
        N = self._gains.horizon
        if self.schedule is None:
            z = self._standing_zmp
            return z, np.broadcast_to(z, (N, 2))
        i = int(round((t - self._zmp_grid_t0) / self.dt))
        i = max(0, i)
        g = self._zmp_grid
        stale = self._zmp_grid_stale_from
        if stale is not None and (i + N + 1 > stale):
            # samples from ``stale`` on predate the last placement correction
            g[stale:] = self.schedule.zmp_reference(self._zmp_grid_t0 + self.dt * np.arange(stale, g.shape[0]))
            self._zmp_grid_stale_from = None
        if i + N + 1 > g.shape[0]:
            last = g[-1]
            return (g[min(i, g.shape[0] - 1)], np.broadcast_to(last, (N, 2)))
        return g[i], g[i + 1 : i + 1 + N]

    def _modify_footsteps(self, t: float) -> None:
        """Footstep modifier: at a landing, shift the future footsteps with the hands."""
        sch = self.schedule
        first = sch.first_future_step(t)
        if first is None:
            return
        hl = self.wb.T_world(self.frames["left_hand"])[:2, 3]
        hr = self.wb.T_world(self.frames["right_hand"])[:2, 3]
        shift, dyaw, pivot = self.modifier.absorb(
            self.admittance["left_hand"].displacement[:2], self.admittance["right_hand"].displacement[:2],
            hl, hr)
        if not np.any(shift) and dyaw == 0.0:
            return
        sch.replace_future_steps(t, transform_footsteps(sch.steps[first:], shift, dyaw, pivot))
        self._rebuild_zmp_grid()

    def _advance_schedule(self, t: float) -> tuple:
        """Start a queued walk when standing; track the walking phase at ``t``.

        Returns ``(schedule or None, planned sole poses {side: 4x4}, swing side or None,
        placed feet {side: Footstep})`` in the controller world. Sets ``_landed_now``
        (a swing just ended this tick); with ``follow_hands`` a new double support
        shifts the footsteps not yet started by the hands' displacement.
        """
        if self.schedule is None and self._pending_walks:
            self._start_walk(self._pending_walks.pop(0), t)
        sch = self.schedule
        if sch is None:
            self._landed_now = False
            return None, {s: f.T_world_sole() for s, f in self.feet.items()}, None, self.feet
        feet_T, swing = sch.feet_at(t)
        placed = sch.planar_feet_at(t)
        phase = sch.phase_at(t)
        # phases are rebuilt when footsteps change: compare them by start time
        # (the key of the same phase object is kept: round(x, 9) is not cheap)
        if phase is not self._last_phase_obj:
            self._last_phase_obj = phase
            self._last_phase_key = (round(phase.t_start, 9), phase.swing)
        key = self._last_phase_key
        new_phase = key != self._last_phase
        self._landed_now = (new_phase and self._last_phase is not None
                            and phase.swing is None and self._last_phase[1] is not None)
        if self.inputs.follow_hands and new_phase and phase.swing is None:
            self._modify_footsteps(t)
            feet_T, swing = sch.feet_at(t)
        self._last_phase = key
        return sch, feet_T, swing, placed

    def _end_walk(self, sch: WalkingSchedule) -> None:
        """The walk ``sch`` is over: its final feet become the standing feet."""
        self.feet = sch.final_feet
        self._standing_zmp = (self.feet[LEFT].xy + self.feet[RIGHT].xy) / 2.0
        self.schedule = None

    def _absorb_walk_frame_shift(self, t: float) -> None:
        """Move the admittance rest points by what the modified footsteps moved the hands.

        The hands' nominal targets ride on the walking frame; once the footsteps are
        shifted, the part of the walking-frame motion due to the modification is taken
        out of the admittance displacement, so the hands' absolute targets stay
        continuous and the springs relax as the feet catch up (paper: the robot follows
        the object's actual motion).
        """
        fm, _ = self.schedule.feet_at(t)
        fo, _ = self._schedule_orig.feet_at(t)
        Wm, Wo = walk_frame(fm[LEFT], fm[RIGHT]), walk_frame(fo[LEFT], fo[RIGHT])
        # the hands ride on the COM reference, which lags the feet; the feet-based frames
        # give the same total shift once the COM has caught up
        for h in HANDS:
            delta = self._hand_nominal(h, Wm)[:3, 3] - self._hand_nominal(h, Wo)[:3, 3]
            self.admittance[h].shift(delta - self._hand_shift_prev[h])
            self._hand_shift_prev[h] = delta
