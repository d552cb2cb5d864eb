"""Release strategies: ``dbl-*->sep`` (OR contacts disappear) and ``sep2-manip``
(the releasing half of the sep phases).

``dbl-f->sep`` opens the hands and retracts them until the wrist forces vanish
(``released``). ``sep2-manip`` retreats to the key posture and decides where the graph
goes next: ``done`` when the task objective is met, ``retry`` to re-reach and re-grasp
after an error (recovery heuristic), ``switch`` to the next primitive by priority
(multi-primitive heuristic, e.g. after ``tumbling``).
"""

from __future__ import annotations

from csgc.strategies.base import ManipulationStrategy, PhasePattern
from csgc.strategies.registry import register_strategy


@register_strategy
class Release(ManipulationStrategy):
    name = "release"
    family = "release"
    description = "open the hands and move them off the object"
    serves = (
        PhasePattern("dbl-f->sep"),
        PhasePattern("dbl-l->sep"),
        PhasePattern("dbl-p->sep"),
        PhasePattern("co->sep"),
    )
    outcomes = frozenset({"released"})
    estimators = ()


@register_strategy
class Retreat(ManipulationStrategy):
    name = "retreat"
    family = "release"
    description = "step back to the key posture; finish, retry, or switch primitive"
    serves = (PhasePattern("sep-manip", role="release"),)
    outcomes = frozenset({"done", "retry", "switch"})
    estimators = ()
