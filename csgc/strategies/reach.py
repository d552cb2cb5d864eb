"""Reach / approach strategies (``sep1-manip``: the reaching half of the sep phases).

Motion Generator (paper Sec. IV-B): footstep planner to a stance in front of the
object, then full-body IK reach of the hands to the grasp/contact points given by the
object model. Manip. Info: the object's pose (from the task file's object model).
Transition Condition: ``done`` when the hands are at their pre-contact poses.
"""

from __future__ import annotations

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy


@register_strategy
class Reach(ManipulationStrategy):
    name = "reach"
    family = "reach"
    description = "walk to the object and bring the hands to their pre-contact poses"
    serves = (PhasePattern("sep-manip", role="reach"),)
    outcomes = frozenset({"done"})
    estimators = ()
