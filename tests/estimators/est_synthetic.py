"""Synthetic sensor data with known generating values for the estimator tests.

Only the tests read the generating values; the estimators see the sensor-like arrays.
"""

from __future__ import annotations

import math

import numpy as np

G = 9.81


def rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]], float)


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]], float)


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]], float)


def axis_angle(axis, angle: float) -> np.ndarray:
    axis = np.asarray(axis, float)
    axis = axis / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def small_random_rotation(rng: np.random.Generator, std_rad: float) -> np.ndarray:
    return axis_angle(rng.normal(size=3), abs(rng.normal(scale=std_rad)) + 1e-12)


def smoothstep(s: np.ndarray | float) -> np.ndarray:
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3 - 2 * s)


# -------------------------------------------------------------------------------- carry
def carry_dataset(
    mass_kg: float,
    com_obj_m,
    rng: np.random.Generator,
    force_noise_n: float = 0.0,
    moment_noise_nm: float = 0.0,
    tilt_deg: float = 15.0,
    Q_world_scene: np.ndarray | None = None,
    p_world_scene=(0.0, 0.0, 0.0),
    rate_hz: float = 100.0,
    include_transport: bool = True,
):
    """A dual-hand hold of an object: level hold, slow pitch tilt and back, a fast transport (sideways and up).

    The object frame origin is the midpoint of the two grasp points; ``com_obj_m`` is the
    COM in that frame. Forces include the object's inertia (m a), so fast phases bias a
    non-gated estimate. The whole scene can be rotated about the vertical (``Q``) and
    translated. Returns a list of per-tick dicts with the estimator inputs.
    """
    Q = np.eye(3) if Q_world_scene is None else Q_world_scene
    p0 = np.asarray(p_world_scene, float) + Q @ np.array([0.4, 0.0, 0.9])
    com_obj = np.asarray(com_obj_m, float)
    h_obj = [np.array([0.0, 0.2, 0.0]), np.array([0.0, -0.2, 0.0])]
    R_h_obj = [rot_x(-math.pi / 2), rot_x(math.pi / 2)]  # hand frames relative to the object
    g = np.array([0, 0, -G])
    dt = 1.0 / rate_hz
    T_level, T_tilt, T_hold = 1.5, 2.5, 1.0
    phases_T = T_level + 2 * T_tilt + T_hold
    T_transport = 1.5 if include_transport else 0.0
    ts = np.arange(0.0, phases_T + T_transport, dt)

    def pose(t):
        # object orientation: pitch up then back; transport: fast sideways translation
        if t < T_level:
            th = 0.0
        elif t < T_level + T_tilt:
            th = smoothstep((t - T_level) / T_tilt)
        elif t < T_level + T_tilt + T_hold:
            th = 1.0
        elif t < phases_T:
            th = 1.0 - smoothstep((t - T_level - T_tilt - T_hold) / T_tilt)
        else:
            th = 0.0
        R = Q @ rot_y(math.radians(tilt_deg) * float(th))
        x = p0.copy()
        if t >= phases_T:
            s = (t - phases_T) / max(T_transport, 1e-9)
            x = x + Q @ (np.array([0.0, 0.6, 0.3]) * (s - math.sin(2 * math.pi * s) / (2 * math.pi)))
        return x, R

    samples = []
    for t in ts:
        x, R = pose(t)
        # numerical acceleration of the COM from the pose (central differences)
        xm, Rm = pose(t - dt)
        xp, Rp = pose(t + dt)
        c = lambda xx, RR: xx + RR @ com_obj  # noqa: E731
        a_com = (c(xp, Rp) - 2 * c(x, R) + c(xm, Rm)) / dt**2
        F = mass_kg * (a_com - g)  # total force of the hands on the object
        p = np.array([x + R @ h for h in h_obj])
        R_hands = np.array([R @ Rh for Rh in R_h_obj])
        c_w = c(x, R)
        o = p.mean(axis=0)
        tau = np.cross(c_w - o, F)  # required total moment about o (rotational inertia neglected)
        delta = rng.normal(scale=2.0, size=3)  # arbitrary internal force split between the hands
        f = np.array([F / 2 + delta, F / 2 - delta])
        n_total = tau - np.cross(p[0] - p[1], delta)
        w = 0.3
        n = np.array([w * n_total, (1 - w) * n_total])
        f_meas = f + rng.normal(scale=force_noise_n, size=f.shape) if force_noise_n else f
        n_meas = n + rng.normal(scale=moment_noise_nm, size=n.shape) if moment_noise_nm else n
        samples.append(
            {"t": float(t), "p": p, "R": R_hands, "f": f_meas, "n": n_meas, "com_world": c_w, "phase_T": phases_T}
        )
    return samples


# -------------------------------------------------------------------------------- push
def push_dataset(
    resistance_n: float,
    moment_nm: float,
    rng: np.random.Generator,
    mass_kg: float = 25.0,
    inertia_kgm2: float = 2.0,
    heading_rad: float = math.radians(30.0),
    cruise_speed_m_s: float = 0.2,
    accel_m_s2: float = 0.25,
    cruise_s: float = 6.0,
    turn_rate_amp_rad_s: float = 0.05,
    force_noise_n: float = 0.5,
    moment_noise_nm: float = 0.05,
    position_noise_m: float = 1e-4,
    rate_hz: float = 250.0,
    moment_model: str = "steady",
):
    """Dual-hand pushing: rest, accelerate, cruise with a gentle weave, decelerate, rest.

    Generating model (the object's reference point is the hands' midpoint ``o``):
    hands' force = F_r v_hat + m a, hands' vertical moment about o = M_r + I psi_ddot
    ("steady") or M_r sign(psi_dot) + I psi_ddot ("coulomb" turning resistance).
    """
    dt = 1.0 / rate_hz
    T_acc = cruise_speed_m_s / accel_m_s2
    T_rest = 0.5
    T_total = 2 * T_rest + 2 * T_acc + cruise_s
    ts = np.arange(0.0, T_total, dt)

    def speed(t):
        if t < T_rest:
            return 0.0, 0.0
        if t < T_rest + T_acc:
            return accel_m_s2 * (t - T_rest), accel_m_s2
        if t < T_rest + T_acc + cruise_s:
            return cruise_speed_m_s, 0.0
        if t < T_rest + 2 * T_acc + cruise_s:
            return cruise_speed_m_s - accel_m_s2 * (t - T_rest - T_acc - cruise_s), -accel_m_s2
        return 0.0, 0.0

    w_weave = 2 * math.pi / 4.0
    samples = []
    o = np.array([0.0, 0.0, 0.9])
    psi = heading_rad
    for t in ts:
        v, a_t = speed(t)
        moving = v > 0
        # weave scaled by the speed, so the turn rate is continuous (no infinite psi_ddot)
        env, env_d = v / cruise_speed_m_s, a_t / cruise_speed_m_s
        psi_dot = turn_rate_amp_rad_s * math.sin(w_weave * t) * env
        psi_dd = turn_rate_amp_rad_s * (w_weave * math.cos(w_weave * t) * env + math.sin(w_weave * t) * env_d)
        v_hat = np.array([math.cos(psi), math.sin(psi), 0.0])
        n_hat = np.array([-math.sin(psi), math.cos(psi), 0.0])
        a = a_t * v_hat + v * psi_dot * n_hat
        F = (resistance_n * v_hat if moving else np.zeros(3)) + mass_kg * a
        if moment_model == "coulomb":
            M = moment_nm * float(np.sign(psi_dot)) + inertia_kgm2 * psi_dd
        else:
            M = (moment_nm if moving else 0.0) + inertia_kgm2 * psi_dd
        r = 0.25 * n_hat  # left hand offset from o
        p = np.array([o + r, o - r])
        # split: f_L = F/2 + d v_hat, f_R = F/2 - d v_hat, moment 2 (r x d v_hat)_z = M
        d = M / (2 * float(np.cross(r, v_hat)[2]))
        f = np.array([F / 2 + d * v_hat, F / 2 - d * v_hat])
        samples.append(
            {
                "t": float(t),
                "p": p + rng.normal(scale=position_noise_m, size=p.shape),
                "f": f + rng.normal(scale=force_noise_n, size=f.shape),
                "n": rng.normal(scale=moment_noise_nm, size=(2, 3)),
            }
        )
        o = o + v * v_hat * dt
        psi = psi + psi_dot * dt
    return samples


# -------------------------------------------------------------------------------- lift
def lift_dataset(
    weight_n: float,
    rng: np.random.Generator,
    stiffness_n_m: float = 1500.0,
    speed_m_s: float = 0.02,
    force_noise_n: float = 0.5,
    pause=None,
    hold_s: float = 2.0,
    rate_hz: float = 250.0,
    rise_travel_m: float | None = None,
    preloaded: bool = False,
):
    """Lift then put down: the hands rise at ``speed_m_s``, hold, descend back to the start.

    The lifting force is ``min(k max(h - h0, 0), W)`` plus the object's inertia while
    lifted. ``pause=(h_rel, duration)`` stops the hands at height h0 + h_rel while loading.
    Returns (samples, t_liftoff, t_touchdown) with the true event times (s).
    """
    m = weight_n / G
    h_lift = weight_n / stiffness_n_m
    travel = rise_travel_m if rise_travel_m is not None else h_lift + 0.06
    dt = 1.0 / rate_hz
    t0 = 0.5
    # piecewise hand height profile h_rel(t) built from segments (duration, start, end)
    segs = [(t0, 0.0, 0.0)]
    if pause is not None:
        h_p, T_p = pause
        segs += [(h_p / speed_m_s, 0.0, h_p), (T_p, h_p, h_p), ((travel - h_p) / speed_m_s, h_p, travel)]
    else:
        segs += [(travel / speed_m_s, 0.0, travel)]
    segs += [(hold_s, travel, travel), (travel / speed_m_s, travel, 0.0), (1.0, 0.0, 0.0)]
    edges = np.cumsum([0.0] + [s[0] for s in segs])

    def h_rel(t):
        i = min(int(np.searchsorted(edges, t, side="right")) - 1, len(segs) - 1)
        T, a, b = segs[i]
        s = (t - edges[i]) / T if T > 0 else 1.0
        return a + (b - a) * min(max(s, 0.0), 1.0)

    ts = np.arange(0.0, edges[-1], dt)
    h = np.array([h_rel(t) for t in ts])
    k_smooth = int(0.2 * rate_hz)  # 0.2 s moving average: bounded acceleration at the speed changes
    h = np.convolve(np.pad(h, (k_smooth // 2, k_smooth - 1 - k_smooth // 2), mode="edge"), np.ones(k_smooth) / k_smooth, mode="valid")
    L = np.minimum(stiffness_n_m * np.maximum(h, 0.0), weight_n)
    lifted = h > h_lift
    if preloaded:  # the grasp already carries the weight: lift-off as soon as the hands rise
        L = np.full_like(h, weight_n)
        lifted = h > 1e-4
    acc = np.gradient(np.gradient(h, dt), dt)
    L = L + np.where(lifted, m * acc, 0.0)
    t_lift = float(ts[np.argmax(lifted)])
    after = ts > t_lift
    idx_down = np.where(after & ~lifted)[0]
    t_touch = float(ts[idx_down[0]]) if idx_down.size else math.nan
    samples = []
    for t, hh, LL in zip(ts, h, L):
        p = np.array([[0.5, 0.2, 0.8 + hh], [0.5, -0.2, 0.8 + hh]])
        f = np.array([[0.0, -5.0, LL / 2], [0.0, 5.0, LL / 2]])  # plus a squeeze
        samples.append({"t": float(t), "p": p, "f": f + rng.normal(scale=force_noise_n, size=f.shape)})
    return samples, t_lift, t_touch
