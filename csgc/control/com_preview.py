"""COM trajectory by preview control of the ZMP (Kajita et al. 2003, cart-table model).

Per horizontal axis the COM is a triple integrator driven by its jerk ``u``:

    x = [c, c', c''],  x(k+1) = A x(k) + B u(k),  p(k) = C x(k) = c - (z_c / g) c''.

The optimal preview servo (Katayama et al. 1985) minimises
``sum Q_e (p - p_ref)^2 + R u^2`` on the incremental augmented system; its gains are the
solution of one discrete algebraic Riccati equation (scipy), computed once:

    u(k) = -G_i * sum_{i<=k} (p(i) - p_ref(i)) - G_x x(k) - sum_{j=1..N} G_d(j) p_ref(k+j).

The reference ``p_ref`` fed here is the cart-table ZMP; the hands' reaction forces are
accounted for by :class:`csgc.control.zmp.HandForceZmpCompensation` (Harada 2003), which
shifts it so that the total ZMP follows the footstep ZMP reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_discrete_are

from csgc.control.errors import InvalidControllerInput
from csgc.control.zmp import GRAVITY


@dataclass(frozen=True)
class PreviewGains:
    """Gains of the preview servo for one (dt, z_c).

    Attributes:
        dt: period (s); com_height_m: z_c (m); gi: integral gain; gx: (3,) state gain;
        gd: (N,) preview gains for p_ref(k+1..k+N); A, B, C: the discrete model.
    """

    dt: float
    com_height_m: float
    gi: float
    gx: np.ndarray
    gd: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray

    @property
    def horizon(self) -> int:
        return int(self.gd.shape[0])


def cart_table_model(dt: float, com_height_m: float, g: float = GRAVITY):
    """(A 3x3, B 3, C 3) of the discrete cart-table model."""
    A = np.array([[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([dt**3 / 6.0, dt * dt / 2.0, dt])
    C = np.array([1.0, 0.0, -com_height_m / g])
    return A, B, C


def compute_preview_gains(
    dt: float,
    com_height_m: float,
    preview_time_s: float = 1.6,
    q_zmp: float = 1.0,
    r_jerk: float = 1e-6,
    g: float = GRAVITY,
) -> PreviewGains:
    """Solve the Riccati equation of the augmented system and build the preview gains."""
    if dt <= 0 or com_height_m <= 0 or preview_time_s <= 0:
        raise InvalidControllerInput("dt, com height and preview time must be positive")
    A, B, C = cart_table_model(dt, com_height_m, g)
    At = np.zeros((4, 4))
    At[0, 0] = 1.0
    At[0, 1:] = C @ A
    At[1:, 1:] = A
    Bt = np.concatenate([[C @ B], B]).reshape(4, 1)
    It = np.array([1.0, 0.0, 0.0, 0.0]).reshape(4, 1)
    Q = np.zeros((4, 4))
    Q[0, 0] = q_zmp
    R = np.array([[r_jerk]])
    P = solve_discrete_are(At, Bt, Q, R)
    S = float(R[0, 0] + (Bt.T @ P @ Bt)[0, 0])
    K = (Bt.T @ P @ At) / S
    gi = float(K[0, 0])
    gx = K[0, 1:].copy()
    n = int(round(preview_time_s / dt))
    Ac = At - Bt @ K
    gd = np.zeros(n)
    gd[0] = -gi
    X = -Ac.T @ P @ It
    for j in range(1, n):
        gd[j] = (Bt.T @ X)[0, 0] / S
        X = Ac.T @ X
    return PreviewGains(dt, com_height_m, gi, gx, gd, A, B, C)


class ZmpPreviewController:
    """Online COM generator for both horizontal axes.

    Args:
        gains: :class:`PreviewGains` (precomputed once, shared between instances).
        com_xy: initial COM position (2,) world (m), at rest.
    """

    def __init__(self, gains: PreviewGains, com_xy: np.ndarray | None = None) -> None:
        self.gains = gains
        # the state per axis on Python floats: [[x, vx, ax], [y, vy, ay]] (m, m/s, m/s^2);
        # the per-tick update runs on floats (numpy's per-call cost dominates at this size)
        self._state = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
        self._err_sum = [0.0, 0.0]
        self._gd_sum = float(gains.gd.sum())
        # the 3-state model as floats: the per-tick update runs on Python floats
        self._A = gains.A.tolist()
        self._B = gains.B.tolist()
        self._C = gains.C.tolist()
        self._gx = np.asarray(gains.gx, dtype=float).tolist()
        if com_xy is not None:
            self.reset(com_xy)

    def reset(self, com_xy: np.ndarray) -> None:
        """Restart at rest at ``com_xy`` (the integral of the ZMP error is cleared)."""
        x, y = np.asarray(com_xy, dtype=float)[:2].tolist()
        self._state = [[x, 0.0, 0.0], [y, 0.0, 0.0]]
        self._err_sum = [0.0, 0.0]

    @property
    def _x(self) -> np.ndarray:
        """The state as a (3, 2) array: rows position, velocity, acceleration; columns x, y."""
        return np.array(self._state).T

    @property
    def com(self) -> np.ndarray:
        return np.array((self._state[0][0], self._state[1][0]))

    @property
    def com_vel(self) -> np.ndarray:
        return np.array((self._state[0][1], self._state[1][1]))

    @property
    def com_acc(self) -> np.ndarray:
        return np.array((self._state[0][2], self._state[1][2]))

    def transform(self, R_xy: np.ndarray, pivot_xy: np.ndarray) -> None:
        """Turn the COM state by the 2x2 rotation ``R_xy`` about ``pivot_xy`` (world)."""
        X = self._x
        X[0] = R_xy @ (X[0] - pivot_xy) + pivot_xy
        X[1] = R_xy @ X[1]
        X[2] = R_xy @ X[2]
        self._state = X.T.tolist()

    @property
    def zmp(self) -> np.ndarray:
        """Cart-table ZMP of the current state (2,) (m)."""
        return self.gains.C @ self._x

    def step(self, zmp_ref_now: np.ndarray, zmp_ref_future: np.ndarray,
             scale: float = 1.0, offset: np.ndarray | None = None) -> np.ndarray:
        """Advance one period.

        Args:
            zmp_ref_now: reference at the current sample k (2,).
            zmp_ref_future: references at k+1..k+N, shape (N, 2); shorter arrays are
                padded with their last row.
            scale, offset: the reference actually tracked is ``scale * ref + offset``
                (the hand-force compensation), applied without copying the horizon.

        Returns:
            the new COM position (2,) world (m).
        """
        g = self.gains
        fut = zmp_ref_future
        n = g.horizon
        if fut.shape[0] < n:
            fut = np.asarray(fut, dtype=float)
            pad = np.repeat(fut[-1:] if fut.shape[0] else np.atleast_2d(zmp_ref_now),
                            n - fut.shape[0], axis=0)
            fut = np.concatenate([fut, pad], axis=0)
        off = [0.0, 0.0] if offset is None else np.asarray(offset, dtype=float).tolist()
        ref_now = np.asarray(zmp_ref_now, dtype=float).tolist()
        # the horizon's weighted sum is the one sizeable product (N x 2)
        preview = (g.gd @ fut[:n]).tolist()
        A, B, C, gx, gi = self._A, self._B, self._C, self._gx, g.gi
        x = self._state  # per axis: [position, velocity, acceleration]
        err_sum = self._err_sum
        for j in range(2):
            xj = x[j]
            now = scale * ref_now[j] + off[j]
            err_sum[j] += (C[0] * xj[0] + C[1] * xj[1] + C[2] * xj[2]) - now
            u = (-gi * err_sum[j] - (gx[0] * xj[0] + gx[1] * xj[1] + gx[2] * xj[2])
                 - (scale * preview[j] + self._gd_sum * off[j]))
            x[j] = [A[r][0] * xj[0] + A[r][1] * xj[1] + A[r][2] * xj[2] + B[r] * u for r in range(3)]
        return np.array((x[0][0], x[1][0]))

    def offset(self, delta_xy: np.ndarray) -> None:
        """Translate the COM state (used when the ZMP reference is translated)."""
        dx, dy = np.asarray(delta_xy, dtype=float)[:2].tolist()
        self._state[0][0] += dx
        self._state[1][0] += dy
