"""Registry, base-class conventions and the F/T conversion helper."""

import numpy as np
import pytest

from csgc import estimators
from csgc.estimators import Estimator, EstimatorInputError, UnknownEstimatorError, hand_wrench_on_object_world
from csgc.estimators.detection import PersistentThreshold
from csgc.estimators.registry import register

EXPECTED = {"mass_com", "resistance", "oe_reaction", "inclination", "grasp_state", "operational_force"}


def test_all_estimators_are_registered_and_constructible():
    assert EXPECTED <= set(estimators.names())
    for name in EXPECTED:
        cls = estimators.get(name)
        assert issubclass(cls, Estimator) and cls.name == name
        kwargs = {"references": {"success": [0.0], "fail1": [1.0]}} if name == "grasp_state" else {}
        est = estimators.create(name, **kwargs)
        assert not est.ready
        assert isinstance(est.estimate(), dict)


def test_unknown_name_lists_known_and_duplicates_are_refused():
    with pytest.raises(UnknownEstimatorError) as exc:
        estimators.get("mas_com")
    assert "mass_com" in str(exc.value)
    with pytest.raises(ValueError):

        @register("mass_com")
        class Dup(Estimator):  # noqa: F841
            def update(self, t):
                pass

            def estimate(self):
                return {}

            @property
            def ready(self):
                return False


def test_time_must_not_go_backwards_and_shapes_are_checked():
    est = estimators.create("inclination")
    est.update(1.0, np.eye(3))
    with pytest.raises(EstimatorInputError):
        est.update(0.5, np.eye(3))
    with pytest.raises(EstimatorInputError):
        estimators.create("mass_com").update(0.0, np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((2, 2)))


def test_wrench_conversion_rotates_and_negates_the_reaction():
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    f, n = hand_wrench_on_object_world([[1.0, 0.0, 0.0]], [[0.0, 0.0, 2.0]], [Rz])
    assert np.allclose(f, [[0.0, -1.0, 0.0]]) and np.allclose(n, [[0.0, 0.0, -2.0]])
    f, _ = hand_wrench_on_object_world([[1.0, 0.0, 0.0]], None, [Rz], sensor_reports="force_on_object")
    assert np.allclose(f, [[0.0, 1.0, 0.0]])


def test_persistent_threshold_hysteresis_and_duration():
    det = PersistentThreshold(5.0, 3.0, 0.1)
    assert not det.update(0.0, 6.0)
    assert not det.update(0.05, 4.0)  # inside the band: the candidate continues
    assert det.update(0.1, 6.0) and det.onset_t == 0.0 and det.fired_t == 0.1
    det.reset()
    det.update(0.0, 6.0)
    det.update(0.05, 2.0)  # below the off threshold: cancelled
    assert not det.update(0.12, 6.0)


def test_estimates_are_strict_json_before_and_after_updates():
    import json

    for name in EXPECTED:
        kwargs = {"references": {"success": [0.0], "fail1": [1.0]}} if name == "grasp_state" else {}
        est = estimators.create(name, **kwargs)
        assert isinstance(json.loads(json.dumps(est.estimate(), allow_nan=False)), dict)
        for k in range(3):
            t = 0.01 * k
            p = np.array([[0.0, 0.2, 1.0 + 0.001 * k], [0.0, -0.2, 1.0 + 0.001 * k]])
            R = np.array([np.eye(3), np.eye(3)])
            f = np.array([[0.0, 0.0, 10.0], [0.0, 0.0, 10.0]])
            if name == "mass_com":
                est.update(t, p, R, f)
            elif name in ("resistance", "oe_reaction"):
                est.update(t, p, f)
            elif name == "inclination":
                est.update(t, R)
            elif name == "grasp_state":
                est.update(t, [0.1])
            else:
                est.update(t, f, [1.0, 0.0, 0.0])
        # allow_nan=False raises on NaN/inf: the estimate must stay strict JSON
        assert isinstance(json.loads(json.dumps(est.estimate(), allow_nan=False)), dict)


def test_layering_estimators_import_numpy_and_stdlib_only():
    """docs/architecture.md: csgc/estimators may import numpy only (no csgc layer, no mujoco, no placo)."""
    import ast
    import pathlib
    import sys

    allowed = {"numpy", "__future__"} | set(sys.stdlib_module_names)
    for path in pathlib.Path(estimators.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                mods = [node.module]
            else:
                continue
            for mod in mods:
                assert mod.split(".")[0] in allowed, f"{path.name} imports {mod}"


def test_every_estimator_reports_the_keys_it_provides():
    for name in EXPECTED:
        cls = estimators.get(name)
        assert cls.provides, name
        kwargs = {"references": {"success": [0.0], "fail1": [1.0]}} if name == "grasp_state" else {}
        assert set(cls.provides) <= set(estimators.create(name, **kwargs).estimate()), name
