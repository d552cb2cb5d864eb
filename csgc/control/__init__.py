"""The Contact-force Controller (paper Sec. V-B): one controller whose inputs are
switched per phase (Fig. 5).

Modules, one concept each: ``hand_impedance`` (force error -> hand motion), ``footsteps``
(planner and modifier), ``walking_schedule`` (timing, footstep ZMP, swing feet),
``zmp`` (measured ZMP, Harada's ZMP with hand forces), ``com_preview`` (Kajita's preview
control), ``whole_body`` (PlaCo posture), ``stabilizer`` (DCM/ZMP feedback, ankle damping),
``state_estimation`` (encoders + IMU + odometry), ``payload``, ``inputs``, ``errors``,
``controller`` (the assembly). The public names below import lazily (PlaCo loads on use).
"""

from __future__ import annotations

_PUBLIC = {
    "ContactForceController": "csgc.control.controller",
    "ControllerConfig": "csgc.control.controller",
    "ControllerStatus": "csgc.control.controller",
    "ControllerInputs": "csgc.control.inputs",
    "HandTarget": "csgc.control.inputs",
    "WalkCommand": "csgc.control.inputs",
    "Payload": "csgc.control.payload",
    "ImpedanceGains": "csgc.control.hand_impedance",
    "Footstep": "csgc.control.footsteps",
    "StepLimits": "csgc.control.footsteps",
    "GaitTiming": "csgc.control.walking_schedule",
    "StabilizerGains": "csgc.control.stabilizer",
    "WholeBodyWeights": "csgc.control.whole_body",
    "ControllerError": "csgc.control.errors",
    "WholeBodySolveError": "csgc.control.errors",
    "InvalidControllerInput": "csgc.control.errors",
    "PlanningError": "csgc.control.errors",
}

__all__ = sorted(_PUBLIC)


def __getattr__(name: str):
    if name in _PUBLIC:
        import importlib

        return getattr(importlib.import_module(_PUBLIC[name]), name)
    raise AttributeError(f"module 'csgc.control' has no attribute {name!r}; known: {', '.join(__all__)}")
