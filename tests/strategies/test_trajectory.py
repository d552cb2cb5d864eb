import numpy as np
import pytest

from csgc.control.smallmath import rot_z
from csgc.strategies.geometry import make_T
from csgc.strategies.trajectory import PoseTrajectory, duration_for, min_jerk


def test_min_jerk_ends_and_symmetry():
    assert min_jerk(0) == 0 and min_jerk(1) == 1 and min_jerk(0.5) == pytest.approx(0.5)
    assert min_jerk(-1) == 0 and min_jerk(2) == 1


def test_pose_trajectory_interpolates_position_and_rotation():
    A = make_T(rot_z(0.0), [0, 0, 0])
    B = make_T(rot_z(np.pi / 2), [1, 2, 3])
    traj = PoseTrajectory(A, B, t0=1.0, duration_s=2.0)
    np.testing.assert_allclose(traj.at(0.0), A, atol=1e-12)
    np.testing.assert_allclose(traj.at(3.5), B, atol=1e-12)
    mid = traj.at(2.0)
    np.testing.assert_allclose(mid[:3, 3], [0.5, 1, 1.5], atol=1e-12)
    np.testing.assert_allclose(mid[:3, :3], rot_z(np.pi / 4), atol=1e-9)
    assert traj.done(3.0) and not traj.done(2.9)


def test_duration_scales_with_distance():
    A = make_T(np.eye(3), [0, 0, 0])
    assert duration_for(A, A) == 0.6
    B = make_T(np.eye(3), [0.3, 0, 0])
    assert duration_for(A, B, speed_mps=0.15) == pytest.approx(1.875 * 2)
