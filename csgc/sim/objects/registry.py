"""The simulator's view of the object-kind registry (:mod:`csgc.object_kinds`).

A kind is registered once, as a bundle, in :mod:`csgc.object_kinds`; its
``sim_builder`` names the :class:`~csgc.sim.objects.base.ObjectKind` subclass that builds
it here. :func:`object_kind` gives that builder (one shared instance, imported on first
use) and names the known kinds when the name is unknown.
"""

from __future__ import annotations

from csgc import object_kinds
from csgc.object_kinds import UnknownObjectKind
from csgc.sim.objects.base import ObjectKind

__all__ = ["UnknownObjectKind", "known_object_kinds", "object_kind"]


def object_kind(name: str) -> ObjectKind:
    """The builder of kind ``name``; raises :class:`UnknownObjectKind`."""
    bundle = object_kinds.get(name)
    if bundle.sim_builder is None:
        raise UnknownObjectKind(name, known_object_kinds())
    return bundle.sim()


def known_object_kinds() -> list[str]:
    """Names of the registered kinds the simulator can build, sorted."""
    return [b.name for b in object_kinds.bundles() if b.sim_builder is not None]
