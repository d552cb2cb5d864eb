"""Simulated object kinds (one file each), registered by the task file's ``kind:`` name.

Importing this package registers the built-in kinds: cart, basket, shelf, door.
"""

from csgc.sim.objects import basket, cart, door, shelf  # noqa: F401  (registers the kinds)
from csgc.sim.objects.base import BuiltObject, Handle, ObjectKind, WallOpening
from csgc.sim.objects.registry import known_object_kinds, object_kind, register_object_kind

__all__ = [
    "BuiltObject",
    "Handle",
    "ObjectKind",
    "WallOpening",
    "known_object_kinds",
    "object_kind",
    "register_object_kind",
]
