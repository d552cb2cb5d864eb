"""Landing corrections of the Contact-force Controller: at each landing the placed foot
is re-anchored where the measured kinematics put it (heading and position), so that the
odometry follows the feet (a mixin of :class:`csgc.control.controller.ContactForceController`).
"""

from __future__ import annotations

import numpy as np

from csgc.control.footsteps import LEFT, RIGHT, Footstep
from csgc.control.smallmath import rot_z, wrap_angle
from csgc.control.state_estimation import yaw_of
from csgc.control.walk_frame import FEET


class LandingCorrection:
    """Methods of the controller; see the module docstring."""

    def _correct_landings(self, t: float, est, fz: dict[str, float], swing: str | None) -> bool:
        """While walking, the configured landing correction; True when the plan changed.

        With ``landing_correction`` and ``imu_heading`` a landing re-anchors both feet
        (:meth:`_correct_landing`); else, with ``landing_position_correction``, the landed
        foot's placement moves to its measured position (:meth:`_correct_landing_position`).
        """
        cfg = self.cfg
        if cfg.landing_correction and cfg.imu_heading and self._landed_now:
            self._correct_landing(t, est)
            return True
        return cfg.landing_position_correction and self._correct_landing_position(t, est, fz, swing)

    def _correct_landing(self, t: float, est) -> None:
        """At a landing, put both feet of the plan where they are measured.

        The stance foot keeps its position (odometry assumes it did not slide) but takes
        its measured heading (IMU + kinematics); the landed foot takes its measured pose.
        The COM reference turns with the stance foot. The footsteps to come stay where
        they are in the world, so the walk steers back onto its path.
        """
        sch = self.schedule
        ph = sch.phase_at(t)
        if ph.step_index < 0:
            return
        landed = sch.steps[ph.step_index]
        stance_side = RIGHT if landed.side == LEFT else LEFT
        placed = sch.planar_feet_at(t)
        P_s = placed[stance_side]
        max_d, max_yaw = self.cfg.max_landing_correction
        T_s = est.frames[self.frames[FEET[stance_side]]]
        max_h = self.cfg.max_heading_correction_rad
        dyaw = float(np.clip(wrap_angle(yaw_of(T_s[:3, :3]) - P_s.yaw), -max_h, max_h))
        # rigid part: the whole body turned by dyaw about the stance foot
        C = np.eye(4)
        C[:3, :3] = rot_z(dyaw)
        C[:2, 3] = P_s.xy - C[:2, :2] @ P_s.xy
        landed_rigid = C @ landed.T_world_sole()
        # residual of the landed foot beyond the rigid turn (tracking errors), small
        T_l = est.frames[self.frames[FEET[landed.side]]]
        d_l = np.clip(T_l[:2, 3] - landed_rigid[:2, 3], -max_d, max_d)
        dyaw_l = float(np.clip(wrap_angle(yaw_of(T_l[:3, :3]) - yaw_of(landed_rigid[:3, :3])),
                               -max_yaw, max_yaw))
        new = {
            stance_side: Footstep(stance_side, P_s.x, P_s.y, wrap_angle(P_s.yaw + dyaw)),
            landed.side: Footstep(landed.side, float(landed_rigid[0, 3] + d_l[0]),
                                  float(landed_rigid[1, 3] + d_l[1]),
                                  wrap_angle(yaw_of(landed_rigid[:3, :3]) + dyaw_l)),
        }
        # the reference configuration turns rigidly too, so the IK does not have to move
        self.wb.transform_base(C)
        sch.correct_placements(t, new)
        self._schedule_orig.correct_placements(t, new)
        # the COM reference turns with the body about the stance foot
        self.preview.transform(rot_z(dyaw)[:2, :2], P_s.xy)
        self._rebuild_zmp_grid()
        self.landing_corrections.append((t, dyaw, *d_l, dyaw_l))

    def _correct_landing_position(self, t: float, est, fz: dict[str, float],
                                  swing: str | None) -> bool:
        """Position-only landing correction; True when the plan changed this tick.

        At a landing the landed step is remembered. Once that foot is loaded (more than
        ``contact_force_n``, ``landing_measure_delay_s`` after touch-down) and while both
        feet are on the ground, its position is measured relative to the stance foot: the
        difference of the two soles in the estimated configuration (encoders, IMU tilt,
        the reference heading), which does not depend on the odometry's anchors. The
        landed step's placement then moves from the plan to ``stance placement +
        measured difference`` linearly over ``landing_ramp_s``. Headings are not touched.
        The footsteps to come stay where they are in the world, so the next step takes up
        the difference and the walk steers back onto its plan. The same shift is applied
        to the unmodified schedule so the footstep modifier's hand shift is unaffected.
        """
        sch, cfg = self.schedule, self.cfg
        if self._landed_now:
            ph = sch.phase_at(t)
            self._landing_ramp = None
            if ph.step_index >= 0:
                self._landing_ramp = {"sch": sch, "index": ph.step_index, "t_land": t,
                                      "side": sch.steps[ph.step_index].side, "t_meas": None}
        r = self._landing_ramp
        if r is None:
            return False
        if r["sch"] is not sch or r["index"] >= len(sch.steps):
            self._landing_ramp = None
            return False
        side = r["side"]
        if r["t_meas"] is None:
            if swing is not None:  # the next swing started before the foot was loaded
                self._landing_ramp = None
                return False
            if t - r["t_land"] < cfg.landing_measure_delay_s - 1e-9 or fz[side] < cfg.contact_force_n:
                return False
            stance = RIGHT if side == LEFT else LEFT
            placed = sch.planar_feet_at(t)
            T_l = est.frames[self.frames[FEET[side]]]
            T_s = est.frames[self.frames[FEET[stance]]]
            lim = cfg.max_landing_position_correction_m
            dx = placed[stance].x + (T_l[0, 3] - T_s[0, 3]) - placed[side].x
            dy = placed[stance].y + (T_l[1, 3] - T_s[1, 3]) - placed[side].y
            r["delta"] = (min(max(float(dx), -lim), lim), min(max(float(dy), -lim), lim))
            r["from"] = placed[side]
            orig = self._schedule_orig
            r["from_orig"] = orig.steps[r["index"]] if r["index"] < len(orig.steps) else None
            r["t_meas"] = t
            self.landing_corrections.append((t, 0.0, *r["delta"], 0.0))
        ramp = cfg.landing_ramp_s
        a = 1.0 if ramp <= 0 else min(1.0, (t - r["t_meas"] + self.dt) / ramp)
        dx, dy = r["delta"]
        f = r["from"]
        new = {side: Footstep(side, f.x + a * dx, f.y + a * dy, f.yaw)}
        new_orig = {}
        fo = r["from_orig"]
        if fo is not None:
            new_orig[side] = Footstep(side, fo.x + a * dx, fo.y + a * dy, fo.yaw)
        sch.correct_placements(t, new)
        if new_orig:
            self._schedule_orig.correct_placements(t, new_orig)
        self._refresh_zmp_window(t)
        if a >= 1.0:
            self._landing_ramp = None
        return True
