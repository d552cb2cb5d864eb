"""The edge-tilt estimator on synthetic data: a box standing on its face, the hands
loading it until its face leaves the floor (the rise of the edge), tipping it over its
edge past the tipping point, lowering it onto its side (the landing). The generating
values are read by the tests only."""

import math

import numpy as np
import pytest

from csgc.estimators import EdgeTiltEstimator, EstimatorInputError, create
from est_synthetic import G, rot_y, rot_z

DT = 0.005
DEPTH = 0.4
BAR = [np.array([-0.25, 0.15, 0.55]), np.array([-0.25, -0.15, 0.55])]  # box frame


def tumble(mass, com_x, com_z, yaw=0.0, noise_n=0.3, seed=0, end_deg=90.0,
           omega=0.3, step_deg=5.0, hold_s=0.3, landing=True):
    """Samples (t, p, R, f, n) and the times of the rise and of the landing.

    The tilt goes in steps of ``step_deg`` at ``omega`` (rad/s), each held ``hold_s``.

    The box's frame: footprint centre, its pivot edge at x = DEPTH / 2, tipped about +y
    (world: turned by ``yaw``). ``com_x`` is the COM's x in the box frame."""
    rng = np.random.default_rng(seed)
    Rz = rot_z(yaw)
    e = Rz @ np.array([DEPTH / 2, 0.0, 0.0])
    u = Rz @ np.array([0.0, 1.0, 0.0])
    a = mass * (DEPTH / 2 - com_x)  # first moment about the edge, horizontal, kg m
    b = mass * com_z
    p0 = [Rz @ q for q in BAR]
    R_hand0 = Rz @ np.column_stack([[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    out, t = [], 0.0

    def sample(theta, M, extra_travel=0.0):
        nonlocal t
        R = Rz @ rot_y(theta) @ Rz.T
        ps, Rs, fs, ns = [], [], [], []
        for q in p0:
            p = e + R @ (q - e)
            tan = np.cross(u, p - e)
            r = np.linalg.norm(tan)
            p = p + extra_travel * tan / r
            f = (M / 2) * tan / r**2 + rng.normal(scale=noise_n, size=3)
            ps.append(p)
            Rs.append(R @ R_hand0)
            fs.append(f)
            ns.append(rng.normal(scale=0.05 * noise_n, size=3))
        out.append((t, np.array(ps), np.array(Rs), np.array(fs), np.array(ns)))
        t += DT

    M_rise = G * a
    k = M_rise / 0.006  # the arms' stiffness against the standing box (N m per m)
    for _ in range(int(0.3 / DT)):  # still, unloaded
        sample(0.0, 0.0)
    v = 0.01  # the hands' travel along the tilt while loading, m/s
    s = 0.0
    while k * s < M_rise:
        sample(0.0, k * s, s)
        s += v * DT
    t_rise = t
    theta, end = 0.0, math.radians(end_deg)
    while theta < end:
        goal = min(end, theta + math.radians(step_deg))
        while theta < goal:
            sample(theta, G * (a * math.cos(theta) - b * math.sin(theta)), s)
            theta = min(goal, theta + omega * DT)
        for _ in range(int(hold_s / DT)):
            sample(theta, G * (a * math.cos(theta) - b * math.sin(theta)), s)
    t_land = t
    if landing:  # the floor takes the weight on the new face: the hands' moment goes to 0
        M_end = G * (a * math.cos(end) - b * math.sin(end))
        for i in range(int(1.0 / DT)):
            sample(end, M_end * max(0.0, 1.0 - i * DT / 0.3), s)
    return out, t_rise, t_land, e, u


def run(samples, e, u, **kw):
    est = EdgeTiltEstimator(edge_point_world=e, edge_axis_world=u, **kw)
    history = []
    for t, p, R, f, n in samples:
        est.update(t, p, R, f, n)
        history.append((t, est.risen, est.ready, est.landed))
    return est, history


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mass_com_height_and_tipping_angle_from_the_tilt_for_drawn_boxes(seed):
    rng = np.random.default_rng(100 + seed)
    mass, com_z = rng.uniform(15.0, 30.0), rng.uniform(0.2, 0.4)
    yaw = rng.uniform(-math.pi, math.pi)
    samples, t_rise, t_land, e, u = tumble(mass, 0.0, com_z, yaw=yaw, seed=seed)
    est, _ = run(samples, e, u, com_offset_prior_m=DEPTH / 2)
    r = est.estimate()
    assert r["mass_kg"] == pytest.approx(mass, rel=0.02)
    assert r["com_height_m"] == pytest.approx(com_z, rel=0.02)
    assert r["tipping_angle_deg"] == pytest.approx(math.degrees(math.atan2(DEPTH / 2, com_z)),
                                                   abs=0.5)
    assert est.holding_moment_nm(0.0) == pytest.approx(G * mass * DEPTH / 2, rel=0.02)


def test_the_rise_fires_once_the_moment_saturates_not_while_it_grows():
    samples, t_rise, _, e, u = tumble(20.0, 0.0, 0.3)
    est, history = run(samples, e, u)
    r = est.estimate()
    assert r["rise_onset_s"] == pytest.approx(t_rise, abs=0.1)
    assert t_rise <= r["rise_time_s"] <= t_rise + 0.4
    assert not any(risen for t, risen, _, _ in history if t < t_rise - 0.05)


def test_the_landing_fires_when_the_floor_takes_the_weight_not_while_lowering():
    samples, _, t_land, e, u = tumble(25.0, 0.0, 0.35)
    est, history = run(samples, e, u)
    r = est.estimate()
    assert r["landed"] and t_land <= r["landing_time_s"] <= t_land + 0.5
    assert not any(landed for t, _, _, landed in history if t < t_land)
    assert r["inclination_deg"] == pytest.approx(90.0, abs=0.2)
    # lowered without a landing: no landing detected
    samples, _, _, e, u = tumble(25.0, 0.0, 0.35, end_deg=80.0, landing=False)
    est, _ = run(samples, e, u)
    assert not est.landed and est.risen


def test_a_com_off_the_prior_biases_mass_and_height_by_the_documented_factor():
    mass, com_x, com_z = 20.0, 0.04, 0.3  # the COM 4 cm toward the edge
    samples, *_, e, u = tumble(mass, com_x, com_z)
    est, _ = run(samples, e, u, com_offset_prior_m=DEPTH / 2)
    r = est.estimate()
    x_c = DEPTH / 2 - com_x
    factor = x_c / (DEPTH / 2)
    assert r["mass_kg"] == pytest.approx(mass * factor, rel=0.02)
    assert r["com_height_m"] == pytest.approx(com_z / factor, rel=0.02)
    # the first moments and the tipping angle need no prior
    assert r["first_moment_kgm"] == pytest.approx([mass * x_c, mass * com_z], rel=0.02)
    assert r["tipping_angle_deg"] == pytest.approx(math.degrees(math.atan2(x_c, com_z)), abs=0.5)


def test_without_a_prior_or_before_the_tilt_there_is_no_mass():
    samples, t_rise, *_ , e, u = tumble(20.0, 0.0, 0.3)
    est, _ = run(samples, e, u)
    assert est.estimate()["mass_kg"] is None and est.estimate()["tipping_angle_deg"] is not None
    est = create("edge_tilt", edge_point_world=e, edge_axis_world=u, com_offset_prior_m=0.2)
    for t, p, R, f, n in samples:
        if t >= t_rise:
            break
        est.update(t, p, R, f, n)
    assert not est.ready and est.estimate()["mass_kg"] is None


def test_bad_inputs_are_refused():
    with pytest.raises(EstimatorInputError, match="horizontal"):
        EdgeTiltEstimator(edge_axis_world=(0, 0, 1))
    with pytest.raises(EstimatorInputError, match="com_offset_prior_m"):
        EdgeTiltEstimator(com_offset_prior_m=0.0)
    est = EdgeTiltEstimator(edge_point_world=(0, 0, 0.5))
    with pytest.raises(EstimatorInputError, match="on the pivot edge"):
        est.update(0.0, [[0, 0.1, 0.5]], [np.eye(3)], [[0, 0, 0]], [[0, 0, 0]])
    with pytest.raises(EstimatorInputError, match="disagree"):
        EdgeTiltEstimator().update(0.0, [[-0.3, 0, 0.5]] * 2, [np.eye(3)], [[0, 0, 0]] * 2,
                                   [[0, 0, 0]] * 2)
