"""csgc.estimators: on-line estimators of the Manip. Info (numpy only; see docs/architecture.md).

Each estimator reads sensor-derived quantities (hand wrenches, hand poses from the
controller's kinematics, hand joint angles, time), never the simulator's truth, and is
registered by name so strategies can declare which they need::

    from csgc import estimators
    est = estimators.create("mass_com")
    est.update(t, p_world_hands, R_world_hands, f_world_on_object, n_world_on_object)
    est.estimate()["mass_kg"]

Registered names: ``mass_com``, ``resistance``, ``oe_reaction``, ``inclination``,
``grasp_state``, ``operational_force``, ``hinge_resistance``, ``edge_tilt``,
``joint_overload`` (see :func:`names`).
"""

from .base import DEFAULT_GRAVITY_M_S2, Estimator, EstimatorInputError
from .registry import UnknownEstimatorError, create, get, names, register
from .wrench import SensorTare, hand_wrench_on_object_world

# Importing the modules registers the estimators.
from .edge_tilt import EdgeTiltEstimator
from .grasp_state import GraspStateEstimator
from .hinge_resistance import HingeResistanceEstimator
from .inclination import InclinationEstimator
from .joint_overload import JointOverloadEstimator
from .mass_com import MassComEstimator
from .oe_reaction import OEReactionEstimator
from .operational_force import OperationalForceEstimator
from .resistance import ResistanceEstimator

__all__ = [
    "DEFAULT_GRAVITY_M_S2",
    "Estimator",
    "EstimatorInputError",
    "UnknownEstimatorError",
    "create",
    "get",
    "names",
    "register",
    "SensorTare",
    "hand_wrench_on_object_world",
    "EdgeTiltEstimator",
    "GraspStateEstimator",
    "HingeResistanceEstimator",
    "InclinationEstimator",
    "JointOverloadEstimator",
    "MassComEstimator",
    "OEReactionEstimator",
    "OperationalForceEstimator",
    "ResistanceEstimator",
]
