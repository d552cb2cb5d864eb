"""Walking stabilizer: DCM and ZMP feedback that modifies the COM target.

Inputs are measured, never simulator truth: the COM position from joint encoders, the
IMU orientation and leg odometry (see :mod:`csgc.control.state_estimation`), and the ZMP
from the foot force/torque sensors (:func:`csgc.control.zmp.zmp_from_foot_wrenches`).

With ``omega = sqrt(g / z_c)`` and the divergent component of motion
``xi = c + c' / omega``, the COM target sent to the whole-body solver is

    c_cmd = c_ref + delta_dcm + delta_zmp
    delta_dcm = -k_dcm * (xi_meas - xi_ref)                       (proportional, m)
    d/dt delta_zmp = k_zmp * (p_meas - p_ref) - leak * delta_zmp    (COM admittance, m/s)

A robot falling forward has ``xi_meas > xi_ref``: the target moves back, the commanded
COM acceleration points backwards and the ZMP moves forward, under the COM. A measured
ZMP behind its reference likewise pulls the COM target back (the same reflex from the
foot sensors). Both terms are clipped to ``max_offset_m``, then smoothed by a critically
damped second-order low-pass (``offset_cutoff_hz``): a position-controlled robot turns
every COM-target acceleration into a ZMP shift (``z_c / g`` per m/s^2), so the offset must
change smoothly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from csgc.control.zmp import GRAVITY


@dataclass(frozen=True)
class StabilizerGains:
    """Gains of :class:`WalkingStabilizer`.

    Attributes:
        dcm_gain: k_dcm (m per m of DCM error).
        zmp_gain: k_zmp (1/s); 0 disables the ZMP admittance.
        leak_per_s: decay of the ZMP admittance offset (1/s).
        max_offset_m: clip of the total offset norm per axis (m).
        velocity_cutoff_hz: low-pass of the measured COM velocity (Hz).
        offset_cutoff_hz: natural frequency of the offset smoothing filter (Hz).
    """

    dcm_gain: float = 0.5
    zmp_gain: float = 0.0
    leak_per_s: float = 1.0
    max_offset_m: float = 0.05
    velocity_cutoff_hz: float = 8.0
    offset_cutoff_hz: float = 15.0


class WalkingStabilizer:
    """COM-target offset from the measured DCM and ZMP (both horizontal axes).

    Args:
        dt: control period (s); com_height_m: z_c (m); gains: :class:`StabilizerGains`.
    """

    def __init__(self, dt: float, com_height_m: float, gains: StabilizerGains | None = None):
        self.dt = float(dt)
        self.omega = float(np.sqrt(GRAVITY / com_height_m))
        self.gains = gains or StabilizerGains()
        self._alpha = 1.0 - np.exp(-2 * np.pi * self.gains.velocity_cutoff_hz * self.dt)
        self._prev_com: np.ndarray | None = None
        self._vel = np.zeros(2)
        self._zmp_offset = np.zeros(2)
        self.offset = np.zeros(2)
        self._offset_rate = np.zeros(2)
        self._wn = 2 * np.pi * self.gains.offset_cutoff_hz
        self.dcm_error = np.zeros(2)
        self.zmp_error = np.zeros(2)

    def reset(self) -> None:
        self._prev_com = None
        self._vel[:] = 0.0
        self._zmp_offset[:] = 0.0
        self.offset = np.zeros(2)
        self._offset_rate = np.zeros(2)

    def measured_com_velocity(self) -> np.ndarray:
        return self._vel.copy()

    def update(
        self,
        com_ref_xy: np.ndarray,
        com_vel_ref_xy: np.ndarray,
        zmp_ref_xy: np.ndarray,
        com_meas_xy: np.ndarray,
        zmp_meas_xy: np.ndarray | None,
    ) -> np.ndarray:
        """One period; returns the COM target offset (2,) world (m)."""
        c = np.asarray(com_meas_xy, dtype=float)[:2]
        if self._prev_com is None:
            self._prev_com = c.copy()
        raw_v = (c - self._prev_com) / self.dt
        self._prev_com = c.copy()
        self._vel += self._alpha * (raw_v - self._vel)
        xi_meas = c + self._vel / self.omega
        xi_ref = np.asarray(com_ref_xy)[:2] + np.asarray(com_vel_ref_xy)[:2] / self.omega
        self.dcm_error = xi_meas - xi_ref
        g = self.gains
        delta_dcm = -g.dcm_gain * self.dcm_error
        if zmp_meas_xy is not None and g.zmp_gain > 0.0:
            self.zmp_error = np.asarray(zmp_meas_xy)[:2] - np.asarray(zmp_ref_xy)[:2]
            self._zmp_offset += self.dt * (g.zmp_gain * self.zmp_error
                                           - g.leak_per_s * self._zmp_offset)
        else:
            self._zmp_offset *= max(0.0, 1.0 - g.leak_per_s * self.dt)
        self._zmp_offset = np.clip(self._zmp_offset, -g.max_offset_m, g.max_offset_m)
        raw = np.clip(delta_dcm + self._zmp_offset, -g.max_offset_m, g.max_offset_m)
        # critically damped 2nd-order filter, semi-implicit Euler (stable for wn*dt < 1)
        acc = self._wn ** 2 * (raw - self.offset) - 2.0 * self._wn * self._offset_rate
        self._offset_rate = self._offset_rate + self.dt * acc
        self.offset = self.offset + self.dt * self._offset_rate
        return self.offset.copy()
