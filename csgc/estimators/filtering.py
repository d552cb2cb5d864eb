"""Small signal-processing helpers shared by the estimators (numpy only)."""

from __future__ import annotations

import math

import numpy as np


class LowPass:
    """First-order low-pass filter with time constant ``tau_s`` (s), tolerant of uneven dt.

    ``y += (1 - exp(-dt / tau)) * (x - y)``; the first sample initializes the state.
    Works on scalars and arrays. ``tau_s = 0`` passes the input through.
    """

    def __init__(self, tau_s: float) -> None:
        if tau_s < 0:
            raise ValueError("tau_s must be >= 0")
        self.tau_s = float(tau_s)
        self.value: np.ndarray | float | None = None

    def reset(self) -> None:
        self.value = None

    def update(self, x, dt: float):
        x = np.asarray(x, dtype=float)
        if self.value is None or self.tau_s == 0.0:
            self.value = x.copy() if x.ndim else float(x)
        else:
            alpha = 1.0 - math.exp(-max(dt, 0.0) / self.tau_s)
            self.value = self.value + alpha * (x - self.value)
            if np.ndim(self.value) == 0:
                self.value = float(self.value)
        return self.value


def polyfit_derivatives(
    t: np.ndarray, x: np.ndarray, t_eval: float, degree: int = 2
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Local least-squares polynomial fit (Savitzky-Golay style) of samples ``x(t)``.

    Args:
        t: (n,) sample times, s.
        x: (n,) or (n, d) samples.
        t_eval: time at which value and derivatives are evaluated, s.
        degree: polynomial degree (>= 2 for a second derivative).

    Returns:
        (value, first derivative, second derivative) at ``t_eval``, each of shape (d,)
        (or () for 1-D input). Times are centred and scaled internally for conditioning.
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    scale = max(float(np.ptp(t)), 1e-9)
    s = (t - t_eval) / scale
    V = np.vander(s, degree + 1, increasing=True)  # columns 1, s, s^2, ...
    # the normal equations: with the times centred and scaled (|s| <= 1) the Gram matrix
    # of a low degree is well conditioned, and a (degree+1)^2 solve is several times
    # cheaper than the SVD of lstsq (this runs every control tick)
    try:
        coef = np.linalg.solve(V.T @ V, V.T @ x)
    except np.linalg.LinAlgError:  # too few distinct times: the minimum-norm fit
        coef, *_ = np.linalg.lstsq(V, x, rcond=None)
    value = coef[0]
    d1 = coef[1] / scale if degree >= 1 else np.zeros_like(coef[0])
    d2 = 2.0 * coef[2] / scale**2 if degree >= 2 else np.zeros_like(coef[0])
    return value, d1, d2


def project_to_rotation(M: np.ndarray) -> np.ndarray:
    """Nearest rotation matrix (Frobenius norm) to a 3x3 matrix, via SVD."""
    U, _, Vt = np.linalg.svd(M)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def mean_rotation(Rs: np.ndarray) -> np.ndarray:
    """Chordal L2 mean of rotations (k, 3, 3): projection of their average onto SO(3)."""
    return project_to_rotation(np.mean(np.asarray(Rs, dtype=float), axis=0))


def rotation_angle(R: np.ndarray) -> float:
    """Angle (rad) of a rotation matrix, robust near 0 and pi."""
    c = (np.trace(R) - 1.0) / 2.0
    return float(math.acos(min(1.0, max(-1.0, c))))


def skew(v: np.ndarray) -> np.ndarray:
    """Skew-symmetric matrix [v]x with [v]x w = v x w."""
    x, y, z = np.asarray(v, dtype=float)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (..., 3) arrays (a faster np.cross for small arrays)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return np.stack(
        [
            a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
            a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
            a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0],
        ],
        axis=-1,
    )


class SlidingWindow:
    """FIFO of time-stamped rows in contiguous numpy storage (amortized O(1) append).

    ``t`` (n,) and ``x`` (n, d) are views of the samples currently held, oldest first.
    """

    def __init__(self, dim: int, capacity: int = 256) -> None:
        self.dim = int(dim)
        self._t = np.empty(max(capacity, 8))
        self._x = np.empty((max(capacity, 8), self.dim))
        self._start = 0
        self._end = 0

    def __len__(self) -> int:
        return self._end - self._start

    def clear(self) -> None:
        self._start = self._end = 0

    def append(self, t: float, row) -> None:
        if self._end == len(self._t):
            n = len(self)
            if n > len(self._t) // 2:  # grow
                new_t = np.empty(2 * len(self._t))
                new_x = np.empty((2 * len(self._t), self.dim))
            else:  # compact in place
                new_t, new_x = self._t, self._x
            new_t[:n] = self._t[self._start : self._end]
            new_x[:n] = self._x[self._start : self._end]
            self._t, self._x = new_t, new_x
            self._start, self._end = 0, n
        self._t[self._end] = t
        self._x[self._end] = row
        self._end += 1

    def pop_front(self, count: int = 1) -> None:
        self._start = min(self._start + count, self._end)

    @property
    def t(self) -> np.ndarray:
        return self._t[self._start : self._end]

    @property
    def x(self) -> np.ndarray:
        return self._x[self._start : self._end]
