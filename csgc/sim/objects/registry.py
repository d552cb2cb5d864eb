"""Registry of simulated object kinds, keyed by the task file's ``kind:`` name.

Kinds register with the :func:`register_object_kind` class decorator, which refuses a
name that is already taken; :func:`object_kind` looks one up and names the known kinds
when it fails. New kinds (a drawer, a box...) are one file with a decorated class.
"""

from __future__ import annotations

from typing import TypeVar

from csgc.sim.objects.base import ObjectKind

_KINDS: dict[str, ObjectKind] = {}

K = TypeVar("K", bound=type[ObjectKind])


class UnknownObjectKind(KeyError):
    """No object kind is registered under the requested name."""

    def __init__(self, name: str, known: list[str]):
        self.name, self.known = name, known
        super().__init__(f"unknown object kind {name!r}; known: {', '.join(known) or '(none)'}")


def register_object_kind(cls: K) -> K:
    """Class decorator: register one instance of ``cls`` under ``cls.kind``."""
    name = getattr(cls, "kind", None)
    if not isinstance(name, str) or not name:
        raise TypeError(f"{cls.__name__} must define a non-empty class attribute 'kind'")
    if name in _KINDS:
        raise ValueError(
            f"object kind {name!r} is already registered by {type(_KINDS[name]).__name__}"
        )
    _KINDS[name] = cls()
    return cls


def object_kind(name: str) -> ObjectKind:
    """The registered builder for ``name``; raises :class:`UnknownObjectKind`."""
    try:
        return _KINDS[name]
    except KeyError:
        raise UnknownObjectKind(name, known_object_kinds()) from None


def known_object_kinds() -> list[str]:
    """Names of all registered kinds, sorted."""
    return sorted(_KINDS)
