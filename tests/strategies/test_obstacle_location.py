"""The obstacle's contact point from the believed pose and the hands' wrenches, on
synthetic static balances: exact when the resistance is as assumed, within the stated
bound when its unknown parts are anywhere in their ranges."""

import math

import numpy as np
import pytest

from csgc.strategies.obstacle_location import leading_face, locate_contact

HL, HW = 0.4, 0.25
HANDS = np.array([[-0.45, 0.2, 0.9], [-0.45, -0.2, 0.9]])  # object frame


def _cross_z(a, b):
    return a[0] * b[1] - a[1] * b[0]


def _balance(pose, offset, f_obs, r_force, r_moment):
    """Hand forces (world, (2, 3)) that hold the object still against the obstacle force
    ``f_obs`` (2,) at ``offset`` along the leading face, the resistance ``r_force`` (2,) at
    the origin and the moment ``r_moment``; the hands apply no moments."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    R = np.array([[c, -s], [s, c]])
    o = np.array([x, y])
    P = o + HANDS[:, :2] @ R.T
    contact = o + R @ np.array([HL, offset])
    need_f = -(np.asarray(f_obs) + np.asarray(r_force))
    need_m = -(_cross_z(contact - o, f_obs) + r_moment)
    # unknowns: the two hands' forces (4); equations: force (2), moment (1), equal
    # lateral shares (1)
    A = np.zeros((4, 4))
    b = np.zeros(4)
    A[0, [0, 2]] = 1.0
    A[1, [1, 3]] = 1.0
    b[:2] = need_f
    for i in range(2):
        r = P[i] - o
        A[2, 2 * i] = -r[1]
        A[2, 2 * i + 1] = r[0]
    b[2] = need_m
    A[3, 1], A[3, 3] = 1.0, -1.0
    f = np.linalg.solve(A, b)
    F = np.zeros((2, 3))
    F[0, :2], F[1, :2] = f[:2], f[2:]
    Pw = np.zeros((2, 3))
    Pw[:, :2], Pw[:, 2] = P, 0.9
    return Pw, F


def test_leading_face_follows_the_push_direction():
    c, n, half = leading_face((1.0, 0.0, 0.0), HL, HW, (1.0, 0.0))
    assert np.allclose(c, (1.4, 0.0)) and np.allclose(n, (1, 0)) and half == HW
    c, n, half = leading_face((1.0, 0.0, math.pi / 2), HL, HW, (1.0, 0.05))
    assert np.allclose(c, (1.25, 0.0)) and np.allclose(n, (1, 0), atol=1e-12) and half == HL


@pytest.mark.parametrize("offset", [-0.2, -0.05, 0.0, 0.1, 0.22])
def test_the_offset_is_exact_when_the_resistance_is_as_assumed(offset):
    pose = (1.5, 0.1, math.radians(4.0))
    d = np.array([math.cos(pose[2]), math.sin(pose[2])])
    F_res = 7.5
    P, F = _balance(pose, offset, -40.0 * d, -F_res * d, 0.0)
    est = locate_contact(pose, HL, HW, d, pose[:2], P, F, np.zeros((2, 3)), F_res, 0.8)
    assert est.offset_m == pytest.approx(offset, abs=1e-9)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    expected = np.array(pose[:2]) + np.array([[c, -s], [s, c]]) @ (HL, offset)
    assert np.allclose(est.xy, expected)
    assert np.allclose(est.obstacle_force_n, -40.0 * d)
    # the bound: (arm 0.4 m x 7.5 N + 0.8 N m) / 40 N
    assert est.lateral_bound_m == pytest.approx((0.4 * 7.5 + 0.8) / 40.0)


def test_the_unknown_resistance_keeps_the_error_within_the_bound():
    rng = np.random.default_rng(3)
    d = np.array([1.0, 0.0])
    pose = (1.5, 0.0, 0.0)
    for _ in range(50):
        offset = rng.uniform(-HW, HW)
        push = rng.uniform(20.0, 80.0)
        F_res, M_res = 7.5, 0.8
        r = np.array([-rng.uniform(0.0, F_res), rng.uniform(-F_res, F_res)])  # static friction
        m = rng.uniform(-M_res, M_res)
        f_obs = np.array([-push, rng.uniform(-0.2, 0.2) * push])
        P, F = _balance(pose, offset, f_obs, r, m)
        est = locate_contact(pose, HL, HW, d, pose[:2], P, F, np.zeros((2, 3)), F_res, M_res)
        # the along-push part of the friction has no arm about the face centre; the
        # obstacle's own tangential force changes its lever a little (20 %)
        assert abs(est.offset_m - offset) <= 1.25 * est.lateral_bound_m + 1e-9
        assert -HW <= est.offset_m <= HW
