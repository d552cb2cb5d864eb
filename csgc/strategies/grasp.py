"""Contact / grasp strategies (``sep->dbl-*`` transitions: OR contacts appear).

Motion Generator: close the hands on the handles (hand grasping) or press the palms
until a contact force builds up (contact without grasping). Transition Condition:
``contact`` when the grasp state estimator classifies the finger angles as the
``success`` reference posture (Fig. 9 gamma/delta) or the wrist force exceeds the
contact threshold; ``grasp-failed`` when it classifies ``fail1``/``fail2``.
"""

from __future__ import annotations

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy


@register_strategy
class Grasp(ManipulationStrategy):
    name = "grasp"
    family = "grasp"
    description = "close the hands on the handles; classify the grasp by hand joint angles"
    serves = (
        PhasePattern("sep->dbl-f"),
        PhasePattern("sep->dbl-l"),
        PhasePattern("sep->dbl-p"),
    )
    outcomes = frozenset({"contact", "grasp-failed"})
    estimators = ("grasp_state",)
