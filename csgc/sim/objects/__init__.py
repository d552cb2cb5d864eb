"""Simulated object kinds (one file each): builders named by the bundles of
:mod:`csgc.object_kinds` and looked up by the task file's ``kind:`` name."""

from csgc.sim.objects.base import BuiltObject, Handle, ObjectKind, WallOpening
from csgc.sim.objects.registry import known_object_kinds, object_kind

__all__ = [
    "BuiltObject",
    "Handle",
    "ObjectKind",
    "WallOpening",
    "known_object_kinds",
    "object_kind",
]
