"""Push-pull strategies (``dbl-f-manip`` of push-pull: graspless planar motion).

Motion Generator: follow the Objective Motion (relative move, target pose, velocity with
a stop condition, hinge angle) with the hands under impedance; the footsteps follow the
hands. Manip. Info: resistance force and moment (cart), operational force (door),
inclination (shelf). Transition Condition: ``done`` when the objective converged,
``tumbling`` when the inclination detector fires, ``contact-lost`` when a hand loses
its contact (the err state).
"""

from __future__ import annotations

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy


@register_strategy
class PushPull(ManipulationStrategy):
    name = "push-pull"
    family = "push"
    description = "move the object along its objective under hand impedance; footsteps follow"
    serves = (PhasePattern("dbl-f-manip", primitive="push-pull"),)
    outcomes = frozenset({"done", "tumbling", "contact-lost"})
    estimators = ("resistance", "operational_force", "inclination")
