"""The Manipulation Strategies (paper Sec. IV) and their registry.

Importing this package registers the built-in strategies, one file per family:
reach, grasp, push, lift, pivot, release. See :mod:`csgc.strategies.registry`.
"""

from csgc.strategies import grasp, lift, pivot, push, reach, release  # noqa: F401  (registration)
from csgc.strategies.base import ManipulationStrategy, PhasePattern, StrategyNotImplemented
from csgc.strategies.registry import (
    REGISTRY,
    StrategyRegistry,
    StrategyRegistryError,
    load_entry_point_strategies,
    register_strategy,
)

__all__ = [
    "REGISTRY",
    "ManipulationStrategy",
    "PhasePattern",
    "StrategyNotImplemented",
    "StrategyRegistry",
    "StrategyRegistryError",
    "load_entry_point_strategies",
    "register_strategy",
]
