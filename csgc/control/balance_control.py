"""Balance in the Contact-force Controller: the COM by ZMP preview control, the measured
ZMP from the foot sensors, the sole tilts by gyro and ankle damping, and the servo
targets with the servos' static deflection (a mixin of
:class:`csgc.control.controller.ContactForceController`).
"""

from __future__ import annotations

import numpy as np

from csgc.control.footsteps import LEFT, RIGHT
from csgc.control.stabilizer import TiltDamper
from csgc.control.walk_frame import HANDS
from csgc.control.zmp import foot_pressure_centre


class BalanceControl:
    """Methods of the controller; see the module docstring."""

    def _com_preview(self, t: float, est) -> tuple[np.ndarray, np.ndarray]:
        """One step of the COM preview control: ``(footstep ZMP reference now (2,), COM
        reference (2,))`` (m, world).

        The preview tracks ``scale * reference + offset``: the footstep ZMP shifted for
        the hand forces (Harada), low-passed at ``zmp_hand_cutoff_hz`` (the preview holds
        them constant over its horizon; a fast loop through the COM and the arms could
        ring). ``_comp_lean`` is the COM shift this asks for standing still.
        """
        zmp_now, zmp_future = self._zmp_horizon(t)
        if self.cfg.hand_force_in_zmp:
            raw_scale, raw_ox, raw_oy = self._hand_force_zmp_terms(est)
            b = self._comp_alpha
            self._comp_scale += b * (raw_scale - self._comp_scale)
            ox, oy = self._comp_offset.tolist()
            self._comp_offset = np.array((ox + b * (raw_ox - ox), oy + b * (raw_oy - oy)))
        sc, off = self._comp_scale, self._comp_offset
        # Standing still the COM sits at sc * ref + off, so the lean (COM minus the
        # reference) is (sc - 1) ref + off; the offset alone holds moments about the
        # world origin, which the scale's term cancels.
        self._comp_lean = np.array(((sc - 1.0) * float(zmp_now[0]) + float(off[0]),
                                    (sc - 1.0) * float(zmp_now[1]) + float(off[1])))
        self.preview.step(zmp_now, zmp_future, sc, off)
        return zmp_now, self.preview.com

    def _measured_zmp(self, est, w) -> tuple[dict, np.ndarray | None]:
        """Centres of pressure and ZMP from the foot F/T sensors on the estimated soles.

        Returns ``({side: (x, y) m, world, or None below contact_force_n}, ZMP (2,) m or
        None when the feet carry less than contact_force_n in total)``.
        """
        cfg = self.cfg
        cops = {}
        num_x = num_y = den = 0.0
        for s_, key in ((LEFT, "left_foot"), (RIGHT, "right_foot")):
            x, y, f = foot_pressure_centre(w[key], est.frames[self.sensor_frames[key]])
            cops[s_] = (x, y) if f > cfg.contact_force_n else None
            if f > 0.0:
                num_x += f * x
                num_y += f * y
                den += f
        zmp_meas = np.array([num_x / den, num_y / den]) if den >= cfg.contact_force_n else None
        return cops, zmp_meas

    def _trunk_tilt_rate(self, frame, est) -> tuple[float, float]:
        """The gyro damping's sole tilt (rad) from the trunk's angular velocity about the
        world x and y axes: ``R_world_trunk @ R_imu_trunk^T @ omega`` through
        :class:`TiltDamper` (called every tick: the damper filters)."""
        gx, gy, gz = np.asarray(frame.imu_gyro, dtype=float).tolist()
        (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = self._R_trunk_imu_rows
        ox, oy, oz = (a00 * gx + a01 * gy + a02 * gz, a10 * gx + a11 * gy + a12 * gz,
                      a20 * gx + a21 * gy + a22 * gz)  # in the trunk frame
        (t00, t01, t02, _), (t10, t11, t12, _) = est.T_world_trunk[:2].tolist()
        return self.tilt_damper.update_xy((t00 * ox + t01 * oy + t02 * oz,
                                           t10 * ox + t11 * oy + t12 * oz))

    def _tilt_soles(self, frame, est, fz, feet_T, swing, placed, cops, zmp_now) -> dict:
        """The sole targets tilted by the gyro damping of the rocking mode and the ankle
        damping control; returns a new dict ``{side: 4x4}`` (``feet_T`` is not changed).

        Each supporting sole takes its load share of the gyro tilt, smoothed at 10 Hz
        (load transfers do not jerk the ankles). The ankle damping drives each loaded
        sole's measured CoP toward its plan placement in double support, toward the
        reference ZMP clipped into the sole (``_cop_box``) in single support.
        """
        cfg = self.cfg
        tilt_x, tilt_y = self._trunk_tilt_rate(frame, est)
        fz_tot = max(fz[LEFT], 0.0) + max(fz[RIGHT], 0.0)
        feet_T = dict(feet_T)
        # (per sole, on Python floats: two components each)
        zmp_x, zmp_y = zmp_now.tolist()
        box_x, box_y = self._cop_box.tolist()
        for s_, key in ((LEFT, "left_foot"), (RIGHT, "right_foot")):
            total_x = total_y = 0.0
            if cfg.tilt_damping_s > 0:
                share = max(fz[s_], 0.0) / fz_tot if (s_ != swing and fz_tot > cfg.contact_force_n) else 0.0
                sx, sy = self._sole_tilt[s_]
                sx += self._tilt_alpha * (share * tilt_x - sx)
                sy += self._tilt_alpha * (share * tilt_y - sy)
                self._sole_tilt[s_] = (sx, sy)
                total_x, total_y = total_x + sx, total_y + sy
            if cfg.foot_damping_gain > 0:
                cop, desired = cops[s_], None
                if cop is not None and s_ != swing:
                    cx, cy = placed[s_].x, placed[s_].y
                    if swing is None:
                        desired = (cx, cy)
                    else:  # single support: the stance sole carries the whole reference ZMP
                        desired = (cx + min(max(zmp_x - cx, -box_x), box_x),
                                   cy + min(max(zmp_y - cy, -box_y), box_y))
                    # CoP measured on the estimated sole; compare in the plan's frame
                    T_sole = est.frames[self.frames[key]]
                    cop = (cop[0] - (T_sole[0, 3] - cx), cop[1] - (T_sole[1, 3] - cy))
                dx, dy = self.foot_damping[s_].update_xy(cop, desired)
                total_x, total_y = total_x + dx, total_y + dy
            if total_x != 0.0 or total_y != 0.0:
                feet_T[s_] = TiltDamper.tilt_sole(feet_T[s_], (total_x, total_y), 1.0)
        return feet_T

    def _servo_targets(self, feet_T, swing, zmp_now, w_share) -> np.ndarray:
        """Servo targets (rad): ``q_ref`` plus the servos' static deflection, gravity torque
        / kp, clipped to ``max_sag_compensation_rad`` (``servo_sag_compensation``).

        The soles' load shares come from the reference ZMP (open loop: shares from the
        measured forces would close a fast loop through the servos). Without a payload in
        the model the arms also hold the slow part of the measured hand forces (minus
        ``w_share``, N): with kp 600 N m/rad an arm is only ~1 kN/m stiff at the hand.
        """
        cfg = self.cfg
        if not cfg.servo_sag_compensation:
            return self.q_ref
        if swing is not None:
            share_left = 0.0 if swing == LEFT else 1.0
        else:
            zmp_x, zmp_y = zmp_now.tolist()
            plx, ply = feet_T[LEFT][:2, 3].tolist()
            prx, pry = feet_T[RIGHT][:2, 3].tolist()
            dx, dy = plx - prx, ply - pry
            zx, zy = zmp_x - prx, zmp_y - pry
            share_left = min(1.0, max(0.0, float(zx * dx + zy * dy) / max(float(dx * dx + dy * dy), 1e-9)))
        shares = {self.frames["left_foot"]: share_left, self.frames["right_foot"]: 1 - share_left}
        tau = self.wb.gravity_torques(shares)
        if cfg.hand_force_servo_compensation and self._payload is None:
            # (with a payload in the model the arms' load is in the gravity torques;
            # the residual beyond it is left to the arm servos)
            tau += self.wb.external_force_torques(
                {self.frames[h]: self._hand_force_servo[h] - w_share for h in HANDS})
        sag = tau / self._kp
        lim = cfg.max_sag_compensation_rad
        return self.q_ref + np.minimum(np.maximum(sag, -lim), lim)
