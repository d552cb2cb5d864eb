"""Pivot and tumble strategies: graspless manipulation on an edge or a corner.

``dbl-f->dbl-p`` / ``dbl-f->dbl-l`` tilt the object onto a corner or an edge,
``dbl-p-manip`` / ``dbl-l-manip`` rotate it about that contact, the way back puts it
down on its face. In pivot, ``dbl-f2-manip`` checks convergence of the object's
position and orientation: ``done`` when reached, ``not-converged`` loops back to the
tilting transition (paper Sec. VI-A). Manip. Info: inclination and operational force.
"""

from __future__ import annotations

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy

_TILTED_STEADY = ("dbl-l-manip", "dbl-p-manip")
_TILT_TRANSITIONS = ("dbl-f->dbl-l", "dbl-f->dbl-p", "dbl-l->dbl-l", "dbl-l->dbl-p",
                     "dbl-p->dbl-l")
_PUT_DOWN_TRANSITIONS = ("dbl-l->dbl-f", "dbl-p->dbl-f")


@register_strategy
class PivotCheck(ManipulationStrategy):
    name = "pivot-check"
    family = "pivot"
    description = "steady on the face between pivot steps; check the objective pose"
    serves = (
        PhasePattern("dbl-f-manip", primitive="pivot"),
        PhasePattern("dbl-f-manip", primitive="pivot-line"),
        PhasePattern("dbl-f-manip", primitive="tumble"),
    )
    outcomes = frozenset({"done", "not-converged", "contact-lost"})
    estimators = ("inclination",)


@register_strategy
class Tilt(ManipulationStrategy):
    name = "tilt"
    family = "pivot"
    description = "tilt the object onto an edge or a corner (OE face -> line/point)"
    serves = tuple(PhasePattern(k) for k in _TILT_TRANSITIONS)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("inclination", "operational_force")


@register_strategy
class Pivot(ManipulationStrategy):
    name = "pivot"
    family = "pivot"
    description = "rotate the tilted object about its edge/corner toward the objective pose"
    serves = tuple(PhasePattern(k) for k in _TILTED_STEADY)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("inclination", "operational_force")


@register_strategy
class PutDown(ManipulationStrategy):
    name = "put-down"
    family = "pivot"
    description = "lower the tilted object back onto its face (OE line/point -> face)"
    serves = tuple(PhasePattern(k) for k in _PUT_DOWN_TRANSITIONS)
    outcomes = frozenset({"done", "contact-lost"})
    estimators = ("inclination",)
