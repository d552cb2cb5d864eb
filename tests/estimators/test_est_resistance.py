"""Resistance force and moment while pushing (Nozawa 2012) on synthetic pushes."""

import math

import numpy as np
import pytest

from csgc.estimators import ResistanceEstimator
from est_synthetic import push_dataset


def run(samples, **kw):
    est = ResistanceEstimator(**kw)
    for s in samples:
        est.update(s["t"], s["p"], s["f"], s["n"])
    return est, est.estimate()


@pytest.mark.parametrize(
    "force, moment, heading_deg",
    [(7.5, 0.79, 30.0), (12.0, -3.0, -120.0), (4.0, 8.86, 175.0)],
)
def test_recovers_generating_values_within_two_percent_with_noise(force, moment, heading_deg):
    data = push_dataset(force, moment, np.random.default_rng(11), heading_rad=math.radians(heading_deg))
    est, e = run(data, moment_model="steady")
    assert est.ready and e["resistance_moment_model"] == "steady"
    assert abs(e["resistance_force_n"] - force) / force < 0.02
    assert abs(e["resistance_moment_nm"] - moment) < 0.02 * abs(moment)
    # standard errors are positive, small and consistent with the error
    assert 0 < e["resistance_force_se_n"] < 0.05
    assert abs(e["resistance_force_n"] - force) < 5 * e["resistance_force_se_n"]
    assert abs(e["resistance_moment_nm"] - moment) < 5 * e["resistance_moment_se_nm"]
    # the resistance vector opposes the (final) motion direction; the inertial fit is plausible
    assert np.linalg.norm(e["resistance_force_world_n"]) == pytest.approx(force, rel=0.05)
    assert e["object_mass_fit_kg"] == pytest.approx(25.0, rel=0.2)


def test_acceleration_transients_bias_a_plain_average_but_not_the_fit():
    """Hard accelerations: averaging the moving samples is biased, the F = F_r + m a fit is not."""
    force, moment = 7.5, 0.79
    data = push_dataset(force, moment, np.random.default_rng(12), accel_m_s2=0.05, cruise_s=2.0, mass_kg=60.0)
    data = [s for s in data if s["t"] < 0.5 + 4.0 + 2.0]  # read before the deceleration
    _, fit = run(data, moment_model="steady")
    _, avg = run(data, fit_inertia=False, moment_model="steady")
    assert abs(fit["resistance_force_n"] - force) / force < 0.02
    assert abs(avg["resistance_force_n"] - force) / force > 0.05


def test_no_estimate_without_motion_and_running_estimate_improves():
    data = push_dataset(7.5, 0.79, np.random.default_rng(13))
    est = ResistanceEstimator(moment_model="steady")
    errs = []
    for i, s in enumerate(data):
        est.update(s["t"], s["p"], s["f"], s["n"])
        if s["t"] < 0.6:  # at rest: nothing accepted
            assert est.n_samples == 0 and not est.ready
        if i in (1500, 3000, 4500):
            errs.append(abs(est.estimate()["resistance_force_n"] - 7.5))
    assert est.estimate()["resistance_force_se_n"] < 0.05
    assert errs[-1] < 0.15


def test_moment_about_a_given_reference_point():
    """The moment about another vertical axis adds the lever arm of the hands' force."""
    force, moment = 7.5, 0.79
    data = push_dataset(force, moment, np.random.default_rng(14), turn_rate_amp_rad_s=0.0, heading_rad=0.0)
    est = ResistanceEstimator(moment_model="steady")
    offset = np.array([0.0, 0.3, 0.0])  # reference 0.3 m to the left of the hands' midpoint
    for s in data:
        est.update(s["t"], s["p"], s["f"], s["n"], p_world_ref=s["p"].mean(axis=0) + offset)
    e = est.estimate()
    # pushing along +x with F_r from an axis 0.3 m to the left: extra moment -(0.3 * F_r)... r x F
    expected = moment + float(np.cross(-offset, [force, 0.0, 0.0])[2])
    assert e["resistance_moment_nm"] == pytest.approx(expected, abs=0.03)


@pytest.mark.parametrize("moment", [0.8, 3.0])
def test_coulomb_turning_resistance_is_fitted_while_the_object_turns(moment):
    """A Coulomb yaw resistance (like the simulated cart's hinge) only shows while turning."""
    data = push_dataset(7.5, moment, np.random.default_rng(15), moment_model="coulomb", turn_rate_amp_rad_s=0.1)
    est, e = run(data)  # "auto" picks the Coulomb model once it has enough turning samples
    assert est.ready and e["resistance_moment_model"] == "coulomb"
    assert e["resistance_moment_nm"] == pytest.approx(moment, rel=0.03)
    assert e["resistance_force_n"] == pytest.approx(7.5, rel=0.02)
    assert e["object_inertia_fit_kgm2"] == pytest.approx(2.0, rel=0.2)


def test_coulomb_moment_needs_turning():
    data = push_dataset(7.5, 0.8, np.random.default_rng(16), moment_model="coulomb", turn_rate_amp_rad_s=0.0)
    est, e = run(data, moment_model="coulomb")
    assert e["n_turning_samples"] == 0 and e["resistance_moment_model"] is None
    assert e["resistance_moment_nm"] is None and not est.ready and est.force_ready
    assert e["resistance_force_n"] == pytest.approx(7.5, rel=0.02)


def test_restore_forgets_the_samples_after_the_snapshot():
    data = push_dataset(7.5, 0.79, np.random.default_rng(21))
    mid = len(data) // 2
    est = ResistanceEstimator(moment_model="steady")
    for s in data[:mid]:
        est.update(s["t"], s["p"], s["f"], s["n"])
    before, state = est.estimate(), est.snapshot()
    for s in data[mid:mid + 300]:  # pressed against something: three times the force
        est.update(s["t"], s["p"], 3.0 * np.asarray(s["f"]), s["n"])
    assert est.estimate()["resistance_force_n"] > 1.2 * before["resistance_force_n"]
    est.restore(state)
    assert est.estimate() == before
    for s in data[mid + 300:]:  # and it goes on learning from later samples
        est.update(s["t"], s["p"], s["f"], s["n"])
    assert est.n_samples > before["n_samples"]
    assert est.estimate()["resistance_force_n"] == pytest.approx(7.5, rel=0.03)
