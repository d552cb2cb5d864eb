"""Lift-up strategies: holding, rising (``dbl-f->co``), carrying (``co-manip``) and
landing (``co->dbl-f``).

Rising is detected by the saturation of the estimated OE reaction force while the
lifting force increases (paper ref. [10], Fig. 9 alpha). In ``co-manip`` the object's
mass and COM are estimated from the hands' wrenches (ref. [1]) and added to the
whole-body model, so the walking Motion Generator is the robot's own.
"""

from __future__ import annotations

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy


@register_strategy
class HoldForLift(ManipulationStrategy):
    name = "hold"
    family = "lift"
    description = "hold the grasped object resting on the environment (before rising, after landing)"
    serves = (PhasePattern("dbl-f-manip", primitive="lift-up"),)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("oe_reaction",)


@register_strategy
class Rise(ManipulationStrategy):
    name = "rise"
    family = "lift"
    description = "raise the hands with increasing lifting force until rising is detected"
    serves = (PhasePattern("dbl-f->co"),)
    outcomes = frozenset({"rising", "contact-lost"})
    estimators = ("oe_reaction",)


@register_strategy
class Carry(ManipulationStrategy):
    name = "carry"
    family = "lift"
    description = "walk with the object; its estimated mass and COM in the whole-body model"
    serves = (PhasePattern("co-manip"),)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("mass_com",)


@register_strategy
class Land(ManipulationStrategy):
    name = "land"
    family = "lift"
    description = "lower the object until the OE reaction force reappears (landing)"
    serves = (PhasePattern("co->dbl-f"),)
    outcomes = frozenset({"landing", "contact-lost"})
    estimators = ("oe_reaction",)
