"""Registry of estimators by name.

Strategies declare the estimators they need by name (``"mass_com"``, ``"resistance"``,
``"oe_reaction"``, ``"inclination"``, ``"grasp_state"``, ``"operational_force"``) and
build them with :func:`create`. Registration refuses duplicate names; lookups of an
unknown name list the known ones.
"""

from __future__ import annotations

from typing import Any, Callable, TypeVar

from .base import Estimator

E = TypeVar("E", bound=type[Estimator])

_REGISTRY: dict[str, type[Estimator]] = {}


class UnknownEstimatorError(KeyError):
    """Lookup of an estimator name that is not registered."""

    def __init__(self, name: str, known: tuple[str, ...]) -> None:
        self.name = name
        self.known = known
        super().__init__(f"unknown estimator {name!r}; known: {', '.join(known) or '(none)'}")

    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0])


def register(name: str) -> Callable[[E], E]:
    """Class decorator: register an :class:`Estimator` subclass under ``name``."""

    def decorate(cls: E) -> E:
        if not (isinstance(cls, type) and issubclass(cls, Estimator)):
            raise TypeError(f"{cls!r} is not an Estimator subclass")
        if name in _REGISTRY:
            raise ValueError(
                f"estimator name {name!r} already registered by {_REGISTRY[name].__qualname__}"
            )
        cls.name = name
        _REGISTRY[name] = cls
        return cls

    return decorate


def names() -> tuple[str, ...]:
    """Registered estimator names, sorted."""
    return tuple(sorted(_REGISTRY))


def get(name: str) -> type[Estimator]:
    """The estimator class registered as ``name``."""
    try:
        return _REGISTRY[name]
    except KeyError:
        raise UnknownEstimatorError(name, names()) from None


def create(name: str, **kwargs: Any) -> Estimator:
    """Instantiate the estimator registered as ``name`` with keyword parameters."""
    return get(name)(**kwargs)
