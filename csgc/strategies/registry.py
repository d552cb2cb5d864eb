"""The registry of Manipulation Strategies.

Strategies register by name with :func:`register_strategy`; a second registration under
the same name is refused. The compiler asks :meth:`StrategyRegistry.resolve` which
strategy serves a phase: the most specific matching :class:`PhasePattern` wins, and two
equally specific candidates are an error (the registry never guesses).

Third-party strategies come from Python entry points in the group ``csgc.strategies``
(each entry point names a module or a strategy class); they are loaded only by
:func:`load_entry_point_strategies`, which the command line calls when the user passes
``--plugins``: nothing named by a task file is ever imported.
"""

from __future__ import annotations

import difflib
from importlib import metadata
from typing import Any, Iterator, Mapping, TypeVar

from csgc.strategies.base import ManipulationStrategy

ENTRY_POINT_GROUP = "csgc.strategies"

S = TypeVar("S", bound=type[ManipulationStrategy])


class StrategyRegistryError(ValueError):
    """A registration or lookup the registry refuses (duplicate, unknown, ambiguous)."""


class StrategyRegistry:
    """Name -> strategy class, with phase resolution."""

    def __init__(self) -> None:
        self._by_name: dict[str, type[ManipulationStrategy]] = {}

    def add(self, cls: type[ManipulationStrategy]) -> None:
        """Register ``cls`` under ``cls.name``; refuses empty and duplicate names."""
        if not cls.name:
            raise StrategyRegistryError(f"{cls.__qualname__} has no name")
        if cls.name in self._by_name:
            other = self._by_name[cls.name]
            raise StrategyRegistryError(
                f"strategy '{cls.name}' is already registered by "
                f"{other.__module__}.{other.__qualname__}"
            )
        if not cls.serves:
            raise StrategyRegistryError(f"strategy '{cls.name}' serves no phase")
        if not cls.outcomes:
            raise StrategyRegistryError(f"strategy '{cls.name}' declares no outcome")
        self._by_name[cls.name] = cls

    def get(self, name: str) -> type[ManipulationStrategy]:
        """The strategy called ``name``; the error lists the known ones."""
        try:
            return self._by_name[name]
        except KeyError:
            close = difflib.get_close_matches(name, self._by_name, n=1)
            hint = f"did you mean '{close[0]}'? " if close else ""
            raise StrategyRegistryError(
                f"unknown strategy '{name}'; {hint}known: {', '.join(self.names())}"
            ) from None

    def names(self) -> list[str]:
        return sorted(self._by_name)

    def __iter__(self) -> Iterator[type[ManipulationStrategy]]:
        return iter(self._by_name[n] for n in self.names())

    def __len__(self) -> int:
        return len(self._by_name)

    def __contains__(self, name: object) -> bool:
        return name in self._by_name

    def candidates(self, phase: Mapping[str, Any]) -> list[tuple[int, type[ManipulationStrategy]]]:
        """(specificity, strategy) for every strategy serving ``phase``, best first."""
        found = []
        for cls in self:
            best = max((p.specificity for p in cls.serves if p.matches(phase)), default=None)
            if best is not None:
                found.append((best, cls))
        found.sort(key=lambda item: (-item[0], item[1].name))
        return found

    def resolve(self, phase: Mapping[str, Any]) -> type[ManipulationStrategy]:
        """The one strategy that serves ``phase`` (a CSG node's attributes)."""
        found = self.candidates(phase)
        if not found:
            raise StrategyRegistryError(
                f"no strategy serves phase '{phase.get('name')}' (key '{phase.get('key')}', "
                f"primitive '{phase.get('primitive')}'); known strategies: {', '.join(self.names())}"
            )
        if len(found) > 1 and found[0][0] == found[1][0]:
            tied = [cls.name for spec, cls in found if spec == found[0][0]]
            raise StrategyRegistryError(
                f"phase '{phase.get('name')}' is served equally well by {', '.join(tied)}; "
                "make one pattern more specific"
            )
        return found[0][1]


REGISTRY = StrategyRegistry()


def register_strategy(cls: S) -> S:
    """Class decorator: add a strategy to the global :data:`REGISTRY`."""
    REGISTRY.add(cls)
    return cls


def load_entry_point_strategies(registry: StrategyRegistry = REGISTRY) -> list[str]:
    """Import the strategies installed under the ``csgc.strategies`` entry-point group.

    An entry point may name a module (its strategies register themselves on import) or a
    :class:`ManipulationStrategy` subclass (registered here if it is not already).
    Returns the names of the entry points loaded.
    """
    loaded = []
    for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
        obj = ep.load()
        if isinstance(obj, type) and issubclass(obj, ManipulationStrategy):
            if obj.name not in registry:
                registry.add(obj)
        loaded.append(ep.name)
    return loaded


def strategy_table(registry: StrategyRegistry = REGISTRY) -> list[dict[str, Any]]:
    """The registry as rows (for ``csgc strategies`` and docs)."""
    return [cls.describe() for cls in registry]

