import numpy as np
import pytest

from csgc.control.hand_impedance import HandAdmittance, ImpedanceGains


def test_steady_state_displacement_is_force_error_over_stiffness():
    adm = HandAdmittance(0.002, ImpedanceGains(stiffness_n_per_m=(500.0, 1000.0, 2000.0)))
    f = np.array([10.0, -20.0, 5.0])
    for _ in range(3000):
        x = adm.update(f, np.zeros(3))
    np.testing.assert_allclose(x, f / np.array([500.0, 1000.0, 2000.0]), rtol=1e-4)


def test_reference_force_cancels_measured_force():
    adm = HandAdmittance(0.002, ImpedanceGains.uniform(800.0))
    for _ in range(2000):
        x = adm.update(np.array([0.0, 0.0, -30.0]), np.array([0.0, 0.0, -30.0]))
    np.testing.assert_allclose(x, 0.0, atol=1e-12)


@pytest.mark.parametrize("dt", [0.002, 0.005, 0.05])
def test_stable_and_not_overshooting_when_critically_damped(dt):
    adm = HandAdmittance(dt, ImpedanceGains(stiffness_n_per_m=(1e4, 1e4, 1e4), virtual_mass_kg=0.5))
    xs = [adm.update(np.array([10.0, 0, 0]), np.zeros(3))[0] for _ in range(int(2.0 / dt))]
    assert max(xs) <= 10.0 / 1e4 * (1 + 1e-6)
    assert xs[-1] == pytest.approx(1e-3, rel=1e-3)


def test_rigid_axis_does_not_move_and_clip_holds():
    adm = HandAdmittance(0.002, ImpedanceGains(stiffness_n_per_m=(np.inf, 10.0, 10.0),
                                               max_displacement_m=0.05))
    for _ in range(5000):
        x = adm.update(np.array([100.0, 100.0, 0.0]), np.zeros(3))
    assert x[0] == 0.0 and x[1] == pytest.approx(0.05)


def test_shift_moves_rest_point():
    adm = HandAdmittance(0.002, ImpedanceGains.uniform(1000.0))
    for _ in range(3000):
        adm.update(np.array([20.0, 0, 0]), np.zeros(3))
    adm.shift(np.array([0.02, 0, 0]))
    assert adm.displacement[0] == pytest.approx(0.0, abs=1e-6)
