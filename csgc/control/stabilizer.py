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

from csgc.control.smallmath import rodrigues_rows
from csgc.control.zmp import GRAVITY


def rotation_from_vector(r: np.ndarray) -> np.ndarray:
    """Rodrigues: the rotation matrix of rotation vector ``r`` (rad)."""
    return np.array(rodrigues_rows(*np.asarray(r, dtype=float).tolist()))


class TiltDamper:
    """Damps the body's rocking on the stiff ankle servos with the IMU rate gyro.

    A position-servoed humanoid rocks on its ankles (servo compliance) with little
    damping. The soles in contact are given a target tilt ``delta = k * omega_xy`` (rad;
    ``omega`` the trunk's horizontal angular velocity in the world, rad/s, low-passed):
    the IK turns it into ankle targets whose servo torque opposes the rocking, i.e. extra
    ankle damping of about ``kp_ankle * k`` N m s/rad.

    Args:
        dt: period (s); gain_s: k (s); max_tilt_rad: clip; cutoff_hz: gyro low-pass.
    """

    def __init__(self, dt: float, gain_s: float = 0.1, max_tilt_rad: float = 0.08,
                 cutoff_hz: float = 20.0) -> None:
        self.gain_s = gain_s
        self.max_tilt_rad = max_tilt_rad
        self._alpha = float(1.0 - np.exp(-2 * np.pi * cutoff_hz * dt))  # a Python float
        self._omega_xy = (0.0, 0.0)  # low-passed gyro x, y (rad/s), Python floats
        self._tilt_xy = (0.0, 0.0)

    def reset(self) -> None:
        self._omega_xy = (0.0, 0.0)
        self._tilt_xy = (0.0, 0.0)

    def update(self, omega_world: np.ndarray) -> np.ndarray:
        """Returns the sole tilt (rotation vector x, y components, rad, world)."""
        return np.array(self.update_xy(omega_world))

    def update_xy(self, omega_world: np.ndarray) -> tuple[float, float]:
        """:meth:`update` returning the tilt as two Python floats (the controller's tick)."""
        wx, wy = np.asarray(omega_world, dtype=float)[:2].tolist()
        ox, oy = self._omega_xy
        a, k, m = self._alpha, self.gain_s, self.max_tilt_rad
        ox += a * (wx - ox)
        oy += a * (wy - oy)
        self._omega_xy = (ox, oy)
        self._tilt_xy = (min(max(k * ox, -m), m), min(max(k * oy, -m), m))
        return self._tilt_xy

    @property
    def tilt(self) -> np.ndarray:
        """The last sole tilt (rotation vector x, y, rad, world)."""
        return np.array(self._tilt_xy)

    @tilt.setter
    def tilt(self, value) -> None:
        x, y = np.asarray(value, dtype=float)[:2].tolist()
        self._tilt_xy = (x, y)

    @staticmethod
    def tilt_sole(T_world_sole: np.ndarray, tilt_xy: np.ndarray, weight: float) -> np.ndarray:
        """The sole target turned by ``weight * tilt`` about world x, y (4x4)."""
        # on Python floats: this runs for each sole every tick (numpy costs more on 3x3)
        (a, b, c, px), (d, e, f, py), (g, h, i, pz), r3 = np.asarray(T_world_sole, dtype=float).tolist()
        (t00, t01, t02), (t10, t11, t12), (t20, t21, t22) = rodrigues_rows(
            weight * tilt_xy[0], weight * tilt_xy[1], 0.0)
        # (mat3_mul(tilt, R) written out, with the translation column in place)
        return np.array(((t00 * a + t01 * d + t02 * g, t00 * b + t01 * e + t02 * h, t00 * c + t01 * f + t02 * i, px),
                         (t10 * a + t11 * d + t12 * g, t10 * b + t11 * e + t12 * h, t10 * c + t11 * f + t12 * i, py),
                         (t20 * a + t21 * d + t22 * g, t20 * b + t21 * e + t22 * h, t20 * c + t21 * f + t22 * i, pz),
                         r3))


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
    offset_cutoff_hz: float = 4.0


class WalkingStabilizer:
    """COM-target offset from the measured DCM and ZMP (both horizontal axes).

    Args:
        dt: control period (s); com_height_m: z_c (m); gains: :class:`StabilizerGains`.
    """

    def __init__(self, dt: float, com_height_m: float, gains: StabilizerGains | None = None):
        self.dt = float(dt)
        self.omega = float(np.sqrt(GRAVITY / com_height_m))
        self.gains = gains or StabilizerGains()
        self._alpha = float(1.0 - np.exp(-2 * np.pi * self.gains.velocity_cutoff_hz * self.dt))  # a Python float
        # the filter states are per-axis Python floats (updated every tick)
        self._prev_com: list[float] | None = None
        self._vel = [0.0, 0.0]
        self._zmp_offset = [0.0, 0.0]
        self._offset = [0.0, 0.0]
        self._offset_rate = [0.0, 0.0]
        self._wn = 2 * np.pi * self.gains.offset_cutoff_hz
        self._dcm_error = [0.0, 0.0]
        self._zmp_error = [0.0, 0.0]

    def reset(self) -> None:
        self._prev_com = None
        self._vel = [0.0, 0.0]
        self._zmp_offset = [0.0, 0.0]
        self._offset = [0.0, 0.0]
        self._offset_rate = [0.0, 0.0]

    def measured_com_velocity(self) -> np.ndarray:
        return np.array(self._vel)

    def update(
        self,
        com_ref_xy: np.ndarray,
        com_vel_ref_xy: np.ndarray,
        zmp_ref_xy: np.ndarray,
        com_meas_xy: np.ndarray,
        zmp_meas_xy: np.ndarray | None,
    ) -> np.ndarray:
        """One period; returns the COM target offset (2,) world (m)."""
        # per axis on Python floats (numpy's per-call cost dominates on 2-vectors)
        c = _xy(com_meas_xy)
        c_ref, v_ref, p_ref = _xy(com_ref_xy), _xy(com_vel_ref_xy), _xy(zmp_ref_xy)
        p_meas = None if zmp_meas_xy is None else _xy(zmp_meas_xy)
        prev = c if self._prev_com is None else self._prev_com
        self._prev_com = c
        g, dt, omega, alpha, wn = self.gains, self.dt, self.omega, self._alpha, self._wn
        m = g.max_offset_m
        use_zmp = p_meas is not None and g.zmp_gain > 0.0
        decay = max(0.0, 1.0 - g.leak_per_s * dt)
        vel, zmp_offset, offset, rate = self._vel, self._zmp_offset, self._offset, self._offset_rate
        dcm_error, zmp_error = [0.0, 0.0], [0.0, 0.0]
        for i in range(2):
            vel[i] += alpha * ((c[i] - prev[i]) / dt - vel[i])
            dcm_error[i] = (c[i] + vel[i] / omega) - (c_ref[i] + v_ref[i] / omega)
            z = zmp_offset[i]
            if use_zmp:
                zmp_error[i] = p_meas[i] - p_ref[i]
                z += dt * (g.zmp_gain * zmp_error[i] - g.leak_per_s * z)
            else:
                z *= decay
            z = zmp_offset[i] = min(max(z, -m), m)
            raw = min(max(-g.dcm_gain * dcm_error[i] + z, -m), m)
            # critically damped 2nd-order filter, semi-implicit Euler (stable for wn*dt < 1)
            acc = wn ** 2 * (raw - offset[i]) - 2.0 * wn * rate[i]
            rate[i] = rate[i] + dt * acc
            offset[i] = offset[i] + dt * rate[i]
        self._dcm_error = dcm_error
        if use_zmp:
            self._zmp_error = zmp_error
        return np.array(offset)

    @property
    def offset(self) -> np.ndarray:
        """The current COM target offset (2,) world (m)."""
        return np.array(self._offset)

    @property
    def dcm_error(self) -> np.ndarray:
        """The last DCM error, measured minus reference (2,) (m)."""
        return np.array(self._dcm_error)

    @property
    def zmp_error(self) -> np.ndarray:
        """The last ZMP error, measured minus reference (2,) (m); zero until the ZMP
        feedback has run."""
        return np.array(self._zmp_error)


def _xy(v) -> list[float]:
    """The first two components of a vector as Python floats."""
    if type(v) is np.ndarray and v.dtype == np.float64:  # the tick's case, a cheaper path
        return v[:2].tolist()
    return np.asarray(v, dtype=float)[:2].tolist()


class FootDampingControl:
    """Ankle damping control (Kajita et al.): the sole complies to its centre of pressure error.

    For one foot in contact with measured centre of pressure ``cop`` and desired ``cop_d``
    (world xy, m), the sole target tilt ``(roll, pitch)`` (rad, world axes) evolves as

        d/dt roll  = +gain * (cop_y - cop_d_y) - roll / leak_s
        d/dt pitch = -gain * (cop_x - cop_d_x) - pitch / leak_s

    Too much pressure at the toe (cop ahead) lifts the toe target, so the ankle servo
    eases that pressure instead of tipping the robot over the toe. A foot off the ground
    relaxes to zero with the leak. Clipped to ``max_tilt_rad``.
    """

    def __init__(self, dt: float, gain: float = 2.0, leak_s: float = 0.5,
                 max_tilt_rad: float = 0.1) -> None:
        self.dt, self.gain, self.leak_s, self.max_tilt_rad = dt, gain, leak_s, max_tilt_rad
        self.tilt = np.zeros(2)

    def reset(self) -> None:
        self.tilt = np.zeros(2)

    def update(self, cop_xy: np.ndarray | None, cop_desired_xy: np.ndarray | None) -> np.ndarray:
        if cop_xy is not None and cop_desired_xy is not None:
            cop_xy = np.asarray(cop_xy, dtype=float)[:2].tolist()
            cop_desired_xy = np.asarray(cop_desired_xy, dtype=float)[:2].tolist()
        return np.array(self.update_xy(cop_xy, cop_desired_xy))

    def update_xy(self, cop_xy: tuple[float, float] | None,
                  cop_desired_xy: tuple[float, float] | None) -> tuple[float, float]:
        """:meth:`update` on (x, y) pairs of Python floats; returns (roll, pitch) (the
        controller's per-tick form)."""
        roll, pitch = self._tilt
        rate_roll, rate_pitch = -roll / self.leak_s, -pitch / self.leak_s
        if cop_xy is not None and cop_desired_xy is not None:
            cx, cy = cop_xy
            dx, dy = cop_desired_xy
            rate_roll = rate_roll + self.gain * (cy - dy)
            rate_pitch = rate_pitch + self.gain * -(cx - dx)
        m, dt = self.max_tilt_rad, self.dt
        self._tilt = (min(max(roll + dt * rate_roll, -m), m), min(max(pitch + dt * rate_pitch, -m), m))
        return self._tilt

    @property
    def tilt(self) -> np.ndarray:
        """The current sole tilt (roll, pitch) (rad, world axes)."""
        return np.array(self._tilt)

    @tilt.setter
    def tilt(self, value) -> None:
        roll, pitch = np.asarray(value, dtype=float)[:2].tolist()
        self._tilt = (roll, pitch)
