"""Object-kind behaviours (stance, grasp frames, belief updates), one file per kind.

The behaviours are named by the kinds' bundles in :mod:`csgc.object_kinds`;
:func:`behaviour_for` gives one by kind name. The capability protocols (hinged,
pivotable, ...) are in :mod:`csgc.strategies.kinds.capabilities`.
"""

from csgc.strategies.kinds.base import ObjectBehaviour, ObjectBelief, behaviour_for

__all__ = ["ObjectBehaviour", "ObjectBelief", "behaviour_for"]
