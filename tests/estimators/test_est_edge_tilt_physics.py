"""The edge-tilt estimator against MuJoCo truth: a box tumbled onto its side by two
probe hands on its bar (``csgc.benchkit.probe_tumble``: the estimator sees only the
probes' wrenches and poses, the truth is read to check it), its mass and COM height drawn
from issue 12's ranges."""

import math

import numpy as np
import pytest

pytest.importorskip("mujoco")

from csgc.benchkit.probe_tumble import tumble_with_probes  # noqa: E402

pytestmark = pytest.mark.physics


@pytest.mark.parametrize("seed", [0, 1])
def test_rise_landing_mass_and_com_height_follow_the_simulated_truth(seed):
    rng = np.random.default_rng(seed)  # hidden values drawn from issue 12's ranges
    mass, com_z, yaw = rng.uniform(15.0, 30.0), rng.uniform(0.2, 0.4), rng.uniform(-90, 90)
    r, t_rise, t_land, truth = tumble_with_probes(mass, com_z, yaw)
    assert truth["tilt_deg"] == pytest.approx(90.0, abs=1.0)  # on its side
    assert r["risen"] and t_rise is not None
    assert t_rise - 0.1 <= r["rise_time_s"] <= t_rise + 0.6
    assert r["mass_kg"] == pytest.approx(truth["mass_kg"], rel=0.03)
    assert r["com_height_m"] == pytest.approx(truth["com_height_m"], rel=0.03)
    assert r["tipping_angle_deg"] == pytest.approx(math.degrees(math.atan2(0.2, com_z)), abs=1.0)
    assert r["landed"] and t_land - 0.2 <= r["landing_time_s"] <= t_land + 0.6


def test_without_the_quasi_static_gate_the_probes_damping_biases_the_fit():
    # every sample, moving ones too (the gate opened): the probes' weld damping while the
    # mounts move enters the fit and the estimates are off by more than the gated ones
    rng = np.random.default_rng(0)
    mass, com_z, yaw = rng.uniform(15.0, 30.0), rng.uniform(0.2, 0.4), rng.uniform(-90, 90)
    r, *_ = tumble_with_probes(mass, com_z, yaw, max_angular_speed_rad_s=10.0)
    assert abs(r["mass_kg"] / mass - 1) > 0.03 or abs(r["com_height_m"] / com_z - 1) > 0.03
